"""Open-Source Leg adapter: the crossing controller in opensourceleg's ``SoftRealtimeLoop``.

``pip install -e ".[osl,onnx,workflow]"`` (opensourceleg 3.5 with its Dephy actuator support; it pins numpy<2, so
install it in an environment of its own; with the ONNX model nothing needs torch at run time; ``workflow`` reads
the recordings).

``obstacle-phase osl-replay RECORDING.mcap --offline`` runs :func:`run_osl`: a ``SoftRealtimeLoop`` at
``rate_hz`` (default 150 Hz) whose every tick reads one sample from a source, steps the
:class:`~obstacle_phase.control.CrossingController` and sends the knee set point to the knee actuator
(``DephyActuator(offline=True)``: every hardware call is a logged no-op) with ``set_output_position``, and
logs every commanded knee position to a CSV (``t_s, state, knee_set_point_deg, progress, valid, reason,
crossing_index, step_us``). The recording stands in for the IMUs: :class:`RecordingSource` gives, at the
loop's own clock, the trailing thigh angle, the sound ankle's height and the measured knee of the recording
(derived as the workflow does, :func:`obstacle_phase.control.replay.recording_inputs`), linearly interpolated
onto the loop's ticks (``t = tick * dt``, so the replay is the same whether the loop keeps time or not).

Without ``--offline`` the same command drives the real knee actuator (``DephyActuator(port=..., gear_ratio=...)``,
position control): a bench test of the leg following the controller over a recorded walk. On the leg, the
source is the wearer's IMUs instead of a recording (:class:`ImuSource`, from Python: ``run_osl(controller,
ImuSource(...), actuator, rate_hz, log)``, which runs until the loop is stopped); the wiring:

- **thigh angle** (the estimator's and the level-walking baseline's input): the OSL's own IMU (Lord
  Microstrain 3DM-CX5 on the thigh/socket frame, ``LordMicrostrainIMU``), its sagittal pitch = the thigh's
  angle to the vertical, flexion positive (``--thigh-sign -1`` if it is mounted the other way round);
- **sound-ankle height** (the trigger and the predictor's ankle window): a second IMU on the SOUND leg's lateral
  malleolus (e.g. a BNO055 over I2C, ``BNO055``), whose gravity-free vertical acceleration is integrated by
  :class:`OnlineAnkleHeight` (zero-velocity updates in stance; the stance is detected from the acceleration);
- **knee**: the knee actuator's output position (encoder) is the measured knee, used for the onset knee of the
  prediction; the set point goes back to the same actuator. Knee flexion in degrees = output position in
  radians times 180 / pi (``--knee-zero-rad`` is the output position of the straight knee after homing).

Nothing here is imported by the core: ``obstacle_phase.control`` works without opensourceleg.
"""

from __future__ import annotations

import csv
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from obstacle_phase.control.config import ControllerConfig
from obstacle_phase.control.controller import CrossingController
from obstacle_phase.errors import ConfigError, DataError

LOG_COLUMNS = ("t_s", "state", "knee_set_point_deg", "progress", "valid", "reason", "crossing_index", "step_us")


#: actuator arguments: (name on the command line, lowest, highest, lowest excluded) of each checked number
_ACTUATOR_LIMITS = {
    # the controller's histories hold 4 s at up to 1 kHz; below 5 Hz every sample is further than the sample gate's
    # max_forward_gap_s (0.2 s) from the one before (a new clock each time: no sample would ever be used), and the
    # loop would sleep that long between ticks
    "rate_hz": ("--rate-hz", 5.0, 1000.0, False),
    # a reduction, >= 1 (a sign flip would invert the knee; a ratio near 0 would scale every position to nothing)
    "gear_ratio": ("--gear-ratio", 1.0, 1000.0, False),
    "knee_zero_rad": ("--knee-zero-rad", -2.0 * math.pi, 2.0 * math.pi, False),  # within one output turn
    "max_s": ("--max-s", 0.0, math.inf, True),
}


def check_actuator_arguments(**values) -> None:
    """Every argument that reaches the actuator, checked before the first command: a finite number inside its
    range (:data:`_ACTUATOR_LIMITS`; ``max_s=None`` is "the whole recording"), else a one-line
    :class:`ConfigError` naming the option."""
    for name, value in values.items():
        flag, lo, hi, open_lo = _ACTUATOR_LIMITS[name]
        if name == "max_s" and value is None:
            continue
        try:
            x = float(value)
        except (TypeError, ValueError):
            x = math.nan
        ok = math.isfinite(x) and (x > lo if open_lo else x >= lo) and x <= hi
        if not ok:
            rng = f"{'(' if open_lo else '['}{lo:g}, {hi:g}]"
            raise ConfigError(f"osl-replay {flag}: expected a finite number in {rng}, got {value!r}")


def checked_position_rad(knee_zero_rad: float, knee_deg: float, knee_min_deg: float, knee_max_deg: float):
    """The actuator's output position for a knee command, rad, or None when it must not be sent: a command
    that is not finite or outside [knee_min_deg, knee_max_deg] (the controller never gives one; this is the last
    guard before the hardware)."""
    k = float(knee_deg)
    if not (math.isfinite(k) and knee_min_deg <= k <= knee_max_deg):
        return None
    pos = float(knee_zero_rad) + math.radians(k)
    return pos if math.isfinite(pos) else None


def require_opensourceleg():
    """The opensourceleg package, or a one-line :class:`ConfigError` saying how to install it."""
    try:
        import opensourceleg
        from opensourceleg.utilities import SoftRealtimeLoop  # noqa: F401
    except ImportError as exc:
        raise ConfigError(f"osl: opensourceleg is not importable ({exc}); expected `pip install -e \".[osl]\"` in "
                          "an environment of its own (it pins numpy<2)") from None
    return opensourceleg


class RecordingSource:
    """A recording standing in for the IMUs: ``read(t_s) -> (thigh_deg, ankle_height_mm, knee_deg)`` at any
    time (interpolated), relative to the recording's first frame; ``duration_s`` is its length."""

    def __init__(self, recording: Path | str):
        from obstacle_phase.control.replay import recording_inputs

        rec, df = recording_inputs(recording)
        self.meta = rec.meta
        t = df["t_s"].to_numpy(float)
        if t.size < 2:
            raise DataError(f"{recording}: fewer than 2 usable frames; expected a walk to replay")
        self._t = t - t[0]
        self._cols = [df[c].to_numpy(float) for c in ("thigh_deg", "ankle_height_mm", "knee_deg")]
        self.duration_s = float(self._t[-1])

    def read(self, t_s: float) -> tuple[float, float, float]:
        return tuple(float(np.interp(t_s, self._t, c)) for c in self._cols)


class OnlineAnkleHeight:
    """Causal height of the sound ankle from its IMU's vertical free acceleration (m/s^2, gravity removed).

    Velocity and height are integrated (trapezoid); while the foot stands still (|acceleration| below
    ``still_acc_mps2`` for ``still_s``) the velocity is zeroed and the height held (a zero-velocity update), so
    velocity drift never outlives a step. What drift one swing (0.4-0.8 s) leaves in the height is an offset of
    the next stance, which the controller's ankle tracker takes as the new ground level at each landing (the lift
    of one step is what the trigger and the prediction need); while still, the height also returns to 0 with the
    time constant ``level_tau_s``, so the offsets of many steps never add up (they would: an accelerometer bias
    of 0.02 m/s^2 alone leaves about 6 mm per swing, beyond the controller's ``max_abs_ankle_mm`` of 3 m within
    half an hour of walking, after which no height is seen and no crossing triggered). A lift is not touched:
    the foot is not still during it.
    """

    def __init__(self, still_acc_mps2: float = 0.6, still_s: float = 0.08, level_tau_s: float = 2.0):
        self.still_acc_mps2 = float(still_acc_mps2)
        self.still_s = float(still_s)
        self.level_tau_s = float(level_tau_s)
        for name in ("still_acc_mps2", "still_s", "level_tau_s"):
            x = getattr(self, name)
            if not (math.isfinite(x) and x > 0.0):
                raise ConfigError(f"OnlineAnkleHeight {name}: expected a finite number > 0, got {x!r}")
        self.reset()

    def reset(self) -> None:
        self._t = math.nan
        self._a = 0.0
        self._v = 0.0
        self._h = 0.0
        self._still_since = math.nan

    def update(self, t_s: float, acc_vertical_mps2: float, acc_norm_mps2: float | None = None) -> float:
        """One sample; returns the height, mm. Non-finite samples leave the state alone."""
        t, a = float(t_s), float(acc_vertical_mps2)
        n = abs(a) if acc_norm_mps2 is None else float(acc_norm_mps2)
        if not (math.isfinite(t) and math.isfinite(a) and math.isfinite(n)):
            return 1000.0 * self._h
        if not math.isfinite(self._t):
            self._t, self._a = t, a
            return 1000.0 * self._h
        dt = t - self._t
        if dt <= 0:
            return 1000.0 * self._h
        if n < self.still_acc_mps2:
            if not math.isfinite(self._still_since):
                self._still_since = t
        else:
            self._still_since = math.nan
        still = math.isfinite(self._still_since) and t - self._still_since >= self.still_s
        if still:  # a zero-velocity update; the height returns towards 0 (see the class)
            self._v = 0.0
            self._h *= math.exp(-dt / self.level_tau_s)
        else:
            v_new = self._v + 0.5 * (a + self._a) * dt
            self._h += 0.5 * (self._v + v_new) * dt
            self._v = v_new
        self._t, self._a = t, a
        return 1000.0 * self._h


class ImuSource:
    """The wearer's IMUs (see the module's wiring): ``read(t_s)`` updates both opensourceleg IMU objects and
    returns ``(thigh_deg, ankle_height_mm, knee_deg)``; the knee comes from ``knee_reader()`` (the actuator)."""

    def __init__(self, thigh_imu, ankle_imu, knee_reader, thigh_sign: float = 1.0):
        self.thigh_imu, self.ankle_imu, self.knee_reader = thigh_imu, ankle_imu, knee_reader
        self.thigh_sign = float(thigh_sign)
        self.height = OnlineAnkleHeight()
        self.duration_s = math.inf

    def read(self, t_s: float) -> tuple[float, float, float]:
        self.thigh_imu.update()
        self.ankle_imu.update()
        thigh = self.thigh_sign * math.degrees(float(self.thigh_imu.pitch))
        ax, ay, az = (float(getattr(self.ankle_imu, k)) for k in ("acc_x", "acc_y", "acc_z"))
        norm = math.sqrt(ax * ax + ay * ay + az * az)
        # a gravity-including accelerometer: the free vertical part is approximately |a| - g while the shank is
        # near vertical (stance and most of the swing); a fused linear acceleration (BNO055) is used as given
        free = norm - 9.80665 if norm > 5.0 else az
        return thigh, self.height.update(t_s, free, abs(free)), float(self.knee_reader())


def make_knee_actuator(offline: bool, port: str = "/dev/ttyACM0", gear_ratio: float = 41.4,
                       frequency_hz: int = 500):
    """The OSL's knee: a Dephy actuator in position control (``offline=True``: no hardware touched)."""
    require_opensourceleg()
    from opensourceleg.actuators.dephy import DephyActuator

    return DephyActuator(tag="knee", port=port, gear_ratio=gear_ratio, frequency=frequency_hz, offline=offline)


#: run_osl's step times are kept for the last this many ticks (7 min at 150 Hz): a live run has no end, and its
#: summary must not grow with it
STEP_TIMES_KEPT = 1 << 16


def run_osl(controller: CrossingController, source, actuator, rate_hz: float, log_path: Path | str,
            knee_zero_rad: float = 0.0, max_s: float | None = None, position_gains=(40.0, 0.0, 0.0, 0.0),
            report: bool = False) -> dict:
    """Run the loop until the source ends (or ``max_s``; a live source, ``duration_s`` inf, runs until the loop is
    stopped); returns a summary (ticks, crossings, faults, step times of the last :data:`STEP_TIMES_KEPT` ticks).

    Every tick: ``read`` the source at the loop's time, ``controller.step``, ``actuator.set_output_position``
    (``knee_zero_rad + radians(set point)``), ``actuator.update()``, one log row. The log is written to a new
    temporary file beside ``log_path`` (never an existing file: a name in its place, or a link there, is not
    touched) and renamed to ``log_path`` at the end; on an error it is removed.
    """
    check_actuator_arguments(rate_hz=rate_hz, knee_zero_rad=knee_zero_rad, max_s=max_s)
    gap = float(controller.config.phase.max_forward_gap_s)
    if 1.0 / float(rate_hz) > gap:
        raise ConfigError(f"osl-replay --rate-hz: expected at least 1 / phase.max_forward_gap_s = {1.0 / gap:g} Hz "
                          f"(a longer period is a time jump for the controller's sample gate), got {rate_hz!r}")
    require_opensourceleg()
    from opensourceleg.actuators.base import CONTROL_MODES
    from opensourceleg.utilities import SoftRealtimeLoop

    dt = 1.0 / float(rate_hz)
    knee_zero_rad = float(knee_zero_rad)
    kmin, kmax = float(controller.config.knee_min_deg), float(controller.config.knee_max_deg)
    end_s = float(source.duration_s) if max_s is None else min(float(source.duration_s), float(max_s))
    n_ticks = math.floor(end_s / dt) + 1 if math.isfinite(end_s) else math.inf
    log_path = Path(log_path)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    kept = np.zeros(STEP_TIMES_KEPT)
    state = {"i": 0, "crossings": 0, "faults": set(), "refused": 0}
    loop = SoftRealtimeLoop(dt=dt, report=report)
    fd, tmp = tempfile.mkstemp(prefix=f".{log_path.name}.", suffix=".tmp", dir=log_path.parent)
    try:
        umask = os.umask(0)  # mkstemp creates 0600; the log is a file like any other: the umask decides
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh, actuator:
            writer = csv.writer(fh)
            writer.writerow(LOG_COLUMNS)
            actuator.set_control_mode(CONTROL_MODES.POSITION)
            actuator.set_position_gains(*position_gains)

            def tick() -> int:
                i = state["i"]
                if i >= n_ticks:
                    return 0
                t = i * dt
                thigh, ankle, knee = source.read(t)
                t0 = time.perf_counter_ns()
                cmd = controller.step(t, thigh, ankle, knee_deg=knee)
                us = (time.perf_counter_ns() - t0) / 1e3
                pos = checked_position_rad(knee_zero_rad, cmd.knee_set_point_deg, kmin, kmax)
                reason = cmd.reason
                if pos is None:  # never sent: the actuator holds its last position
                    state["refused"] += 1
                    reason = f"position not sent (knee command {cmd.knee_set_point_deg!r} deg); {reason}"
                else:
                    actuator.set_output_position(pos)
                actuator.update()
                writer.writerow((f"{t:.6f}", cmd.state, f"{cmd.knee_set_point_deg:.4f}", f"{cmd.progress:.4f}",
                                 int(cmd.valid), reason, cmd.crossing_index, f"{us:.1f}"))
                state["crossings"] += int(cmd.entered)
                if cmd.state == "fault" and len(state["faults"]) < 100:  # the distinct reasons, a bounded set
                    state["faults"].add(cmd.reason)
                kept[i % STEP_TIMES_KEPT] = us
                state["i"] = i + 1
                return 1

            loop.run(tick)
        os.replace(tmp, log_path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    su = kept[:min(state["i"], STEP_TIMES_KEPT)] if state["i"] else np.zeros(1)
    return {"ticks": state["i"], "rate_hz": float(rate_hz), "crossings": state["crossings"],
            "refused": state["refused"],
            "faults": sorted(state["faults"]), "log": str(log_path), "step_p50_us": float(np.percentile(su, 50)),
            "step_p99_us": float(np.percentile(su, 99)), "loop_time_s": float(loop.time_since_start)
            if hasattr(loop, "time_since_start") else math.nan}


def osl_replay(recording: Path | str, predictor, log_path: Path | str, offline: bool = True, rate_hz: float = 150.0,
               config: ControllerConfig | None = None, port: str = "/dev/ttyACM0", gear_ratio: float = 41.4,
               knee_zero_rad: float = 0.0, max_s: float | None = None) -> dict:
    """``osl-replay``: the recording through the controller in the OSL loop (see module). Every argument that
    reaches the actuator is checked first (:func:`check_actuator_arguments`)."""
    check_actuator_arguments(rate_hz=rate_hz, gear_ratio=gear_ratio, knee_zero_rad=knee_zero_rad, max_s=max_s)
    require_opensourceleg()
    from opensourceleg.logging import LOGGER

    # opensourceleg's own log goes beside ours, not into the working folder (an absolute name is kept whole)
    LOGGER.set_file_name(str(Path(log_path).resolve().with_name(f"{Path(log_path).stem}_opensourceleg")))
    source = RecordingSource(recording)
    cfg = config or ControllerConfig(leg_length_mm=float(source.meta.leg_length_mm), trigger="ankle")
    ctl = CrossingController(predictor, cfg)
    actuator = make_knee_actuator(offline, port=port, gear_ratio=gear_ratio)
    return run_osl(ctl, source, actuator, rate_hz, log_path, knee_zero_rad=knee_zero_rad, max_s=max_s)
