"""The crossing swing's clearance solve (``obstacle_phase.synth.swing_solve``): a solved trial's feet stay
outside the obstacle with the drawn clearance, the solve is deterministic, a trial it cannot clear is refused
with one line and never written, and with the solve off the drawn curves are left as they are."""

import dataclasses

import numpy as np
import pytest

from obstacle_phase.config import DataConfig
from obstacle_phase.rng import stage_rng
from obstacle_phase.synth import generate_trial, write_synthetic_dataset
from obstacle_phase.synth.config import SolveConfig, SynthConfig
from obstacle_phase.synth.swing_solve import ClearanceError

SOLVE = SynthConfig(solve=SolveConfig(enabled=True))
DRAWN = SynthConfig(solve=SolveConfig(enabled=False))
SUBJECT_A, SUBJECT_B = DataConfig().subjects[:2]


def _trial(subject, index, cfg=SOLVE, seed=0):
    return generate_trial(subject, f"trial_{index + 1:03d}", cfg, stage_rng(seed, "synth", subject.id, index))


@pytest.fixture(scope="module")
def solved():
    return _trial(SUBJECT_B, 1)


def test_a_solved_crossing_keeps_both_feet_outside_the_obstacle_with_the_drawn_clearance(solved):
    p = solved.params
    tol = SOLVE.solve.full_grid_tolerance_mm
    for role in ("trail", "lead"):
        assert p[f"{role}_toe_clearance_mm"] >= SOLVE.solve.toe_clearance_min_mm - tol
        # the drawn clearance is the target: met within 20 mm on this trial (the shortfall is charged)
        assert p[f"{role}_toe_clearance_mm"] >= p[f"{role}_clearance_target_mm"] - 20.0
        assert p[f"{role}_foot_box_distance_mm"] >= 0.0
    # the drawn curves on the planned pelvis do not clear this trial: the solve is what carries the feet over
    drawn = _trial(SUBJECT_B, 1, DRAWN).params
    assert min(drawn["trail_toe_clearance_mm"] - drawn["trail_clearance_target_mm"],
               drawn["lead_toe_clearance_mm"] - drawn["lead_clearance_target_mm"]) < -tol


def test_the_solved_curves_stay_near_the_drawn_ones(solved):
    s = solved.kinematics["summary"]
    for role in ("trail", "lead"):
        # mean squared change of hip and knee curves, deg^2: a few degrees RMS, not a different swing
        assert s[role]["solve_cost_deg2"] < 100.0
        assert abs(s[role]["solve_thigh_offset_deg"]) <= SOLVE.solve.thigh_offset_max_deg


def test_same_seed_gives_the_same_bytes_with_the_solve(solved):
    again = _trial(SUBJECT_B, 1)
    for x, y in ((solved.truth.to_numpy(), again.truth.to_numpy()),
                 (solved.recording.markers.xyz_mm, again.recording.markers.xyz_mm),
                 (solved.recording.imu.free_acc_mps2, again.recording.imu.free_acc_mps2)):
        assert np.ascontiguousarray(x).tobytes() == np.ascontiguousarray(y).tobytes()


def test_the_solve_is_on_by_default():
    assert SynthConfig().solve.enabled


REFUSED = 2  # A/trial_003: no lead placement tried lets its trailing foot clear


def test_a_crossing_the_solve_cannot_clear_is_refused_in_one_line_and_never_written(tmp_path, caplog):
    with pytest.raises(ClearanceError) as err:
        _trial(SUBJECT_A, REFUSED)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith("A/trial_003: ") and "cannot clear the obstacle (height" in msg
    only = dataclasses.replace(SOLVE, trials_per_subject=REFUSED + 1,
                               solve=dataclasses.replace(SOLVE.solve, max_redraws=0))
    with pytest.raises(ClearanceError):
        write_synthetic_dataset(tmp_path / "raw", only, [SUBJECT_A], seed=0)
    assert not (tmp_path / "raw" / "A" / "trial_003.mcap").exists()
    assert not (tmp_path / "raw" / "manifest.csv").exists()
    # with redraws the slot is filled by a new draw, the refused one named in one log line
    with caplog.at_level("WARNING", logger="obstacle_phase.synth.dataset"):
        from obstacle_phase.synth.dataset import clearing_trial

        tr = clearing_trial(SUBJECT_A, "trial_003", REFUSED, SOLVE, 0)
    assert tr.params["trail_foot_box_distance_mm"] >= 0 and tr.params["lead_foot_box_distance_mm"] >= 0
    assert any(r.getMessage().startswith("A/trial_003: synth: the trail foot cannot clear the obstacle (height")
               for r in caplog.records)


def test_with_the_solve_off_the_drawn_curves_are_kept_and_the_foot_measured():
    tr = _trial(SUBJECT_B, 1, DRAWN)
    s = tr.kinematics["summary"]
    assert not any(k.startswith("solve_") for k in s["trail"])
    assert np.isfinite(tr.params["trail_foot_box_distance_mm"])


def test_a_solution_far_from_the_drawn_curves_is_refused_naming_its_cost():
    # B/trial_002 clears near its drawn curves (cost < 100 deg^2, the test above); with a cap below that every
    # placement's solution is refused in one line naming the cost and the cap
    capped = dataclasses.replace(SOLVE, solve=dataclasses.replace(SOLVE.solve, max_cost_deg2=0.01))
    with pytest.raises(ClearanceError) as err:
        _trial(SUBJECT_B, 1, capped)
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("B/trial_002: synth: the ")
    assert "cannot clear the obstacle (height" in msg and "(at most 0)" in msg and "deg^2" in msg
