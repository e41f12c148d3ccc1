"""Rule ga_search: genetic architecture search on the training trials -> history.csv, best_genome.yaml.

Checkpointed per generation under results/ga/checkpoint/ (not a rule output, so a killed job resumes).
Candidates run in ``threads`` spawned processes; the ``__main__`` guard keeps those from rerunning this script.
"""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.config import SegmentConfig
    from obstacle_phase.model.config import ModelConfig, TrainConfig
    from obstacle_phase.phase.config import PhaseConfig
    from obstacle_phase.search.config import GAConfig
    from obstacle_phase.search.stage import search_dataset, write_search_outputs
    from obstacle_phase.model.data import load_dataset

    result = search_dataset(load_dataset(Path(run.input.dataset)), run.cfg("ga", GAConfig),
                            run.cfg("model", ModelConfig), run.cfg("train", TrainConfig),
                            run.cfg("phase", PhaseConfig), run.seed, run.cfg("segment", SegmentConfig).pre_fraction,
                            threads=run.threads, checkpoint_dir=Path(run.params["checkpoint_dir"]),
                            progress=run.progress)
    write_search_outputs(result, Path(run.output.history), Path(run.output.best))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
