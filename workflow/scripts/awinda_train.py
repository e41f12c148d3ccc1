"""Rule awinda_train: the GA's genome trained on the train tests' pairs with model seed ``{model_seed}``."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.model.config import ModelConfig, TrainConfig
    from obstacle_phase.model.genome import read_yaml
    from obstacle_phase.model.stages import train_final
    from obstacle_phase.realimu.config import AwindaConfig
    from obstacle_phase.realimu.pipeline import train_dataset

    cfg = run.cfg("awinda", AwindaConfig)
    model_cfg = run.cfg("model", ModelConfig)
    ds = train_dataset(run.input.sessions, run.input.pairs, cfg)
    predictor = train_final(ds, read_yaml(Path(run.input.best), model_cfg), model_cfg, run.cfg("train", TrainConfig),
                            run.seed, int(run.wildcards.model_seed))
    predictor.save(Path(run.output.model))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
