"""Rule awinda_ga: the GA at a small budget on the train tests' pairs only."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.model.config import ModelConfig, TrainConfig
    from obstacle_phase.phase.config import PhaseConfig
    from obstacle_phase.realimu.config import AwindaConfig
    from obstacle_phase.realimu.pipeline import ga_config, train_dataset
    from obstacle_phase.search.config import GAConfig
    from obstacle_phase.search.stage import search_dataset, write_search_outputs

    cfg = run.cfg("awinda", AwindaConfig)
    ds = train_dataset(run.input.sessions, run.input.pairs, cfg)
    result = search_dataset(ds, ga_config(cfg, run.cfg("ga", GAConfig)), run.cfg("model", ModelConfig),
                            run.cfg("train", TrainConfig), run.cfg("phase", PhaseConfig), run.seed,
                            cfg.pre_fraction, threads=run.threads, progress=run.progress)
    write_search_outputs(result, Path(run.output.history), Path(run.output.best))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
