"""The Open-Source Leg adapter: `obstacle-phase osl-replay --offline` end to end (opensourceleg's
SoftRealtimeLoop and a Dephy knee actuator in offline mode). Skips where opensourceleg is not importable: it
pins numpy<2, so it lives in an environment of its own (.ci/run builds one)."""

import csv
import math
import subprocess
import sys
from types import SimpleNamespace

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
                                               ("--rate-hz", "-150"), ("--rate-hz", "1e-300"), ("--rate-hz", "4"),
                                               ("--gear-ratio", "1e-300"), ("--gear-ratio", "0.5"),
                                               ("--max-s", "nan"), ("--max-s", "-1")])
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


def test_run_osl_refuses_a_non_finite_command_that_got_through(fake_opensourceleg, tmp_path):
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


class _FakeLoop:
    """opensourceleg's SoftRealtimeLoop as run_osl uses it, without sleeping: calls the tick until it returns 0,
    or ``stop_after`` ticks (a live loop stopped by the user)."""

    stop_after = None

    def __init__(self, dt, report=False):
        self.dt, self.time_since_start = dt, 0.0

    def run(self, fn):
        n = 0
        while fn() and (self.stop_after is None or n + 1 < self.stop_after):
            n += 1
            self.time_since_start = n * self.dt


@pytest.fixture
def fake_opensourceleg(monkeypatch):
    """The two opensourceleg names run_osl imports (its loop and the control modes), as stand-ins: run_osl's own
    logic checked where opensourceleg is not installed (test_osl_replay_offline_... runs the real one)."""
    import types

    mods = {name: types.ModuleType(name) for name in ("opensourceleg", "opensourceleg.utilities",
                                                       "opensourceleg.actuators", "opensourceleg.actuators.base")}
    mods["opensourceleg.utilities"].SoftRealtimeLoop = _FakeLoop
    mods["opensourceleg.actuators.base"].CONTROL_MODES = types.SimpleNamespace(POSITION="position")
    for name, mod in mods.items():
        monkeypatch.setitem(sys.modules, name, mod)
    monkeypatch.setattr(_FakeLoop, "stop_after", None)
    return _FakeLoop


class _Counter(_Recorder):
    """An actuator counting the positions it is sent (keeping none)."""

    def __init__(self):
        self.sent = 0

    def set_output_position(self, rad):
        self.sent += 1


def _stance_source(duration_s):
    from types import SimpleNamespace

    return SimpleNamespace(duration_s=duration_s, read=lambda t: (0.0, 0.0, 5.0))


def test_run_osl_with_a_live_source_runs_until_the_loop_stops_and_its_memory_does_not_grow(fake_opensourceleg,
                                                                                          tmp_path, monkeypatch):
    """A live source (ImuSource: duration_s inf) used to raise OverflowError before the first command
    (floor(inf) ticks); and every tick's step time was kept, a list growing with the run. Now the run goes on
    until the loop stops, and its memory is the same after 4000 ticks as after 40000."""
    import tracemalloc

    from obstacle_phase.control import ControllerConfig, CrossingController
    from obstacle_phase.control import osl
    from obstacle_phase.control.osl import run_osl

    monkeypatch.setattr(osl, "STEP_TIMES_KEPT", 1000)  # (both runs longer than the step times kept)
    pred = SimpleNamespace(shapes=SimpleNamespace(ankle_length=50, pre_length=20))
    ctl = CrossingController(pred, ControllerConfig())
    peaks = []
    for n in (4000, 40000):
        fake_opensourceleg.stop_after = n
        tracemalloc.start()
        act = _Counter()
        res = run_osl(ctl, _stance_source(math.inf), act, 150.0, tmp_path / "k.csv")
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert res["ticks"] == act.sent == n and res["refused"] == 0 and math.isfinite(res["step_p99_us"])
        with open(tmp_path / "k.csv", encoding="utf-8") as fh:
            assert sum(1 for _ in fh) == n + 1
    # 36000 more ticks kept as Python floats in a list would be > 1 MB
    assert peaks[1] - peaks[0] < 50_000, peaks


def test_run_osl_writes_its_log_through_a_new_temporary_file_and_leaves_nothing_on_an_error(fake_opensourceleg,
                                                                                            tmp_path):
    """The log went through the fixed name `.<log>.tmp`: a file or a link there (here a link to the recording)
    was written through and renamed away, the input lost; an error mid-run left the temporary file behind."""
    from obstacle_phase.control import ControllerConfig, CrossingController
    from obstacle_phase.control.osl import run_osl

    rec = tmp_path / "rec.mcap"
    rec.write_bytes(b"recording")
    (tmp_path / ".k.csv.tmp").symlink_to(rec)
    pred = SimpleNamespace(shapes=SimpleNamespace(ankle_length=50, pre_length=20))
    ctl = CrossingController(pred, ControllerConfig())
    res = run_osl(ctl, _stance_source(1.0), _Recorder(), 100.0, tmp_path / "k.csv")
    assert res["ticks"] == 101 and rec.read_bytes() == b"recording"
    assert (tmp_path / ".k.csv.tmp").is_symlink() and (tmp_path / "k.csv").read_text().startswith("t_s,")

    def broken(t):
        if t > 0.5:
            raise RuntimeError("IMU unplugged")
        return 0.0, 0.0, 5.0

    with pytest.raises(RuntimeError, match="IMU unplugged"):
        run_osl(ctl, SimpleNamespace(duration_s=1.0, read=broken), _Recorder(), 100.0, tmp_path / "k2.csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".k.csv.tmp", "k.csv", "rec.mcap"]


@pytest.mark.parametrize(("rate_hz", "gap_s"), [(20.0, 0.04), (100.0, 0.005)])
def test_run_osl_refuses_a_rate_whose_period_the_sample_gate_takes_as_a_time_jump(fake_opensourceleg, tmp_path,
                                                                                  rate_hz, gap_s):
    """Below 1 / phase.max_forward_gap_s every sample is a time jump for the controller: not one would be used."""
    from obstacle_phase.config_base import ConfigError
    from obstacle_phase.control import ControllerConfig, CrossingController
    from obstacle_phase.control.osl import run_osl
    from obstacle_phase.phase.config import PhaseConfig

    pred = SimpleNamespace(shapes=SimpleNamespace(ankle_length=50, pre_length=20))
    ctl = CrossingController(pred, ControllerConfig(phase=PhaseConfig(max_forward_gap_s=gap_s)))
    act = _Recorder()
    with pytest.raises(ConfigError, match="--rate-hz: expected at least"):
        run_osl(ctl, _stance_source(1.0), act, rate_hz, tmp_path / "k.csv")
    assert not act.sent and not list(tmp_path.iterdir())


def test_online_ankle_height_stays_level_over_half_an_hour_of_steps_with_an_accelerometer_bias():
    """The height's stance offsets used to add up step after step: with a 0.02 m/s^2 bias the stance height was
    3.3 m after 21 min of the synthetic walk, beyond the controller's max_abs_ankle_mm (3000 mm), after which no
    height is seen and no crossing is triggered. While still, the height now returns to 0 (level_tau_s)."""
    from walks import synthetic_walk

    w, _, _ = synthetic_walk(4)
    dt = 1.0 / 150.0
    h_m = w["ankle_height_mm"] / 1000.0
    acc = np.gradient(np.gradient(h_m, dt), dt)
    period_s = len(acc) * dt
    rng = np.random.default_rng(0)
    for bias in (0.0, 0.02, 0.05):
        est = OnlineAnkleHeight()
        for r in range(80):  # 80 x 21.5 s = 29 min
            a = acc + bias + rng.normal(0.0, 0.02, acc.size)
            h = np.array([est.update(t, x) for t, x in zip((np.arange(acc.size) * dt + r * period_s).tolist(),
                                                           a.tolist(), strict=True)])
        # the last pass: standing height near 0, and each lift still measured (within 3 % of the true 440 mm)
        assert abs(h[-1]) < 50.0, (bias, h[-1])
        assert abs((h.max() - h[-1]) - 1000.0 * h_m.max()) < 0.03 * 1000.0 * h_m.max(), (bias, h.max())


def test_online_ankle_height_refuses_a_time_constant_that_is_not_a_positive_number():
    from obstacle_phase.config_base import ConfigError

    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ConfigError, match="level_tau_s: expected a finite number > 0"):
            OnlineAnkleHeight(level_tau_s=bad)
