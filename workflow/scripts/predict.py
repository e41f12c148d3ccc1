"""Rule predict: every seed's thigh and knee predictions for the held-out test trials -> predictions.npz."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.model.predictor import Predictor
    from obstacle_phase.model.stages import predict_test, trials_of, write_predictions
    from obstacle_phase.model.data import load_dataset

    test = trials_of(load_dataset(Path(run.input.dataset)), "test", run.input.dataset)
    models = list(run.input.models) if isinstance(run.input.models, (list, tuple)) else [run.input.models]
    predictors = [Predictor.load(Path(m)) for m in models]
    seeds = [int(p.meta.get("model_seed", i)) for i, p in enumerate(predictors)]
    write_predictions(Path(run.output.predictions), predict_test(test, predictors, seeds))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
