"""The real-crossing harness (obstacle_phase.sim.real) on small synthetic Xu-shaped tables."""

import numpy as np
import pandas as pd
import pytest
from xu_fixture import walk_angles, xu_table

from obstacle_phase.errors import DataError
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.sim import real as R
from obstacle_phase.sim.config import RealConfig
from obstacle_phase.swings import detect_awinda_crossings


def small_cfg(**kw):
    base = {"rates_hz": [25.0, 100.0], "rate_sigmas_deg": [0.0], "sigmas_deg": [0.0, 2.0], "noise_rate_hz": 100.0,
            "trials_per_group": 1, "latency_mode": "fixed", "n_chunks": 2}
    base.update(kw)
    return RealConfig(**base)


@pytest.fixture(scope="module")
def table():
    return xu_table()


def test_clocked_swing_puts_the_cycle_points_on_the_trial_clock(table):
    row = table.iloc[3]
    sw = R.clocked_swing(row, 1.3, "k")
    s, e = int(row["swing_start_idx"]), int(row["swing_end_idx"])
    assert sw.onset_t_s == pytest.approx(s / 100 * 1.3)
    assert sw.end_t_s == pytest.approx(e / 100 * 1.3)
    assert sw.t_s[0] == 0.0 and sw.t_s[-1] == pytest.approx(sw.end_t_s)
    # the spline passes through every point of the cycle (at i / 100 of the cycle)
    pts = np.arange(0, e + 1) / 100 * 1.3
    np.testing.assert_allclose(np.interp(pts, sw.t_s, sw.thigh_deg), row["hip_deg"][: e + 1], atol=1e-6)
    np.testing.assert_allclose(np.interp(pts, sw.t_s, sw.knee_deg), row["knee_deg"][: e + 1], atol=1e-6)


def test_loo_reference_is_the_mean_of_the_other_trials_only(table):
    g = table[(table.subject == "AB01") & (table.limb == "left") & (table.height_mm == 75)]
    th, kn, share = R.loo_reference(g, int(g.iloc[0]["trial"]), 50)
    others = g.iloc[1:]
    want = np.mean([R.swing_curve(r.hip_deg, r.swing_start_idx, r.swing_end_idx, 50) for r in others.itertuples()],
                   axis=0)
    np.testing.assert_allclose(th, want)
    assert kn.shape == (50,)
    assert share == pytest.approx(np.mean((others.swing_end_idx - others.swing_start_idx) / 100))
    with pytest.raises(DataError, match="no other trial"):
        R.loo_reference(g.iloc[:1], int(g.iloc[0]["trial"]), 50)


def test_perturbation_sizes_act_as_stated():
    c = np.sin(np.linspace(0, np.pi, 101)) * 50 + 10
    np.testing.assert_allclose(R.perturb(c, 1.0, 0.0, 0.0), c)
    # amplitude about the start value, offset added
    np.testing.assert_allclose(R.perturb(c, 1.1, 2.0, 0.0), 10 + 1.1 * (c - 10) + 2.0)
    # the timing warp keeps the ends and moves the peak earlier by about the warp (0.05 of the swing)
    w = R.perturb(c, 1.0, 0.0, 0.05)
    assert w[0] == pytest.approx(c[0]) and w[-1] == pytest.approx(c[-1])
    assert np.argmax(c) - np.argmax(w) == pytest.approx(5, abs=1)


def test_cases_clock_split_and_reference_kinds(table):
    cfg = small_cfg()
    cases = R.xu_cases(table, cfg, seed=0)
    # 2 subjects x 2 limbs x 2 heights, 1 trial each, two reference kinds; h0 never streams
    assert len(cases) == 16
    info = pd.DataFrame([c.info for c in cases])
    assert set(info["height_mm"]) == {75, 150}
    assert set(info.loc[info.subject == "AB07", "split"]) == {"held_out"}
    assert set(info.loc[info.subject == "AB01", "split"]) == {"tuning"}
    assert info["cycle_duration_s"].between(cfg.cycle_duration_s_min, cfg.cycle_duration_s_max).all()
    # the perturbed reference errs more than the leave-one-out mean
    by = info.groupby("reference")["ref_thigh_nrmse_pct"].mean()
    assert by["loo_perturbed"] > by["loo_mean"]
    # one clock per trial, whatever the reference kind
    assert info.groupby("key")["cycle_duration_s"].nunique().max() == 1
    again = pd.DataFrame([c.info for c in R.xu_cases(table, cfg, seed=0)])
    pd.testing.assert_frame_equal(info, again)
    other = pd.DataFrame([c.info for c in R.xu_cases(table, cfg, seed=1)])
    assert not np.allclose(other["cycle_duration_s"], info["cycle_duration_s"])


def test_chunks_partition_the_conditions():
    cfg = RealConfig(n_chunks=3)
    pairs = R.conditions(cfg)
    # every rate at 0, 1 and 3 deg, and every level at 150 Hz: 7 x 3 + 4 extra levels at 150 Hz
    assert len(pairs) == 25 and (150.0, 2.5) in pairs and (25.0, 3.0) in pairs and (25.0, 2.5) not in pairs
    got = [p for i in range(3) for p in R.chunk_conditions(cfg, i)]
    assert sorted(got) == sorted(pairs)
    with pytest.raises(ValueError, match="chunk"):
        R.chunk_conditions(cfg, 3)


def test_time_based_with_the_true_duration_and_reference_tracks_closely(table):
    """A case whose reference and expected duration are the trial's own: time-based progress is then exact
    after onset up to the onset detector's delay, so the harness's truth and clock must agree with it."""
    cfg = small_cfg(methods=["estimator", "time_based"])
    row = table[table.height_mm == 75].iloc[0]
    sw = R.clocked_swing(row, 1.3, "own")
    th = R.swing_curve(row["hip_deg"], row["swing_start_idx"], row["swing_end_idx"], 100)
    kn = R.swing_curve(row["knee_deg"], row["swing_start_idx"], row["swing_end_idx"], 100)
    case = R.StreamCase(sw, th, kn, sw.end_t_s - sw.onset_t_s,
                        {"key": "own", "subject": "AB01", "split": "tuning", "reference": "own",
                         "ref_thigh_nrmse_pct": 0.0, "ref_knee_nrmse_pct": 0.0, "cycle_duration_s": 1.3,
                         "swing_duration_s": sw.end_t_s - sw.onset_t_s})
    df = R.run_cases([case], cfg, PhaseConfig(), pairs=[(100.0, 0.0)], seed=0)
    tb = df[df.method == "time_based"].iloc[0]
    # the onset is confirmed within a few samples of the minimum: a delay of d s costs d / swing of progress
    assert tb["progress_rmse"] < 0.03
    assert df[df.method == "estimator"].iloc[0]["progress_rmse"] < 0.05


def test_run_and_summary_pool_the_splits(table):
    cfg = small_cfg(methods=["estimator", "phase_portrait"])
    df = R.run_cases(R.xu_cases(table, cfg, 0), cfg, PhaseConfig(), pairs=R.conditions(cfg), seed=0)
    # 16 cases x 3 conditions x 2 methods
    assert len(df) == 16 * 3 * 2
    assert list(df.columns) == [c for c in R.TRIAL_KEYS + R.SCORE_COLUMNS if c in df.columns]
    assert {"key", "subject", "limb", "trial", "height_mm", "split", "reference", "method"} <= set(df.columns)
    s = R.summarise_real(df, cfg)
    key = ["rate_hz", "sigma_deg", "reference", "method"]
    a = s[s.split == "all"].set_index(key)
    t = s[s.split == "tuning"].set_index(key)
    h = s[s.split == "held_out"].set_index(key)
    assert set(s.loc[s.split == "held_out", "subjects"]) == {"AB07"}
    assert set(s.loc[s.split == "all", "subjects"]) == {"AB01+AB07"}
    np.testing.assert_array_equal(a["n_updates"], t["n_updates"] + h["n_updates"])
    # pooled RMSE of the union lies between the two splits'
    lo = np.minimum(t["progress_rmse"], h["progress_rmse"]) - 1e-12
    hi = np.maximum(t["progress_rmse"], h["progress_rmse"]) + 1e-12
    assert ((a["progress_rmse"] >= lo) & (a["progress_rmse"] <= hi)).all()
    # noise is keyed by level, seed and trial: the same run twice gives the same table (fixed latency)
    df2 = R.run_cases(R.xu_cases(table, cfg, 0), cfg, PhaseConfig(), pairs=R.conditions(cfg), seed=0)
    pd.testing.assert_frame_equal(df, df2)
    # noise makes it worse for the estimator at the noise rate
    e = a.xs(("estimator",), level=["method"]).xs("loo_mean", level="reference")
    assert e.loc[(100.0, 2.0), "progress_rmse"] > e.loc[(100.0, 0.0), "progress_rmse"]


def test_bad_swing_table_one_line_errors(table):
    with pytest.raises(DataError, match=r"swing_end_idx"):
        R.xu_cases(table.drop(columns=["swing_end_idx"]), small_cfg(), 0)
    bad = table.copy()
    bad.at[3, "hip_deg"] = bad.at[3, "hip_deg"][:100]
    with pytest.raises(DataError, match="101 points"):
        R.clocked_swing(bad.iloc[3], 1.2, "k")
    with pytest.raises(DataError, match="two trials"):
        R.select_trials(table, small_cfg(heights_mm=[300]), 0)


# ------------------------------------------------------------------------------------------ Awinda laps
#: right leads at strides 5 and 9 (left trails each), left leads at stride 14 (right trails at 15)
CROSSINGS = [("right", 5), ("left", 5), ("right", 9), ("left", 9), ("left", 14), ("right", 15)]


def test_awinda_crossings_found_with_bounds_and_roles():
    a = walk_angles(CROSSINGS)
    found = detect_awinda_crossings(a, RealConfig())
    got = [(c.leg, c.role, c.pass_index) for c in found]
    assert got == [("right", "leading", 0), ("left", "trailing", 0), ("right", "leading", 1),
                   ("left", "trailing", 1), ("left", "leading", 2), ("right", "trailing", 2)]
    for c in found:
        assert 55 < c.thigh_peak_deg < 70 and c.knee_peak_deg >= 70
        # onset at the thigh minimum half a stride before the peak, end at the straight knee 0.36 stride after
        # it, stream from the previous swing's end (the same point one stride before)
        assert c.peak_t_s - c.onset_t_s == pytest.approx(0.5, abs=0.06)
        assert c.end_t_s - c.peak_t_s == pytest.approx(0.36, abs=0.06)
        assert c.stream_start_t_s == pytest.approx(c.end_t_s - 1.0, abs=0.06)


def test_awinda_roles_one_high_step_per_obstacle_all_lead():
    """The Awinda laps' pattern: at each obstacle one leg steps high and the other leg's next swing is level;
    the second leg's high step at a later obstacle of the same pass (2 s on) leads its own obstacle."""
    a = walk_angles([("left", 5), ("left", 7), ("right", 9), ("right", 11)])
    found = detect_awinda_crossings(a, RealConfig())
    assert [(c.leg, c.role, c.pass_index) for c in found] == [
        ("left", "leading", 0), ("left", "leading", 0), ("right", "leading", 0), ("right", "leading", 0)]
    # a shorter trailing delay than the step (0.5 s here) turns the fixture's trailing crossings into leads
    short = detect_awinda_crossings(walk_angles(CROSSINGS), RealConfig(awinda_trail_max_delay_s=0.4))
    assert {c.role for c in short} == {"leading"}


def test_awinda_cases_stream_the_raw_samples_and_score_every_method():
    a = walk_angles(CROSSINGS, noise_deg=0.5, seed=3)
    cfg = RealConfig(methods=["estimator", "time_based"])
    cases = R.awinda_cases(a, cfg)
    assert len(cases) == 6
    # raw samples: the stream is the table's own rows, nothing resampled or added
    c = cases[0]
    m = (a.t_s >= c.stream.t_s[0] - 1e-9) & (a.t_s <= c.stream.t_s[-1] + 1e-9)
    np.testing.assert_array_equal(c.stream.thigh_deg, a.loc[m, f"{c.info['leg']}_thigh_deg"].to_numpy())
    assert c.stream.rate_hz == pytest.approx(40.0)
    # (right, leading) has two crossings: each is the other's reference; (left, leading) only one: leg pool
    pools = {(x.info["leg"], x.info["role"]): x.info["reference_pool"] for x in cases}
    assert pools[("right", "leading")] == "leg_and_role" and pools[("left", "leading")] == "leg"
    trials = R.run_cases(cases, cfg, PhaseConfig(), pairs=[], seed=0)
    assert len(trials) == 12 and set(trials["rate_hz"]) == {40.0}
    s = R.summarise_awinda(trials, cfg)
    all_rows = s[s.leg == "all"].set_index("method")
    assert all_rows.loc["estimator", "n_trials"] == 6
    per = s[s.leg != "all"]
    assert per.groupby("method")["n_updates"].sum().to_dict() == all_rows["n_updates"].to_dict()
    # every crossing has the same shape here: a good reference, progress tracked within 10 % RMSE
    assert all_rows.loc["estimator", "progress_rmse"] < 0.10


def test_awinda_level_walking_only_is_a_one_line_error():
    with pytest.raises(DataError, match="found 0 crossing"):
        R.awinda_cases(walk_angles([]), RealConfig())
    with pytest.raises(DataError, match="left_knee_deg"):
        detect_awinda_crossings(walk_angles([]).drop(columns="left_knee_deg"), RealConfig())


# ------------------------------------------------------------------------------------------ headline rows


def _real_table():
    rows = []
    for split, subjects, acc25, rmse3 in (("all", "AB01-AB08", 0.90, 0.10), ("tuning", "AB01-AB06", 0.91, 0.09),
                                          ("held_out", "AB07+AB08", 0.85, 0.12)):
        for ref in ("loo_mean", "loo_perturbed"):
            for rate, sigma, acc, rmse in ((25.0, 0.0, acc25, 0.03), (150.0, 0.0, 0.95, 0.02),
                                           (150.0, 0.5, 0.94, 0.021), (150.0, 3.0, 0.5, rmse3)):
                rows.append({"split": split, "subjects": subjects, "rate_hz": rate, "sigma_deg": sigma,
                             "reference": ref, "method": "estimator", "progress_rmse": rmse, "accuracy": acc,
                             "tolerance": 0.05, "n_trials": 64})
    imu = pd.DataFrame({"leg": ["all", "left"], "role": ["all", "leading"], "method": "estimator",
                        "progress_rmse": [0.058, 0.02], "accuracy": [0.68, 0.9], "rate_hz": 40.0, "n_trials": [11, 4]})
    return pd.DataFrame(rows), imu


def test_headline_gains_real_rows_beside_each_phase_claim():
    from test_sim_experiments import _tables

    from obstacle_phase.config import PaperConfig
    from obstacle_phase.sim.config import NoiseConfig, RateConfig
    from obstacle_phase.sim.headline import headline_table

    real, imu = _real_table()
    t = headline_table(*_tables(), paper_cfg=PaperConfig(), rate_cfg=RateConfig(), noise_cfg=NoiseConfig(),
                       real=real, real_imu=imu)
    claims = list(t.claim)
    i_rate = next(i for i, c in enumerate(claims) if c.startswith("phase accuracy at every rate"))
    i_flat = next(i for i, c in enumerate(claims) if c.startswith("no effect of noise"))
    i_rmse = next(i for i, c in enumerate(claims) if c.startswith("progress RMSE within"))
    # rows on real crossings follow the claim they test: 3 Xu rows (all, held out, perturbed) + 1 Awinda
    assert all(c.startswith("  on real") for c in claims[i_rate + 1:i_flat])
    assert len(claims[i_rate + 1:i_flat]) == 4 and len(claims[i_flat + 1:i_rmse]) == 3
    real_rate = t.iloc[i_rate + 1]
    assert real_rate.project_value == pytest.approx(90.0) and not real_rate.holds
    assert "25 Hz" in real_rate.detail and real_rate.source.startswith("real: Xu 2025")
    held = t.iloc[i_rate + 2]
    assert held.project_value == pytest.approx(85.0) and "held-out AB07+AB08" in held.source
    flat = t.iloc[i_flat + 1]
    assert flat.project_value == pytest.approx(0.1) and flat.holds  # 2.1 - 2.0 % at 150 Hz, sigma 0.5
    rm = t[t.claim.str.contains("progress RMSE up to sigma 3")]
    assert list(rm.project_value) == pytest.approx([10.0, 12.0, 10.0]) and not rm.holds.any()
    aw = t[t.source == "real: Awinda laps (40 Hz IMU)"]
    assert list(aw.project_value) == pytest.approx([68.0, 5.8])
    # the detail names the legs and roles the crossings had (here: one left leading crossing group)
    assert aw.iloc[0].detail == "11 crossing swings; legs: left; roles: leading"
    # the synthetic rows keep their source
    assert t.iloc[i_rate].source == "synthetic"
    # no real tables: the headline is as before
    plain = headline_table(*_tables(), paper_cfg=PaperConfig(), rate_cfg=RateConfig(), noise_cfg=NoiseConfig())
    assert not plain.claim.str.startswith("  on real").any()
