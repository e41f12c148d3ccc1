"""The compiled DTW kernel against a plain reference and against tslearn (issue 3, section 3)."""

import zlib

import numpy as np
import pytest
from dtw_reference import dtw_reference
from tslearn.metrics import dtw as tslearn_dtw
from tslearn.metrics import dtw_path_from_metric

from obstacle_phase.phase.dtw import (
    COST_ABS,
    COST_SEGMENT,
    COST_SQUARED,
    NORM_NONE,
    NORM_PATH,
    Band,
    band_cells,
    banded_open_end,
    banded_open_end_lanes,
    make_work,
)

#: (query length n >= 2, reference length m) of the random cases, from a generator of their own
CASES = [(int(a), int(b)) for a, b in zip(np.random.default_rng(20261212).integers(2, 40, 10),
                                          np.random.default_rng(20261213).integers(1, 60, 10), strict=True)]
#: a band wider than any case and no warp penalty: the project's kernel is then plain open-end DTW
WHOLE = 1e6


@pytest.fixture
def rng(request):
    """A generator seeded by the test's own id: its inputs do not depend on which other tests ran."""
    return np.random.default_rng(zlib.crc32(request.node.nodeid.encode()))


def _unbanded(x, y, mode, norm=NORM_NONE):
    """The project's kernel over every cell (band wider than the matrix, no penalty): (cost, raw) per end."""
    band = Band(WHOLE, 0.0, 0.0, mode, norm)
    out = [banded_open_end(x, y, 0, 1.0, 0.0, float(y.size), band, e, e) for e in range(y.size)]
    assert [int(r[1]) for r in out] == list(range(y.size))
    return np.array([r[0] for r in out]), np.array([r[2] for r in out])


@pytest.mark.parametrize("n, m", CASES)
@pytest.mark.parametrize("mode", [COST_ABS, COST_SQUARED])
def test_the_kernel_over_every_cell_equals_the_plain_reference_for_every_end(n, m, mode, rng):
    x, y = rng.normal(0, 10, n), rng.normal(0, 10, m)
    _, raw = _unbanded(x, y, mode)
    np.testing.assert_allclose(raw, dtw_reference(x, y, mode == COST_SQUARED)[-1], rtol=0, atol=1e-9)
    # the path-normalised cost divides by the cells of the best path: a monotone continuous path from (0, 0)
    # to (n-1, j) has between max(n, j+1) and n + j cells
    cost, _ = _unbanded(x, y, mode, NORM_PATH)
    plen = raw / np.where(cost > 0, cost, np.nan)
    j = np.arange(m)
    ok = np.isfinite(plen)
    assert np.all(plen[ok] >= np.maximum(n, j + 1)[ok] - 1e-6) and np.all(plen[ok] <= (n + j)[ok] + 1e-6)


@pytest.mark.parametrize("n, m", CASES[:6])
def test_the_squared_cost_kernel_matches_tslearn_dtw_for_every_prefix_end(n, m, rng):
    x, y = rng.normal(0, 5, n), rng.normal(0, 5, m)
    _, raw = _unbanded(x, y, COST_SQUARED)
    # tslearn returns the square root of the accumulated squared cost
    expected = np.array([tslearn_dtw(x, y[: j + 1]) ** 2 for j in range(m)])
    np.testing.assert_allclose(raw, expected, rtol=1e-9, atol=1e-9)


def _band_matrix(cs, rs, l1, s_y, t_y, nm, band_min, band_frac, penalty, mode):
    """The banded kernel's local costs as a dense matrix, inf outside its band (what tslearn is given)."""
    n_rows, m_cols = cs.size, rs.size
    n = n_rows - l1
    slope = max(0.0, (nm - 1.0) / (n - 1.0))
    h = max(band_min, band_frac * nm, 0.5 * slope + 1.0)
    d = np.full((n_rows, m_cols), np.inf)
    f = s_y * (rs - t_y)
    plo = 0
    for i in range(n_rows):
        centre = float(i) if i < l1 else l1 + (i - l1) * slope
        lo = max(0, int(np.floor(centre - h)), plo)
        hi = min(m_cols - 1, int(np.ceil(centre + h)))
        if i == 0:
            lo = 0
        for j in range(lo, hi + 1):
            if mode == COST_SEGMENT and j + 1 < m_cols:
                a, b = sorted((f[j], f[j + 1]))
                c = a - cs[i] if cs[i] < a else (cs[i] - b if cs[i] > b else 0.0)
            elif mode == COST_SQUARED:
                c = (cs[i] - f[j]) ** 2
            else:
                c = abs(cs[i] - f[j])
            off = abs((j + 0.5 if mode == COST_SEGMENT else j) - centre) - 0.5
            d[i, j] = c + penalty * max(0.0, off)
        plo = lo
    return d


@pytest.mark.parametrize("mode", [COST_ABS, COST_SEGMENT, COST_SQUARED])
@pytest.mark.parametrize("seed", range(6))
def test_banded_kernel_equals_tslearn_on_the_same_band_for_every_end(mode, seed):
    rng = np.random.default_rng(seed)
    l1, n, m = 4, int(rng.integers(5, 30)), int(rng.integers(8, 60))
    cs = np.cumsum(rng.normal(0.5, 1, l1 + n))
    rs = np.cumsum(rng.normal(0.5, 1, l1 + m))
    s_y, t_y, nm = rng.uniform(0.8, 1.2), rng.uniform(-2, 2), rng.uniform(1, m)
    band_min, band_frac, penalty = 2.0, 0.1, rng.uniform(0, 2)
    dense = _band_matrix(cs, rs, l1, s_y, t_y, nm, band_min, band_frac, penalty, mode)
    checked = 0
    for e in range(l1, rs.size):
        if not np.isfinite(dense[-1, e]):
            continue
        _, end, raw, _ = banded_open_end(cs, rs, l1, s_y, t_y, nm, Band(band_min, band_frac, penalty, mode,
                                                                         NORM_NONE), e, e)
        path, sim = dtw_path_from_metric(dense[:, : e + 1], metric="precomputed")
        assert end == e
        assert raw == pytest.approx(sim, rel=1e-9, abs=1e-9)
        # the path-normalised cost divides by the number of cells on the best path
        cp, _, _, _ = banded_open_end(cs, rs, l1, s_y, t_y, nm, Band(band_min, band_frac, penalty, mode,
                                                                     NORM_PATH), e, e)
        assert cp == pytest.approx(sim / len(path), rel=1e-6)
        checked += 1
    assert checked >= 1


@pytest.mark.parametrize("mode", [COST_ABS, COST_SEGMENT, COST_SQUARED])
@pytest.mark.parametrize("seed", range(8))
def test_lane_kernel_gives_bit_for_bit_what_one_pass_per_transform_gives(mode, seed):
    # the fused kernel the compass search uses: every lane must equal its own single pass exactly (the
    # search's results must not depend on how its candidates are batched)
    rng = np.random.default_rng(100 + seed)
    l1, n, m = int(rng.integers(0, 6)), int(rng.integers(4, 40)), int(rng.integers(8, 80))
    cs = np.cumsum(rng.normal(0.5, 1, l1 + n))
    rs = np.cumsum(rng.normal(0.5, 1, l1 + m))
    lanes = int(rng.integers(1, 5))
    s_y, t_y = rng.uniform(0.8, 1.25, 4), rng.uniform(-3, 3, 4)
    nm = rng.uniform(1, m)
    band_min, band_frac, penalty = rng.uniform(1, 3), rng.uniform(0, 0.1), rng.uniform(0, 2)
    end_lo, end_hi = l1, int(rng.integers(l1, l1 + m))
    for norm in (NORM_PATH, NORM_NONE):
        band = Band(band_min, band_frac, penalty, mode, norm)
        work = make_work(4, rs.size)
        first = banded_open_end_lanes(cs, rs, l1, s_y, t_y, lanes, nm, band, end_lo, end_hi, np.inf, work)
        for q in range(lanes):
            one = banded_open_end(cs, rs, l1, s_y[q], t_y[q], nm, band, end_lo, end_hi)
            assert tuple(work.res[q]) == (one.cost, float(one.end), one.raw, one.frac)
        assert first == banded_open_end(cs, rs, l1, s_y[0], t_y[0], nm, band, end_lo, end_hi)


def test_banded_kernel_without_band_or_transform_is_the_plain_open_end_dtw():
    rng = np.random.default_rng(3)
    cs, rs = rng.normal(0, 3, 30), rng.normal(0, 3, 45)
    full = dtw_reference(cs, rs)[-1]
    no_band = Band(1e6, 0.0, 0.0, COST_ABS, NORM_NONE)
    for e in range(1, rs.size):
        _, end, raw, _ = banded_open_end(cs, rs, 1, 1.0, 0.0, 20.0, no_band, e, e)
        assert end == e and raw == pytest.approx(full[e], abs=1e-9)
    # the open end picks the cheapest prefix in one pass
    _, end, raw, _ = banded_open_end(cs, rs, 1, 1.0, 0.0, 20.0, no_band, 1, rs.size - 1)
    assert end == 1 + int(np.argmin(full[1:])) and raw == pytest.approx(full[1:].min(), abs=1e-9)


def test_segment_cost_removes_the_discretisation_error_of_differently_sampled_sequences():
    # a query sampled between the reference's samples: the point cost sees up to half a sample of slope at
    # every cell, the piecewise-linear cost only the cells a path must visit between two query points
    rs = np.sin(np.linspace(0, 1.4, 60)) * 40
    q = np.interp(np.linspace(0, 30.3, 25), np.arange(60), rs)
    cs = np.concatenate([np.full(3, q[0]), q])
    rs_ext = np.concatenate([np.full(3, rs[0]), rs])
    c, end, _, frac = banded_open_end(cs, rs_ext, 3, 1.0, 0.0, 31.3, Band(3.0, 0.1, 1.0, COST_SEGMENT, NORM_PATH),
                                      3, rs_ext.size - 1)
    c_abs, _, _, _ = banded_open_end(cs, rs_ext, 3, 1.0, 0.0, 31.3, Band(3.0, 0.1, 1.0, COST_ABS, NORM_PATH), 3,
                                     rs_ext.size - 1)
    assert c < 0.25 * c_abs
    # the end plus its fraction lands on the query's last sample position (30.3) to a tenth of a sample
    assert abs(end - 3 + frac - 30.3) < 0.1


@pytest.mark.parametrize("seed", range(4))
def test_abandoned_pass_gives_no_match_only_when_it_cannot_beat_the_bound(seed):
    # the coarse window scan's lower bound: a pass told to give up at a level above its own cost finishes
    # with exactly the full pass's result; one whose every cell costs more than the level reports no match
    rng = np.random.default_rng(300 + seed)
    l1, n, m = 4, int(rng.integers(5, 30)), int(rng.integers(20, 60))
    cs = np.cumsum(rng.normal(0.5, 1, l1 + n))
    rs = np.cumsum(rng.normal(0.5, 1, l1 + m))
    nm = rng.uniform(1, m)
    band = Band(2.0, 0.05, 1.0, COST_SEGMENT, NORM_PATH)
    full = banded_open_end(cs, rs, l1, 1.0, 0.0, nm, band, l1, rs.size - 1)
    work = make_work(1, rs.size)
    one = np.ones(1), np.zeros(1)
    assert banded_open_end_lanes(cs, rs, l1, *one, 1, nm, band, l1, rs.size - 1, full.cost * 1.0001, work) == full
    # every local cost >= 100 deg - the references' spread: the first row's minimum already exceeds 1 deg
    # per cell of the longest path
    far = cs + 100.0 + np.ptp(rs)
    cut = banded_open_end_lanes(far, rs, l1, *one, 1, nm, band, l1, rs.size - 1, 1.0, work)
    assert cut.end == -1 and cut.cost == np.inf and work.res[0, 1] == -1


def test_band_cells_counts_every_cell_inside_the_band():
    # the benchmark's unit (ns per visited cell): the band of the tslearn comparison's dense matrix, counted
    rng = np.random.default_rng(7)
    l1, n, m = 10, 50, 100
    cs, rs = rng.normal(0, 1, l1 + n), rng.normal(0, 1, l1 + m)
    for nm in (1.0, 30.0, 60.0, 100.0):
        dense = _band_matrix(cs, rs, l1, 1.0, 0.0, nm, 2.0, 0.05, 1.0, COST_SEGMENT)
        assert band_cells(l1 + n, l1 + m, l1, nm, 2.0, 0.05) == int(np.isfinite(dense).sum())
