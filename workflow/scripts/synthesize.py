"""Rule synthesize: write the synthetic recordings (MCAP + ground truth) and their manifest."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.config import DataConfig
    from obstacle_phase.synth import write_synthetic_dataset
    from obstacle_phase.synth.config import SynthConfig

    write_synthetic_dataset(
        Path(run.params["out_dir"]),
        run.cfg("synth", SynthConfig),
        run.cfg("data", DataConfig).subjects,
        seed=run.seed,
        progress=run.progress,
        manifest_out=Path(run.output.manifest),
        subjects_out=Path(run.output.subjects),
        workers=run.threads,
        side_view_out=Path(run.output.side_view),
    )


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
