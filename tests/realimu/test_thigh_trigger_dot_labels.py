"""The controller's thigh trigger on the real Awinda laps, scored against labels it cannot see.

The labels (made from the fetched dataset by ``tests/data/awinda_dot_labels.py``, whose docstring says how;
the dataset's labels are never committed) are the Movella Dot system's own stride windows per foot: the experimenters' terrain label and the Dot
foot sensor's peak height, put on the Awinda clock by one offset per test found from the Awinda foot sensors.
No thigh signal enters them; the trigger reads only the prosthetic thigh (``trigger="thigh"``).

Each leg in turn plays the prosthesis (``control.realdata.awinda_inputs``), the controller steps through the
whole recording, and:

- a labelled **crossing** of that leg is entered when the controller enters a crossing between
  ``BEFORE_S`` (0.6 s: longer than a crossing's thigh rise, 0.40-0.52 s on these laps in
  docs/notes/control_measurements.md, shorter than any labelled stride, >= 0.93 s) before and ``AFTER_S``
  (0.3 s, the foot is coming down by then) after the window's centre, where the Dot foot is highest; an entry
  outside that span belongs to another stride's swing, or comes too late to help the crossing;
- a labelled **level** stride of that leg is a false entry when the controller enters a crossing inside it.

Bounds: at least ``MIN_ENTERED`` (90 %) of the crossings entered and at most ``MAX_FALSE`` (15 %) of the level
strides falsely entered, over the development tests (4, 6, 7, 8; 69 crossings, 204 level strides); the tolerance
and these two bounds were chosen looking at them only (measured there: 68 of 69 entered, entry 0.56 s before to
0.22 s after the Dot peak; 18 of 204 level strides falsely entered). Tests 9 and 10 were held out of that choice
and are checked against the same bounds in their own test, a strict xfail: they miss both (its reason). A trigger that never fires fails the first bound, one whose
thresholds are near 0 the second (``test_a_broken_trigger_fails_the_bounds``).
"""

from __future__ import annotations

import functools
import importlib.util
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
#: the fetched copy (``obstacle-phase datasets fetch``, as .ci/run does), else the mirror beside the clone
CANDIDATES = [REPO / "data" / "external" / "awinda-obstacle-laps",
              REPO.parent / "shared" / "datasets" / "awinda-obstacle-laps"]
ROOT = next((p for p in CANDIDATES if (p / "Data" / "Awinda IMUs" / "Test 10").is_dir()
             and (p / "Data" / "Dot IMUs" / "Test 10").is_dir()), None)
pytestmark = pytest.mark.skipif(ROOT is None, reason="Awinda laps with the Dot logs not present "
                                "(obstacle-phase datasets fetch awinda-obstacle-laps)")

LABEL_SCRIPT = REPO / "tests" / "data" / "awinda_dot_labels.py"
DEVELOPMENT = ("Test 4", "Test 6", "Test 7", "Test 8")
HELD_OUT = ("Test 9", "Test 10")
BEFORE_S = 0.6
AFTER_S = 0.3
MIN_ENTERED = 0.90
MAX_FALSE = 0.15


@functools.cache
def _label_rows() -> list[dict]:
    """Every test's labels, as text (as a CSV of them reads back)."""
    spec = importlib.util.spec_from_file_location("awinda_dot_labels", LABEL_SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return [{k: str(v) for k, v in r.items()} for r in mod.labels(ROOT)]


@functools.cache
def _inputs(test: str, leg: str) -> dict:
    from obstacle_phase.control.realdata import awinda_inputs

    return awinda_inputs(ROOT / "Data" / "Awinda IMUs" / test, ROOT / "Analysis" / "Setup" / "myIMUMappings.xml",
                         prosthetic=leg)


@pytest.fixture(scope="module")
def predictor(tmp_path_factory):
    pytest.importorskip("torch")
    pytest.importorskip("onnxruntime")
    pytest.importorskip("onnx")
    from mean_model import write_mean_model

    from obstacle_phase.model.onnx import OnnxPredictor

    return OnnxPredictor.load(write_mean_model(tmp_path_factory.mktemp("model")))


def _entries_s(test: str, leg: str, predictor, **trigger) -> np.ndarray:
    from obstacle_phase.control import ControllerConfig, CrossingController

    x = _inputs(test, leg)
    ctl = CrossingController(predictor, ControllerConfig(trigger="thigh", **trigger))
    cmds = [ctl.step(t, v, h, knee_deg=k) for t, v, h, k in zip(x["t_s"], x["thigh_deg"], x["ankle_height_mm"],
                                                                 x["knee_deg"], strict=True)]
    assert not [c.reason for c in cmds if c.state == "fault"]
    return np.array([c.t_s for c in cmds if c.entered])


def _score(tests, predictor, **trigger) -> dict:
    """Crossings, entered, level strides and false entries over ``tests`` (both legs as the prosthesis)."""
    rows = _label_rows()
    out = {"crossings": 0, "entered": 0, "level": 0, "false": 0, "offsets_s": []}
    for test in tests:
        for leg in ("left", "right"):
            ent = _entries_s(test, leg, predictor, **trigger)
            for r in (r for r in rows if r["test"] == test and r["leg"] == leg):
                t0, t1 = float(r["t0_s"]), float(r["t1_s"])
                if r["kind"] == "crossing":
                    c = 0.5 * (t0 + t1)
                    near = ent[(ent >= c - BEFORE_S) & (ent <= c + AFTER_S)]
                    out["crossings"] += 1
                    out["entered"] += int(near.size > 0)
                    out["offsets_s"].extend((near - c).tolist())
                else:
                    out["level"] += 1
                    out["false"] += int(np.any((ent >= t0) & (ent <= t1)))
    return out


def _report(name: str, s: dict) -> str:
    off = np.asarray(s["offsets_s"])
    return (f"{name}: {s['entered']} of {s['crossings']} crossings entered "
            f"({s['entered'] / s['crossings']:.1%}, entry - Dot peak {np.min(off):+.2f}..{np.max(off):+.2f} s), "
            f"{s['false']} of {s['level']} level strides falsely entered ({s['false'] / s['level']:.1%})")


def _within_bounds(s: dict) -> bool:
    return s["entered"] >= MIN_ENTERED * s["crossings"] and s["false"] <= MAX_FALSE * s["level"]


def _check_bounds(name: str, tests, predictor, min_level: int) -> None:
    s = _score(tests, predictor)
    print("\n" + _report(name, s))
    assert s["crossings"] >= 60 and s["level"] >= min_level, _report(name, s)
    assert s["entered"] >= MIN_ENTERED * s["crossings"], _report(name, s)
    assert s["false"] <= MAX_FALSE * s["level"], _report(name, s)


def test_the_dot_labels_are_synced_to_the_awinda_clock_and_hold_crossings_of_every_test():
    # the Dot -> Awinda sync matched (nearly) every Dot high stride of each test to an Awinda foot high stride
    rows = _label_rows()
    for test in DEVELOPMENT + HELD_OUT:
        r = next(r for r in rows if r["test"] == test)
        assert int(r["sync_matched"]) >= 0.7 * int(r["sync_high_windows"]), r
        assert float(r["sync_max_residual_s"]) <= 0.3, r
        assert sum(1 for x in rows if x["test"] == test and x["kind"] == "crossing") >= 5


def test_the_thigh_trigger_enters_the_dot_labelled_crossings_and_not_the_level_strides(predictor):
    _check_bounds("development tests 4, 6, 7, 8", DEVELOPMENT, predictor, min_level=200)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "held out, measured: 77 of 90 crossings of Tests 9+10 entered within -0.6..+0.3 s of the Dot window's centre "
    "(85.6 % < 90 %; the 13 misses are in 1.9-3.1 s windows whose centre is not the foot's peak, each has an "
    "entry inside its window) and 31 of 142 level strides falsely entered (21.8 % > 15 %): the thigh "
    "thresholds were set on one pass of Test 4"))
def test_the_thigh_trigger_on_the_held_out_tests_9_and_10(predictor):
    _check_bounds("held-out tests 9, 10", HELD_OUT, predictor, min_level=100)


@pytest.mark.parametrize("broken", [
    {"trigger_thigh_rate_deg_s": 1e4, "trigger_thigh_deg": 180.0},   # never fires
    {"trigger_thigh_rate_deg_s": 1e-3, "trigger_thigh_deg": 1e-3},   # thresholds of (nearly) 0
], ids=["never-fires", "thresholds-0"])
def test_a_broken_trigger_fails_the_bounds(broken, predictor):
    s = _score(("Test 6",), predictor, **broken)
    assert not _within_bounds(s), _report(f"broken trigger {broken}", s)
