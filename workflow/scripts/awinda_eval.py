"""Rule awinda_eval: the held-out experiments (prediction, rates, noise, trigger), tables and figures."""

from pathlib import Path

from obstacle_phase.workflow_io import stage_main


def main(run):
    from obstacle_phase.config import PaperConfig
    from obstacle_phase.model.config import ModelConfig
    from obstacle_phase.model.predictor import Predictor
    from obstacle_phase.phase.config import PhaseConfig
    from obstacle_phase.realimu import experiments as E
    from obstacle_phase.realimu import report as R
    from obstacle_phase.realimu.config import AwindaConfig
    from obstacle_phase.realimu.pipeline import held_out, predictions
    from obstacle_phase.tables import write_table

    cfg = run.cfg("awinda", AwindaConfig)
    phase_cfg = run.cfg("phase", PhaseConfig)
    o = run.output
    train, test, sessions, pairs, level = held_out(run.input, cfg)
    predictors = [Predictor.load(p) for p in run.input.models]
    pred = predictions(test, predictors)
    angle = E.angle_accuracy(test, pred, train, run.cfg("model", ModelConfig).knee_blend_fraction)
    write_table(angle, Path(o.angle_accuracy), float_format="%.6g")
    write_table(pairs, Path(o.pairs), float_format="%.6g")
    rate_trials, noise_trials = E.progress_trials(sessions, pairs, test, pred, train, cfg, phase_cfg, run.seed,
                                                  progress=run.progress)
    rate = E.rate_table(rate_trials, cfg)
    write_table(rate, Path(o.rate_accuracy), float_format="%.6g")
    write_table(noise_trials, Path(o.noise_sweep), float_format="%.6g")
    noise = E.summarise(noise_trials, ["sigma_deg"], cfg.methods)
    write_table(noise, Path(o.noise_summary), float_format="%.6g")
    expected = float(train.swing_duration_s.mean())
    trig = E.trigger_counts(sessions, pairs, level, predictors[0], cfg, expected)
    write_table(trig, Path(o.trigger), float_format="%.6g")
    head = R.headline(angle, rate, noise, trig, run.cfg("paper", PaperConfig), "+".join(cfg.test_tests))
    write_table(head, Path(o.headline), float_format="%.6g")
    Path(o.headline_md).write_text(R.markdown(head), encoding="utf-8")
    mth, mkn = E.mean_trajectory(train)
    R.fig_prediction(test, pred, mth, mkn, o.fig5)
    R.fig_noise(noise, o.fig6)
    R.fig_rate(rate, o.rate_fig)


if __name__ == "__main__":
    stage_main(main, snakemake=globals().get("snakemake"))
