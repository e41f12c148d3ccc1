"""Rule train: the winning genome retrained on all training trials with model seed ``{model_seed}``."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.model.config import ModelConfig, TrainConfig
    from obstacle_phase.model.genome import read_yaml
    from obstacle_phase.model.stages import train_final, trials_of
    from obstacle_phase.model.data import load_dataset

    model_cfg = run.cfg("model", ModelConfig)
    trials = trials_of(load_dataset(Path(run.input.dataset)), "train", run.input.dataset)
    genome = read_yaml(Path(run.input.best), model_cfg)
    predictor = train_final(trials, genome, model_cfg, run.cfg("train", TrainConfig), run.seed,
                            int(run.wildcards.model_seed))
    predictor.save(Path(run.output.model))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
