"""A deliberately slow DTW kernel for the test of ``benchmarks/phase_latency.py --check``: a75296f's mistake.

Same signature and results as :func:`obstacle_phase.phase.dtw.banded_open_end_lanes` (one lane), but each cell
is computed by an ``inline="always"`` helper that takes the ARRAYS (as a75296f's ``_cell`` did): numba's
IR-level inlining binds them afresh at every call site, once per cell, each binding wrapped in an
``NRT_incref``/``NRT_decref`` pair in the innermost loop. The guard must fail on it.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from obstacle_phase.phase.dtw import (
    COST_SEGMENT,
    COST_SQUARED,
    NO_MATCH,
    _best_end,
    band_centre,
    band_geometry,
    band_next,
    fill_segments,
)


@nb.njit(inline="always")
def _cell_from_arrays(xi, j, q, r, seg, rows, plen, left, left_len, sq, warp_penalty, shift, centre):
    c = max(max(seg[0, q, j] - xi, xi - seg[1, q, j]), 0.0)
    c = c * (c if sq else 1.0) + warp_penalty * max(abs(j + shift - centre) - 0.5, 0.0)
    best, bl = left, left_len
    if rows[r, q, j] < best:
        best, bl = rows[r, q, j], plen[r, q, j]
    if j > 0 and rows[r, q, j - 1] <= best:
        best, bl = rows[r, q, j - 1], plen[r, q, j - 1]
    return c + best, bl + 1


@nb.njit
def slow_lanes(cs, rs, l1, s_y, t_y, n_lanes, n_matched, band, end_lo, end_hi, abandon_at, work):
    """One lane of the banded open-end DTW, each cell through an array-taking inlined helper (slow on purpose);
    ``n_lanes`` and ``abandon_at`` are accepted for the signature and ignored (one lane, no bound)."""
    n_rows, m_cols = cs.shape[0], rs.shape[0]
    band_min, band_frac, warp_penalty, cost_mode, norm = band
    rows, plen, seg, res = work
    slope, h, hi, j_max = band_geometry(n_rows, m_cols, l1, n_matched, band_min, band_frac)
    sq = cost_mode == COST_SQUARED
    shift = 0.5 if cost_mode == COST_SEGMENT else 0.0
    fill_segments(rs, s_y[0], t_y[0], j_max, cost_mode == COST_SEGMENT, seg, 0)
    lo, plo, phi = 0, 0, -1
    for i in range(n_rows):
        if lo > hi:
            return NO_MATCH
        p, r = i & 1, 1 - (i & 1)
        xi, centre = cs[i], band_centre(i, l1, slope)
        left, left_len = (0.0, 0) if i == 0 else (np.inf, 0)
        for j in range(lo, hi + 1):
            if i == 0:
                v = max(max(seg[0, 0, j] - xi, xi - seg[1, 0, j]), 0.0)
                v = v * (v if sq else 1.0) + warp_penalty * max(abs(j + shift - centre) - 0.5, 0.0) + left
                vl = j + 1
            else:
                v, vl = _cell_from_arrays(xi, j, 0, r, seg, rows, plen, left, left_len, sq, warp_penalty, shift,
                                          centre)
            rows[p, 0, j], plen[p, 0, j] = v, vl
            left, left_len = v, vl
        plo, phi = lo, hi
        if i + 1 < n_rows:
            nlo, nhi = band_next(i, l1, slope, h, lo, m_cols)
            if nlo >= 1 and nlo - 1 < lo:
                rows[p, 0, nlo - 1], plen[p, 0, nlo - 1] = np.inf, 0
            for j in range(hi + 1, nhi + 1):
                rows[p, 0, j], plen[p, 0, j] = np.inf, 0
            lo, hi = nlo, nhi
    one = _best_end(cs, rs, s_y[0], t_y[0], rows, plen, (n_rows - 1) & 1, 0, max(end_lo, plo), min(end_hi, phi),
                   cost_mode, norm)
    res[0, 0], res[0, 1], res[0, 2], res[0, 3] = one.cost, one.end, one.raw, one.frac
    return one
