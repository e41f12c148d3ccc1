"""Rule headline: the paper's headline numbers beside this run's, with spread, verdict and data source."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    import pandas as pd

    from obstacle_phase.config import PaperConfig
    from obstacle_phase.figures.headline import write_headline
    from obstacle_phase.sim.config import NoiseConfig, RateConfig
    from obstacle_phase.sim.headline import headline_table

    read = {"dtype": {"trial_id": str, "method": str}}
    # the real-crossing tables are inputs only when their datasets are present (workflow/rules/real.smk)
    real = pd.read_csv(run.input.real_table, **read) if run.input.get("real_table") else None
    real_imu = pd.read_csv(run.input.real_imu_table, **read) if run.input.get("real_imu_table") else None
    awinda = pd.read_csv(run.input.awinda_headline) if run.input.get("awinda_headline") else None
    table = headline_table(
        pd.read_csv(run.input.angle_accuracy), pd.read_csv(run.input.rate_table, **read),
        pd.read_csv(run.input.noise_table, **read),
        pd.read_csv(run.input.trials, dtype={"trial_id": str, "subject": str, "trial": str}),
        paper_cfg=run.cfg("paper", PaperConfig), rate_cfg=run.cfg("rate", RateConfig),
        noise_cfg=run.cfg("noise", NoiseConfig), real=real, real_imu=real_imu, awinda=awinda)
    write_headline(table, Path(run.output.csv), Path(run.output.md))


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
