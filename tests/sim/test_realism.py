"""Realism measures of synthetic swings against a real population (issue 10, section 3)."""

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.config import DataConfig
from obstacle_phase.sim.realism import (
    HEIGHTS_MM,
    ROLES,
    SWING_POINTS,
    TABLE_COLUMNS,
    compare,
    realism_table,
    resample_swing,
    subject_groups,
)
from obstacle_phase.synth.config import SynthConfig

U = np.linspace(0.0, 1.0, SWING_POINTS)


def population(n=20, seed=0, knee_amp=100.0, knee_peak=0.5, thigh_offset=0.0, sd=5.0):
    rng = np.random.default_rng(seed)
    amp = knee_amp + sd * rng.standard_normal((n, 1))
    knee = 10 + amp * np.exp(-(((U - knee_peak) / 0.2) ** 2))
    thigh = thigh_offset - 10 + 60 * np.sin(np.pi * U * 0.8) + sd * rng.standard_normal((n, 1)) * U
    return {"knee": knee, "thigh": thigh}


def by_measure(rows):
    return {(r["joint"], r["measure"]): r for r in rows}


def test_a_population_against_itself_holds_every_target():
    p = population()
    rows = by_measure(compare(p, p))
    assert rows["knee", "mean_curve_rmse_deg"]["value"] == 0.0
    assert rows["knee", "sd_ratio"]["value"] == pytest.approx(1.0)
    assert all(r["holds"] for r in rows.values())


def test_thigh_rmse_ignores_a_constant_offset_and_knee_rmse_does_not():
    real, synth = population(), population(thigh_offset=25.0)
    rows = by_measure(compare(real, synth))
    assert rows["thigh", "mean_curve_rmse_deg"]["value"] == pytest.approx(0.0, abs=1e-9)
    synth["knee"] = synth["knee"] + 6.0
    assert by_measure(compare(real, synth))["knee", "mean_curve_rmse_deg"]["value"] == pytest.approx(6.0)
    assert not by_measure(compare(real, synth))["knee", "mean_curve_rmse_deg"]["holds"]


def test_peak_timing_and_spread_failures_are_reported():
    rows = by_measure(compare(population(), population(knee_peak=0.35, sd=1.0)))
    # a peak moved by 0.15 of the swing (to the sample grid: 0.15 +- 0.01)
    assert rows["knee", "peak_share"]["value"] == pytest.approx(-0.15, abs=0.011)
    assert not rows["knee", "peak_share"]["holds"]
    assert rows["knee", "sd_ratio"]["value"] < 0.7 and not rows["knee", "sd_ratio"]["holds"]


def test_early_plateau_fails_the_early_rise_check():
    real = population()
    flat = {k: v.copy() for k, v in real.items()}
    k = 10
    flat["thigh"][:, : k + 1] = flat["thigh"][:, :1]  # resting on its minimum for the first 10 %
    rows = by_measure(compare(real, flat))
    assert rows["thigh", "early_rise_deg"]["synthetic"] == pytest.approx(0.0)
    assert not rows["thigh", "early_rise_deg"]["holds"]


def test_resample_swing_takes_the_segment_between_fractional_indices():
    curve = np.arange(101, dtype=float)
    np.testing.assert_allclose(resample_swing(curve, 40.5, 90.5, 11), np.linspace(40.5, 90.5, 11))


def test_held_out_subjects_are_their_own_group():
    groups = subject_groups(["AB08", "AB01", "AB07", "AB02"])
    assert groups == {"calibration": ["AB01", "AB02"], "held_out": ["AB07", "AB08"],
                      "all": ["AB01", "AB02", "AB07", "AB08"]}


def fake_xu(subjects=("AB01", "AB07")):
    """An Xu-like table: 101-point cycles whose swing (hip minimum at 50, knee minimum at 100) is a
    population() swing."""
    rows = []
    for s_i, subject in enumerate(subjects):
        for h in HEIGHTS_MM:
            p = population(n=4, seed=s_i * 1000 + h)
            for j in range(4):
                hip = np.concatenate([np.linspace(20, p["thigh"][j, 0] + 1, 50), np.interp(
                    np.linspace(0, 1, 51), U, p["thigh"][j])])
                hip[50] = hip.min() - 1e-3
                knee = np.concatenate([np.full(50, 10.0), np.interp(np.linspace(0, 1, 51), U, p["knee"][j])])
                knee[100] = knee[85:].min() - 1e-3
                rows.append({"subject": subject, "limb": "left", "trial": j, "height_mm": h, "hip_deg": hip,
                             "knee_deg": knee, "ankle_deg": np.zeros(101), "swing_start_idx": 50,
                             "swing_end_idx": 100, "role": "unknown"})
    return pd.DataFrame(rows)


def test_realism_table_has_one_row_per_height_role_group_and_measure():
    cfg = SynthConfig()
    table, curves = realism_table(fake_xu(), cfg, DataConfig().subjects[:1], seed=0, n_per_subject=2)
    assert list(table.columns) == TABLE_COLUMNS
    groups = {g.split(" ")[0] for g in table.subjects}
    assert groups == {"calibration", "held_out", "all"}
    # 9 measures (knee: 4, thigh: 5) per (height, role, group)
    assert len(table) == len(HEIGHTS_MM) * len(ROLES) * 3 * 9
    assert table.holds.dtype == bool
    assert set(curves) == set(HEIGHTS_MM) and set(curves[150]["synthetic"]) == set(ROLES)
    assert curves[150]["synthetic"]["trailing"]["knee"].shape == (2, SWING_POINTS)


def test_synthetic_swings_are_the_same_for_the_same_seed():
    cfg = SynthConfig()
    a, _ = realism_table(fake_xu(("AB01",)), cfg, DataConfig().subjects[:1], seed=3, n_per_subject=2,
                         heights_mm=(225,))
    b, _ = realism_table(fake_xu(("AB01",)), cfg, DataConfig().subjects[:1], seed=3, n_per_subject=2,
                         heights_mm=(225,))
    pd.testing.assert_frame_equal(a, b)


def test_realism_figure_is_written(tmp_path):
    from obstacle_phase.config import PlotConfig
    from obstacle_phase.figures.realism import plot_realism

    _, curves = realism_table(fake_xu(), SynthConfig(), DataConfig().subjects[:1], seed=0, n_per_subject=2,
                              heights_mm=(150,))
    png = tmp_path / "realism.png"
    plot_realism(curves, PlotConfig(), png)
    assert png.stat().st_size > 10_000


# ------------------------------------------------------------------------- swing durations (Awinda, Kiel)

def test_awinda_swings_flag_crossings_and_the_other_legs_next_swing():
    from xu_fixture import walk_angles

    from obstacle_phase.sim.config import RealConfig
    from obstacle_phase.sim.realism import awinda_durations
    from obstacle_phase.swings import awinda_swings

    a = walk_angles([("right", 3), ("right", 8)])
    sw = awinda_swings(a, RealConfig())
    cross = sw[sw.crossing]
    assert list(cross.leg) == ["right", "right"]
    # the left leg's first swing after each right crossing (half a stride later) is flagged, nothing else
    after = sw[sw.after_crossing]
    assert list(after.leg) == ["left", "left"]
    np.testing.assert_allclose(after.peak_t_s.to_numpy() - cross.peak_t_s.to_numpy(), 0.5, atol=0.03)
    assert (after.thigh_peak_deg < 45).all()
    # the crossings' durations are the ones detect_awinda_crossings bounds (the same segment)
    np.testing.assert_allclose(np.sort(awinda_durations(a, RealConfig())), np.sort(cross.duration_s.to_numpy()))


def _write_generated_omc(folder, rate_hz=200.0):
    """A Kiel-layout OMC file (lAsis, lKne, lAnk, lHeel, lToe and the right side's) of one noise-free
    generator trial (planted feet, known events): points in mm, x forward, y left, z up. Returns (motion_tsv,
    sim)."""
    from dataset_writers import write_bids_motion

    from obstacle_phase.rng import stage_rng
    from obstacle_phase.synth.generator import simulate
    from obstacle_phase.synth.kinematics import forward_kinematics

    cfg = SynthConfig()
    sim = simulate(DataConfig().subjects[0], cfg, stage_rng(0, "test", "kiel"))
    t_sim, body = sim["t_s"], sim["body"]
    t = np.arange(0.0, t_sim[-1], 1.0 / rate_hz)
    channels, cols = [], []
    for side, lat in (("l", 90.0), ("r", -90.0)):
        leg = sim["legs"][side.upper()]
        knee, _ = forward_kinematics(sim["pelvis_xz"], leg["theta"], leg["kappa"], body.thigh_mm, body.shank_mm)
        for name, xz, dy in (("Asis", sim["pelvis_xz"], 40.0), ("Kne", knee, 50.0), ("Ank", leg["ankle_xz"], 35.0),
                             ("Heel", leg["heel_xz"], 0.0), ("Toe", leg["toe_xz"], 0.0)):
            xyz = np.stack([np.interp(t, t_sim, xz[:, 0]), np.full(len(t), lat + np.sign(lat) * dy),
                            np.interp(t, t_sim, xz[:, 1])], axis=1)
            for j, c in enumerate("xyz"):
                channels.append((f"{side}{name}_POS_{c}", "POS", "mm", f"{side}{name}", c))
                cols.append(xyz[:, j])
    path = write_bids_motion(folder, "sub-pp003_task-obstacleHigh_tracksys-omc", channels,
                             np.stack(cols, axis=1), rate_hz)
    return path, sim


def test_kiel_swings_find_roles_durations_pelvis_speed_and_foot_events(tmp_path):
    from obstacle_phase.sim.realism import _segment
    from obstacle_phase.swings import kiel_swings

    motion, sim = _write_generated_omc(tmp_path)
    got = kiel_swings(motion)
    # the generator's right leg leads, the left one trails
    assert got["leading"]["leg"] == "R" and got["trailing"]["leg"] == "L"
    t = sim["t_s"]
    swings = {s.kind: s for s in sim["plan"]["swings"]}
    px_mps = np.gradient(sim["pelvis_xz"][:, 0], t) / 1000.0
    for role, leg, kind, t_from in (("leading", "R", "lead", swings["approach"].t_land_s),
                                    ("trailing", "L", "trail", swings["lead"].t_land_s)):
        summ = sim["summary"][kind]
        t0, t1 = _segment(t, np.rad2deg(sim["legs"][leg]["theta"]), np.rad2deg(sim["legs"][leg]["kappa"]), t_from,
                          summ["t_thigh_peak_s"], summ["t_knee_peak_s"])
        # the model's angles are the marker angles: segment bounds within 3 frames at 200 Hz (detection
        # smoothing over 50 ms and the frame grid)
        assert got[role]["onset_t_s"] == pytest.approx(t0, abs=0.016)
        assert got[role]["end_t_s"] == pytest.approx(t1, abs=0.016)
        on = (t >= t0) & (t <= t1)
        assert got[role]["pelvis_speed_mps"] == pytest.approx(px_mps[on].mean(), rel=0.02)
        # foot events: the model's foot leaves at t_off and lands flat at t_land, at rest at both ends, so
        # the 20 mm / 0.2 m/s ground band holds it on the ground a little after toe-off and from a little
        # before the landing, by up to 50 ms (the time a foot rising at 0.4 m/s takes to leave the 20 mm band), and the detection
        # smoothing blurs each by a frame or two (10 ms at 200 Hz, the lower bound)
        assert -0.01 <= got[role]["toe_off_t_s"] - swings[kind].t_off_s <= 0.05
        assert -0.01 <= swings[kind].t_land_s - got[role]["heel_strike_t_s"] <= 0.05


def test_kiel_rows_place_one_real_crossing_in_the_synthetic_population():
    from obstacle_phase.sim.realism import SINGLE_TRIAL_TOL_SD, kiel_rows

    rng = np.random.default_rng(0)
    timing = pd.DataFrame({"trailing_duration_s": 0.7 + 0.07 * rng.standard_normal(200),
                           "leading_duration_s": 0.9 + 0.06 * rng.standard_normal(200),
                           "trailing_pelvis_speed_mps": np.full(200, 0.7) + 0.01 * rng.standard_normal(200),
                           "leading_pelvis_speed_mps": np.full(200, 0.7) + 0.01 * rng.standard_normal(200)})
    timing["trailing_airborne_s"], timing["leading_airborne_s"] = timing.trailing_duration_s, timing.leading_duration_s
    timing["double_support_s"] = 0.13 + 0.02 * rng.standard_normal(200)
    real = {"trailing": {"duration_s": 0.72, "pelvis_speed_mps": 1.2, "toe_off_t_s": 2.2, "heel_strike_t_s": 2.9},
            "leading": {"duration_s": 1.3, "pelvis_speed_mps": 1.2, "toe_off_t_s": 0.8, "heel_strike_t_s": 2.0}}
    rows = kiel_rows(real, timing, "kiel").set_index(["role", "measure"])
    assert list(kiel_rows(real, timing, "kiel").columns) == TABLE_COLUMNS
    assert rows.loc[("trailing", "swing_duration_s"), "holds"]  # 0.3 SD from the synthetic mean
    assert not rows.loc[("leading", "swing_duration_s"), "holds"]  # ~6.7 SD
    assert rows.loc[("leading", "swing_duration_s"), "value"] > SINGLE_TRIAL_TOL_SD
    # the ratios: 0.72 / 1.3 = 0.55 against ~0.78 fails; equal pelvis speeds in both swings hold
    assert not rows.loc[("trailing", "trail_lead_duration_ratio"), "holds"]
    assert rows.loc[("trailing", "pelvis_speed_trail_over_lead"), "real"] == pytest.approx(1.0)
    assert rows.loc[("trailing", "pelvis_speed_trail_over_lead"), "holds"]
    # foot events: trailing airborne 0.7 s holds, the double support 2.2 - 2.0 = 0.2 s (3.5 SD) does not
    assert rows.loc[("trailing", "airborne_s"), "real"] == pytest.approx(0.7) and rows.loc[("trailing", "airborne_s"), "holds"]
    assert rows.loc[("trailing", "double_support_s"), "real"] == pytest.approx(0.2)
    assert not rows.loc[("trailing", "double_support_s"), "holds"]
    assert (rows.n_real == 1).all() and (rows.n_synthetic == 200).all()


def test_awinda_duration_rows_compare_the_leading_swing():
    from obstacle_phase.sim.realism import duration_rows

    rng = np.random.default_rng(1)
    real = 0.88 + 0.11 * rng.standard_normal(11)
    rows = duration_rows(real, {"leading": real.copy(), "trailing": real * 0.5}, "awinda").set_index("measure")
    assert set(rows.role) == {"leading"}
    assert rows.loc["swing_duration_mean_s", "value"] == pytest.approx(0.0)
    assert rows.loc["swing_duration_cv", "value"] == pytest.approx(1.0) and rows.holds.all()
    short = duration_rows(real, {"leading": 0.6 + 0.0 * real}, "awinda").set_index("measure")
    assert not short.loc["swing_duration_mean_s", "holds"]
