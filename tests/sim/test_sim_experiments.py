"""The rate and noise experiments on in-memory trials: chunking, seeds, pooling, the inset, the headline."""

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.config import PaperConfig
from obstacle_phase.phase import PhaseConfig
from obstacle_phase.sim.config import NoiseConfig, RateConfig
from obstacle_phase.sim.experiments import (
    NOISE_COLUMNS,
    gather_noise,
    run_noise_levels,
    run_rate_sim,
    summarise_noise,
    summarise_rate,
    worst_match_inset,
)
from obstacle_phase.sim.headline import headline_table
from obstacle_phase.sim.levels import chunk_levels, sigma_levels

NOISE = NoiseConfig(sigma_deg_step=0.925, seeds_per_level=2, methods=["estimator"])


@pytest.fixture(scope="module")
def sweep(sim_inputs):
    return run_noise_levels(sim_inputs, NOISE, PhaseConfig(), sigma_levels(NOISE), seed=0)


def test_noise_chunks_gather_to_the_unchunked_sweep(sim_inputs, sweep):
    parts = [run_noise_levels(sim_inputs, NOISE, PhaseConfig(), c, seed=0)
             for c in chunk_levels(sigma_levels(NOISE), 3)]
    pd.testing.assert_frame_equal(gather_noise(parts[::-1]), gather_noise([sweep]))
    assert list(sweep.columns) == NOISE_COLUMNS
    assert len(sweep) == 4 * 2 * 3  # levels x seeds x trials


def test_same_seed_same_sweep_and_another_seed_changes_it(sim_inputs, sweep):
    lv = sigma_levels(NOISE)[-1:]
    a = run_noise_levels(sim_inputs, NOISE, PhaseConfig(), lv, seed=0)
    b = run_noise_levels(sim_inputs, NOISE, PhaseConfig(), lv, seed=7)
    pd.testing.assert_frame_equal(a.reset_index(drop=True),
                                  sweep[sweep.sigma_deg == lv[0]].reset_index(drop=True))
    assert not np.allclose(a["progress_rmse"], b["progress_rmse"])


def test_noise_seed_j_uses_model_seed_j_mod_S(sweep):
    assert (sweep["model_seed"] == sweep["seed"] % 2).all()


def test_noise_summary_pools_trials_then_averages_seeds(sweep):
    s = summarise_noise(sweep, 0.05)
    row = s[(s.sigma_deg == s.sigma_deg.max()) & (s.method == "estimator")].iloc[0]
    g = sweep[sweep.sigma_deg == s.sigma_deg.max()]
    per_seed = [np.sqrt(np.sum(x.n_updates * x.progress_rmse**2) / x.n_updates.sum()) for _, x in g.groupby("seed")]
    assert row.progress_rmse == pytest.approx(np.mean(per_seed))
    assert row.progress_rmse_sd == pytest.approx(np.std(per_seed, ddof=1))
    assert row.n_seeds == 2 and row.n_trials == 3


def test_more_noise_gives_more_progress_error(sweep):
    s = summarise_noise(sweep, 0.05).sort_values("sigma_deg")
    # 0.05 deg vs 2.825 deg of noise on a 60-80 deg swing: the error must not fall
    assert s.progress_rmse.iloc[-1] >= s.progress_rmse.iloc[0]


def test_rate_table_has_every_rate_and_method_and_no_skips_with_fixed_latency(sim_inputs):
    cfg = RateConfig(rates_hz=[25.0, 150.0], methods=["estimator"], latency_mode="fixed")
    trials, latency = run_rate_sim(sim_inputs, cfg, PhaseConfig())
    assert len(trials) == 2 * 2 * 3
    assert (trials.n_skipped == 0).all()
    table = summarise_rate(trials, cfg.latency_mode, cfg.tolerance)
    assert set(zip(table.rate_hz, table.method)) == {(25.0, "estimator"), (150.0, "estimator")}
    assert table.n_model_seeds.eq(2).all() and table.latency_mode.eq("fixed").all()
    # 150 Hz streams six times the samples of 25 Hz
    n = table.set_index("rate_hz").n_updates
    assert 5.0 < n[150.0] / n[25.0] < 7.0
    assert (latency.latency_median_ms > 0).all()


def test_inset_is_the_worst_match_at_the_inset_level(sim_inputs, sweep):
    ins = worst_match_inset(sim_inputs, NOISE, PhaseConfig(), sweep, seed=0)
    at = sweep[(sweep.sigma_deg == 2.825) & (sweep.method == "estimator")]
    worst = at.loc[at.progress_max_error.idxmax()]
    assert float(ins["sigma_deg"]) == 2.825
    assert str(ins["trial_id"]) == worst.trial_id and int(ins["noise_seed"]) == worst.seed
    assert float(ins["update_error"]) == pytest.approx(worst.progress_max_error, abs=1e-12)
    assert ins["cs_noisy_deg"].shape == ins["cs_true_deg"].shape == ins["cs_progress"].shape
    assert ins["matched_deg"].shape == ins["matched_progress"].shape
    assert ins["rs_deg"].size == 100
    # the noise on CS has roughly the level's sigma (a few dozen samples: loose bound)
    resid = ins["cs_noisy_deg"] - ins["cs_true_deg"]
    assert 0.4 * 2.825 < resid.std() < 2.0 * 2.825


def _tables(rate_acc=1.0, rmse_lo=0.010, rmse_hi=0.020):
    angle = pd.DataFrame({"joint": ["knee", "thigh", "knee", "thigh"], "model_seed": [0, 0, 1, 1],
                          "nrmse_pct": [6.0, 9.0, 6.5, 9.5], "r": [0.99, 0.96, 0.98, 0.95],
                          "mean_nrmse_pct": [7.0, 10.0, 7.0, 10.0], "mean_r": [0.97, 0.94, 0.97, 0.94]})
    rate = pd.DataFrame({"rate_hz": [25.0, 150.0], "method": "estimator", "accuracy": [rate_acc, 1.0],
                         "accuracy_sd": 0.0, "latency_mode": "fixed", "n_skipped": 0})
    rows = []
    for sigma, r in [(0.05, rmse_lo), (0.5, rmse_lo + 0.001), (2.0, rmse_hi)]:
        for seed in (0, 1):
            rows.append({"sigma_deg": sigma, "seed": seed, "trial_id": "A/1", "method": "estimator",
                         "model_seed": 0, "progress_rmse": r, "progress_max_error": 2 * r, "accuracy": 1.0,
                         "knee_rmse_deg": 1.0, "n_updates": 50})
    trials = pd.DataFrame({"trial_id": ["A/1", "A/2"], "source": "synthetic", "status": ["ok", "skipped: x"]})
    return angle, rate, pd.DataFrame(rows), trials


def test_headline_states_each_claim_its_verdict_source_and_skipped_trials():
    t = headline_table(*_tables(), paper_cfg=PaperConfig(), rate_cfg=RateConfig(), noise_cfg=NoiseConfig())
    by = {c.split(" (")[0]: r for c, r in zip(t.claim, t.to_dict("records"))}
    knee = by["knee angle normalised RMSE"]
    assert knee["project_value"] == pytest.approx(6.25) and knee["project_sd"] == pytest.approx(np.std([6, 6.5], ddof=1))
    assert knee["holds"] and not by["thigh angle normalised RMSE"]["holds"]  # 9.25 > 8.71
    assert by["knee angle Pearson r"]["holds"] and not by["thigh angle Pearson r"]["holds"]
    assert by["phase accuracy at every rate 25-150 Hz"]["holds"]
    assert by["no effect of noise below sigma 1 deg"]["project_value"] == pytest.approx(0.1)
    assert by["no effect of noise below sigma 1 deg"]["holds"]
    assert by["progress RMSE within 2.4 % up to sigma 2 deg"]["holds"]
    assert set(t.source) == {"synthetic"}
    assert "A/2 (skipped: x)" in by["trials used"]["detail"]


def test_a_prediction_row_holds_only_when_the_network_also_beats_the_training_mean_trajectory():
    angle, rate, sweep, trials = _tables()
    # the network as good as the paper on the knee (6.25 % <= 6.78 %) but no better than the mean curve
    angle["mean_nrmse_pct"] = [6.0, 10.0, 6.0, 10.0]
    t = headline_table(angle, rate, sweep, trials, paper_cfg=PaperConfig(), rate_cfg=RateConfig(),
                       noise_cfg=NoiseConfig())
    by = {c.split(" (")[0]: r for c, r in zip(t.claim, t.to_dict("records"))}
    knee = by["knee angle normalised RMSE"]
    assert knee["baseline_value"] == pytest.approx(6.0) and not knee["holds"]
    assert "does NOT beat" in knee["detail"]
    assert by["knee angle Pearson r"]["baseline_value"] == pytest.approx(0.97) and by["knee angle Pearson r"]["holds"]
    # without the baseline in the table no prediction row can hold
    t = headline_table(angle.drop(columns=["mean_nrmse_pct", "mean_r"]), rate, sweep, trials,
                       paper_cfg=PaperConfig(), rate_cfg=RateConfig(), noise_cfg=NoiseConfig())
    assert not t[t.claim.str.contains("angle")]["holds"].any()
    assert np.isnan(t.loc[t.claim.str.startswith("phase accuracy"), "baseline_value"]).all()


def test_headline_reads_the_evaluate_rules_per_joint_table():
    angle = pd.DataFrame({"joint": ["knee", "thigh"], "nrmse_pct_mean": [6.0, 8.0], "nrmse_pct_sd": [0.5, 0.2],
                          "r_mean": [0.99, 0.97], "r_sd": [0.001, 0.002], "r2_mean": [0.98, 0.94],
                          "n_seeds": [3, 3], "mean_nrmse_pct": [7.0, 9.0], "mean_r": [0.97, 0.95]})
    _, rate, sweep, trials = _tables()
    t = headline_table(angle, rate, sweep, trials, paper_cfg=PaperConfig(), rate_cfg=RateConfig(),
                       noise_cfg=NoiseConfig())
    thigh = t[t.claim == "thigh angle normalised RMSE"].iloc[0]
    assert thigh.project_value == 8.0 and thigh.project_sd == 0.2 and thigh.holds
    assert "r^2 0.94" in t[t.claim == "thigh angle Pearson r"].iloc[0].detail


def test_headline_fails_claims_the_numbers_break():
    t = headline_table(*_tables(rate_acc=0.97, rmse_hi=0.03), paper_cfg=PaperConfig(),
                       rate_cfg=RateConfig(), noise_cfg=NoiseConfig())
    holds = dict(zip([c.split(" (")[0] for c in t.claim], t.holds))
    assert holds["phase accuracy at every rate 25-150 Hz"] is False
    assert holds["progress RMSE within 2.4 % up to sigma 2 deg"] is False


class RecordingPredictor:
    """A test double of ``model.predictor.Predictor``: returns the pre-thigh window's mean as a flat thigh and
    records the inputs it was given."""

    class shapes:
        ankle_length = 30
        pre_length = 10

    def __init__(self):
        self.calls = []

    def predict(self, ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg=None):
        self.calls.append((np.asarray(ankle_height_mm), np.asarray(pre_thigh_deg), leg_length_mm, onset_knee_deg))
        return np.full(100, float(np.mean(pre_thigh_deg))), np.full(100, float(onset_knee_deg))


def _inputs_with_recordings(sim_inputs):
    from obstacle_phase.sim.experiments import SimInputs, SimTrial

    trials = []
    for tr in sim_inputs.trials:
        sw = tr.swing
        angles = pd.DataFrame({"t_s": sw.t_s, "thigh_deg": sw.thigh_deg, "knee_deg": sw.knee_deg,
                               "ankle_height_mm": 100 * np.sin(np.pi * np.clip(sw.t_s / 0.15, 0, 1))})
        seg = pd.Series({"pre_start_t_s": sw.t_s[0], "onset_t_s": sw.onset_t_s, "ankle_start_t_s": 0.0,
                         "ankle_end_t_s": 0.15, "leg_length_mm": 890.0})
        trials.append(SimTrial(tr.trial_id, sw, tr.thigh_ref_deg, tr.knee_ref_deg, angles, seg))
    return SimInputs(trials, sim_inputs.model_seeds, sim_inputs.mean_train_duration_s)


def test_predict_at_rate_reads_the_networks_inputs_from_the_sampled_signals(sim_inputs):
    from obstacle_phase.sim.experiments import predict_at_rate

    inputs = _inputs_with_recordings(sim_inputs)
    preds = {0: RecordingPredictor(), 1: RecordingPredictor()}
    out = predict_at_rate(inputs, preds, 25.0)
    assert len(preds[0].calls) == len(preds[1].calls) == len(inputs.trials)
    ankle, pre, leg, onset_knee = preds[0].calls[0]
    assert ankle.shape == (30,) and pre.shape == (10,) and leg == 890.0
    sw = inputs.trials[0].swing
    # the window is read from the 25 Hz samples (grid anchored at the pre-window's start), not the recording
    a = inputs.trials[0].angles
    grid = sw.t_s[0] + np.arange(0, int((sw.t_s[-1] - sw.t_s[0]) * 25) + 1) / 25.0
    sampled = np.interp(grid, a.t_s, a.ankle_height_mm)
    np.testing.assert_allclose(ankle, np.interp(np.linspace(0, 0.15, 30), grid, sampled), atol=1e-9)
    native = np.interp(np.linspace(0, 0.15, 30), a.t_s, a.ankle_height_mm)
    assert np.max(np.abs(ankle - native)) > 5.0  # 4 samples of a 0.15 s bump lose its shape
    assert onset_knee == pytest.approx(np.interp(sw.onset_t_s, grid, np.interp(grid, a.t_s, a.knee_deg)))
    assert out.trials[0].thigh_ref_deg.shape == (2, 100)
    with pytest.raises(Exception, match="model seed"):
        predict_at_rate(inputs, {0: RecordingPredictor()}, 25.0)


def test_rate_sim_uses_the_references_predicted_for_each_rate(sim_inputs):
    inputs = _inputs_with_recordings(sim_inputs)
    seen = []

    def at_rate(rate_hz):
        seen.append(rate_hz)
        return inputs

    cfg = RateConfig(rates_hz=[25.0, 50.0], methods=["estimator"], latency_mode="fixed")
    trials, _ = run_rate_sim(inputs, cfg, PhaseConfig(), inputs_at_rate=at_rate)
    assert seen == [25.0, 50.0] and len(trials) == 2 * 2 * 3


def _files(tmp_path, sim_inputs, drop=None, extra_trial=False):
    rows, segs = [], []
    for i, tr in enumerate(sim_inputs.trials):
        sw = tr.swing
        rows.append(pd.DataFrame({"trial_id": tr.trial_id, "t_s": sw.t_s, "thigh_deg": sw.thigh_deg,
                                  "knee_deg": sw.knee_deg, "ankle_height_mm": 0.0}))
        segs.append({"trial_id": tr.trial_id, "subject": "A", "split": "test", "onset_t_s": sw.onset_t_s,
                     "end_t_s": sw.end_t_s, "pre_start_t_s": sw.t_s[0], "swing_duration_s": 0.7})
    segs.append({**segs[0], "trial_id": "A/train", "split": "train"})
    pd.concat(rows).to_parquet(tmp_path / "angles.parquet")
    pd.DataFrame(segs).to_parquet(tmp_path / "segments.parquet")
    ids = [t.trial_id for t in sim_inputs.trials] + (["B/ghost"] if extra_trial else [])
    n = len(ids)
    arrays = {"trial_id": np.array(ids), "model_seeds": np.array([0]),
              "thigh_pred_deg": np.zeros((1, n, 100)), "knee_pred_deg": np.zeros((1, n, 100))}
    if drop:
        arrays.pop(drop)
    np.savez(tmp_path / "predictions.npz", **arrays)
    return tmp_path / "angles.parquet", tmp_path / "segments.parquet", tmp_path / "predictions.npz"


def test_bad_simulation_inputs_fail_naming_the_file_and_field(sim_inputs, tmp_path):
    from obstacle_phase.errors import DataError
    from obstacle_phase.sim.experiments import load_sim_inputs

    good = load_sim_inputs(*_files(tmp_path, sim_inputs))
    assert [t.trial_id for t in good.trials] == [t.trial_id for t in sim_inputs.trials]
    assert good.mean_train_duration_s == pytest.approx(0.7)
    with pytest.raises(DataError, match=r"predictions\.npz: array 'knee_pred_deg' missing"):
        load_sim_inputs(*_files(tmp_path, sim_inputs, drop="knee_pred_deg"))
    with pytest.raises(DataError, match=r"trial_id \['B/ghost'\] not among the test trials"):
        load_sim_inputs(*_files(tmp_path, sim_inputs, extra_trial=True))


def test_headline_keeps_the_papers_method_for_the_reproduction_rows_and_puts_the_trackers_beside():
    angle, rate, sweep, trials = _tables(rate_acc=0.9, rmse_hi=0.03)
    trk_rate = rate.assign(method="tracker", accuracy=[1.0, 1.0])
    trk_sweep = sweep.assign(method="tracker", progress_rmse=0.01)
    t = headline_table(angle, pd.concat([rate, trk_rate]), pd.concat([sweep, trk_sweep]), trials,
                       paper_cfg=PaperConfig(), rate_cfg=RateConfig(), noise_cfg=NoiseConfig())
    paper = t[~t.claim.str.contains("tracker") & t.claim.str.startswith("phase accuracy")].iloc[0]
    tracker = t[t.claim.str.contains(r"\[tracker") & t.claim.str.startswith("phase accuracy")].iloc[0]
    assert paper.project_value == pytest.approx(90.0) and not paper.holds
    assert tracker.project_value == pytest.approx(100.0) and tracker.holds
    trk_noise = t[t.claim.str.contains(r"\[tracker") & t.claim.str.startswith("progress RMSE")].iloc[0]
    assert trk_noise.project_value == pytest.approx(1.0) and trk_noise.holds
    assert t.claim.iloc[-1].startswith("trials used")
