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

What each parameter does (fields of :class:`PhaseConfig`; why each value, by measurement: ``docs/notes/estimator.md``)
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
- Onset (:mod:`obstacle_phase.phase.onset`): the ``onset`` section; a false onset restarts the search when the
  recent samples fall ``restart_drop_deg`` (or the noise level) below the start before progress
  ``restart_max_progress``.
- Samples and timestamps: ``max_abs_thigh_deg``, ``max_gap_s``, ``max_forward_gap_s``,
  ``timing_confirm_samples``; references outside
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
  stayed ``max(onset.rise_deg, onset.noise_factor sigma)`` above its running minimum for
  ``onset.confirm_s`` seconds, sigma estimated online (:mod:`obstacle_phase.phase.onset`); CS starts at
  the minimum sample, so the delay costs a few updates at progress 0 (the worst updates of the exact case,
  3-5 %), never a shifted CS. A fall of the recent samples well below the start early in the swing restarts
  the search (a false onset).
- Known limit: where a synthetic swing rests on a flat, noisy minimum for 10-15 % of the cycle, neither the
  onset nor the progress there is observable from the thigh; the estimator's worst updates (up to ~9 %) sit
  there.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.dtw import (
    COL_PAD,
    COST_ABS,
    COST_SEGMENT,
    COST_SQUARED,
    LANES,
    LP_ROWS,
    NORM_NONE,
    NORM_PATH,
    NORM_SUM,
    Band,
    SimdWork,
    Work,
)
from obstacle_phase.phase.extension import (
    EXTENSION_NAMES,
    LONG,
    SHORT,
    Transitions,
    first_slope,
    write_lin_extension,
    write_sin_extension,
)
from obstacle_phase.phase.method import Estimate, GatedMethod, checked_reference
from obstacle_phase.phase.onset import NEW_MIN, ONSET, OnsetDetector
from obstacle_phase.phase.search import (
    OUT_LEN,
    SCRATCH_ROWS,
    Problem,
    SearchSpec,
    Start,
    grid_search,
    heuristic_search,
    pack_spec,
)
from obstacle_phase.phase.stream import SwingBuffer

_NORM_CODES = {"path": NORM_PATH, "sum": NORM_SUM, "none": NORM_NONE}
_COST_CODES = {"abs": COST_ABS, "squared": COST_SQUARED, "segment": COST_SEGMENT}


@nb.njit(cache=True, nogil=True)
def _prepare_cs(t_buf, v_buf, k, n, l1, case, shape, cs_out):
    """Build CS' into ``cs_out`` (l1 + n,) from the first ``k`` raw samples (times s, angles deg), with the
    transition ``case`` (SHORT or LONG) of the :class:`~obstacle_phase.phase.extension.Transitions` ``shape``.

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
        write_sin_extension(cs_out, l1, b, shape.amplitude_deg, shape.decay_k, shape.num_cycles)
    else:
        write_lin_extension(cs_out, l1, b, first_slope(cs_out[l1:], n), shape.decay_c)


# ----------------------------------------------------------------------------- the compiled update
# An in-swing update is one call of :func:`_swing_core` (a Python-to-numba call costs ~0.1 us per array argument, a
# record or NamedTuple argument microseconds, and the update's Python about as much as 3-4 DTW passes:
# docs/notes/estimator.md). Its constants, its per-swing state and every buffer live in two arrays, the *arena*:
# ``a`` (float64) holds the float slots below, then every float buffer; ``ia`` (int64) the int slots below (counts,
# flags as 0 / 1, the offsets of a's buffers), then the DTW kernels' path lengths. The slots are named once, here,
# and both sides (the kernel and PhaseEstimator) index with these names.
#: the int slots of ``ia``
(_M,  # m, the reference's length, samples
 _L1,  # l1, the transition's length, samples
 _N,  # n, CS's length, points
 _CAP,  # the swing buffer's capacity, samples
 _MK,  # the reference knee's length, samples
 _RECENT_Q,  # restart_mean_samples - 1: the recent samples averaged with the new one (false-onset check)
 _ALIGN_SAMPLES, _ALIGN_SKIP_FIRST,  # the t_y alignment: samples averaged, skip the first (0 / 1)
 _TY_NONE,  # ty_mode == "none" (0 / 1)
 _GRID,  # search == "grid" (0 / 1)
 _SHORT_FIRST, _LONG_CONSECUTIVE, _LONG_WINDOW,  # short_first_updates, long_consecutive_updates, long_window_samples
 _COARSE_POINTS, _SCAN_POINTS, _SCAN_PER_UPDATE,  # coarse_points, sy_scan_points, sy_scan_per_update
 _MONOTONE,  # monotone (0 / 1)
 _N_SPEC,  # the packed SearchSpec's length
 # offsets of a's buffers
 _O_T, _O_V, _O_CS, _O_RS, _O_ROWS, _O_SEG, _O_RES, _O_SCRATCH, _O_OUT, _O_SPEC, _O_KNEE, _O_RESULT,
 _O_SROWS, _O_SSEG, _O_SLANEP, _O_SRES,
 # the swing's state (reset by PhaseEstimator._start_swing_state)
 _UPDATES,  # in-swing updates so far
 _CONSECUTIVE,  # consecutive updates with progress above long_progress_threshold
 _CASE,  # the extension of the last update (extension.SHORT / LONG)
 _ALIGN_N,  # samples in the t_y alignment's mean so far
 _K,  # samples in the swing buffer
 _I_SLOTS) = range(40)
#: the float slots of ``a``
(_AMP, _DK, _NCYC, _DC,  # sin_amplitude_deg, sin_decay_k, sin_num_cycles, lin_decay_c
 _TY_SHRINK,  # ty_shrink_deg
 _RS_START,  # the reference's start value for the t_y alignment, deg
 _RESCAN_COST,  # rescan_cost_deg
 _SY_STEP_FIRST, _SY_MIN_FIRST, _SY_STEP_TRACK, _SY_MIN_TRACK,  # the compass steps: first updates, then tracking
 _LONG_THRESHOLD,  # long_progress_threshold
 _RESTART_MAX_PROGRESS,  # restart_max_progress
 # the swing's state
 _PREV_SY, _PREV_NM, _PREV_DTY, _PREV_COST,  # the last match: s_y, window n', t_y offset, cost
 _PREV_END,  # the last match's end (plus its segment fraction), index into RS'
 _PREV_ELAPSED,  # the swing's elapsed time at the last update, s
 _ALIGN_V,  # the t_y alignment's mean, deg
 _CS_START,  # the measured start value the alignment maps RS_1 onto, deg
 _PROGRESS,  # the last reported progress
 _F_SLOTS) = range(23)
#: where the buffers start after the slots (a multiple of 8 elements: 64-byte aligned)
_I_HEAD, _F_HEAD = -(-_I_SLOTS // 8) * 8, -(-_F_SLOTS // 8) * 8
#: what _swing_core's result vector holds (what an Estimate needs)
_RESULT_FIELDS = ("progress", "knee_command_deg", "match_end", "t_y", "s_y", "s_x", "case", "cost", "evaluations")
_new_tuple = tuple.__new__
#: _swing_core's return codes
_OK, _RESTART, _NO_MATCH = 0, 1, 2
#: _swing_core's modes: a new in-swing sample (false-onset check, append, match), or match only (the onset's sample,
#: already in the buffer)
_SAMPLE, _MATCH_ONLY = 0, 1


@nb.njit(cache=True, nogil=True, inline="always")
def _swing_update(a, ia, t, v, drop, mode, heuristic, grid):
    """One in-swing update (``mode`` _SAMPLE: the false-onset check, the sample appended to the swing buffer, the
    match) or the match alone (_MATCH_ONLY) on the arena ``a``, ``ia``, searching with ``heuristic`` (the signature of
    :func:`~obstacle_phase.phase.search.heuristic_search`) or, when the config says grid, ``grid``
    (:func:`~obstacle_phase.phase.search.grid_search`'s); returns _OK (the result vector filled), _RESTART (a
    false onset: nothing changed) or _NO_MATCH. ``drop``: how far (deg) the recent samples' mean may fall below
    the swing's start before the onset counts as false."""
    m = ia[_M]
    l1 = ia[_L1]
    n = ia[_N]
    cap = ia[_CAP]
    o = ia[_O_T]
    tb = a[o:o + cap]
    o = ia[_O_V]
    vb = a[o:o + cap]
    k = ia[_K]
    if mode == _SAMPLE:
        # a false onset (noise at a flat bottom, or while the thigh is still falling): the recent samples'
        # mean falls below the swing's start by more than the noise allows, early in the swing
        q = min(k, ia[_RECENT_Q])
        acc = v
        for i in range(k - q, k):
            acc += vb[i]
        recent = acc / (q + 1)
        if recent < vb[0] - drop and a[_PROGRESS] < a[_RESTART_MAX_PROGRESS]:
            return _RESTART
        if k == cap:  # full: keep every other sample (stream.SwingBuffer.append, in place)
            half = (k + 1) // 2
            for i in range(half):
                tb[i] = tb[2 * i]
                vb[i] = vb[2 * i]
            k = half
        tb[k] = t
        vb[k] = v
        k += 1
        ia[_K] = k
    updates = ia[_UPDATES]
    if updates < ia[_SHORT_FIRST] or ia[_CONSECUTIVE] < ia[_LONG_CONSECUTIVE]:
        case = SHORT
    else:
        case = LONG
    ia[_CASE] = case
    o = ia[_O_CS]
    cs = a[o:o + l1 + n]
    _prepare_cs(tb, vb, k, n, l1, case, Transitions(a[_AMP], a[_DK], a[_NCYC], a[_DC]), cs)
    align_samples = ia[_ALIGN_SAMPLES]
    align_n = ia[_ALIGN_N]
    rs_start = a[_RS_START]
    if align_n < align_samples and k > align_n:
        # the start value for the t_y alignment: mean of the align_samples raw samples right after the
        # swing's first one. The first sample is the running minimum, so with noise it is biased low by
        # the minimum search (about 2 sigma at 1 deg noise, which shifted the whole transform); the next
        # ones are not selected. Fixed once they have arrived, so the buffer's thinning cannot move it.
        # (A sum in order then a division: NumPy's mean, bit for bit, below 8 samples.)
        if k == 1 or ia[_ALIGN_SKIP_FIRST] == 0:
            first = 0
            count = min(align_samples, k)
        else:
            first = 1
            count = min(align_samples, k - 1)
        acc = 0.0
        for i in range(first, first + count):
            acc += vb[i]
        a[_ALIGN_V] = acc / count
        ia[_ALIGN_N] = count
        cs_start = a[_ALIGN_V]
        ts = a[_TY_SHRINK]
        if ts > 0:
            # shrink small start differences toward no translation (they are mostly where the onset
            # detector and the reference disagree about a flat minimum), keep large ones (an offset
            # prediction)
            d = cs_start - rs_start
            cs_start = rs_start + d * d * d / (d * d + ts * ts)
        if ia[_TY_NONE] != 0:
            cs_start = rs_start  # t_y keeps the reference's own start (no alignment)
        a[_CS_START] = cs_start  # fixed with the alignment, so computed once with it
    cs_start = a[_CS_START]
    o = ia[_O_RS] + case * (l1 + m)
    rs = a[o:o + l1 + m]
    elapsed = t - tb[0]
    prev_elapsed = a[_PREV_ELAPSED]
    if updates == 0 or prev_elapsed <= 0.0:
        nm0 = 1.0
    else:
        # constant-speed prediction of the matched span from the last match (warm start)
        # (n' itself, not n' - 1, is scaled: a window stuck at n' = 1 on a flat start can then grow)
        nm0 = a[_PREV_NM] * elapsed / prev_elapsed
        nm0 = min(max(nm0, 1.0), float(m))
    end_lo, end_hi = l1, l1 + m - 1
    if case == LONG:
        # the last match's end predicted forward at constant speed (from the end itself, not from the
        # window, so this holds whatever the band)
        e_prev = a[_PREV_END] - l1
        e_pred = l1 + e_prev * (elapsed / prev_elapsed if prev_elapsed > 0 else 1.0)
        e_pred = round(min(max(e_pred, float(l1)), float(l1 + m - 1)))
        long_window = ia[_LONG_WINDOW]
        end_lo = max(l1, e_pred - long_window)
        end_hi = min(l1 + m - 1, e_pred + long_window)
    cols = l1 + m
    o = ia[_O_ROWS]
    rows = a[o:o + 8 * cols].reshape(2, 4, cols)
    o = ia[_O_SEG]
    seg = a[o:o + 8 * cols].reshape(2, 4, cols)
    o = ia[_O_RES]
    res = a[o:o + 16].reshape(4, 4)
    o = ia[_O_SCRATCH]
    scratch = a[o:o + SCRATCH_ROWS * LANES].reshape(SCRATCH_ROWS, LANES)
    # the lane-parallel kernel's buffers (dtw.SimdWork); ``ia`` holds both kernels' path lengths after its slots
    o = ia[_O_SROWS]
    srows = a[o:o + 2 * (cols + COL_PAD) * LANES].reshape(2, cols + COL_PAD, LANES)
    o = ia[_O_SSEG]
    sseg = a[o:o + 2 * (cols + COL_PAD) * LANES].reshape(2, cols + COL_PAD, LANES)
    o = ia[_O_SLANEP]
    slanep = a[o:o + LP_ROWS * LANES].reshape(LP_ROWS, LANES)
    o = ia[_O_SRES]
    sres = a[o:o + 4 * LANES].reshape(LANES, 4)
    o = _I_HEAD
    plen1 = ia[o:o + 8 * cols].reshape(2, 4, cols)
    o += 8 * cols
    splen = ia[o:o + 2 * (cols + COL_PAD) * LANES].reshape(2, cols + COL_PAD, LANES)
    o = ia[_O_OUT]
    out = a[o:o + OUT_LEN]
    o = ia[_O_SPEC]
    spec = a[o:o + ia[_N_SPEC]]
    pb = Problem(cs, rs, l1, m, cs_start, rs_start, end_lo, end_hi)
    if ia[_GRID] != 0:
        grid(pb, spec, Work(rows, plen1, seg, res), scratch, out)
    else:
        short_first = ia[_SHORT_FIRST]
        first_updates = updates < short_first
        # a coarse window scan on the first updates, and again whenever the last match was poor (the
        # tracked window can get stuck where a flat start made every window look alike)
        rescan = first_updates or a[_PREV_COST] > a[_RESCAN_COST]
        coarse = ia[_COARSE_POINTS] if rescan else 0
        scan_points = ia[_SCAN_POINTS]
        scan_per_update = ia[_SCAN_PER_UPDATE]
        if first_updates:
            sy_step, sy_min_step = a[_SY_STEP_FIRST], a[_SY_MIN_FIRST]
        else:
            sy_step, sy_min_step = a[_SY_STEP_TRACK], a[_SY_MIN_TRACK]
        start = Start(a[_PREV_SY], nm0, a[_PREV_DTY], coarse, 0 if first_updates else scan_points,
                      # after a poor match the whole s_y scan runs (a drifted s_y is rescued at once)
                      scan_points if rescan else scan_per_update,
                      updates * scan_per_update, sy_step, sy_min_step)
        heuristic(pb, start, spec, Work(rows, plen1, seg, res), SimdWork(srows, splen, sseg, slanep, sres), scratch,
                  out)
    ia[_UPDATES] = updates + 1
    cost = out[0]
    end = int(out[1])
    if end < 0 or not math.isfinite(cost):
        # no admissible end (cannot happen with a sane band; kept so a control loop never sees garbage)
        return _NO_MATCH
    s_y = out[2]
    n_matched = out[4]
    frac = out[8]
    a[_PREV_SY] = s_y
    a[_PREV_NM] = n_matched
    a[_PREV_DTY] = out[7]
    a[_PREV_COST] = cost
    a[_PREV_END] = end + frac
    a[_PREV_ELAPSED] = elapsed
    p = (end + frac - l1) / (m - 1)
    p = 0.0 if p < 0.0 else (min(p, 1.0))
    if ia[_MONOTONE] != 0 and p < a[_PROGRESS]:
        p = a[_PROGRESS]
    a[_PROGRESS] = p
    ia[_CONSECUTIVE] = ia[_CONSECUTIVE] + 1 if p > a[_LONG_THRESHOLD] else 0
    mk = ia[_MK]
    o = ia[_O_RESULT]
    r = a[o:o + 9]
    r[0] = p
    r[1] = a[ia[_O_KNEE] + round(p * (mk - 1))]
    r[2] = end
    r[3] = out[3]
    r[4] = s_y
    r[5] = n_matched / n
    r[6] = case
    r[7] = cost
    r[8] = out[5]
    return _OK


@nb.njit(cache=True, nogil=True)
def _swing_core(a, ia, t, v, drop, mode):
    """:func:`_swing_update` with the compiled searches (the estimator's own core)."""
    return _swing_update(a, ia, t, v, drop, mode, heuristic_search, grid_search)


def make_core(heuristic, grid):
    """The in-swing update with these search functions (same signatures as
    :func:`~obstacle_phase.phase.search.heuristic_search` and :func:`~obstacle_phase.phase.search.grid_search`):
    the compiled :func:`_swing_core` for the compiled searches, else :func:`_swing_update`'s Python run with them
    (the benchmark's tslearn twins, the tests' spies)."""
    if heuristic is heuristic_search and grid is grid_search:
        return _swing_core
    body = _swing_update.py_func

    def core(a, ia, t, v, drop, mode):
        return body(a, ia, t, v, drop, mode, heuristic, grid)

    return core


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


class PhaseEstimator(GatedMethod):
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
        rs = self.reference_thigh_deg = checked_reference(reference_thigh_deg, "reference_thigh_deg", 8, config)
        self.reference_knee_deg = checked_reference(reference_knee_deg, "reference_knee_deg", 2, config)
        c = config
        self._m = m = rs.size
        self._l1 = l1 = int(c.l1)
        self._n = n = int(c.n)
        cap = int(c.max_swing_samples)
        mk = self.reference_knee_deg.size
        cols = l1 + m
        # the search's constant arguments, converted once (per update, attribute look-ups and float() calls on
        # the config cost more than a DTW pass, against the 150 Hz latency goal)
        self._cost_mode = int(_COST_CODES[c.local_cost])
        self._norm = int(_NORM_CODES[c.normalisation])
        ty_search = c.ty_mode == "search"
        spec = pack_spec(SearchSpec(
            float(c.sy_min), float(c.sy_max), float(c.sy_prior_deg), float(c.sx_probe_samples),
            int(c.tie_iterations), ty_search, float(c.ty_range_deg) if ty_search else 0.0, int(c.max_evaluations),
            float(c.sy_grid_step), float(c.sx_grid_step_samples), int(c.ty_grid_points),
            Band(float(c.band_min_samples), float(c.band_fraction), float(c.warp_penalty_deg), self._cost_mode,
                 self._norm)))
        # the arena (see _swing_core): the constants, the swing's state, then every buffer, allocated once per
        # estimator (never per update)
        sizes = [("t", cap), ("v", cap), ("cs", l1 + n), ("rs", 2 * cols), ("rows", 8 * cols), ("seg", 8 * cols),
                 ("res", 16), ("scratch", SCRATCH_ROWS * LANES), ("out", OUT_LEN), ("spec", spec.size), ("knee", mk),
                 ("result", len(_RESULT_FIELDS)), ("srows", 2 * (cols + COL_PAD) * LANES),
                 ("sseg", 2 * (cols + COL_PAD) * LANES), ("slanep", LP_ROWS * LANES), ("sres", 4 * LANES)]
        offsets = {}
        pos = _F_HEAD
        for name, size in sizes:
            offsets[name] = pos
            pos += size
        a = self._arena = np.zeros(pos)
        # the int slots, then the kernels' path lengths: the 4-lane kernel's (2, 4, cols), then the lane-parallel one's
        ia = self._ia = np.zeros(_I_HEAD + 8 * cols + 2 * (cols + COL_PAD) * LANES, dtype=np.int64)
        (ia[_O_T], ia[_O_V], ia[_O_CS], ia[_O_RS], ia[_O_ROWS], ia[_O_SEG], ia[_O_RES], ia[_O_SCRATCH], ia[_O_OUT],
         ia[_O_SPEC], ia[_O_KNEE], ia[_O_RESULT], ia[_O_SROWS], ia[_O_SSEG], ia[_O_SLANEP],
         ia[_O_SRES]) = (offsets[name] for name, _ in sizes)

        def view(name, size, shape=None):
            o = offsets[name]
            return a[o:o + size] if shape is None else a[o:o + size].reshape(shape)

        # RS' for both cases, built once: the reference does not change within a swing
        self._rs_ext = view("rs", 2 * cols, (2, cols))
        write_sin_extension(self._rs_ext[SHORT], l1, float(rs[0]), float(c.sin_amplitude_deg),
                            float(c.sin_decay_k), float(c.sin_num_cycles))
        write_lin_extension(self._rs_ext[LONG], l1, float(rs[0]), first_slope(rs, m), float(c.lin_decay_c))
        self._rs_ext[:, l1:] = rs
        view("knee", mk)[:] = self.reference_knee_deg
        view("spec", spec.size)[:] = spec
        self._cs = view("cs", l1 + n)
        # the DTW kernel's buffers (4 lanes: the compass directions)
        self._work = Work(view("rows", 8 * cols, (2, 4, cols)), ia[_I_HEAD:_I_HEAD + 8 * cols].reshape(2, 4, cols),
                          view("seg", 8 * cols, (2, 4, cols)), view("res", 16, (4, 4)))
        self._out = view("out", OUT_LEN)
        self._scratch = view("scratch", SCRATCH_ROWS * LANES, (SCRATCH_ROWS, LANES))
        self._result = view("result", len(_RESULT_FIELDS))
        self._buf = SwingBuffer(cap)
        self._buf.t = view("t", cap)  # the swing buffer's samples live in the arena too
        self._buf.v = view("v", cap)
        # the reference's start value for the t_y alignment, averaged like the measured one (a noisy first
        # sample of a measured reference would otherwise shift the whole transform)
        self._rs_start = float(np.mean(rs[: max(1, min(int(c.align_samples), m))]))
        ia[_M], ia[_L1], ia[_N], ia[_CAP], ia[_MK] = m, l1, n, cap, mk
        ia[_RECENT_Q] = int(c.restart_mean_samples) - 1
        a[_AMP], a[_DK], a[_NCYC], a[_DC] = (float(c.sin_amplitude_deg), float(c.sin_decay_k),
                                             float(c.sin_num_cycles), float(c.lin_decay_c))
        ia[_ALIGN_SAMPLES], ia[_ALIGN_SKIP_FIRST] = int(c.align_samples), bool(c.align_skip_first)
        a[_TY_SHRINK], ia[_TY_NONE] = float(c.ty_shrink_deg), c.ty_mode == "none"
        a[_RS_START], ia[_GRID] = self._rs_start, c.search == "grid"
        ia[_SHORT_FIRST], ia[_LONG_CONSECUTIVE] = int(c.short_first_updates), int(c.long_consecutive_updates)
        ia[_LONG_WINDOW], a[_RESCAN_COST] = int(c.long_window_samples), float(c.rescan_cost_deg)
        ia[_COARSE_POINTS], ia[_SCAN_POINTS], ia[_SCAN_PER_UPDATE] = (int(c.coarse_points), int(c.sy_scan_points),
                                                                      int(c.sy_scan_per_update))
        a[_SY_STEP_FIRST], a[_SY_MIN_FIRST] = float(c.sy_step), float(c.sy_min_step)
        a[_SY_STEP_TRACK], a[_SY_MIN_TRACK] = float(c.sy_track_step), float(c.sy_min_step)
        ia[_MONOTONE], a[_LONG_THRESHOLD] = bool(c.monotone), float(c.long_progress_threshold)
        a[_RESTART_MAX_PROGRESS], ia[_N_SPEC] = float(c.restart_max_progress), spec.size
        # the search functions (compiled); benchmarks/phase_latency.py swaps in the same code with tslearn's DTW
        # (the properties below then build the core with them: make_core)
        self._searches = (heuristic_search, grid_search)
        self._core = _swing_core
        self._onset = OnsetDetector.from_config(c)
        self._init_gate(c)
        self._restart_drop = float(c.restart_drop_deg)
        self.reset()

    @property
    def _heuristic_search(self):
        return self._searches[0]

    @_heuristic_search.setter
    def _heuristic_search(self, fn) -> None:
        self._searches = (fn, self._searches[1])
        self._core = make_core(*self._searches)

    @property
    def _grid_search(self):
        return self._searches[1]

    @_grid_search.setter
    def _grid_search(self, fn) -> None:
        self._searches = (self._searches[0], fn)
        self._core = make_core(*self._searches)

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget the current swing: the next samples are searched for a new onset."""
        self._buf.clear()
        self._onset.reset()
        self._reset_stream()
        self._start_swing_state()

    def _start_swing_state(self) -> None:
        a, ia = self._arena, self._ia
        ia[_UPDATES] = ia[_CONSECUTIVE] = 0
        ia[_CASE] = SHORT
        a[_PREV_SY] = a[_PREV_NM] = 1.0
        a[_PREV_DTY] = a[_PREV_COST] = 0.0
        a[_PREV_END] = float(self._l1)
        a[_PREV_ELAPSED] = 0.0
        ia[_ALIGN_N] = 0
        a[_ALIGN_V] = 0.0
        a[_CS_START] = self._rs_start
        a[_PROGRESS] = 0.0

    # ----------------------------------------------------------------- update (GatedMethod.update)
    def _on_gap(self) -> None:
        # a gap this long cannot be inside one crossing swing: start looking for a new onset
        self._in_swing = False
        self._buf.clear()
        self._onset.rearm()

    def _advance(self, t: float, v: float, prev_t: float) -> Estimate:
        if not self._in_swing:
            return self._pre_onset(t, v)
        drop = max(self._restart_drop, self._onset.noise_sigma_deg())
        code = self._core(self._arena, self._ia, t, v, drop, _SAMPLE)
        if code == _RESTART:
            # the thigh fell well below the swing's start early on: that onset was false, restart the search
            self._in_swing = False
            self._onset.rearm()
            self._buf.k = int(self._ia[_K])
            return self._pre_onset(t, v)
        return self._estimate(code)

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
                self._ia[_K] = self._buf.k  # the in-swing buffer is _swing_core's from here on
                return self._estimate(self._core(self._arena, self._ia, t, v, 0.0, _MATCH_ONLY))
        return self._idle()

    def _estimate(self, code: int) -> Estimate:
        """The :class:`Estimate` of a _swing_core call's result."""
        if code == _NO_MATCH:
            return self._last._replace(valid=True, reason="no match", onset=True, swing_index=self._swing_index)
        p, knee, end, t_y, s_y, s_x, case, cost, evaluations = self._result.tolist()
        # every field given, in order: tuple.__new__ skips the NamedTuple's Python-level __new__ (0.14 us
        # against 0.94, measured: docs/notes/estimator.md)
        return _new_tuple(Estimate, (p, knee, True, int(end), (t_y, s_y, s_x), EXTENSION_NAMES[int(case)], "", True,
                                     self._swing_index, cost, int(evaluations)))
