"""Rule crossing_side_view: the default synthetic trials' foot paths over their obstacles (the Kiel crossing
beside when present)."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.config import PlotConfig
    from obstacle_phase.figures.crossing_side_view import plot_crossing_side_view
    from obstacle_phase.synth.side_view import kiel_paths, load_paths

    kiel = [str(f) for f in run.input.kiel]
    motion = next((f for f in kiel if f.endswith("_motion.tsv")), None)
    plot_crossing_side_view(load_paths(run.input.paths), kiel_paths(motion) if motion else [],
                            run.cfg("plot", PlotConfig), Path(run.output.png))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
