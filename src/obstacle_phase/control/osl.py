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
source is the wearer's IMUs instead of a recording (:class:`ImuSource`, ``--live``); the wiring:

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
import time
from pathlib import Path

import numpy as np

from obstacle_phase.control.config import ControllerConfig
from obstacle_phase.control.controller import CrossingController
from obstacle_phase.errors import ConfigError, DataError

LOG_COLUMNS = ("t_s", "state", "knee_set_point_deg", "progress", "valid", "reason", "crossing_index", "step_us")


#: actuator arguments: (name on the command line, lowest, highest, lowest excluded) of each checked number
_ACTUATOR_LIMITS = {
    "rate_hz": ("--rate-hz", 0.0, 1000.0, True),  # the controller's histories hold 4 s at up to 1 kHz
    "gear_ratio": ("--gear-ratio", 0.0, 1000.0, True),  # a reduction: positive (a sign flip would invert the knee)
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
    velocity drift never outlives a step. What drift one swing (0.4-0.8 s) leaves in the height stays as an
    offset of the next stance, which the controller's ankle tracker takes as the new ground level at each
    landing; the lift of one step is what the trigger and the prediction need.
    """

    def __init__(self, still_acc_mps2: float = 0.6, still_s: float = 0.08):
        self.still_acc_mps2 = float(still_acc_mps2)
        self.still_s = float(still_s)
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
        if still:
            self._v = 0.0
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


def run_osl(controller: CrossingController, source, actuator, rate_hz: float, log_path: Path | str,
            knee_zero_rad: float = 0.0, max_s: float | None = None, position_gains=(40.0, 0.0, 0.0, 0.0),
            report: bool = False) -> dict:
    """Run the loop until the source ends (or ``max_s``); returns a summary (ticks, crossings, faults, steps).

    Every tick: ``read`` the source at the loop's time, ``controller.step``, ``actuator.set_output_position``
    (``knee_zero_rad + radians(set point)``), ``actuator.update()``, one log row.
    """
    check_actuator_arguments(rate_hz=rate_hz, knee_zero_rad=knee_zero_rad, max_s=max_s)
    require_opensourceleg()
    from opensourceleg.actuators.base import CONTROL_MODES
    from opensourceleg.utilities import SoftRealtimeLoop

    dt = 1.0 / float(rate_hz)
    knee_zero_rad = float(knee_zero_rad)
    kmin, kmax = float(controller.config.knee_min_deg), float(controller.config.knee_max_deg)
    end_s = source.duration_s if max_s is None else min(source.duration_s, float(max_s))
    n_ticks = math.floor(end_s / dt) + 1
    log_path = Path(log_path)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = log_path.with_name(f".{log_path.name}.tmp")
    state = {"i": 0, "crossings": 0, "faults": set(), "step_us": [], "refused": 0}
    loop = SoftRealtimeLoop(dt=dt, report=report)
    with open(tmp, "w", newline="", encoding="utf-8") as fh, actuator:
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
            if cmd.state == "fault":
                state["faults"].add(cmd.reason)
            state["step_us"].append(us)
            state["i"] = i + 1
            return 1

        loop.run(tick)
    tmp.replace(log_path)
    su = np.asarray(state["step_us"]) if state["step_us"] else np.zeros(1)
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
