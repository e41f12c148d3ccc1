"""The continuous-gait obstacle-crossing controller: a finite-state machine fed sample by sample.

``CrossingController(predictor, config).step(t_s, thigh_deg, ankle_height_mm, crossing_flag=False,
knee_deg=None) -> Command``. One call per control period; it never raises on a sample.

States (:data:`STATES`)
-----------------------
``stance``
    the prosthetic leg bears weight: knee set point ``stance_knee_deg``. The level-walking progress method
    (the thigh phase portrait, :class:`~obstacle_phase.phase.baselines.PhasePortraitEstimator`, the best
    baseline of the paper's comparison) watches the thigh for the next swing onset.
``level_swing``
    a level-walking swing: the phase portrait's progress over the level-walking reference
    (``level_thigh_deg`` / ``level_knee_deg``), knee set point read off the level knee reference. It ends when
    progress reaches ``end_progress`` or after ``max_level_swing_s``.
``crossing``
    the trailing-leg obstacle crossing of the paper: entered at the prosthetic swing onset that follows a
    trigger. At entry the predictor is called ONCE with the sound ankle's lift window (from its lift-off to
    its landing, resampled as segmentation cuts it), the thigh's pre-angle window (``pre_fraction *
    expected_crossing_swing_s`` before the onset) and the leg length, and the knee's start is blended onto the
    knee at entry; the progress estimator (``obstacle_phase.phase.make_estimator`` when present, else
    :class:`~obstacle_phase.phase.PhaseEstimator`) is built on the predicted thigh and knee and fed the
    thigh samples since ``entry_replay_s`` before the onset, then one sample per step. Knee set point =
    the predicted knee at the estimated progress. It ends like a level swing (``max_crossing_swing_s``), and
    the controller returns to stance and level walking, for any number of strides and crossings.
``fault``
    the safe set point ``safe_knee_deg`` is the target, and :attr:`Command.reason` says why: the predictor
    refused its inputs (or raised), the crossing estimator was never built, no valid estimate came for more than
    ``max_invalid_s`` outside a crossing, a dropout longer than ``max_crossing_dropout_s`` inside one, or the
    clock restarted in a crossing. The fault ends by itself after ``fault_hold_s`` of clean samples: back to
    stance, and the next crossing is entered as usual.

The safety contract (``docs/control.md``), enforced in one place, the output stage :meth:`CrossingController._command`
----------------------------------------------------------------------------------------------------------------------
- The knee command :attr:`Command.knee_set_point_deg` is always finite, inside ``[knee_min_deg, knee_max_deg]``
  (whatever the state: stance, level walking, crossing, fault; a non-finite target holds the last command),
  and moves no faster than ``max_knee_rate_deg_s`` on the sample clock: every change of target, a fault
  included, is a ramp. A step whose sample carries no usable time counts as one sample period (the median of
  the last intervals), so dropout timers and ramps go on while the timestamps are bad.
- One sample gate and one clock (:class:`~obstacle_phase.phase.stream.SampleGate` on ``phase``'s fields),
  shared with the progress methods: the controller checks each sample once and feeds the methods only the
  samples it accepted (they take them as checked: :func:`~obstacle_phase.phase.stream.feed_checked`). A bad timestamp (non-finite,
  repeated, earlier, far ahead) is one rejected sample, never a new clock: the command is held and the FSM's
  timers do not move. A clock that restarted (or jumped and went on) is found by the gate and starts a new
  stream: the sample histories and the sound ankle's lift tracking of the old clock are dropped, level
  walking starts again from stance, and a crossing in progress ends (a fault, ramping to the safe knee),
  unless the jump was forward by at most ``max_crossing_dropout_s`` (samples lost: the crossing goes on).
- A thigh (or sound-ankle) sample far from both the previous sample and the last one used is a spike and
  rejected (``max_thigh_rate_deg_s``, ``max_ankle_rate_mm_s``); a real jump of the signal costs one sample.
- Inside a crossing, a dropout (rejected samples, or a gap in the samples) holds the last good set point and
  the crossing resumes when valid samples return; only a dropout longer than ``max_crossing_dropout_s``
  ends it (a fault: the command ramps to ``safe_knee_deg``).
- A fault ends by itself after ``fault_hold_s`` of clean samples, whatever the timestamps were, and the next
  crossing is entered: no sample sequence locks the controller up (a stream with no usable time at all ends a
  crossing after ``max_crossing_dropout_s`` worth of sample periods and ramps to the safe knee; the fault ends
  once usable times return, ``phase.timing_confirm_samples`` of them for the gate, and clean samples follow).

Trigger (``trigger``): ``"flag"`` (``crossing_flag=True`` on any step before the swing, as the paper assumes
the crossing is known), ``"ankle"`` (the sound ankle rises more than ``trigger_ankle_rise_mm`` above its
ground level) or ``"both"``. Either way the ankle window is the sound ankle's last lift, and the crossing is
entered at the first prosthetic swing onset after that lift has landed (the sound leg leads, METHOD
section 3); a trigger not followed by a swing within ``armed_timeout_s`` is dropped. ``"thigh"`` (alone, or
with the others: ``"flag_thigh"``, ``"ankle_thigh"``, ``"all"``) is the prosthetic leg's own lift: a level swing whose thigh rises faster than
``trigger_thigh_rate_deg_s`` or above ``trigger_thigh_deg`` becomes a crossing on that step (entered
mid-swing: the estimator is built on the prediction and replayed the swing so far; the ankle window is the
sound ankle's last lift). On the real Awinda laps each crossing is one leg's high stride with level strides
of the other leg around it, which the sound-leg triggers cannot see (docs/notes/control_measurements.md).

Run time: NumPy and numba only (the estimator's kernels), no torch: with an ONNX model
(:class:`~obstacle_phase.model.onnx.OnnxPredictor`) the whole loop runs without torch. Per step it is O(1)
(ring buffers, no allocation) except the step that enters a crossing, which resamples the windows, calls the
predictor and builds and primes the estimator (``Command.entry_us`` reports that step's extra cost).
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np

from obstacle_phase.control.config import ControllerConfig, trigger_set
from obstacle_phase.phase.baselines import PhasePortraitEstimator
from obstacle_phase.phase.stream import NEW_STREAM, REJECT, SampleGate, feed_checked

STANCE, LEVEL_SWING, CROSSING, FAULT = "stance", "level_swing", "crossing", "fault"
STATES = (STANCE, LEVEL_SWING, CROSSING, FAULT)


class Command(NamedTuple):
    """One step's output. Angles in degrees, times in seconds."""

    #: the controller's clock: the newest sample time the gate used (nan before the first), s; on a step whose
    #: sample has no usable time, plus a sample period per such step since then
    t_s: float
    #: one of :data:`STATES`
    state: str
    #: the knee position commanded, deg: finite, in [knee_min_deg, knee_max_deg], rate-limited (the output
    #: stage's; the state's own set point is its target)
    knee_set_point_deg: float
    #: progress of the current swing (0..1), 0 in stance and fault
    progress: float
    #: the progress estimate of this step was valid (False: the sample was rejected, the set point held)
    valid: bool
    #: why the controller is in fault, or why the sample was rejected ("" otherwise)
    reason: str = ""
    #: a crossing is armed (triggered, waiting for the prosthetic swing)
    armed: bool = False
    #: what armed it: "flag", "ankle" or ""
    trigger: str = ""
    #: crossings entered since reset (0-based index of the current one, -1 before the first)
    crossing_index: int = -1
    #: swings (level and crossing) started since reset
    swing_count: int = 0
    #: the crossing estimator's match details of this step (end index, normalised cost deg, (t_y deg, s_y, s_x));
    #: no match, (-1, 0.0, (0.0, 1.0, 0.0)), outside a crossing and before its estimator confirmed the onset
    match_end: int = -1
    match_cost_deg: float = 0.0
    match_params: tuple = (0.0, 1.0, 0.0)
    #: True on the step that entered a crossing (the predictor was called)
    entered: bool = False
    #: extra time the entry took on that step (predictor call, estimator build and priming), us
    entry_us: float = 0.0
    #: sound ankle height above its tracked ground level, mm (nan when not given)
    ankle_rise_mm: float = math.nan
    #: the state's own set point, deg: what the output stage moves the command towards (it may be outside the
    #: knee range or not finite; knee_set_point_deg never is)
    knee_target_deg: float = math.nan


_new_command = tuple.__new__
_NEG_INF, _NAN = -math.inf, math.nan
_isfinite = math.isfinite
_NO_MATCH = (-1, 0.0, (0.0, 1.0, 0.0))


class _Ring:
    """Fixed-capacity (t, value) history; O(1) append, ordered window read on demand."""

    def __init__(self, capacity: int):
        self.t = np.full(capacity, -np.inf)
        self.v = np.zeros(capacity)
        # per-sample writes through memoryviews of the same memory (a third of a NumPy item assignment's time)
        self._tm = memoryview(self.t)
        self._vm = memoryview(self.v)
        self.n = 0
        self.cap = capacity

    def clear(self) -> None:
        self.t[:] = -np.inf
        self.n = 0

    def append(self, t: float, v: float) -> None:
        i = self.n % self.cap
        self._tm[i] = t
        self._vm[i] = v
        self.n += 1

    def ordered(self) -> tuple[np.ndarray, np.ndarray]:
        if self.n <= self.cap:
            return self.t[:self.n], self.v[:self.n]
        i = self.n % self.cap
        return np.concatenate([self.t[i:], self.t[:i]]), np.concatenate([self.v[i:], self.v[:i]])

    def between(self, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
        t, v = self.ordered()
        m = (t >= t0) & (t <= t1)
        return t[m], v[m]


def _make_crossing_estimator(thigh_ref, knee_ref, phase_cfg):
    try:
        from obstacle_phase.phase import make_estimator
    except ImportError:
        make_estimator = None
    if make_estimator is not None:
        est = make_estimator(reference_thigh_deg=thigh_ref, reference_knee_deg=knee_ref, config=phase_cfg)
    else:
        from obstacle_phase.phase import PhaseEstimator

        est = PhaseEstimator(reference_thigh_deg=thigh_ref, reference_knee_deg=knee_ref, config=phase_cfg)
    return feed_checked(est)  # the controller's gate checks its samples


class CrossingController:
    """The FSM of the module docstring.

    Parameters
    ----------
    predictor : anything with ``predict(ankle_height_mm (La,), pre_thigh_deg (Lp,), leg_length_mm,
        onset_knee_deg=None) -> (thigh_deg (L,), knee_deg (L,))`` and ``shapes.ankle_length`` /
        ``shapes.pre_length`` (:class:`~obstacle_phase.model.predictor.Predictor`,
        :class:`~obstacle_phase.model.onnx.OnnxPredictor`).
    config : :class:`~obstacle_phase.control.config.ControllerConfig`.
    """

    def __init__(self, predictor, config: ControllerConfig | None = None):
        self.config = c = config or ControllerConfig()
        self.predictor = predictor
        triggers = trigger_set(c.trigger)
        self._flag_trigger = "flag" in triggers
        self._ankle_trigger = "ankle" in triggers
        self._thigh_trigger = "thigh" in triggers
        self.ankle_length = int(predictor.shapes.ankle_length)
        self.pre_length = int(predictor.shapes.pre_length)
        #: the prediction's length, when the predictor declares it (``shapes.out_length``): checked at each entry
        out_length = getattr(predictor.shapes, "out_length", None)
        self.out_length = None if out_length is None else int(out_length)
        # what every step reads, as floats once (the config is read at construction: a changed config needs a
        # new controller)
        self._stance_knee = float(c.stance_knee_deg)
        self._safe_knee = float(c.safe_knee_deg)
        self._knee_min = float(c.knee_min_deg)
        self._knee_max = float(c.knee_max_deg)
        self._knee_rate = float(c.max_knee_rate_deg_s)
        self._max_invalid = float(c.max_invalid_s)
        self._max_dropout = float(c.max_crossing_dropout_s)
        self._fault_hold = float(c.fault_hold_s)
        self._max_abs_ankle = float(c.max_abs_ankle_mm)
        self._thigh_rate, self._thigh_slack = float(c.max_thigh_rate_deg_s), float(c.spike_slack_deg)
        self._ankle_rate, self._ankle_slack = float(c.max_ankle_rate_mm_s), float(c.ankle_spike_slack_mm)
        # the one sample gate: the progress methods get only the samples it accepted (and are reset when it
        # starts a new stream), so they take them as checked (stream.feed_checked): one gate, one clock
        self._gate = SampleGate.from_config(c.phase, min_interval_s=c.min_sample_interval_s)
        self._level_knee = np.asarray(c.level_knee_deg, float)
        self._level = feed_checked(PhasePortraitEstimator(reference_thigh_deg=np.asarray(c.level_thigh_deg, float),
                                                          reference_knee_deg=self._level_knee,
                                                          mean_swing_duration_s=c.level_swing_s, config=c.phase))
        # history long enough for a slow crossing's lead lift + the pre-angle window, at up to 1 kHz
        self._thigh = _Ring(4096)
        self._ankle = _Ring(4096)
        # compile (or load) the estimator's kernels now, not at the first crossing
        ref = np.concatenate([np.linspace(-10.0, 50.0, 60), np.linspace(50.0, 30.0, 40)])
        _make_crossing_estimator(ref, ref, c.phase)
        self.reset()

    # ------------------------------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget the walk (clock, histories, swing, crossing, fault): back to stance. The last command is
        kept as the output stage's start, so the command ramps from where the knee was to the stance knee at
        ``max_knee_rate_deg_s``: a reset mid-crossing never drops the knee in one step."""
        self.state = STANCE
        self._gate.reset()
        self._level.reset()
        self._thigh.clear()
        self._ankle.clear()
        self._est = None
        self._swing_t0 = math.nan
        self._last_valid_t = math.nan
        self._ok_t = math.nan  # time of the previous step's sample when it was accepted (nan: it was not)
        self._clean_s = 0.0  # clean sample time since the fault began, s
        self._stuck_s = 0.0  # sample periods of the steps since the clock last moved (no usable time), s
        self._raw_t, self._raw_v = math.nan, math.nan  # the previous sample the gate accepted (spike test)
        self._reason = ""
        self._set_point = self._stance_knee
        # the last command, deg: kept across a reset (the knee is where it was: a reset mid-crossing ramps from
        # there to the stance knee, it does not jump); at construction the stance knee
        if not hasattr(self, "_out"):
            self._out = min(max(self._stance_knee, self._knee_min), self._knee_max)
        self._out_t = math.nan  # its time on the sample clock
        self._progress = 0.0
        self._crossing_index = -1
        self._swing_count = 0
        self._match = _NO_MATCH  # read only in a crossing, whose every step sets it
        #: the last crossing's predicted (thigh_deg, knee_deg), set at its entry
        self.prediction = None
        self._armed_was = ""
        self._knee_meas = math.nan
        self._forget_lifts()

    def _forget_lifts(self) -> None:
        """The sound ankle's lift tracking and any armed crossing start again (at reset, or on a new clock)."""
        self._ankle_raw = (math.nan, math.nan)
        self._ground = math.nan
        self._on_ground = True
        self._lift_t0 = math.nan
        self._lift_peak = 0.0
        self._lift_triggered = ""
        self._flag_pending = False
        self._flag_t = math.nan
        self._last_lift = None
        self._rise = math.nan
        self._window = None  # (lift_t0, land_t) of the last triggered, landed lift
        self._armed = ""
        self._armed_t = math.nan

    @property
    def armed(self) -> bool:
        return bool(self._armed)

    # ------------------------------------------------------------------------------------------ step
    def step(self, t_s, thigh_deg, ankle_height_mm=math.nan, crossing_flag: bool = False,
             knee_deg=None) -> Command:
        """One control period. ``knee_deg``: the prosthesis' measured knee (encoder), used for the onset knee
        of the prediction when it lies inside [knee_min_deg, knee_max_deg]; without it (or outside that range, or not
        finite) the last set point is taken (the knee follows its command)."""
        try:
            return self._step(t_s, thigh_deg, ankle_height_mm, crossing_flag, knee_deg)
        except Exception as exc:  # noqa: BLE001 - the loop must go on: any internal error is a fault
            return self._enter_fault(self._gate.clock_t, f"internal error: {type(exc).__name__}: {exc}")

    def _step(self, t_s, thigh_deg, ankle_height_mm, crossing_flag, knee_deg) -> Command:
        gate = self._gate
        clock0 = gate.clock_t
        t, v, action, why = gate.check(t_s, thigh_deg)
        if knee_deg is not None:
            self._knee_meas = _finite_or(knee_deg, math.nan)
        prev_ok = self._ok_t
        if action == REJECT:
            self._ok_t = math.nan
            now = gate.clock_t
            if now > clock0:  # a good time with a bad thigh value: the clock runs on
                self._stuck_s = 0.0
                self._on_time(now, ankle_height_mm, crossing_flag)
            else:  # no usable time: the step still takes a sample period (the dropout timers and ramps go on)
                self._stuck_s += self._period_s()
                now += self._stuck_s
            return self._rejected(now, why)
        self._stuck_s = 0.0
        # a spike: far from both the previous sample and the last one used (a real jump: the next one is near it)
        pt, pv = self._raw_t, self._raw_v
        self._raw_t, self._raw_v = t, v
        if action != NEW_STREAM and abs(v - pv) > self._thigh_rate * (t - pt) + self._thigh_slack:
            r = self._thigh
            i = (r.n - 1) % r.cap
            if r.n and abs(v - r._vm[i]) > self._thigh_rate * (t - r._tm[i]) + self._thigh_slack:
                self._ok_t = math.nan
                self._on_time(t, ankle_height_mm, crossing_flag)
                return self._rejected(t, f"thigh spike ({pv:.4g} -> {v:.4g} deg in {t - pt:.3g} s)")
        self._ok_t = t
        if action == NEW_STREAM:
            return self._new_stream(t, v, ankle_height_mm, crossing_flag, why)
        self._thigh.append(t, v)
        self._track_ankle(t, ankle_height_mm)
        if crossing_flag and self._flag_trigger:
            self._on_flag(t)
        if self._armed or self._flag_pending:
            self._update_arming(t)
        state = self.state
        if state == FAULT:
            return self._fault_step(t, t - prev_ok)
        if state == CROSSING:
            return self._crossing_step(t, v)
        return self._level_step(t, v)

    def _period_s(self) -> float:
        """The sample period, s: the median of the last (up to 5) intervals between accepted samples, at most
        phase.max_forward_gap_s (0 until two samples). Read only on steps without a usable time."""
        r = self._thigh
        n = min(r.n, r.cap, 6)
        if n < 2:
            return 0.0
        tm, cap, last = r._tm, r.cap, r.n - 1
        d = sorted(tm[(last - k) % cap] - tm[(last - k - 1) % cap] for k in range(n - 1))
        p = d[len(d) // 2]
        return p if 0.0 < p <= self._gate.max_forward_gap_s else 0.0

    def _on_time(self, t: float, ankle_height_mm, crossing_flag) -> None:
        self._track_ankle(t, ankle_height_mm)
        if crossing_flag and self._flag_trigger:
            self._on_flag(t)
        self._update_arming(t)

    def _new_stream(self, t: float, v: float, ankle_height_mm, crossing_flag, why: str) -> Command:
        """The gate found a clock that restarted or jumped: this sample starts a new stream."""
        jump = self._gate.jump_s
        self._out_t = t  # the jump is no elapsed time: the command does not move on this step
        if jump < 0.0:  # times of the old clock mean nothing on the new one
            self._thigh.clear()
            self._ankle.clear()
            self._forget_lifts()
            self._last_valid_t = math.nan
        self._thigh.append(t, v)
        self._on_time(t, ankle_height_mm, crossing_flag)
        state = self.state
        if state == FAULT:  # clean time counts from here
            return self._command(t, False, reason=self._reason)
        if state == CROSSING:
            if 0.0 < jump <= self._max_dropout:  # samples were lost for a while: the crossing goes on
                return self._crossing_step(t, v)
            return self._enter_fault(t, f"{why} in the crossing: crossing ended")
        self._level.reset()
        self.state = STANCE
        self._set_point = self._stance_knee
        self._progress = 0.0
        return self._level_step(t, v)

    # ------------------------------------------------------------------------------ sound ankle lifts
    def _track_ankle(self, t: float, h: float) -> None:
        """Sound ankle lifts: off the ground when ``ankle_ground_tolerance_mm`` above the ground level, landed
        once still (speed under ``ankle_still_speed_mm_s`` for ``ankle_still_s``) below half its peak rise:
        the landing is where it became still, the new ground level the height there (a ZUPT-levelled IMU
        height may settle a few cm off the level it left)."""
        c = self.config
        try:
            h = float(h)
        except (TypeError, ValueError, OverflowError):
            return
        if not abs(h) <= self._max_abs_ankle:  # non-finite or implausible: not seen
            return
        pt, ph = self._ankle_raw
        self._ankle_raw = (t, h)
        if abs(h - ph) > self._ankle_rate * (t - pt) + self._ankle_slack:  # a spike (the thigh's test)
            a = self._ankle
            i = (a.n - 1) % a.cap
            if a.n and abs(h - a._vm[i]) > self._ankle_rate * (t - a._tm[i]) + self._ankle_slack:
                return
        self._ankle.append(t, h)
        if not math.isfinite(self._ground):
            self._ground, self._ground_t, self._lift_t0 = h, t, t
            self._h_prev, self._h_prev_t, self._still_t = h, t, t
        dt = t - self._h_prev_t
        speed = abs(h - self._h_prev) / dt if dt > 0 else 0.0
        self._h_prev, self._h_prev_t = h, t
        if speed > c.ankle_still_speed_mm_s:
            self._still_t = math.nan
        elif not math.isfinite(self._still_t):
            self._still_t = t
        rise = h - self._ground
        self._rise = rise
        if self._on_ground:
            if rise <= c.ankle_ground_tolerance_mm:
                a = 1.0 - math.exp(-max(0.0, t - self._ground_t) / c.ankle_ground_tau_s)
                self._ground += a * (h - self._ground)
                self._ground_t = t
                self._lift_t0 = t  # the last instant on the ground: the lift window's start
            else:
                self._on_ground = False
                self._lift_peak = rise
                self._lift_triggered = "flag" if self._flag_pending else ""
            return
        if t - self._lift_t0 > c.max_ankle_lift_s:
            # lifted for longer than any step: the ground level was wrong (an implausible height taken as a
            # landing); level it again here and drop the lift, so the next lift is seen
            self._on_ground = True
            self._ground, self._ground_t, self._lift_t0 = h, t, t
            self._lift_triggered = ""
            return
        self._lift_peak = max(self._lift_peak, rise)
        if not self._lift_triggered:
            if self._flag_pending:
                self._lift_triggered = "flag"
            elif self._ankle_trigger and rise > c.trigger_ankle_rise_mm:
                self._lift_triggered = "ankle"
        still = math.isfinite(self._still_t) and t - self._still_t >= c.ankle_still_s
        if (still and rise < 0.5 * self._lift_peak) or rise <= c.ankle_ground_tolerance_mm:
            land_t = self._still_t if still else t
            self._on_ground = True
            self._ground, self._ground_t = h, t
            if self._lift_triggered and not self._armed:
                self._window = (self._lift_t0, land_t)
                self._armed, self._armed_t = self._lift_triggered, t
                self._flag_pending = False
                self._last_lift = None
            else:
                self._last_lift = (self._lift_t0, land_t)
            self._lift_triggered = ""
            self._lift_t0 = t
            self._rise = 0.0

    def _on_flag(self, t: float) -> None:
        """An explicit crossing flag: the sound ankle's lift in progress, else the one that landed last
        (within ``armed_timeout_s``, not yet used), else the next lift, is the crossing's."""
        if self._armed:
            return
        if not self._on_ground:
            self._lift_triggered = self._lift_triggered or "flag"
        elif self._last_lift is not None and t - self._last_lift[1] <= self.config.armed_timeout_s:
            self._window = self._last_lift
            self._armed, self._armed_t = "flag", t
            self._last_lift = None
        else:
            self._flag_pending, self._flag_t = True, t

    def _update_arming(self, t: float) -> None:
        timeout = self.config.armed_timeout_s
        if self._armed and t - self._armed_t > timeout:
            self._armed = ""
            self._window = None
        if self._flag_pending and t - self._flag_t > timeout:
            self._flag_pending = False

    # ------------------------------------------------------------------------------------ level walking
    def _level_step(self, t: float, v: float) -> Command:
        c = self.config
        e = self._level.update(t, v)
        if not e.valid:
            return self._rejected(t, e.reason)
        self._last_valid_t = t
        if self.state == STANCE:
            self._set_point = self._stance_knee
            self._progress = 0.0
            if e.onset:
                v0 = float(self._level._onset.min_v)
                t0 = float(self._level._onset.min_t)
                if v < v0 - c.phase.restart_drop_deg or t - t0 > c.swing_confirm_max_s:
                    # the thigh went below the onset's minimum, or never rose: not a swing; look again
                    self._level.reset()
                    self._level.update(t, v)
                elif v - v0 >= c.swing_confirm_rise_deg:
                    self._swing_count += 1
                    self._swing_t0 = t0
                    self._swing_max = v
                    if self._armed:
                        return self._enter_crossing(t, t0)
                    self.state = LEVEL_SWING
                    self._progress = float(e.progress)
                    self._set_point = float(e.knee_command_deg)
            return self._command(t, True)
        # level swing
        if self._thigh_trigger and self._thigh_lifts(t, v):
            window = self._window or self._last_lift
            if window is not None:  # the sound ankle's last lift is the predictor's ankle window
                self._window, self._armed = window, "thigh"
                return self._enter_crossing(t, self._swing_t0)
        self._progress = float(e.progress)
        self._set_point = float(e.knee_command_deg)
        self._swing_max = max(self._swing_max, v)
        fell = v < self._swing_max - c.level_end_drop_deg
        if e.progress >= c.end_progress or fell or t - self._swing_t0 > c.max_level_swing_s:
            cmd = self._command(t, True)
            self._to_stance()
            return cmd
        return self._command(t, True)

    def _thigh_lifts(self, t: float, v: float) -> bool:
        """The "thigh" trigger: this level swing's thigh is above ``trigger_thigh_deg`` or rose faster than
        ``trigger_thigh_rate_deg_s`` over the last ``trigger_thigh_rate_window_s`` (the wearer lifting the leg over an
        obstacle: a crossing of the prosthetic leg's own, not the trailing-leg case of the paper)."""
        c = self.config
        if v >= c.trigger_thigh_deg:
            return True
        r = self._thigh
        w = c.trigger_thigh_rate_window_s
        tm, vm, n, cap = r._tm, r._vm, r.n, r.cap
        for k in range(1, min(n, cap)):  # the latest sample at least w before this one
            i = (n - 1 - k) % cap
            dt = t - tm[i]
            if dt >= w:
                return (v - vm[i]) / dt >= c.trigger_thigh_rate_deg_s
        return False

    def _to_stance(self) -> None:
        self._level.reset()
        self._end_crossing()

    def _end_crossing(self) -> None:
        """Back to stance after a crossing. The level estimator was reset at the entry, and the crossing
        estimator is kept until the next entry replaces it, so this step frees and resets nothing."""
        self.state = STANCE
        self._progress = 0.0
        self._set_point = self._stance_knee

    # ------------------------------------------------------------------------------------------ crossing
    def _enter_crossing(self, t: float, onset_t: float) -> Command:
        c = self.config
        t_start = time.perf_counter_ns()
        lift_t0, land_t = self._window
        self._armed_was = self._armed
        self._armed = ""
        self._window = None
        self._crossing_index += 1
        try:
            ta, ha = self._ankle.between(lift_t0, land_t)
            if ta.size < 2:
                raise ValueError(f"the sound ankle's lift window holds {ta.size} sample(s) "
                                 f"({lift_t0:.3f}..{land_t:.3f} s); expected at least 2")
            ankle = np.interp(np.linspace(lift_t0, land_t, self.ankle_length), ta, ha)
            pre_t0 = onset_t - c.pre_fraction * c.expected_crossing_swing_s
            tp, vp = self._thigh.between(pre_t0 - 0.1, onset_t + 1e-9)
            if tp.size < 2 or tp[0] > pre_t0 + 0.5 * (onset_t - pre_t0):
                raise ValueError(f"the thigh's pre-angle window ({pre_t0:.3f}..{onset_t:.3f} s) holds too few "
                                 "samples")
            pre = np.interp(np.linspace(pre_t0, onset_t, self.pre_length), tp, vp)
            # the measured knee when it is a knee angle the command could have (a glitched encoder value, e.g.
            # 1e9 or -500 deg, would be blended into the prediction's start: the last set point instead)
            km = self._knee_meas
            knee0 = km if self._knee_min <= km <= self._knee_max else self._set_point
            thigh_ref, knee_ref = self.predictor.predict(ankle, pre, float(c.leg_length_mm), onset_knee_deg=knee0)
            thigh_ref = np.asarray(thigh_ref, float)
            knee_ref = np.asarray(knee_ref, float)
            if not (thigh_ref.ndim == 1 and thigh_ref.shape == knee_ref.shape and thigh_ref.size >= 2
                    and self.out_length in (None, thigh_ref.size)):
                raise ValueError(f"the prediction's thigh {thigh_ref.shape} and knee {knee_ref.shape} are not two "
                                 f"curves of {self.out_length or 'one'} points")
            if not (np.all(np.isfinite(thigh_ref)) and np.all(np.isfinite(knee_ref))):
                raise ValueError("the prediction holds non-finite values")
        except Exception as exc:  # noqa: BLE001 - DataError from the input checks, or anything the model raises
            return self._enter_fault(t, f"predictor refused its inputs: {' '.join(str(exc).split())}",
                                     entry_us=(time.perf_counter_ns() - t_start) / 1e3)
        try:
            est = _make_crossing_estimator(thigh_ref, knee_ref, c.phase)
        except Exception as exc:  # noqa: BLE001 - a reference the estimator will not take
            return self._enter_fault(t, f"crossing estimator not built: {' '.join(str(exc).split())}",
                                     entry_us=(time.perf_counter_ns() - t_start) / 1e3)
        self.state = CROSSING
        self._est = est  # the previous crossing's estimator is freed here, on the (amortised) entry step
        # the level-walking estimator is not fed during the crossing: reset it now, not on the crossing's
        # last step (a reset on a cold cache costs tens of us there, measured: docs/notes/control_measurements.md)
        self._level.reset()
        self._swing_t0 = onset_t
        self._thigh_ref = thigh_ref
        self._knee_ref = knee_ref
        self._knee_ref0 = float(knee_ref[0])
        self.prediction = (thigh_ref, knee_ref)
        tr, vr = self._thigh.between(onset_t - c.entry_replay_s, t)
        e = None
        for ti, vi in zip(tr.tolist(), vr.tolist(), strict=True):
            e = est.update(ti, vi)
        entry_us = (time.perf_counter_ns() - t_start) / 1e3
        if e is None:
            return self._enter_fault(t, "no thigh samples to start the crossing estimator", entry_us=entry_us)
        return self._crossing_result(t, e, entered=True, entry_us=entry_us)

    def _crossing_step(self, t: float, v: float) -> Command:
        e = self._est.update(t, v)
        if not e.valid:
            return self._rejected(t, e.reason)
        return self._crossing_result(t, e)

    def _crossing_result(self, t: float, e, entered: bool = False, entry_us: float = 0.0) -> Command:
        c = self.config
        self._last_valid_t = t
        if e.onset:
            progress = self._progress = float(e.progress)
            self._set_point = float(e.knee_command_deg)
            q = e.params
            self._match = (int(e.match_end), float(e.cost), (float(q[0]), float(q[1]), float(q[2])))
        else:  # the estimator has not confirmed the onset yet: hold the prediction's start; no match yet (not the
            # previous crossing's, nor the one before a false onset)
            progress = self._progress = 0.0
            self._set_point = self._knee_ref0
            self._match = _NO_MATCH
        cmd = self._command(t, True, entered=entered, entry_us=entry_us)
        if progress >= c.end_progress or t - self._swing_t0 > c.max_crossing_swing_s:
            self._end_crossing()
        return cmd

    # -------------------------------------------------------------------------------------------- faults
    def _rejected(self, now: float, reason: str) -> Command:
        """A rejected sample: hold the set point. Outside a crossing a fault once no valid estimate came for
        max_invalid_s; inside one, once the dropout is longer than max_crossing_dropout_s (both on the clock)."""
        state = self.state
        if state == FAULT:
            return self._command(now, False, reason=self._reason)
        last = self._last_valid_t
        if state == CROSSING:
            if now - last > self._max_dropout:
                return self._enter_fault(now, f"dropout of {now - last:.3f} s in the crossing (> "
                                              f"max_crossing_dropout_s {self._max_dropout:g} s): {reason}")
        elif now - last > self._max_invalid:
            return self._enter_fault(now, f"no valid estimate for {now - last:.3f} s (> max_invalid_s "
                                          f"{self._max_invalid:g} s): {reason}")
        if math.isnan(last) and math.isfinite(now):
            self._last_valid_t = now
        return self._command(now, False, reason=reason)

    def _enter_fault(self, t: float, reason: str, entry_us: float = 0.0) -> Command:
        self.state = FAULT
        self._clean_s = 0.0
        self._reason = reason
        self._est = None
        self._progress = 0.0
        self._set_point = self._safe_knee
        return self._command(t, False, reason=reason, entry_us=entry_us)

    def _fault_step(self, t: float, dt_clean: float) -> Command:
        """An accepted sample in a fault: ``dt_clean`` (time since the previous step's sample when that was
        accepted too, else nan) adds to the clean time; after fault_hold_s of it, back to stance."""
        if dt_clean > 0.0:
            self._clean_s += dt_clean
        if self._clean_s >= self._fault_hold:
            self.state = STANCE
            self._level.reset()
            self._reason = ""
            self._last_valid_t = t
            self._set_point = self._stance_knee
            return self._command(t, True)
        return self._command(t, False, reason=self._reason)

    # ------------------------------------------------------------------------------------------- output
    def _command(self, t: float, valid: bool, reason: str = "", entered: bool = False,
                 entry_us: float = 0.0) -> Command:
        """The output stage, the one place the safety contract's command rules are enforced: the state's set
        point is the target; a non-finite target holds the last command; the target is clamped to [knee_min_deg,
        knee_max_deg]; the command moves towards it by at most max_knee_rate_deg_s times the clock's time since
        the last command (nothing when the clock did not move)."""
        out = self._out
        target = self._set_point
        if not _isfinite(target):
            target = out
        elif target < self._knee_min:
            target = self._knee_min
        elif target > self._knee_max:
            target = self._knee_max
        dt = t - self._out_t
        if dt > 0.0:
            step = self._knee_rate * dt
            if target > out + step:
                out += step
            elif target < out - step:
                out -= step
            else:
                out = target
            self._out = out
            self._out_t = t
        elif (dt < 0.0 or math.isnan(self._out_t)) and math.isfinite(t):
            self._out_t = t  # the first time on the clock, or back from the steps that had no usable time
        # every value is already of its field's type (floats from the gate and float(); bools): the tuple is
        # built directly, without the keyword binding of Command(...), which was a fifth of a stance step's own
        # time (measured: docs/notes/control_measurements.md)
        m = self._match if entered or self.state == CROSSING else _NO_MATCH
        armed = self._armed
        return _new_command(Command, (t if t > _NEG_INF else _NAN, self.state, out, self._progress, valid,
                                      reason, armed != "", armed or (self._armed_was if entered else ""),
                                      self._crossing_index, self._swing_count, m[0], m[1], m[2], entered,
                                      entry_us, self._rise, self._set_point))


def _finite_or(x, default: float) -> float:
    try:
        f = float(x)
    except (TypeError, ValueError, OverflowError):
        return default
    return f if math.isfinite(f) else default
