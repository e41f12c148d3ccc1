"""Compiled open-end DTW kernel of the phase estimator (paper II-C-2, METHOD section 6).

Step pattern: the classic symmetric one, ``D[i, j] = c(i, j) + min(D[i-1, j], D[i, j-1], D[i-1, j-1])``,
``D[0, 0] = c(0, 0)``: monotone and continuous, as the paper requires, and the same recursion as
``tslearn.metrics.dtw`` (which uses the squared local cost and returns the square root).

Open end: the last row ``D[N-1, j]`` is the DTW distance between the whole query and the reference prefix
``y[0 .. j]``, so one dynamic-programming pass gives the cost of every prefix end at once; nothing loops over
end positions. Alongside it the kernel keeps the number of cells on the chosen path, so that costs of different
prefix lengths can be compared fairly (mean cost per path cell).

One kernel, :func:`banded_open_end_lanes`, computes one or several passes ("lanes": transforms sharing one
band) in one sweep; :func:`banded_open_end` is its allocating one-pass form. :func:`banded_open_end_simd` computes
up to ``LANES`` passes with their own transforms and windows as vectors across the lanes (explicit vector code,
:mod:`obstacle_phase.phase.simd_row`), each lane bit for bit its one-lane pass. Everything is NumPy + numba
(``cache=True``), no Python objects inside the loops; the work rows are 2-D/3-D buffers indexed by row parity,
never array variables swapped per row (numba reference-counts every array binding).
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from obstacle_phase.phase.simd_row import (
    COL_PAD,
    LANES,
    LP_H,
    LP_HI,
    LP_LO,
    LP_ROWS,
    LP_SLOPE,
    LP_SY,
    LP_TY,
    simd_fill_segments4,
    simd_fill_segments8,
    simd_rows4,
    simd_rows8,
)

#: normalisation codes shared with :mod:`obstacle_phase.phase.search`
NORM_PATH, NORM_SUM, NORM_NONE = 0, 1, 2
#: local-cost codes: |x - y|, (x - y)**2, and |x - segment(y_j, y_j+1)| (distance to the piecewise-linear
#: reference between sample j and j + 1, which removes the discretisation error of comparing two sequences
#: sampled at different densities; see ``docs/notes/estimator.md``)
COST_ABS, COST_SQUARED, COST_SEGMENT = 0, 1, 2


class Band(NamedTuple):
    """How one pass scores a cell: the band around the window's line and the local cost (scalars)."""

    #: the band's half width is never below this, RS samples
    band_min_samples: float
    #: ... nor below this share of the matched window n', RS samples per sample
    band_fraction: float
    #: added to a cell's local cost per RS sample it lies off the band's centre line (beyond the half sample
    #: a discrete path cannot avoid), degrees per sample: a soft band
    warp_penalty_deg: float
    #: COST_ABS, COST_SQUARED or COST_SEGMENT
    cost_mode: int
    #: NORM_PATH (mean cost per path cell), NORM_SUM (sum / (N + e + 1)) or NORM_NONE
    norm: int


class PassResult(NamedTuple):
    """The best admissible end of one pass (lane)."""

    #: normalised cost at the best end (inf when no admissible end is reachable)
    cost: float
    #: best end, index into RS' (-1 when none)
    end: int
    #: accumulated (raw) cost at the best end
    raw: float
    #: fraction in [0, 1] of the last CS value along the reference segment [end, end + 1] (COST_SEGMENT)
    frac: float


#: columns of the per-lane result rows (``Work.res``)
RES_COST, RES_END, RES_RAW, RES_FRAC = 0, 1, 2, 3

NO_MATCH = PassResult(np.inf, -1, np.inf, 0.0)


class Work(NamedTuple):
    """Preallocated buffers of the kernel for up to L lanes and M = len(RS') columns."""

    #: (2, L, M) accumulated costs, the previous and the current row by row parity
    rows: np.ndarray
    #: (2, L, M) int64 path lengths, alongside ``rows``
    plen: np.ndarray
    #: (2, L, M) the transformed reference's segment bounds min / max(f(RS'_j), f(RS'_j+1)) per lane
    seg: np.ndarray
    #: (L, 4) per-lane result: RES_COST, RES_END, RES_RAW, RES_FRAC
    res: np.ndarray


def make_work(n_lanes: int, m_cols: int) -> Work:
    """Buffers for :func:`banded_open_end_lanes` with up to ``n_lanes`` lanes over ``m_cols`` RS' columns."""
    return Work(np.empty((2, n_lanes, m_cols)), np.empty((2, n_lanes, m_cols), dtype=np.int64),
                np.empty((2, n_lanes, m_cols)), np.empty((n_lanes, 4)))


@nb.njit(cache=True, nogil=True, inline="always")
def _band_half_width(n_matched, slope, band_min, band_frac):
    """Half width of the band in RS samples: wide enough for local warping, never narrower than the slope
    (so that consecutive rows always overlap and a path exists)."""
    h = band_frac * n_matched
    h = max(h, band_min)
    h = max(h, 0.5 * slope + 1.0)
    return h


@nb.njit(cache=True, nogil=True, inline="always")
def band_geometry(n_rows, m_cols, l1, n_matched, band_min, band_frac):
    """``(slope, h, hi0, j_max)`` of the band: the centre line's slope (RS samples per CS row), the half width,
    row 0's last column and the last column any row reaches (the bands move right: the last row's, or the
    extension's)."""
    n = n_rows - l1
    slope = (n_matched - 1.0) / (n - 1.0) if n > 1 else 0.0
    slope = max(slope, 0.0)
    h = _band_half_width(n_matched, slope, band_min, band_frac)
    hi0 = min(int(np.ceil(0.0 + h)), m_cols - 1)  # row 0's band (centre 0, or l1 = 0: also 0)
    top = float(l1 - 1) if l1 > 0 else 0.0
    if n_rows > l1:
        top = max(top, l1 + (n_rows - 1 - l1) * slope)
    j_max = min(int(np.ceil(top + h)), m_cols - 1)
    return slope, h, hi0, j_max


@nb.njit(cache=True, nogil=True, inline="always")
def band_centre(i, l1, slope):
    """The band's centre column in row ``i``: the extension aligned one to one, then the window's line."""
    return float(i) if i < l1 else l1 + (i - l1) * slope


@nb.njit(cache=True, nogil=True, inline="always")
def band_next(i, l1, slope, h, lo, m_cols):
    """Row ``i + 1``'s band ``(lo, hi)`` after row ``i``'s started at ``lo`` (monotone: never left of it)."""
    nc = band_centre(i + 1, l1, slope)
    nlo = max(max(int(np.floor(nc - h)), 0), lo)
    nhi = min(int(np.ceil(nc + h)), m_cols - 1)
    return nlo, nhi


@nb.njit(cache=True, nogil=True)
def band_cells(n_rows, m_cols, l1, n_matched, band_min, band_frac):
    """Number of cells one pass visits (the sum of the rows' band widths): the unit of the kernel benchmark."""
    slope, h, hi, _j_max = band_geometry(n_rows, m_cols, l1, n_matched, band_min, band_frac)
    lo = 0
    total = 0
    for i in range(n_rows):
        if lo > hi:
            break
        total += hi - lo + 1
        lo, hi = band_next(i, l1, slope, h, lo, m_cols)
    return total


@nb.njit(cache=True, nogil=True, inline="always")
def _local_cost(xi, lo_j, hi_j, sq, warp_penalty, jf, centre):
    """Local cost of CS value ``xi`` against one column: the distance to the segment [lo_j, hi_j] (the point
    costs have lo_j = hi_j = f_j: then it is |xi - f_j|, bit for bit), squared when ``sq``, plus the soft-band
    penalty for the column's position ``jf`` (j, or j + 0.5 for the segment cost). Scalars only: no array
    crosses an inlined call (numba would reference-count it once per cell)."""
    c = max(max(lo_j - xi, xi - hi_j), 0.0)
    c = c * (c if sq else 1.0)
    return c + warp_penalty * max(abs(jf - centre) - 0.5, 0.0)


@nb.njit(cache=True, nogil=True, inline="always")
def _cell_step(c, left, left_len, up, up_len, diag, diag_len):
    """``(D[i, j], path length)`` from the local cost and the three predecessors, with the plain recursion's
    ties (left, then up if strictly lower, then diagonal if lower or equal), in a form whose serial chain along
    the row (``left -> D[i, j]``) is one minimum and one addition: up and diagonal are combined first."""
    dle = diag <= up
    t = diag if dle else up
    t_len = diag_len if dle else up_len
    take = (t <= left) if dle else (t < left)
    return c + min(t, left), (t_len if take else left_len) + 1


@nb.njit(cache=True, nogil=True)
def fill_segments(rs, s_y, t_y, j_max, segment, seg, lane):
    """``seg[0, lane, j], seg[1, lane, j] = min, max(f_j, f_j+1)`` (``f_j`` alone at the last column; both
    ``f_j`` when not ``segment``) for ``j = 0 .. j_max``, ``f = s_y (rs - t_y)``."""
    m_cols = rs.shape[0]
    fa = s_y * (rs[0] - t_y)
    for j in range(j_max + 1):
        fb = s_y * (rs[j + 1] - t_y) if j + 1 < m_cols else fa
        if segment:
            seg[0, lane, j] = min(fa, fb)
            seg[1, lane, j] = max(fa, fb)
        else:
            seg[0, lane, j] = fa
            seg[1, lane, j] = fa
        fa = fb


def _make_best_end(lane_innermost: bool):
    """The best admissible end ``a .. b`` of the last row (row buffer ``p``, lane ``lane``) as a
    :class:`PassResult`, compiled for one buffer layout: ``rows[p, lane, j]`` (the 4-lane kernel's) or, with
    ``lane_innermost``, ``rows[p, j + 1, lane]`` (the lane-parallel kernel's: column -1 first, lanes innermost).
    One body, two compiled functions (``lane_innermost`` is a compile-time constant of each)."""

    @nb.njit(cache=True, nogil=True)
    def best_end(cs, rs, s_y, t_y, rows, plen, p, lane, a, b, cost_mode, norm):
        n_rows = cs.shape[0]
        m_cols = rs.shape[0]
        best_norm = np.inf
        best = -1
        best_raw = np.inf
        for j in range(a, b + 1):
            raw = rows[p, j + 1, lane] if lane_innermost else rows[p, lane, j]
            if norm == NORM_PATH:
                v = raw / (plen[p, j + 1, lane] if lane_innermost else plen[p, lane, j])
            elif norm == NORM_SUM:
                v = raw / (n_rows + j + 1)
            else:
                v = raw
            if v < best_norm:
                best_norm = v
                best = j
                best_raw = raw
        frac = 0.0
        if cost_mode == COST_SEGMENT and 0 <= best < m_cols - 1:
            ya = s_y * (rs[best] - t_y)
            yb = s_y * (rs[best + 1] - t_y)
            if yb != ya:
                frac = (cs[n_rows - 1] - ya) / (yb - ya)
                if frac < 0.0:
                    frac = 0.0
                elif frac > 1.0:
                    frac = 1.0
        return PassResult(best_norm, best, best_raw, frac)

    return best_end


#: :func:`_make_best_end` for the 4-lane kernel's rows ``[parity][lane][column]``
_best_end = _make_best_end(lane_innermost=False)
#: ... and for the lane-parallel kernel's ``[parity][column + 1][lane]``
_best_end_simd = _make_best_end(lane_innermost=True)


@nb.njit(cache=True, nogil=True)
def banded_open_end_lanes(cs, rs, l1, s_y, t_y, n_lanes, n_matched, band, end_lo, end_hi, abandon_at, work):
    """Best open end of the banded DTW of CS' against f(RS') = s_y (RS' - t_y) (paper II-C-2), for
    ``n_lanes`` transforms ``(s_y[l], t_y[l])`` sharing one window n' (so one band), in one sweep.

    Parameters
    ----------
    cs : (N,) CS' = [extension (l1), CS resampled (n)], degrees.
    rs : (M,) RS' = [extension (l1), RS (m)], degrees (untransformed).
    l1 : extension length; rows/columns ``< l1`` are the extensions, aligned one to one.
    s_y, t_y : (>= n_lanes,) the lanes' vertical scales and translations of f.
    n_matched : s_x n, the matched RS length in samples (the RS span the n CS points are stretched over).
        The band's centre runs along ``j = l1 + (i - l1) (n_matched - 1) / (n - 1)`` for ``i >= l1``; its half
        width is max(band_min_samples, band_fraction n_matched, slope / 2 + 1) RS samples.
    band : :class:`Band`, the band and local-cost settings.
    end_lo, end_hi : admissible ends (inclusive, RS' indices) besides the band.
    abandon_at : give up (every lane :data:`NO_MATCH`) as soon as no lane's normalised cost can fall below it;
        ``inf`` never gives up. The bound (valid for non-negative local costs and warp penalty): every path
        crosses each row and costs only grow along it, so the raw cost at any end is at least the row's
        minimum; a path to end e has at most N + e cells. So after row i the normalised cost is at least
        ``min_j D[i, j] / (N + e_max)`` (path), ``/ (N + e_max + 1)`` (sum) or ``min_j D[i, j]`` (none). A
        caller that keeps a strict minimum (``c < best``) and passes its best gets exactly the minimum full
        passes would give, with the hopeless candidates cut short.
    work : :class:`Work` with at least ``n_lanes`` lanes and M columns; ``work.res[l]`` receives lane l's
        result (RES_COST, RES_END, RES_RAW, RES_FRAC).

    Returns
    -------
    lane 0's :class:`PassResult` (what a one-lane caller reads).

    Why lanes: a pass is bound by the serial chain ``D[i, j-1] -> D[i, j]`` along each row; the independent
    chains of several candidates interleave (one lane's row after the other's, the out-of-order core overlaps
    them) and share the band bookkeeping, so the compass search's directions, which all share n', cost far
    less together than one after another. Each lane's arithmetic is that of a one-lane pass, so a lane gives
    bit for bit what a pass of its own gives.
    """
    n_rows = cs.shape[0]
    m_cols = rs.shape[0]
    band_min, band_frac, warp_penalty, cost_mode, norm = band
    rows, plen, seg, res = work
    slope, h, hi, j_max = band_geometry(n_rows, m_cols, l1, n_matched, band_min, band_frac)
    segment = cost_mode == COST_SEGMENT
    sq = cost_mode == COST_SQUARED
    shift = 0.5 if segment else 0.0
    inf = np.inf
    for q in range(n_lanes):
        res[q, RES_COST] = inf
        res[q, RES_END] = -1.0
        res[q, RES_RAW] = inf
        res[q, RES_FRAC] = 0.0
    bounded = abandon_at < inf and warp_penalty >= 0.0
    e_max = min(end_hi, m_cols - 1)
    if norm == NORM_PATH:
        denom = float(n_rows + e_max)
    elif norm == NORM_SUM:
        denom = float(n_rows + e_max + 1)
    else:
        denom = 1.0
    for q in range(n_lanes):
        fill_segments(rs, s_y[q], t_y[q], j_max, segment, seg, q)
    # Speed (docs/notes/estimator.md): the predecessors outside the previous row's band are read as +inf sentinels
    # written into the row buffers (at lo - 1 and hi + 1 .. the next hi) instead of being range-checked per
    # cell; the local cost is branch-free (min/max) and computed in the recursion's own loop (one loop per row
    # and lane: with rows of 5-12 cells the loop's set-up, not the cells, was half the time); the squared cost
    # has a loop of its own (no select per cell); the column position runs as a float counter; j and every
    # buffer index are unsigned (numba then skips the negative-index wraparound on every access); the diagonal
    # predecessor is the previous cell's "up", carried in a register.
    lo = 0
    plo = 0
    phi = -1
    for i in range(n_rows):
        if lo > hi:
            return NO_MATCH
        p = i & 1  # this row's buffer; the previous row is in 1 - p
        r = 1 - p
        xi = cs[i]
        centre = band_centre(i, l1, slope)
        row_min = inf
        for q in range(n_lanes):
            jf = lo + shift
            if i == 0:
                # row 0: D[0, j] = c(0, j) + D[0, j - 1], D[0, -1] = 0
                left = 0.0
                for jj in range(lo, hi + 1):
                    j = nb.uint64(jj)
                    left = _local_cost(xi, seg[0, q, j], seg[1, q, j], sq, warp_penalty, jf, centre) + left
                    jf += 1.0
                    rows[p, q, j] = left
                    plen[p, q, j] = jj - lo + 1
            else:
                left = inf
                left_len = 0
                diag = inf
                diag_len = 0
                if lo > 0:
                    diag = rows[r, q, nb.uint64(lo - 1)]
                    diag_len = plen[r, q, nb.uint64(lo - 1)]
                if sq:
                    for jj in range(lo, hi + 1):
                        j = nb.uint64(jj)
                        c = _local_cost(xi, seg[0, q, j], seg[1, q, j], True, warp_penalty, jf, centre)
                        jf += 1.0
                        up = rows[r, q, j]
                        up_len = plen[r, q, j]
                        left, left_len = _cell_step(c, left, left_len, up, up_len, diag, diag_len)
                        rows[p, q, j] = left
                        plen[p, q, j] = left_len
                        diag = up
                        diag_len = up_len
                else:  # the same loop with the point or segment cost (the select on `sq` constant-folded)
                    for jj in range(lo, hi + 1):
                        j = nb.uint64(jj)
                        c = _local_cost(xi, seg[0, q, j], seg[1, q, j], False, warp_penalty, jf, centre)
                        jf += 1.0
                        up = rows[r, q, j]
                        up_len = plen[r, q, j]
                        left, left_len = _cell_step(c, left, left_len, up, up_len, diag, diag_len)
                        rows[p, q, j] = left
                        plen[p, q, j] = left_len
                        diag = up
                        diag_len = up_len
            if bounded:
                for jj in range(lo, hi + 1):
                    row_min = min(row_min, rows[p, q, nb.uint64(jj)])
        if bounded and row_min / denom >= abandon_at:
            return NO_MATCH
        plo = lo
        phi = hi
        if i + 1 < n_rows:
            nlo, nhi = band_next(i, l1, slope, h, lo, m_cols)
            # sentinels: the next row reads this row at nlo - 1 .. nhi; what lies outside [lo, hi] must be +inf
            for q in range(n_lanes):
                if nlo >= 1 and nlo - 1 < lo:
                    rows[p, q, nb.uint64(nlo - 1)] = inf
                    plen[p, q, nb.uint64(nlo - 1)] = 0
                jj = hi + 1
                while jj <= nhi:  # 0-2 cells: a while loop, which LLVM does not vectorise
                    rows[p, q, nb.uint64(jj)] = inf
                    plen[p, q, nb.uint64(jj)] = 0
                    jj += 1
            lo = nlo
            hi = nhi
    p = (n_rows - 1) & 1
    a = max(end_lo, plo)
    b = min(end_hi, phi)
    first = NO_MATCH
    for q in range(n_lanes):
        one = _best_end(cs, rs, s_y[q], t_y[q], rows, plen, p, q, a, b, cost_mode, norm)
        res[q, RES_COST] = one.cost
        res[q, RES_END] = one.end
        res[q, RES_RAW] = one.raw
        res[q, RES_FRAC] = one.frac
        if q == 0:
            first = one
    return first


@nb.njit(cache=True, nogil=True)
def banded_open_end(cs, rs, l1, s_y, t_y, n_matched, band, end_lo, end_hi):
    """One pass of :func:`banded_open_end_lanes` for one transform ``(s_y, t_y)``, allocating its buffers
    (for tests and one-off use; the search preallocates). Returns a :class:`PassResult`."""
    work = _make_work_nb(1, rs.shape[0])
    return banded_open_end_lanes(cs, rs, l1, np.full(1, s_y), np.full(1, t_y), 1, n_matched, band, end_lo, end_hi,
                                 np.inf, work)


@nb.njit(cache=True, nogil=True)
def _make_work_nb(n_lanes, m_cols):
    """:func:`make_work` inside compiled code."""
    return Work(np.empty((2, n_lanes, m_cols)), np.empty((2, n_lanes, m_cols), dtype=np.int64),
                np.empty((2, n_lanes, m_cols)), np.empty((n_lanes, 4)))


# ----------------------------------------------------------------------------- lane-parallel (SIMD) kernel
class SimdWork(NamedTuple):
    """Buffers of :func:`banded_open_end_simd` for M = len(RS') columns, the lane index innermost: one cell of
    every lane is one vector. Column j lives at index j + 1 (index 0 is the column left of 0, a sentinel; COL_PAD - 1 spare columns at the end)."""

    #: (2, M + COL_PAD, LANES) accumulated costs by row parity
    rows: np.ndarray
    #: (2, M + COL_PAD, LANES) int64 path lengths
    plen: np.ndarray
    #: (2, M + COL_PAD, LANES) the transformed reference's segment bounds (0: min, 1: max) per lane
    seg: np.ndarray
    #: (LP_ROWS, LANES) per-lane band state (:mod:`obstacle_phase.phase.simd_row`)
    lanep: np.ndarray
    #: (LANES, 4) per-lane result: RES_COST, RES_END, RES_RAW, RES_FRAC
    res: np.ndarray


def make_simd_work(m_cols: int) -> SimdWork:
    """Buffers for :func:`banded_open_end_simd` over ``m_cols`` RS' columns (zeroed: the lanes a pass leaves off
    compute on finite values, then masked)."""
    return SimdWork(np.zeros((2, m_cols + COL_PAD, LANES)), np.zeros((2, m_cols + COL_PAD, LANES), dtype=np.int64),
                    np.zeros((2, m_cols + COL_PAD, LANES)), np.zeros((LP_ROWS, LANES)), np.zeros((LANES, 4)))


@nb.njit(cache=True, nogil=True)
def banded_open_end_simd(cs, rs, l1, s_y, t_y, n_matched, n_lanes, band, end_lo, end_hi, abandon_at, work):
    """:func:`banded_open_end_lanes` for up to ``LANES`` transforms ``(s_y[q], t_y[q])`` each with its OWN window
    ``n_matched[q]`` (so its own band), computed as vectors across the lanes: lane q's result is bit for bit
    that of a one-lane pass at ``(s_y[q], t_y[q], n_matched[q])``.

    Every lane walks the union of the live lanes' bands; a cell outside a lane's own band is its sentinel (+inf,
    path length 0: what its one-lane pass reads outside its band), so each lane's arithmetic is its one-lane
    pass's, and one vector operation does it for every lane (:mod:`obstacle_phase.phase.simd_row`,
    which also moves the bands row by row). Lanes ``n_lanes .. LANES - 1`` are off (results NO_MATCH).
    ``abandon_at``: as :func:`banded_open_end_lanes` (every lane NO_MATCH once no lane can fall below it).
    ``work``: :class:`SimdWork`; ``work.res[q]`` receives lane q's result. Returns lane 0's :class:`PassResult`.

    Cost: a row of the union for every lane at about the price of one lane's row (the union of nearby windows is
    a little wider than one band); measured in docs/notes/estimator.md, "Speed, fourth round"."""
    n_rows = cs.shape[0]
    m_cols = rs.shape[0]
    band_min, band_frac, warp_penalty, cost_mode, norm = band
    rows, plen, seg, lanep, res = work
    segment = cost_mode == COST_SEGMENT
    sq = cost_mode == COST_SQUARED
    shift = 0.5 if segment else 0.0
    inf = np.inf
    j_top = 0
    for q in range(LANES):
        res[q, RES_COST] = inf
        res[q, RES_END] = -1.0
        res[q, RES_RAW] = inf
        res[q, RES_FRAC] = 0.0
        if q < n_lanes:
            slope, h, hi0, j_max = band_geometry(n_rows, m_cols, l1, n_matched[q], band_min, band_frac)
            lanep[LP_SLOPE, q] = slope
            lanep[LP_H, q] = h
            lanep[LP_LO, q] = 0.0
            lanep[LP_HI, q] = hi0
            lanep[LP_SY, q] = s_y[q]
            lanep[LP_TY, q] = t_y[q]
            j_top = max(j_top, j_max)
        else:
            lanep[LP_SLOPE, q] = 0.0
            lanep[LP_H, q] = 0.0
            lanep[LP_LO, q] = inf  # off
            lanep[LP_HI, q] = -inf
            lanep[LP_SY, q] = 1.0
            lanep[LP_TY, q] = 0.0
    # every lane's segment bounds up to the last column any lane reaches (a lane's own fill_segments stops at
    # its own last column: the columns beyond are outside its bands, so never read unmasked)
    if n_lanes <= 4:  # 256-bit vectors (a 512-bit one costs ~1.3x here)
        simd_fill_segments4(rs, lanep, seg, j_top, segment)
    else:
        simd_fill_segments8(rs, lanep, seg, j_top, segment)
    bounded = abandon_at < inf and warp_penalty >= 0.0
    e_max = min(end_hi, m_cols - 1)
    if norm == NORM_PATH:
        denom = float(n_rows + e_max)
    elif norm == NORM_SUM:
        denom = float(n_rows + e_max + 1)
    else:
        denom = 1.0
    if n_lanes <= 4:
        cut = simd_rows4(cs, rows, plen, seg, lanep, l1, m_cols, shift, warp_penalty, sq, bounded, denom, abandon_at)
    else:
        cut = simd_rows8(cs, rows, plen, seg, lanep, l1, m_cols, shift, warp_penalty, sq, bounded, denom, abandon_at)
    if cut:
        return NO_MATCH  # every lane off, or abandoned
    p = (n_rows - 1) & 1
    first = NO_MATCH
    for q in range(n_lanes):
        lo = lanep[LP_LO, q]
        hi = lanep[LP_HI, q]
        if lo <= hi:  # the lane is live (its last row's band)
            a = max(end_lo, int(lo))
            b = min(end_hi, int(hi))
            one = _best_end_simd(cs, rs, s_y[q], t_y[q], rows, plen, p, q, a, b, cost_mode, norm)
            res[q, RES_COST] = one.cost
            res[q, RES_END] = one.end
            res[q, RES_RAW] = one.raw
            res[q, RES_FRAC] = one.frac
            if q == 0:
                first = one
    return first
