"""The streaming gait-progress estimator: feature matching by open-end DTW (paper II-C, METHOD section 6).

``PhaseEstimator(*, reference_thigh_deg, reference_knee_deg, config)`` is a small object a 150 Hz control loop can
own. Each :meth:`PhaseEstimator.update` takes one thigh sample and returns an :class:`Estimate`; it never
raises on a sample and never returns NaN.

Per update, once the swing has started (trailing thigh rising from its minimum):

1. CS = the thigh samples since onset, resampled by time to n points (so irregular sampling, as in the rate
   simulation where the estimator skips samples, is handled).
2. Both sequences get the paper's transition of length l1 prepended: Case 1 (short, damped sinusoid) for the
   first ``short_first_updates`` updates and until progress has been above ``long_progress_threshold`` for
   ``long_consecutive_updates`` consecutive updates, Case 2 (long, linear) from then on
   (:mod:`obstacle_phase.phase.extension`).
3. The transform ``f(RS') = s_y (RS' - t_y)`` and the window ``n' = s_x n`` are searched
   (:mod:`obstacle_phase.phase.search`); each candidate is one banded open-end DTW pass that scores every
   admissible prefix end at once (:mod:`obstacle_phase.phase.dtw`).
4. progress = (e - l1) / (m - 1) for the best end e (0-based), clipped to [0, 1] and, with ``monotone``, never
   below the previous update's; knee command = reference knee at ``round(progress (m_knee - 1))``.

What each parameter does (fields of :class:`PhaseConfig`; why each value, by measurement: ``docs/estimator.md``)
--------------------------------------------------------------------------------------------------------
- CS: ``n`` points (resampled by time); buffer of ``max_swing_samples`` raw samples (thinned when full).
- Extension (step 2): ``l1`` samples; Case 1 ``sin_amplitude_deg``, ``sin_decay_k``, ``sin_num_cycles``;
  Case 2 ``lin_decay_c``; the switch ``short_first_updates``, ``long_progress_threshold``,
  ``long_consecutive_updates``; in Case 2 the admissible ends lie within ``long_window_samples`` of the last
  end predicted forward at constant speed.
- One DTW pass: ``local_cost`` ("segment": |CS_i - segment(f(RS_j), f(RS_j+1))|, the distance to the
  piecewise-linear reference, which removes the error of comparing sequences sampled at different densities;
  "abs" the paper's |CS_i - f(RS_j)|; "squared" tslearn's); ``normalisation`` ("path": mean cost per cell of
  the warping path, so prefixes of different lengths compare; "sum": / (N + e + 1); "none"); the band: the
  path stays within max(``band_min_samples``, ``band_fraction`` n', slope / 2 + 1) RS samples of the line that
  stretches the n CS points over the first n' RS samples, and pays ``warp_penalty_deg`` per sample it strays
  from that line (a soft band: this is how s_x ties the matched prefix to the elapsed samples).
- The transform: s_y in [``sy_min``, ``sy_max``] at a cost of ``sy_prior_deg`` per unit of |s_y - 1|; t_y
  (``ty_mode``: "search" +-``ty_range_deg`` around the aligned value, "aligned", "none") aligned on the mean of
  ``align_samples`` samples after onset (``align_skip_first``), a start difference below ``ty_shrink_deg``
  shrunk toward none.
- The search (``search``: "heuristic" or "grid"): the heuristic starts from the last match predicted forward,
  window probes +-``sx_probe_samples``, ``sy_scan_per_update`` of ``sy_scan_points`` s_y values per update, a
  coarse window scan of ``coarse_points`` on the first updates and after a match costlier than
  ``rescan_cost_deg``, then a compass search from ``sy_step`` (first updates) or ``sy_track_step`` down to
  ``sy_min_step``, each candidate's window tied to its own match (``tie_iterations``), at most
  ``max_evaluations`` passes; the grid: steps ``sy_grid_step``, ``sx_grid_step_samples``, ``ty_grid_points``.
- Onset (:mod:`obstacle_phase.phase.onset`): ``onset_*`` fields; a false onset restarts the search when the
  recent samples fall ``restart_drop_deg`` (or the noise level) below the start before progress
  ``restart_max_progress``.
- Samples and timestamps: ``max_abs_thigh_deg``, ``max_gap_s``, ``max_forward_gap_s``, ``restart_backward_s``,
  ``timing_confirm_samples``, ``max_held_samples``; references outside
  ``reference_{thigh,knee}_{min,max}_deg`` are refused at construction; ``monotone`` keeps progress from
  decreasing within a swing.

Where this departs from the paper or METHOD (METHOD is followed where the two disagree)
-------------------------------------------------------------------------------------
- progress = (e - l1) / (m - 1) with a 0-based end (plus the segment fraction), not METHOD's (e - l1) / m:
  that maps RS's first sample to 1/m, a bias of up to 1 % of the cycle, the whole error budget of the exact
  case. RS's first sample is progress 0 and its last 1, which is what the segment means.
- The local cost is the absolute difference to the piecewise-linear reference (above), not to its samples;
  ``local_cost="abs"`` is the paper's, ``"squared"`` tslearn's.
- s_x is a band of the DTW path rather than the length of a sliding window whose start i is also searched:
  the paper's ``RS''_i`` is a prefix of RS' anyway (``RS'_{1:i+n'+l1-1}``), so the open end replaces i.
- The paper's constraint n' > l1 is not enforced: it would forbid progress below l1 / m (10 %).
- Case 2's "the optimal matching sequence ... is used to extend the data selection within RS based on its
  position" is read as METHOD words it: in Case 2 the admissible ends lie within ``long_window_samples`` of
  the last best end predicted forward at constant speed.
- Case 2's x runs l1 + 1 .. 2 toward the sequence (so T_lin meets it at b); the paper does not say.
- Swing onset (METHOD: "the trailing thigh starts to rise from its minimum"): confirmed when the thigh has
  stayed ``max(onset_rise_deg, onset_noise_factor sigma)`` above its running minimum for
  ``onset_confirm_s`` seconds, sigma estimated online (:mod:`obstacle_phase.phase.onset`); CS starts at
  the minimum sample, so the delay costs a few updates at progress 0 (the worst updates of the exact case,
  3-5 %), never a shifted CS. A fall of the recent samples well below the start early in the swing restarts
  the search (a false onset).
- Known limit: where a synthetic swing rests on a flat, noisy minimum for 10-15 % of the cycle, neither the
  onset nor the progress there is observable from the thigh; the estimator's worst updates (up to ~9 %) sit
  there.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

from obstacle_phase.errors import DataError
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.dtw import (
    COST_ABS,
    COST_SEGMENT,
    COST_SQUARED,
    NORM_NONE,
    NORM_PATH,
    NORM_SUM,
    Band,
    make_work,
)
from obstacle_phase.phase.extension import (
    EXTENSION_NAMES,
    LONG,
    SHORT,
    first_slope,
    write_lin_extension,
    write_sin_extension,
)
from obstacle_phase.phase.onset import NEW_MIN, ONSET, OnsetDetector
from obstacle_phase.phase.search import (
    OUT_LEN,
    SearchSpec,
    grid_search,
    heuristic_search,
    make_scratch,
    pack_spec,
)
from obstacle_phase.phase.stream import NEW_STREAM, REJECT, SampleGate, SwingBuffer

_NORM_CODES = {"path": NORM_PATH, "sum": NORM_SUM, "none": NORM_NONE}
_COST_CODES = {"abs": COST_ABS, "squared": COST_SQUARED, "segment": COST_SEGMENT}


class Estimate(NamedTuple):
    """One update's result. Angles in degrees, progress as a share of the crossing swing (0..1)."""

    #: gait progress in the current crossing swing, 0 before onset
    progress: float
    #: predicted knee at the progress index, degrees
    knee_command_deg: float
    #: False for a rejected sample; every other field then holds the last good estimate
    valid: bool
    #: best match end, 0-based index into RS' (extension included); -1 before the first match
    match_end: int
    #: (t_y deg, s_y, s_x) of the best match
    params: tuple
    #: "short" (Case 1), "long" (Case 2) or "none" before onset
    extension: str
    #: why the sample was rejected ("" when valid)
    reason: str = ""
    #: the swing has started (onset detected) at or before this sample
    onset: bool = False
    #: index of the swing since reset (increments at each onset, restarts included); -1 before the first
    swing_index: int = -1
    #: normalised DTW cost of the best match (mean absolute difference per path cell, degrees)
    cost: float = 0.0
    #: DTW evaluations spent on this update
    evaluations: int = 0

    @property
    def in_swing(self) -> bool:
        """Alias of :attr:`onset`: the estimate belongs to a detected swing."""
        return self.onset


@nb.njit(cache=True, nogil=True)
def prepare_cs(t_buf, v_buf, k, n, l1, case, amplitude, decay_k, num_cycles, decay_c, cs_out):
    """Build CS' into ``cs_out`` (l1 + n,) from the first ``k`` raw samples (times s, angles deg).

    CS is the raw thigh resampled by time onto n equally spaced instants from onset to the newest sample
    (linear interpolation); the extension's base b is CS_1.
    """
    t0 = t_buf[0]
    t1 = t_buf[k - 1]
    if k == 1 or t1 <= t0:
        for i in range(n):
            cs_out[l1 + i] = v_buf[k - 1]
    else:
        src = 0
        for i in range(n):
            tq = t0 + (t1 - t0) * i / (n - 1)
            while src < k - 2 and t_buf[src + 1] < tq:
                src += 1
            ta = t_buf[src]
            tb = t_buf[src + 1]
            w = (tq - ta) / (tb - ta) if tb > ta else 0.0
            if w < 0.0:
                w = 0.0
            elif w > 1.0:
                w = 1.0
            cs_out[l1 + i] = v_buf[src] + w * (v_buf[src + 1] - v_buf[src])
    b = cs_out[l1]
    if case == SHORT:
        write_sin_extension(cs_out, l1, b, amplitude, decay_k, num_cycles)
    else:
        write_lin_extension(cs_out, l1, b, first_slope(cs_out[l1:], n), decay_c)


def _as_reference(values, name: str, min_len: int) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a 1-D array of numbers, got {type(values).__name__}") from None
    if arr.ndim != 1 or arr.size < min_len or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected a finite 1-D array of at least {min_len} values, "
                         f"got shape {arr.shape} with {int(np.sum(~np.isfinite(arr)))} non-finite values")
    return np.ascontiguousarray(arr)


def check_reference_range(arr: np.ndarray, name: str, config: PhaseConfig) -> np.ndarray:
    """``arr`` if its values lie in the config's physical range of its joint (``reference_thigh_min_deg`` ...);
    :class:`~obstacle_phase.errors.DataError` (one line) otherwise: a reference of 1e29 deg is not a gait."""
    joint = "knee" if "knee" in name else "thigh"
    lo, hi = getattr(config, f"reference_{joint}_min_deg"), getattr(config, f"reference_{joint}_max_deg")
    if arr.size and (arr.min() < lo or arr.max() > hi):
        raise DataError(f"{name}: expected degrees in [{lo:g}, {hi:g}] (phase.reference_{joint}_min_deg/max_deg), "
                        f"got values from {float(arr.min()):.6g} to {float(arr.max()):.6g}")
    return arr


_warmed = False


def _warm_up() -> None:
    """Compile (or load from numba's cache) every kernel with the exact argument types used per update."""
    global _warmed
    if _warmed:
        return
    est = PhaseEstimator.__new__(PhaseEstimator)
    ref = np.concatenate([np.linspace(-10.0, 50.0, 12), np.linspace(50.0, 30.0, 6)])
    for search in ("heuristic", "grid"):
        cfg = PhaseConfig(search=search, sy_grid_step=0.2, sx_grid_step_samples=8.0)
        est._init(ref, ref, cfg)
        t = 0.0
        for v in np.concatenate([np.full(3, -10.0), np.linspace(-10.0, 50.0, 40)]):
            est.update(t, float(v))
            t += 1.0 / 150.0
    _warmed = True


class PhaseEstimator:
    """Streaming gait-progress estimator of the crossing swing (paper II-C, METHOD section 6).

    Parameters
    ----------
    reference_thigh_deg : (m,) predicted thigh trajectory over the target segment (thigh minimum to knee
        minimum), degrees, m >= 8.
    reference_knee_deg : (m_knee,) predicted knee trajectory over the same segment, degrees, m_knee >= 2.
    config : :class:`PhaseConfig` (None: defaults).

    Construction compiles the kernels (or loads them from numba's on-disk cache) and runs a warm-up stream,
    and allocates every buffer, so the first update of a swing costs what every other update costs.
    """

    def __init__(self, *, reference_thigh_deg, reference_knee_deg, config: PhaseConfig | None = None):
        self._init(reference_thigh_deg, reference_knee_deg, config or PhaseConfig())
        _warm_up()

    def _init(self, reference_thigh_deg, reference_knee_deg, config: PhaseConfig) -> None:
        self.config = config
        rs = check_reference_range(_as_reference(reference_thigh_deg, "reference_thigh_deg", 8),
                                   "reference_thigh_deg", config)
        self.reference_thigh_deg = rs
        self.reference_knee_deg = check_reference_range(_as_reference(reference_knee_deg, "reference_knee_deg", 2),
                                                        "reference_knee_deg", config)
        c = config
        self._m = m = rs.size
        self._l1 = l1 = int(c.l1)
        self._n = n = int(c.n)
        # RS' for both cases, built once: the reference does not change within a swing
        self._rs_ext = np.empty((2, l1 + m))
        write_sin_extension(self._rs_ext[SHORT], l1, float(rs[0]), float(c.sin_amplitude_deg),
                            float(c.sin_decay_k), float(c.sin_num_cycles))
        write_lin_extension(self._rs_ext[LONG], l1, float(rs[0]), first_slope(rs, m), float(c.lin_decay_c))
        self._rs_ext[:, l1:] = rs
        # the reference's start value for the t_y alignment, averaged like the measured one (a noisy first
        # sample of a measured reference would otherwise shift the whole transform)
        self._rs_start = float(np.mean(rs[: max(1, min(int(c.align_samples), m))]))
        # work buffers, allocated once per estimator (never per update)
        self._cs = np.empty(l1 + n)
        self._work = make_work(4, l1 + m)  # the DTW kernel's buffers (4 lanes: the compass directions)
        self._out = np.zeros(OUT_LEN)
        self._scratch = make_scratch()
        self._buf = SwingBuffer(int(c.max_swing_samples))
        # scalar arguments with fixed types (so numba never recompiles on a new type)
        self._cost_mode = int(_COST_CODES[c.local_cost])
        self._norm = int(_NORM_CODES[c.normalisation])
        self._ty_search = c.ty_mode == "search"
        self._ty_range = float(c.ty_range_deg) if self._ty_search else 0.0
        self._grid = c.search == "grid"
        # the search functions (compiled); benchmarks/phase_latency.py swaps in the same code with tslearn's DTW
        self._grid_search = grid_search
        self._heuristic_search = heuristic_search
        self._onset = OnsetDetector.from_config(c)
        # the search's constant arguments, converted once (per update, attribute look-ups and float() calls on
        # the config cost more than a DTW pass; issue 3's latency goal)
        self._spec = pack_spec(SearchSpec(
            float(c.sy_min), float(c.sy_max), float(c.sy_prior_deg), float(c.sx_probe_samples),
            int(c.tie_iterations), self._ty_search, self._ty_range, int(c.max_evaluations), float(c.sy_grid_step),
            float(c.sx_grid_step_samples), int(c.ty_grid_points),
            Band(float(c.band_min_samples), float(c.band_fraction), float(c.warp_penalty_deg), self._cost_mode,
                 self._norm)))
        self._ext_args = (float(c.sin_amplitude_deg), float(c.sin_decay_k), float(c.sin_num_cycles),
                          float(c.lin_decay_c))
        self._scan_points = int(c.sy_scan_points)
        self._scan_per_update = int(c.sy_scan_per_update)
        self._coarse_points = int(c.coarse_points)
        self._sy_steps_first = (float(c.sy_step), float(c.sy_min_step))
        self._sy_steps_track = (float(c.sy_track_step), float(c.sy_min_step))
        self._short_first = int(c.short_first_updates)
        self._long_consecutive = int(c.long_consecutive_updates)
        self._long_window = int(c.long_window_samples)
        self._rescan_cost = float(c.rescan_cost_deg)
        self._recent_q = int(c.restart_mean_samples) - 1
        self._gate = SampleGate.from_config(c)
        self._max_gap = float(c.max_gap_s)
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget the current swing: the next samples are searched for a new onset."""
        self._buf.clear()
        self._onset.reset()
        self._gate.reset()
        self._in_swing = False
        self._last_t = -math.inf
        self._swing_index = -1
        self._start_swing_state()
        self._last = Estimate(0.0, float(self.reference_knee_deg[0]), True, -1, (0.0, 1.0, 0.0), "none")

    def _start_swing_state(self) -> None:
        self._updates = 0
        self._consecutive_above = 0
        self._case = SHORT
        self._prev_sy = 1.0
        self._prev_nm = 1.0
        self._prev_dty = 0.0
        self._prev_cost = 0.0
        self._prev_end_pos = float(self._l1)
        self._prev_elapsed = 0.0
        self._align_n = 0
        self._align_v = 0.0
        self._cs_start = self._rs_start
        self._progress = 0.0

    @property
    def last(self) -> Estimate:
        """The most recent estimate (the one a rejected sample repeats)."""
        return self._last

    # ----------------------------------------------------------------- update
    def update(self, t_s, thigh_deg) -> Estimate:
        """Feed one sample (time s, thigh angle deg); return the current :class:`Estimate`. Never raises."""
        t, v, action, problem = self._gate.check(t_s, thigh_deg)
        if action == REJECT:
            return self._reject(problem)
        if action == NEW_STREAM:  # the clock restarted or jumped (stream.SampleGate): as after reset()
            self.reset()
            self._gate.check(t, v)
        if t - self._last_t > self._max_gap and self._last_t > -math.inf:
            # a gap this long cannot be inside one crossing swing: start looking for a new onset
            self._in_swing = False
            self._buf.clear()
            self._onset.rearm()
        self._last_t = t
        try:
            if not self._in_swing:
                est = self._pre_onset(t, v)
            else:
                est = self._in_swing_update(t, v)
        except Exception as exc:  # noqa: BLE001  # pragma: no cover - defensive: a control loop must never see an exception
            return self._reject(f"internal error: {type(exc).__name__}")
        self._last = est
        return est

    def _reject(self, reason: str) -> Estimate:
        return self._last._replace(valid=False, reason=reason)

    def noise_sigma_deg(self) -> float:
        """Thigh noise level (deg) estimated from the samples before onset (0 until three samples)."""
        return self._onset.noise_sigma_deg()

    def _pre_onset(self, t: float, v: float) -> Estimate:
        code = self._onset.step(t, v)
        if code == NEW_MIN:
            # a new running minimum: the swing, if it starts, starts here
            self._buf.start(t, v)
        else:
            self._buf.append(t, v)
            if code == ONSET:
                self._in_swing = True
                self._swing_index += 1
                self._start_swing_state()
                return self._match(t)
        return Estimate(0.0, float(self.reference_knee_deg[0]), True, -1, (0.0, 1.0, 0.0), "none",
                        swing_index=self._swing_index)

    def _in_swing_update(self, t: float, v: float) -> Estimate:
        c = self.config
        # a false onset (noise at a flat bottom, or while the thigh is still falling): the recent samples'
        # mean falls below the swing's start by more than the noise allows, early in the swing
        buf = self._buf
        k = buf.k
        q = min(k, self._recent_q)
        vb = buf.v
        acc = v
        for i in range(k - q, k):  # a handful of samples: a loop beats a NumPy slice + sum here
            acc += vb[i]
        recent = acc / (q + 1)
        drop = max(c.restart_drop_deg, self._onset.noise_sigma_deg())
        if recent < vb[0] - drop and self._progress < c.restart_max_progress:
            # the thigh fell well below the swing's start early on: that onset was false, restart the search
            self._in_swing = False
            self._onset.rearm()
            return self._pre_onset(t, v)
        buf.append(t, v)
        return self._match(t)

    def _match(self, t: float) -> Estimate:
        c = self.config
        m, l1, n = self._m, self._l1, self._n
        updates = self._updates
        if updates < self._short_first or self._consecutive_above < self._long_consecutive:
            case = SHORT
        else:
            case = LONG
        self._case = case
        amp, dk, ncyc, dc = self._ext_args
        buf = self._buf
        k = buf.k
        prepare_cs(buf.t, buf.v, k, n, l1, case, amp, dk, ncyc, dc, self._cs)
        if self._align_n < c.align_samples and k > self._align_n:
            # the start value for the t_y alignment: mean of the align_samples raw samples right after the
            # swing's first one. The first sample is the running minimum, so with noise it is biased low by
            # the minimum search (about 2 sigma at 1 deg noise, which shifted the whole transform); the next
            # ones are not selected. Fixed once they have arrived, so the buffer's thinning cannot move it.
            if k == 1 or not c.align_skip_first:
                a = min(int(c.align_samples), k)
                self._align_v = float(np.mean(buf.v[:a]))
                self._align_n = a
            else:
                a = min(int(c.align_samples), k - 1)
                self._align_v = float(np.mean(buf.v[1:1 + a]))
                self._align_n = a
            cs_start = self._align_v
            if c.ty_shrink_deg > 0:
                # shrink small start differences toward no translation (they are mostly where the onset
                # detector and the reference disagree about a flat minimum), keep large ones (an offset
                # prediction)
                d = cs_start - self._rs_start
                cs_start = self._rs_start + d * d * d / (d * d + c.ty_shrink_deg * c.ty_shrink_deg)
            if c.ty_mode == "none":
                cs_start = self._rs_start  # t_y keeps the reference's own start (no alignment)
            self._cs_start = cs_start  # fixed with the alignment, so computed once with it
        cs_start = self._cs_start
        rs = self._rs_ext[case]
        rs_start = self._rs_start
        elapsed = t - float(buf.t[0])
        first = updates == 0 or self._prev_elapsed <= 0.0
        if first:
            nm0 = 1.0
        else:
            # constant-speed prediction of the matched span from the last match (warm start)
            # (n' itself, not n' - 1, is scaled: a window stuck at n' = 1 on a flat start can then grow)
            nm0 = self._prev_nm * elapsed / self._prev_elapsed
            nm0 = min(max(nm0, 1.0), float(m))
        end_lo, end_hi = l1, l1 + m - 1
        if case == LONG:
            # the last match's end predicted forward at constant speed (from the end itself, not from the
            # window, so this holds whatever the band)
            e_prev = self._prev_end_pos - l1
            e_pred = l1 + e_prev * (elapsed / self._prev_elapsed if self._prev_elapsed > 0 else 1.0)
            e_pred = round(min(max(e_pred, float(l1)), float(l1 + m - 1)))
            end_lo = max(l1, e_pred - self._long_window)
            end_hi = min(l1 + m - 1, e_pred + self._long_window)
        out = self._out
        if self._grid:
            self._grid_search(self._cs, rs, l1, m, cs_start, rs_start, end_lo, end_hi, self._spec, *self._work,
                              self._scratch, out)
        else:
            first_updates = updates < self._short_first
            # a coarse window scan on the first updates, and again whenever the last match was poor (the
            # tracked window can get stuck where a flat start made every window look alike)
            rescan = first_updates or self._prev_cost > self._rescan_cost
            coarse = self._coarse_points if rescan else 0
            scan_points = self._scan_points
            sy_step, sy_min_step = self._sy_steps_first if first_updates else self._sy_steps_track
            self._heuristic_search(self._cs, rs, l1, m, cs_start, rs_start, self._prev_sy, nm0,
                                   self._prev_dty, coarse, 0 if first_updates else scan_points,
                                   # after a poor match the whole s_y scan runs (a drifted s_y is rescued at
                                   # once)
                                   scan_points if rescan else self._scan_per_update,
                                   updates * self._scan_per_update, sy_step, sy_min_step, end_lo, end_hi,
                                   self._spec, *self._work, self._scratch, out)
        self._updates += 1
        # the search's Match fields, by name (one conversion instead of a NumPy scalar per field)
        cost, end, s_y, t_y, n_matched, evaluations, _raw, dty, frac = out.tolist()
        end = int(end)
        if end < 0 or not math.isfinite(cost):
            # no admissible end (cannot happen with a sane band; kept so a control loop never sees garbage)
            return self._last._replace(valid=True, reason="no match", onset=True, swing_index=self._swing_index)
        self._prev_sy, self._prev_nm, self._prev_dty = s_y, n_matched, dty
        self._prev_cost = cost
        self._prev_end_pos = end + frac
        self._prev_elapsed = elapsed
        p = (end + frac - l1) / (m - 1)
        p = 0.0 if p < 0.0 else (min(p, 1.0))
        if c.monotone and p < self._progress:
            p = self._progress
        self._progress = p
        self._consecutive_above = self._consecutive_above + 1 if p > c.long_progress_threshold else 0
        mk = self.reference_knee_deg.size
        knee = float(self.reference_knee_deg[round(p * (mk - 1))])
        return Estimate(p, knee, True, end, (t_y, s_y, n_matched / n),
                        EXTENSION_NAMES[case], "", True, self._swing_index, cost, int(evaluations))
