"""Feet and pelvis over the obstacle (issue 10): the Kiel measures on a BIDS fixture written with the project's
own writer, the floor-slope fit, the generator's kinematics measured the same way, the table's targets."""

from __future__ import annotations

import dataset_writers as W
import numpy as np
import pytest

from obstacle_phase.config import DataConfig
from obstacle_phase.datasets.kiel import FLAT_FOOT_SPEED_MM_S, crossing_kinematics, floor_slope
from obstacle_phase.errors import DataError
from obstacle_phase.kinematics import leg_angles_deg
from obstacle_phase.sim.realism import (
    FOOT_ROLES,
    crossing_segment,
    foot_rows,
    kiel_measures,
    synthetic_crossing_measures,
)
from obstacle_phase.synth.config import SynthConfig

RATE_HZ = 199.86
OBST_X, OBST_TOP = 2600.0, 205.0  # bids_walk's obstacle markers
OBST_LEN = 20.0  # datasets.kiel.ASSUMED_OBSTACLE_LENGTH_MM
FWD, UP = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def fixture_motion(tmp_path_factory):
    root = W.write_kiel_dataset(tmp_path_factory.mktemp("kiel"), rate_hz=RATE_HZ)
    motion = next(root.rglob("*_tracksys-omc_motion.tsv"))
    t, pts, truth = W.bids_walk(RATE_HZ)
    return motion, t, pts, truth


def _first_pass(t, x, edge):
    k = int(np.flatnonzero((x[:-1] < edge) & (x[1:] >= edge))[0])
    return t[k] + (edge - x[k]) / (x[k + 1] - x[k]) * (t[k + 1] - t[k])


def test_kiel_measures_follow_the_written_walk(fixture_motion):
    motion, t, pts, _truth = fixture_motion
    # bids_walk has no flat-foot frames (its legs swing all the time): the floor is given as level
    got = kiel_measures(motion, floor_slope_mm_per_mm=0.0)
    pelvis = np.mean([pts[p] for p in ("lAsis", "rAsis", "lPsis", "rPsis")], axis=0)
    for role, side in (("leading", "r"), ("trailing", "l")):
        toe, m = pts[f"{side}Toe"], got[role]
        t_over = _first_pass(t, toe[:, 0], OBST_X)
        assert abs(m["t_over_s"] - t_over) < 1e-9
        # the segment of the marker angles (METHOD section 2: ASIS -> knee -> malleolus) of the written points,
        # the knee centre the written one (the recording's is the virtual SCoRE centre: within a frame)
        thigh, knee = leg_angles_deg(pts[f"{side}Asis"], pts[f"{side}KneeC"], pts[f"{side}Ank"], FWD, UP)
        t0, t1 = crossing_segment(t, thigh, knee, t_over)
        assert abs(m["t0_s"] - t0) <= 1.01 / RATE_HZ and abs(m["t1_s"] - t1) <= 1.01 / RATE_HZ
        assert abs(m["toe_over_share"] - (t_over - m["t0_s"]) / (m["t1_s"] - m["t0_s"])) < 1e-9
        seg = (t >= m["t0_s"]) & (t <= m["t1_s"])
        over = seg & (toe[:, 0] >= OBST_X) & (toe[:, 0] <= OBST_X + OBST_LEN)
        lowest = min(np.interp(t_over, t, toe[:, 2]), *toe[over, 2]) - OBST_TOP
        assert abs(m["toe_clearance_mm"] - lowest) < 1.0  # the far edge's interpolated height: < 1 mm apart
        assert abs(m["toe_peak_share"] - (t[seg][np.argmax(toe[seg, 2])] - m["t0_s"]) / (m["t1_s"] - m["t0_s"])) < 1e-9
        assert abs(m["pelvis_to_obstacle_mm"] - (np.interp(t_over, t, pelvis[:, 0]) - OBST_X)) < 1e-6
        rise = np.interp(t_over, t, pelvis[:, 2]) - np.median(pelvis[t <= t[0] + 0.5, 2])
        assert abs(m["pelvis_rise_at_toe_over_mm"] - rise) < 1e-6
    # the written pelvis does not tilt: ASIS 20 mm below PSIS, 170 mm ahead
    assert got["crossing"]["pelvic_tilt_range_deg"] < 1e-6
    assert abs(got["crossing"]["pelvic_tilt_mean_deg"] - np.degrees(np.arctan2(20.0, 170.0))) < 1e-6
    span = (t >= got["leading"]["t0_s"]) & (t <= got["trailing"]["t1_s"])
    assert abs(got["crossing"]["pelvis_excursion_mm"] - np.ptp(pelvis[span, 2])) < 1e-6


def test_a_walk_without_flat_feet_is_refused_for_the_floor_fit(fixture_motion):
    motion = fixture_motion[0]
    with pytest.raises(DataError, match="flat-foot frames .* expected >= 500 mm"):
        crossing_kinematics(motion)


def test_floor_slope_is_fitted_to_the_flat_heel_heights():
    rate = 200.0
    t = np.arange(0, 6.0, 1 / rate)
    slope = -0.0055  # the Kiel lab's: -5.5 mm per m
    feet = []
    for lag in (0.0, 0.5):
        # stance (still) for 0.6 s, swing 0.4 s, 1 m per stride: steps of flat frames along 5 m
        k = np.floor((t - lag) / 1.0)
        u = (t - lag) - k
        x = 1000.0 * (k + np.clip((u - 0.6) / 0.4, 0, 1))
        lift = 80.0 * np.sin(np.pi * np.clip((u - 0.6) / 0.4, 0, 1))
        z = 30.0 + slope * x + lift
        heel = np.stack([x, 0 * x, z], axis=1)
        feet.append((x, z, heel, heel + [200.0, 0.0, 0.0]))
    assert abs(floor_slope(feet, rate, "test") - slope) < 1e-9
    # one stance of one foot (its first 0.5 s, all at x = 0): no span along the walk to fit a slope on
    with pytest.raises(DataError, match="test: flat-foot frames .* span 0 mm"):
        floor_slope([tuple(a[:100] for a in feet[0])], rate, "test")
    # the swing frames (1 m in 0.4 s) are no flat foot: the fit does not see the 80 mm lift
    assert FLAT_FOOT_SPEED_MM_S < 1000.0 / 0.4


def test_synthetic_measures_agree_with_the_generator_summary():
    from obstacle_phase.synth.draws import clearing_sim

    cfg = SynthConfig()
    subjects = DataConfig().subjects[:1]
    got = synthetic_crossing_measures(cfg, subjects, seed=0, n_per_subject=3)
    for i, m in enumerate(got):
        # drawn as the dataset draws it (A/trial_003's first draw is refused by the clearance solve)
        summary = clearing_sim(subjects[0], cfg, 0, "synth", subjects[0].id, i)["summary"]
        for role, kind in (("leading", "lead"), ("trailing", "trail")):
            # the same toe over the same obstacle: the segment's ends lie on the ground, off the obstacle
            assert abs(m[role]["toe_clearance_mm"] - summary[kind]["toe_clearance_mm"]) < 1e-6
            assert abs(m[role]["malleolus_obstacle_mm"] - summary[kind]["malleolus_obstacle_mm"]) < 1e-6
            assert 0.0 < m[role]["toe_over_share"] < 1.0 and 0.0 <= m[role]["toe_peak_share"] <= 1.0


def _measures(clearance, malleolus, share=0.5):
    role = {"toe_clearance_mm": clearance, "malleolus_obstacle_mm": malleolus, "toe_over_share": share,
            "toe_peak_share": share, "pelvis_to_obstacle_mm": 0.0, "pelvis_rise_at_toe_over_mm": 0.0,
            "loading_knee_flexion_deg": 8.0}
    cross = {"pelvis_excursion_mm": 60.0, "pelvis_drop_at_lead_landing_mm": 50.0,
             "lead_ankle_ahead_of_pelvis_at_landing_mm": 300.0}
    return {r: dict(role) for r in FOOT_ROLES} | {"crossing": cross}


def test_foot_rows_targets():
    real = _measures(127.0, 145.0) | {"crossing": _measures(0, 0)["crossing"] | {"pelvic_tilt_range_deg": 10.0}}
    synth = [_measures(c, m) for c, m in ((140.0, 160.0), (150.0, 165.0), (-5.0, 0.0))]
    rows = foot_rows(real, synth, 0.85).set_index(["role", "joint", "measure"])
    # one trial through the obstacle fails the minimum rows
    assert not rows.loc[("leading", "toe", "clearance_min_mm"), "holds"]
    assert rows.loc[("leading", "toe", "clearance_min_mm"), "synthetic"] == -5.0
    assert not rows.loc[("leading", "malleolus", "obstacle_distance_min_mm"), "holds"]
    # the median 140 is in the published band (lead 148-184, lower end x 0.85 = 126) widened to Kiel's 127
    assert rows.loc[("leading", "toe", "clearance_median_mm"), "target"] == "126-184"
    assert rows.loc[("leading", "toe", "clearance_median_mm"), "holds"]
    # the malleolus band (lead 160-170) widened to Kiel's 145
    assert rows.loc[("leading", "malleolus", "obstacle_distance_median_mm"), "target"] == "145-170"
    assert rows.loc[("leading", "toe", "over_share"), "holds"]
    assert rows.loc[("leading", "knee", "loading_flexion_deg"), "holds"]  # 8 against 8
    # a pelvis that does not tilt (no tilt in the synthetic measures): ratio 0, fails
    assert not rows.loc[("crossing", "pelvis", "tilt_range_deg"), "holds"]
    assert (rows["n_real"] == 1).all() and (rows["n_synthetic"] == 3).all()
    assert rows["real_population"].str.contains("one subject").all()
