"""Search of the transform parameters (t_y, s_y, s_x) and the match end (paper II-C-3, METHOD section 6).

One *evaluation* = one banded open-end DTW pass (:func:`obstacle_phase.phase.dtw.banded_open_end`) for one
(t_y, s_y, s_x); it returns the best end among all admissible prefix ends at once. Two searches over the
parameters use it:

- :func:`grid_search`: every point of the grid ``s_y in [sy_min, sy_max]`` (step ``sy_grid_step``) x
  ``s_x n in [1, m]`` (step ``sx_grid_step_samples``) x t_y offsets: the exhaustive reference.
- :func:`heuristic_search`: an optional coarse scan over s_x, then a compass (pattern) search that tries one step
  each way along every parameter, moves to the best improvement and halves the steps when nothing improves,
  down to the finest steps. Warm-started from the previous update's match, it needs a few tens of
  evaluations instead of the grid's hundreds.

``s_x`` is carried as ``n_matched = s_x n``, the RS span (samples) the n CS points are stretched over; it ties
the matched prefix to the elapsed samples through the band of the DTW. ``t_y`` is carried as an offset ``dty``
(degrees) from the aligned value ``t_y = RS_1 - (CS_1 + dty) / s_y`` that maps the reference's first value
onto the measured one.

The searches take their constant settings as a :class:`SearchSpec` packed once into a float64 array
(:func:`pack_spec`: a NamedTuple crossing from Python into numba costs microseconds per call, an array next to
nothing) and write the best match into a float64 vector ``out`` whose fields are :class:`Match`'s, in order
(``Match(*out.tolist())``, or unpacked by name).
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from obstacle_phase.phase.dtw import (
    LANES,
    RES_COST,
    RES_END,
    RES_FRAC,
    RES_RAW,
    Band,
    banded_open_end_lanes,
    banded_open_end_simd,
)


class Match(NamedTuple):
    """The fields of a search's output vector ``out``, in order."""

    #: normalised DTW cost of the best match plus the s_y prior
    cost: float
    #: best end, index into RS' (-1: none)
    end: float
    s_y: float
    t_y: float
    #: s_x n, the matched RS span, samples
    n_matched: float
    #: DTW passes computed
    evaluations: float
    #: accumulated cost at the best end
    raw_cost: float
    #: the t_y offset from the aligned value, degrees
    dty: float
    #: fraction of the end's reference segment (segment cost)
    end_fraction: float
    #: DTW lanes actually computed, the speculative ones included (``evaluations`` counts the passes of the
    #: search run one candidate after another, as before the lane-parallel kernel)
    lanes_computed: float
    #: kernel calls (a lane-parallel sweep of several lanes is one)
    sweeps: float


OUT_LEN = len(Match._fields)


# rows of :func:`make_scratch`'s (SCRATCH_ROWS, LANES) array
_S_RES = 0  # 0 .. LANES - 1: the lanes' first passes' results (``Work.res`` columns)
_S_LSY, _S_LTY, _S_LDTY, _S_LDIR, _S_LNM = 8, 9, 10, 11, 12  # the lanes' s_y, t_y, t_y offset, direction, window
_S_TIED = 13  # a tied evaluation's result: cost, end, fraction, window, raw (:func:`_eval_tied`)
_S_ONE_SY, _S_ONE_TY = 14, 15  # the one-lane transform (column 0)
_S_SY, _S_TY, _S_NM = 16, 17, 18  # a tie sweep's lanes (:func:`_ties_lockstep`)
_S_TIE = 19  # 19 .. 19 + LANES - 1: the lanes' tie chains (as _S_TIED)
_S_PASSES, _S_RUNNING, _S_SLOT = 27, 28, 29  # per lane: tie passes, chain still running; sweep slot -> lane
SCRATCH_ROWS = 30


def make_scratch() -> np.ndarray:
    """The searches' small work arrays in one preallocated (SCRATCH_ROWS, LANES) array (rows ``_S_*``), so that
    an update allocates nothing (eight small allocations cost ~1.2 us per update, measured: docs/notes/estimator.md)."""
    return np.zeros((SCRATCH_ROWS, LANES))


class SearchSpec(NamedTuple):
    """The constant settings of a search (one estimator's), see :class:`obstacle_phase.phase.PhaseConfig`."""

    sy_min: float
    sy_max: float
    #: cost per unit of |s_y - 1|, degrees
    sy_prior_deg: float
    #: window probes either side of the warm start, samples
    sx_probe_samples: float
    tie_iterations: int
    #: t_y offset searched (True) or held at the aligned value
    ty_search: bool
    #: t_y offsets within +-ty_range_deg
    ty_range_deg: float
    max_evaluations: int
    #: the grid search's steps
    sy_grid_step: float
    sx_grid_step_samples: float
    ty_grid_points: int
    band: Band


def pack_spec(spec: SearchSpec) -> np.ndarray:
    """:class:`SearchSpec` as the float64 array the compiled searches take (fields in order, the band's last)."""
    return np.array([*spec[:-1], *spec.band], dtype=np.float64)


@nb.njit(cache=True, nogil=True)
def unpack_spec(a):
    """The :class:`SearchSpec` of a :func:`pack_spec` array, inside compiled code."""
    return SearchSpec(a[0], a[1], a[2], a[3], int(a[4]), a[5] != 0.0, a[6], int(a[7]), a[8], a[9], int(a[10]),
                      Band(a[11], a[12], a[13], int(a[14]), int(a[15])))


class Problem(NamedTuple):
    """One update's match problem: the two sequences and where a match may end."""

    #: CS' (l1 + n,): the transition, then the measured thigh resampled, deg
    cs: np.ndarray
    #: RS' (l1 + m,): the transition, then the reference thigh, deg
    rs: np.ndarray
    #: the transition's length, samples
    l1: int
    #: the reference's length, samples
    m: int
    #: the measured start value the t_y alignment maps the reference's onto, deg
    cs_start: float
    #: the reference's start value, deg
    rs_start: float
    #: the admissible ends, indices into RS' (inclusive)
    end_lo: int
    end_hi: int


class Start(NamedTuple):
    """Where :func:`heuristic_search` starts, and what it scans, this update."""

    #: the previous update's s_y
    sy0: float
    #: its window n' predicted forward at constant speed, samples
    nm0: float
    #: its t_y offset, deg
    dty0: float
    #: windows of the coarse scan (<= 1: none)
    coarse_points: int
    #: the s_y scan's grid points (<= 1: no scan)
    sy_scan_points: int
    #: of which this update visits this many ...
    sy_scan_count: int
    #: ... from this one on (rotating)
    sy_scan_offset: int
    #: the compass search's first s_y step and its finest
    sy_step: float
    sy_min_step: float


class _Round(NamedTuple):
    """One compass round (:func:`_compass_lanes`): from (sy, dty) at steps (ssy, sty), ``n_dirs`` directions
    starting with ``last_dir``, ``back`` (-1: none) left out."""

    sy: float
    dty: float
    ssy: float
    sty: float
    n_dirs: int
    last_dir: int
    back: int


@nb.njit(cache=True, nogil=True, inline="always")
def _ty(rs_start, cs_start, s_y, dty):
    return rs_start - (cs_start + dty) / s_y


@nb.njit(cache=True, nogil=True, inline="always")
def _one_pass(pb, band, s_y, t_y, nm, abandon_at, work, scratch):
    """One DTW pass of the :class:`Problem` ``pb`` (lane 0 of ``work``) for one transform: ``(cost, end, raw,
    frac)``."""
    one_sy = scratch[_S_ONE_SY]
    one_ty = scratch[_S_ONE_TY]
    one_sy[0] = s_y
    one_ty[0] = t_y
    return banded_open_end_lanes(pb.cs, pb.rs, pb.l1, one_sy, one_ty, 1, nm, band, pb.end_lo, pb.end_hi, abandon_at,
                                 work)


@nb.njit(cache=True, nogil=True)
def _clip(v, lo, hi):
    if v < lo:
        return lo
    if v > hi:
        return hi
    return v


@nb.njit(cache=True, nogil=True)
def grid_search(pb, spec, work, scratch, out):
    """Exhaustive search over the (s_y, s_x, t_y) grid of the :class:`Problem` ``pb``; writes the best match
    into ``out`` (:class:`Match`). ``spec``: a :func:`pack_spec` array; ``work``: a
    :class:`obstacle_phase.phase.dtw.Work` (one lane or more); ``scratch``: :func:`make_scratch`'s array."""
    m, cs_start, rs_start = pb.m, pb.cs_start, pb.rs_start
    sp = unpack_spec(spec)
    sy_min, sy_max, sy_step, nm_step = sp.sy_min, sp.sy_max, sp.sy_grid_step, sp.sx_grid_step_samples
    ty_points = sp.ty_grid_points if sp.ty_search else 1
    ty_range = sp.ty_range_deg
    band = sp.band
    n_sy = int(np.floor((sy_max - sy_min) / sy_step + 1e-9)) + 1
    n_nm = int(np.floor((m - 1.0) / nm_step + 1e-9)) + 1
    best = np.inf
    evals = 0
    out[0] = np.inf
    out[1] = -1.0
    for a in range(n_sy):
        s_y = sy_min + a * sy_step
        for b in range(n_nm + 1):
            nm = 1.0 + b * nm_step
            if b == n_nm:
                nm = float(m)  # the grid always contains the full reference
            if nm > m:
                continue
            for q in range(ty_points):
                dty = 0.0 if ty_points == 1 else -ty_range + 2.0 * ty_range * q / (ty_points - 1)
                t_y = _ty(rs_start, cs_start, s_y, dty)
                c, e, raw, fr = _one_pass(pb, band, s_y, t_y, nm, np.inf, work, scratch)
                evals += 1
                c += sp.sy_prior_deg * abs(s_y - 1.0)
                if c < best:
                    best = c
                    out[0] = c
                    out[1] = e
                    out[2] = s_y
                    out[3] = t_y
                    out[4] = nm
                    out[6] = raw
                    out[7] = dty
                    out[8] = fr
    out[5] = evals
    out[9] = evals
    out[10] = evals


@nb.njit(cache=True, nogil=True)
def _eval_tied(pb, sp, sy, nm, dty, work, scratch, res):
    """Evaluate s_y (at the t_y offset ``dty``, first window ``nm``) with the window tied to the match: n' is moved to the end the DTW found and re-evaluated
    (at most ``tie_iterations`` times) while that lowers the cost. Writes ``res = [cost, end, frac, n', raw]``
    and returns the number of DTW passes.

    Why: the cost has a narrow diagonal valley in (s_y, n') (a larger amplitude with a shorter window fits the
    newest value about as well), and a search that moves s_y with n' held still falls off it. Moving n' to the
    end the match itself chose follows the valley with one or two extra passes."""
    t_y = _ty(pb.rs_start, pb.cs_start, sy, dty)
    first = _one_pass(pb, sp.band, sy, t_y, nm, np.inf, work, scratch)
    return 1 + _tie_continue(pb, sp, sy, t_y, nm, first, work, scratch, res)


@nb.njit(cache=True, nogil=True)
def _tie_continue(pb, sp, sy, t_y, nm, first, work, scratch, res):
    """The tie iterations of :func:`_eval_tied` after its first pass ``first = (c, e, raw, fr)`` at
    ``(sy, t_y, nm)``; writes ``res`` and returns the number of extra DTW passes."""
    l1, m = pb.l1, pb.m
    c, e, raw, fr = first
    passes = 0
    best_c, best_e, best_fr, best_nm, best_raw = c, e, fr, nm, raw
    for _ in range(sp.tie_iterations):
        if best_e < 0:
            break
        nm1 = _clip(best_e + best_fr - l1 + 1.0, 1.0, float(m))
        if abs(nm1 - best_nm) < 0.25:
            break
        c, e, raw, fr = _one_pass(pb, sp.band, sy, t_y, nm1, np.inf, work, scratch)
        passes += 1
        if c < best_c:
            best_c, best_e, best_fr, best_nm, best_raw = c, e, fr, nm1, raw
        else:
            break
    res[0] = best_c + sp.sy_prior_deg * abs(sy - 1.0)
    res[1] = best_e
    res[2] = best_fr
    res[3] = best_nm
    res[4] = best_raw
    return passes


@nb.njit(cache=True, nogil=True)
def _ties_lockstep(pb, sp, n, swork, scratch):
    """:func:`_tie_continue` for ``n`` lanes at once: lane q's chain starts from its first pass ``first[q]``
    (``Work.res`` columns, scratch rows _S_RES ..) at ``(lane_sy[q], lane_ty[q], nm0[q])`` (scratch rows _S_LSY,
    _S_LTY, _S_LNM); every tie iteration of every lane whose chain
    still runs is one lane of one :func:`banded_open_end_simd` sweep. Writes lane q's :func:`_eval_tied` result
    into ``scratch[_S_TIE + q]`` and its number of tie passes into ``scratch[_S_PASSES, q]`` (each exactly what
    :func:`_tie_continue` gives for that lane alone); returns the number of sweeps."""
    l1, m = pb.l1, pb.m
    lane_sy = scratch[_S_LSY]
    lane_ty = scratch[_S_LTY]
    nm0 = scratch[_S_LNM]
    first = scratch[_S_RES:_S_RES + LANES, 0:4]
    st = scratch[_S_TIE:_S_TIE + LANES]
    passes = scratch[_S_PASSES]
    running = scratch[_S_RUNNING]
    s_sy = scratch[_S_SY]
    s_ty = scratch[_S_TY]
    s_nm = scratch[_S_NM]
    slot = scratch[_S_SLOT]
    for q in range(n):
        st[q, 0] = first[q, RES_COST]
        st[q, 1] = first[q, RES_END]
        st[q, 2] = first[q, RES_FRAC]
        st[q, 3] = nm0[q]
        st[q, 4] = first[q, RES_RAW]
        passes[q] = 0.0
        running[q] = 1.0
    sweeps = 0
    for _ in range(sp.tie_iterations):
        k = 0
        for q in range(n):
            if running[q] == 0.0:
                continue
            if st[q, 1] < 0:
                running[q] = 0.0
                continue
            nm1 = _clip(st[q, 1] + st[q, 2] - l1 + 1.0, 1.0, float(m))
            if abs(nm1 - st[q, 3]) < 0.25:
                running[q] = 0.0
                continue
            s_sy[k] = lane_sy[q]
            s_ty[k] = lane_ty[q]
            s_nm[k] = nm1
            slot[k] = q
            k += 1
        if k == 0:
            break
        banded_open_end_simd(pb.cs, pb.rs, l1, s_sy, s_ty, s_nm, k, sp.band, pb.end_lo, pb.end_hi, np.inf, swork)
        sweeps += 1
        res = swork.res
        for s in range(k):
            q = int(slot[s])
            passes[q] += 1.0
            c = res[s, RES_COST]
            if c < st[q, 0]:
                st[q, 0] = c
                st[q, 1] = res[s, RES_END]
                st[q, 2] = res[s, RES_FRAC]
                st[q, 3] = s_nm[s]
                st[q, 4] = res[s, RES_RAW]
            else:
                running[q] = 0.0
    for q in range(n):
        st[q, 0] = st[q, 0] + sp.sy_prior_deg * abs(lane_sy[q] - 1.0)
    return sweeps


@nb.njit(cache=True, nogil=True)
def _compass_lanes(pb, sp, rnd, scratch, first):
    """The candidates of the compass round ``rnd`` (:class:`_Round`), in the order the round takes them, into the
    lanes ``first, first + 1, ...`` of ``scratch`` (rows _S_LSY, _S_LTY, _S_LDTY, _S_LDIR); returns their
    number."""
    sy, dty, ssy, sty, n_dirs, last_dir, back = rnd
    sy_min, sy_max, ty_range = sp.sy_min, sp.sy_max, sp.ty_range_deg
    rs_start, cs_start = pb.rs_start, pb.cs_start
    n = 0
    for r in range(n_dirs):
        # the last successful direction first; once one direction improves, take it (opportunistic)
        d = (last_dir + r) % n_dirs
        if d == back:
            # the point just left, at the same step, was worse than where the move landed: going back is not
            # evaluated again (one tied evaluation saved per move)
            continue
        tsy, tty = sy, dty
        if d == 0:
            tsy = _clip(sy + ssy, sy_min, sy_max)
        elif d == 1:
            tsy = _clip(sy - ssy, sy_min, sy_max)
        elif d == 2:
            tty = _clip(dty + sty, -ty_range, ty_range)
        else:
            tty = _clip(dty - sty, -ty_range, ty_range)
        if tsy == sy and tty == dty:
            continue
        scratch[_S_LSY, first + n] = tsy
        scratch[_S_LDTY, first + n] = tty
        scratch[_S_LTY, first + n] = _ty(rs_start, cs_start, tsy, tty)
        scratch[_S_LDIR, first + n] = d
        n += 1
    return n


@nb.njit(cache=True, nogil=True)
def _first_passes(pb, band, n, swork, scratch):
    """One lane-parallel sweep of the ``n`` lanes in scratch rows _S_LSY, _S_LTY, _S_LNM; their results into rows
    _S_RES .. (the tie sweeps reuse the kernel's result rows)."""
    banded_open_end_simd(pb.cs, pb.rs, pb.l1, scratch[_S_LSY], scratch[_S_LTY], scratch[_S_LNM], n, band, pb.end_lo,
                         pb.end_hi, np.inf, swork)
    for q in range(n):
        for c in range(4):
            scratch[_S_RES + q, c] = swork.res[q, c]


@nb.njit(cache=True, nogil=True)
def heuristic_search(pb, start, spec, work, swork, scratch, out):
    """Coarse-to-fine search for the best (s_y, s_x, t_y) of the :class:`Problem` ``pb`` from the :class:`Start`
    ``start``; writes the best match into ``out`` (see module).

    1. Start from ``(sy0, nm0)``, the previous update's s_y and its window predicted forward at constant
       speed. ``sy_scan_points > 1``: also scan s_y over its whole range (tied windows) and start from the
       best. ``coarse_points > 1`` (the first updates of a swing, and after a poor match): scan n' over the
       whole reference at that s_y and start from the best.
    2. Compass search over s_y (and the t_y offset when ``ty_search``) from step ``sy_step`` halving to
       ``sy_min_step``; every candidate is evaluated with the window tied to its own match
       (:func:`_eval_tied`), so s_x is optimised along with it.

    ``spec``: a :func:`pack_spec` array; ``work``: a :class:`obstacle_phase.phase.dtw.Work` of 4 lanes;
    ``swork``: a :class:`obstacle_phase.phase.dtw.SimdWork`; ``scratch``: :func:`make_scratch`'s array; the best match goes
    into ``out`` (:class:`Match`).

    Independent passes run as lanes of one :func:`obstacle_phase.phase.dtw.banded_open_end_simd` sweep (bit for
    bit each lane's own pass): the four start points (one transform, four windows) and their tie chains in
    lock-step, the compass directions (one window) and, speculatively, every direction's tie chain (the
    sequential search computes them lazily until the first improvement; the others' results are discarded).
    Candidates are then taken in the sequential order, so every result is that of the sequential search, and
    ``evaluations`` counts the passes it computes (``lanes_computed`` the lanes actually computed).
    """
    m, cs_start, rs_start = pb.m, pb.cs_start, pb.rs_start
    (sy0, nm0, dty0, coarse_points, sy_scan_points, sy_scan_count, sy_scan_offset, sy_step,
     sy_min_step) = start
    sp = unpack_spec(spec)
    sy_min, sy_max, sx_probe = sp.sy_min, sp.sy_max, sp.sx_probe_samples
    ty_search, ty_range, max_evals = sp.ty_search, sp.ty_range_deg, sp.max_evaluations
    band = sp.band
    # the work arrays: rows of ``scratch`` (:func:`make_scratch`)
    res = scratch[_S_TIED]
    lane_sy = scratch[_S_LSY]
    lane_ty = scratch[_S_LTY]
    lane_dty = scratch[_S_LDTY]
    lane_dir = scratch[_S_LDIR]  # compass directions 0-3, as floats
    lane_nm = scratch[_S_LNM]
    passes = scratch[_S_PASSES]
    evals = 0
    sy = _clip(sy0, sy_min, sy_max)
    nm = _clip(nm0, 1.0, float(m))
    dty = _clip(dty0, -ty_range, ty_range) if ty_search else 0.0
    # starting points, each evaluated with its window tied to its match; the best becomes the start of the
    # compass search: the warm start, window probes either side of it (a tracked window stuck where a flat
    # start made every window look alike escapes through them), the s_y scan, the coarse window scan
    n_scan = 0
    if sy_scan_points > 1:
        n_scan = min(sy_scan_points, sy_scan_count)
    n_starts = 4 + n_scan + (1 if coarse_points > 1 else 0)
    best_c = np.inf
    best_e = -1.0
    best_fr = 0.0
    best_raw = np.inf
    best_sy = sy
    best_nm = nm
    # the first four (one transform, four windows): one lane-parallel sweep, their tie chains in lock-step,
    # then taken in order
    t_y0 = _ty(rs_start, cs_start, sy, dty)
    for k in range(4):
        lane_sy[k] = sy
        lane_ty[k] = t_y0
    lane_nm[0] = nm
    lane_nm[1] = _clip(nm - sx_probe, 1.0, float(m))
    lane_nm[2] = _clip(nm + sx_probe, 1.0, float(m))
    # a longer forward probe: the window cost is not convex in n' (a flat start, a plateau)
    lane_nm[3] = _clip(nm + 2.5 * sx_probe, 1.0, float(m))
    _first_passes(pb, band, 4, swork, scratch)
    sweeps = 1 + _ties_lockstep(pb, sp, 4, swork, scratch)
    computed = 4
    for k in range(4):
        tie = scratch[_S_TIE + k]
        evals += 1 + int(passes[k])
        computed += int(passes[k])
        if tie[0] < best_c:
            best_c, best_e, best_fr, best_nm, best_raw = tie[0], tie[1], tie[2], tie[3], tie[4]
            best_sy = sy
    n_dirs = 4 if ty_search else 2
    # one s_y scan start and no coarse scan (a typical update): the scan start shares the compass's window
    # (both start from the best window so far), and unless it wins, the compass's first round starts from the
    # best of the first four; so its lanes run in the scan start's sweeps, speculatively (``pre`` of them, kept
    # only when the scan start does not win)
    pre = 0
    if n_scan == 1 and coarse_points <= 1:
        q = sy_scan_offset % sy_scan_points
        tsy = sy_min + (sy_max - sy_min) * q / (sy_scan_points - 1)
        lane_sy[0] = tsy
        lane_ty[0] = _ty(rs_start, cs_start, tsy, dty)
        n_c = _compass_lanes(pb, sp, _Round(best_sy, dty, sy_step, ty_range / 2.0, n_dirs, 0, -1), scratch, 1)
        for k in range(1 + n_c):
            lane_nm[k] = best_nm
        _first_passes(pb, band, 1 + n_c, swork, scratch)
        sweeps += 1 + _ties_lockstep(pb, sp, 1 + n_c, swork, scratch)
        for k in range(1 + n_c):
            computed += 1 + int(passes[k])
        e_k = 1 + int(passes[0])  # the scan start, as the sequential search takes it
        evals += e_k
        tie = scratch[_S_TIE]
        if tie[0] < best_c:  # the scan start wins: the compass starts from it (the speculative lanes are lost)
            best_c, best_e, best_fr, best_nm, best_raw = tie[0], tie[1], tie[2], tie[3], tie[4]
            best_sy = tsy
        else:  # the compass's first round, lanes 1 .. n_c moved to 0 .. n_c - 1
            pre = n_c
            for k in range(n_c):
                for row in (_S_LSY, _S_LTY, _S_LDTY, _S_LDIR, _S_PASSES):
                    scratch[row, k] = scratch[row, k + 1]
                for c in range(5):
                    scratch[_S_TIE + k, c] = scratch[_S_TIE + k + 1, c]
    else:
        for k in range(4, n_starts):
            tsy = sy
            tnm = nm
            if k >= 4 and k < 4 + n_scan:
                # global scan of s_y: the tied cost has several local minima in s_y (amplitude against timing);
                # ``sy_scan_count`` of the ``sy_scan_points`` grid values per call, rotating with the offset, so
                # that every value is visited every few updates at a fraction of the cost
                q = (sy_scan_offset + k - 4) % sy_scan_points
                tsy = sy_min + (sy_max - sy_min) * q / (sy_scan_points - 1)
                tnm = best_nm
            elif k == n_starts - 1 and coarse_points > 1:
                # coarse scan of the window over the whole reference (quadratic spacing: dense where the first
                # updates of a swing are), untied, at the best s_y so far; the best is then tied below
                tsy = best_sy
                t_y = _ty(rs_start, cs_start, tsy, dty)
                best_cc = np.inf
                for q in range(coarse_points):
                    cand = 1.0 + (m - 1.0) * (q / (coarse_points - 1)) ** 2
                    # a pure arg-min: a candidate that provably cannot beat the best so far is cut short
                    # (exact: the scan picks what full passes would pick)
                    c = _one_pass(pb, band, tsy, t_y, cand, best_cc, work, scratch).cost
                    evals += 1
                    if c < best_cc:
                        best_cc = c
                        tnm = cand
                computed += coarse_points
                sweeps += coarse_points
            e_k = _eval_tied(pb, sp, tsy, tnm, dty, work, scratch, res)
            evals += e_k
            computed += e_k
            sweeps += e_k
            if res[0] < best_c:
                best_c, best_e, best_fr, best_nm, best_raw = res[0], res[1], res[2], res[3], res[4]
                best_sy = tsy
    sy = best_sy
    nm = best_nm
    if n_scan > 0 and best_sy != _clip(sy0, sy_min, sy_max):
        # the scan moved s_y: refine from half its spacing (then no lane ran speculatively: pre = 0)
        sy_step = (sy_max - sy_min) / (sy_scan_points - 1) / 2.0
    ssy = sy_step
    sty = ty_range / 2.0
    last_dir = 0
    back = -1  # the direction that leads straight back to the point just left (-1: none)
    # the compass directions share the window n', so their first passes run together in one lane-parallel
    # sweep (bit-identical to one pass each), and so do their tie chains (speculatively: the sequential search
    # stops at the first improvement); they are then taken in the same order as one after another would, so the
    # result is exactly that of the sequential search. ``evals`` counts what the sequential search would have
    # run (it bounds the loop), ``spent`` the passes the search computed before the lane-parallel kernel (the
    # directions' first passes fused, their tie passes lazily: ``evaluations``), ``computed`` every lane.
    spent = 0
    compass_seq = evals  # passes before the compass (run one by one: they count as they are)
    while evals < max_evals:
        improved = False
        if pre > 0:  # the first round's lanes ran with the scan start's (same point, step and window)
            n_lanes = pre
            pre = 0
            spent += n_lanes
        else:
            n_lanes = _compass_lanes(pb, sp, _Round(sy, dty, ssy, sty, n_dirs, last_dir, back), scratch, 0)
            if n_lanes > 0:
                for q in range(n_lanes):
                    lane_nm[q] = nm
                _first_passes(pb, band, n_lanes, swork, scratch)
                spent += n_lanes
                computed += n_lanes
                sweeps += 1 + _ties_lockstep(pb, sp, n_lanes, swork, scratch)
                for q in range(n_lanes):
                    computed += int(passes[q])
        for q in range(n_lanes):
            d = int(lane_dir[q])
            tsy = lane_sy[q]
            tty = lane_dty[q]
            extra = int(passes[q])
            for c in range(5):
                res[c] = scratch[_S_TIE + q, c]
            evals += 1 + extra
            spent += extra
            if res[0] < best_c:
                best_c, best_e, best_fr, best_raw = res[0], res[1], res[2], res[4]
                sy, dty, nm = tsy, tty, res[3]
                last_dir = d
                back = d ^ 1  # 0 <-> 1 (s_y up / down), 2 <-> 3 (t_y up / down)
                improved = True
                break
        if not improved:
            back = -1  # a new step size: every direction is a new point
            ssy *= 0.5
            sty *= 0.5
            if ssy < sy_min_step:
                break
    out[0] = best_c
    out[1] = best_e
    out[2] = sy
    out[3] = _ty(rs_start, cs_start, sy, dty)
    out[4] = nm
    out[5] = compass_seq + spent
    out[6] = best_raw
    out[7] = dty
    out[8] = best_fr
    out[9] = computed
    out[10] = sweeps
