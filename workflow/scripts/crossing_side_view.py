"""Rule crossing_side_view: every default trial's foot paths over its obstacle, the Kiel crossing beside."""

from pathlib import Path

from obstacle_phase.workflow_io import log, stage_main


def main(run):
    from obstacle_phase.config import DataConfig
    from obstacle_phase.synth.config import SynthConfig
    from obstacle_phase.synth.side_view import kiel_paths, plot_side_view, side_view_paths

    paths = side_view_paths(run.cfg("synth", SynthConfig), run.cfg("data", DataConfig).subjects, run.seed)
    motion = [str(f) for f in run.input.kiel if str(f).endswith("_motion.tsv")]
    kiel = kiel_paths(motion[0]) if motion else []
    for role in ("leading", "trailing"):
        inside = [p["trial"] for p in paths if p["role"] == role and p["inside"]]
        log.info("%s: %d of %d swings with a foot point inside the obstacle", role, len(inside),
                 sum(p["role"] == role for p in paths))
    log.info("%s", plot_side_view(paths, kiel, Path(run.output.png)))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
