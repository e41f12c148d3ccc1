"""Rule evaluate: angle accuracy of the test predictions beside the paper's values and the training-mean
trajectory's -> angle_accuracy.csv/.md."""

from pathlib import Path

from obstacle_phase.workflow_io import log, stage_main


def main(run):
    from obstacle_phase.config import PaperConfig
    from obstacle_phase.model.stages import angle_accuracy, read_predictions
    from obstacle_phase.tables import write_table

    from obstacle_phase.model.data import load_dataset

    train = load_dataset(Path(run.input.dataset)).subset("train")
    train_mean = {"thigh": train.thigh_deg.mean(axis=0), "knee": train.knee_deg.mean(axis=0)}
    table, per_seed = angle_accuracy(read_predictions(Path(run.input.predictions)),
                                     run.cfg("paper", PaperConfig), train_mean)
    for _, r in table.iterrows():
        log.info("%s: network nrmse %.3f %% vs training-mean trajectory %.3f %%; predicted peak SD %.2f deg "
                 "(true %.2f)", r.joint, r.nrmse_pct_mean, r.mean_nrmse_pct, r.pred_peak_sd_deg,
                 r.true_peak_sd_deg)
    for _, r in per_seed.iterrows():
        log.info("seed %d %s: nrmse %.3f %%, rmse %.3f deg, r %.4f", r.model_seed, r.joint, r.nrmse_pct,
                 r.rmse_deg, r.r)
    write_table(table, Path(run.output.csv), Path(run.output.md), float_format="%.6g")


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
