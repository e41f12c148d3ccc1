"""The controller over the real Awinda laps (continuous 40 Hz streams with crossings), when the shared mirror is
present (/work/shared/datasets or ../shared beside the clone); skipped cleanly otherwise.

What is asserted: every stride of the prosthetic leg is tracked (a swing per thigh maximum), nothing faults and
every command is finite; with the prosthetic leg's own "thigh" trigger, the hits, misses and false alarms per
pass and leg of docs/notes/control_measurements.md, and that its two thresholds separate the level from the crossing
strides of the pass they were set on (pass 2, 34-58 s, both legs; passes 1, 3, 4 held out). The sound-leg
triggers ("both") are run and reported, not asserted: on these laps each crossing is one leg's high stride
with level strides of the other leg around it, not the sound-leg-first pair they wait for.
"""

import math
from pathlib import Path

import pytest

from obstacle_phase.control import ControllerConfig, CrossingController
from obstacle_phase.control.realdata import (
    awinda_inputs,
    outcomes_by_pass,
    stride_outcomes,
    stride_thigh_features,
    walking_passes,
)

REPO = Path(__file__).resolve().parents[2]
#: the fetched copy (``obstacle-phase datasets fetch``, as .ci/run does), else the mirror beside the clone
CANDIDATES = [REPO / "data" / "external" / "awinda-obstacle-laps",
              REPO.parent / "shared" / "datasets" / "awinda-obstacle-laps"]
ROOT = next((p for p in CANDIDATES if (p / "Data" / "Awinda IMUs" / "Test 4").is_dir()), None)

pytestmark = pytest.mark.skipif(ROOT is None, reason="Awinda laps not present (shared/datasets/awinda-obstacle-laps)")


@pytest.mark.parametrize("prosthetic", ["left", "right"])
def test_the_controller_tracks_every_stride_of_the_real_laps_and_reports_its_crossings(prosthetic, mean_model):
    from obstacle_phase.model.onnx import OnnxPredictor

    x = awinda_inputs(ROOT / "Data" / "Awinda IMUs" / "Test 4", ROOT / "Analysis" / "Setup" / "myIMUMappings.xml",
                      prosthetic=prosthetic)
    assert x["rate_hz"] == pytest.approx(40.0)
    ctl = CrossingController(OnnxPredictor.load(mean_model), ControllerConfig())
    cmds = [ctl.step(t, v, h, knee_deg=k) for t, v, h, k in zip(x["t_s"], x["thigh_deg"], x["ankle_height_mm"],
                                                                 x["knee_deg"], strict=True)]
    assert all(math.isfinite(c.knee_set_point_deg) for c in cmds)
    assert not [c.reason for c in cmds if c.state == "fault"]
    o = stride_outcomes(x["t_s"], x["thigh_deg"], [c.state for c in cmds])
    assert o["strides"] >= 40 and o["crossing_strides"] >= 4  # the laps: ~50 strides a side, 8 crossing strides
    # a swing per stride: the level-walking FSM neither drops strides nor splits them (within 10 %)
    assert abs(cmds[-1].swing_count - o["strides"]) <= 0.1 * o["strides"]
    print(f"\nawinda prosthetic={prosthetic}: {o['strides']} strides, {o['crossing_strides']} crossing strides; "
          f"hits {len(o['hits'])}, misses {len(o['misses'])}, false alarms {len(o['false_alarms'])}")


FOLDER = None if ROOT is None else ROOT / "Data" / "Awinda IMUs" / "Test 4"
MAPPING = None if ROOT is None else ROOT / "Analysis" / "Setup" / "myIMUMappings.xml"

#: (hits, misses, false alarms) per pass with trigger="thigh", measured (docs/notes/control_measurements.md). Pass 2
#: is the tuning pass; 1, 3, 4 are held out. Left misses: the two high leg lifts while standing at 3.6 and
#: 5.9 s (pass 1) and the 45.1 deg bump at 72.6 s that follows the 70.7 s crossing (pass 3).
THIGH_TABLE = {"left": {"1": (0, 2, 0), "2": (2, 0, 0), "3": (3, 1, 0), "4": (0, 0, 0)},
               "right": {"1": (2, 0, 0), "2": (4, 0, 0), "3": (2, 0, 0), "4": (0, 0, 0)}}
TUNING_PASS = 1  # index into walking_passes: the second pass


def _crossing_peaks(x):
    f = stride_thigh_features(x["t_s"], x["thigh_deg"])
    return f, f[f[:, 1] > 45.0, 0].tolist()


def test_the_laps_split_into_four_passes_between_turns():
    passes = walking_passes(FOLDER, MAPPING)
    assert len(passes) == 4
    assert passes[1][0] == pytest.approx(34.2, abs=0.5) and passes[2][0] == pytest.approx(58.4, abs=0.5)


def test_the_thigh_trigger_thresholds_separate_level_from_crossing_strides_of_the_tuning_pass():
    cfg = ControllerConfig()
    t0, t1 = walking_passes(FOLDER, MAPPING)[TUNING_PASS]
    for prosthetic in ("left", "right"):
        f, _ = _crossing_peaks(awinda_inputs(FOLDER, MAPPING, prosthetic=prosthetic))
        f = f[(f[:, 0] >= t0) & (f[:, 0] <= t1)]
        level, cross = f[f[:, 1] <= 45.0], f[f[:, 1] > 45.0]
        assert len(level) >= 10 and len(cross) >= 2
        assert level[:, 2].max() < cfg.trigger_thigh_rate_deg_s < cross[:, 2].min()
        assert level[:, 1].max() < cfg.trigger_thigh_deg < cross[:, 1].min()


@pytest.mark.parametrize("prosthetic", ["left", "right"])
def test_the_thigh_trigger_detects_the_crossings_of_the_real_laps_per_pass(prosthetic, mean_model):
    from obstacle_phase.model.onnx import OnnxPredictor

    x = awinda_inputs(FOLDER, MAPPING, prosthetic=prosthetic)
    ctl = CrossingController(OnnxPredictor.load(mean_model), ControllerConfig(trigger="thigh"))
    cmds = [ctl.step(t, v, h, knee_deg=k) for t, v, h, k in zip(x["t_s"], x["thigh_deg"], x["ankle_height_mm"],
                                                                 x["knee_deg"], strict=True)]
    assert not [c.reason for c in cmds if c.state == "fault"]
    assert all(math.isfinite(c.knee_set_point_deg) for c in cmds)
    o = stride_outcomes(x["t_s"], x["thigh_deg"], [c.state for c in cmds])
    _, peaks = _crossing_peaks(x)
    rows = outcomes_by_pass(o, walking_passes(FOLDER, MAPPING), peaks)
    got = {r["pass"]: (r["hits"], r["misses"], r["false_alarms"]) for r in rows}
    assert got.pop("outside") == (0, 0, 0)
    assert got == THIGH_TABLE[prosthetic]
    # every entry is the thigh trigger's, made before the thigh's peak of a crossing stride
    ent = [c for c in cmds if c.entered]
    assert all(c.trigger == "thigh" for c in ent) and len(ent) == len(o["hits"])
    for c in ent:
        nxt = min(p for p in o["hits"] if p >= c.t_s)
        assert nxt - c.t_s < 0.5
    print(f"\nawinda thigh trigger prosthetic={prosthetic}: " + "; ".join(
        f"pass {r['pass']}: {r['crossings']} crossings, hits {r['hits']}, misses {r['misses']}, false alarms "
        f"{r['false_alarms']}" for r in rows))
