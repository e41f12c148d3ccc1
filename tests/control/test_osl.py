"""The Open-Source Leg adapter: `obstacle-phase osl-replay --offline` end to end (opensourceleg's
SoftRealtimeLoop and a Dephy knee actuator in offline mode). Skips where opensourceleg is not importable: it
pins numpy<2, so it lives in an environment of its own (.ci/run builds one)."""

import csv
import subprocess
import sys

import numpy as np
import pytest

from obstacle_phase.control.osl import LOG_COLUMNS, OnlineAnkleHeight


def test_online_ankle_height_follows_a_lift_and_zeroes_velocity_in_stance():
    """A 0.5 s swing lifting 300 mm (raised-cosine height) between stances, sampled at 100 Hz."""
    dt = 0.01
    t = np.arange(0.0, 2.0, dt)
    u = np.clip((t - 0.6) / 0.5, 0.0, 1.0)
    h_true = 0.15 * (1.0 - np.cos(2.0 * np.pi * u))  # m, 0 in stance, peak 0.3 m
    acc = np.gradient(np.gradient(h_true, dt), dt)
    est = OnlineAnkleHeight(still_acc_mps2=0.2, still_s=0.05)
    h = np.array([est.update(ti, ai) for ti, ai in zip(t, acc, strict=True)])
    assert abs(h.max() - 300.0) < 15.0  # the lift within 5 % (trapezoid on a sampled acceleration)
    assert np.all(np.abs(h[t > 1.3] - h[-1]) < 1.0)  # held still in the stance after the landing
    assert abs(h[-1]) < 20.0
    assert est.update(2.5, float("nan")) == pytest.approx(h[-1])  # a bad sample leaves it alone


def test_osl_replay_offline_runs_the_recording_in_the_soft_realtime_loop(synthetic_recording, mean_model, tmp_path):
    pytest.importorskip("opensourceleg")
    pytest.importorskip("flexsea")
    rec, trial = synthetic_recording
    log = tmp_path / "knee.csv"
    res = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "osl-replay", str(rec), "--offline",
                          "--model", str(mean_model), "--log", str(log), "--rate-hz", "150"],
                         capture_output=True, text=True, check=False, timeout=300, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "1 crossing(s) entered" in res.stdout
    with open(log, encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == LOG_COLUMNS
    t = np.array([float(r["t_s"]) for r in rows])
    # one row per tick of the loop, at the loop's rate, over the whole recording
    assert np.allclose(np.diff(t), 1.0 / 150.0, atol=1e-6)
    duration = trial.truth["t_s"].iloc[-1] - trial.truth["t_s"].iloc[0]
    assert abs(t[-1] - duration) < 0.2
    knee = np.array([float(r["knee_set_point_deg"]) for r in rows])
    states = [r["state"] for r in rows]
    assert np.all(np.isfinite(knee)) and "crossing" in states and "fault" not in states
    assert knee[np.array(states) == "crossing"].max() > 60.0  # the crossing's knee flexion was commanded
    assert not list(tmp_path.glob("logger_*.log"))  # opensourceleg's log is beside ours, not in cwd


def test_osl_replay_without_opensourceleg_is_a_one_line_error(synthetic_recording, tmp_path):
    try:
        import opensourceleg  # noqa: F401

        pytest.skip("opensourceleg is importable here")
    except ImportError:
        pass
    rec, _ = synthetic_recording
    res = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "osl-replay", str(rec), "--offline",
                          "--log", str(tmp_path / "k.csv")], capture_output=True, text=True, check=False)
    assert res.returncode == 1 and "pip install -e" in res.stderr and "[osl]" in res.stderr
    assert not (tmp_path / "k.csv").exists()


def test_imu_source_reads_the_thigh_pitch_in_degrees_and_integrates_the_sound_ankle():
    """Stand-ins with the opensourceleg IMU interface (update(), pitch rad, acc_x/y/z m/s^2 with gravity)."""
    import math
    from types import SimpleNamespace

    from obstacle_phase.control.osl import ImuSource

    thigh = SimpleNamespace(pitch=math.radians(-12.0), update=lambda: None)
    ankle = SimpleNamespace(acc_x=0.0, acc_y=0.0, acc_z=9.80665, update=lambda: None)
    src = ImuSource(thigh, ankle, knee_reader=lambda: 4.0, thigh_sign=-1.0)
    dt = 0.01
    for i in range(20):  # standing: no height
        th, h, kn = src.read(i * dt)
    assert th == pytest.approx(12.0) and kn == 4.0 and h == pytest.approx(0.0, abs=1e-9)
    ankle.acc_z = 9.80665 + 2.0  # 0.2 s of 2 m/s^2 upward: 40 mm
    for i in range(20, 40):
        th, h, kn = src.read(i * dt)
    assert 30.0 < h < 50.0


@pytest.mark.parametrize(("option", "value"), [("--knee-zero-rad", "nan"), ("--knee-zero-rad", "inf"),
                                               ("--knee-zero-rad", "-inf"), ("--knee-zero-rad", "100"),
                                               ("--gear-ratio", "-41.4"), ("--gear-ratio", "0"),
                                               ("--gear-ratio", "nan"), ("--rate-hz", "0"), ("--rate-hz", "inf"),
                                               ("--rate-hz", "-150"), ("--max-s", "nan"), ("--max-s", "-1")])
def test_osl_replay_checks_every_actuator_argument_before_the_first_command(synthetic_recording, tmp_path, option,
                                                                           value):
    """`--knee-zero-rad nan` used to exit 0 with every one of 902 position commands NaN; a negative or zero gear
    ratio passed unchecked. Checked before opensourceleg, the model or the recording are even looked at."""
    rec, _ = synthetic_recording
    log = tmp_path / "k.csv"
    res = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "osl-replay", str(rec), "--offline",
                          "--log", str(log), "--model", str(tmp_path / "missing.onnx"), f"{option}={value}"],
                         capture_output=True, text=True, check=False, timeout=120)
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 1 and len(lines) == 1, res.stderr
    assert lines[0].startswith(f"error: osl-replay {option}: expected a finite number in") and value in lines[0]
    assert not log.exists()


def test_the_adapter_never_sends_a_position_that_is_not_finite_or_out_of_range():
    from obstacle_phase.control.osl import checked_position_rad

    assert checked_position_rad(0.1, 90.0, 0.0, 130.0) == pytest.approx(0.1 + np.pi / 2)
    for knee in (float("nan"), float("inf"), -float("inf"), 131.0, -0.5):
        assert checked_position_rad(0.0, knee, 0.0, 130.0) is None
    assert checked_position_rad(float("nan"), 10.0, 0.0, 130.0) is None


class _Recorder:
    """An actuator with the opensourceleg interface used by run_osl, recording every position it is sent."""

    def __init__(self):
        self.sent = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def set_control_mode(self, mode):
        pass

    def set_position_gains(self, *gains):
        pass

    def set_output_position(self, rad):
        self.sent.append(rad)

    def update(self):
        pass


def test_run_osl_refuses_a_non_finite_command_that_got_through(tmp_path):
    pytest.importorskip("opensourceleg")
    from types import SimpleNamespace

    from obstacle_phase.control import ControllerConfig
    from obstacle_phase.control.controller import Command
    from obstacle_phase.control.osl import run_osl

    class BrokenController:  # a controller that breaks the contract: every other command NaN
        config = ControllerConfig()

        def __init__(self):
            self.k = 0

        def step(self, t, *a, **k):
            self.k += 1
            return Command(t, "stance", float("nan") if self.k % 2 else 5.0, 0.0, True)

    source = SimpleNamespace(duration_s=0.1, read=lambda t: (0.0, 0.0, 5.0))
    act = _Recorder()
    res = run_osl(BrokenController(), source, act, 100.0, tmp_path / "k.csv")
    assert res["refused"] == 6 and len(act.sent) == 5 and all(np.isfinite(act.sent))
    with open(tmp_path / "k.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert sum("position not sent" in r["reason"] for r in rows) == 6
