"""The kernel guard of ``benchmarks/phase_latency.py --check``: its rule (a kernel above the limit per computed
cell fails, named), its cell count for the lane-parallel kernel, and the deliberately slow kernel it is run
against (an inlined per-cell helper taking arrays: numba reference-counts them once per cell) computing what the
real one computes, so that the benchmark's verdict on it is about speed alone."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from slow_dtw_kernel import slow_lanes

from obstacle_phase.phase.dtw import COST_SEGMENT, NORM_PATH, Band, banded_open_end, make_work

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("phase_latency", ROOT / "benchmarks" / "phase_latency.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_slow_kernel_computes_what_the_real_one_computes():
    # so that the guard's verdict is about speed alone
    rng = np.random.default_rng(11)
    l1, n, m = 10, 50, 100
    cs = np.cumsum(rng.normal(0.5, 1, l1 + n))
    rs = np.cumsum(rng.normal(0.5, 1, l1 + m))
    band = Band(2.0, 0.05, 1.0, COST_SEGMENT, NORM_PATH)
    for nm in (20.0, 60.0, 100.0):
        slow = slow_lanes(cs, rs, l1, np.ones(1), np.zeros(1), 1, nm, band, l1, rs.size - 1, np.inf,
                          make_work(1, rs.size))
        assert slow == banded_open_end(cs, rs, l1, 1.0, 0.0, nm, band, l1, rs.size - 1)


def test_the_guard_fails_on_a_kernel_above_the_limit_per_walked_cell_and_names_it(bench, capsys):
    # the guard's rule on given figures (the timing itself is the benchmark's, run by .ci/run: a timed
    # assertion here would fail on a loaded or different machine). The figures are a run's (ns/cell, ratio per
    # useful cell, ratio per walked cell): the slow kernel's 16x; four SIMD lanes at one window 0.86x per
    # useful cell, 3.4x per walked cell (one walked cell serves the four)
    res = {"minimal full DTW": (1.8, 1.0, 1.0), "banded, 1 lane": (4.2, 2.3, 2.3),
           "simd, 4 lanes": (1.5, 0.86, 3.44), "slow_dtw_kernel.slow_lanes": (29.5, 16.1, 16.1)}
    assert bench.verdict(res, 6.0) == 1
    out = capsys.readouterr().out
    assert "FAILED: 'slow_dtw_kernel.slow_lanes' above 6x" in out and "simd" not in out
    del res["slow_dtw_kernel.slow_lanes"]
    assert bench.verdict(res, 6.0) == 0
    assert "--check ok" in capsys.readouterr().out
    # the walked-cell ratio decides, not the useful-cell one, and the limit is inclusive
    assert bench.verdict(res, 3.44) == 0 and bench.verdict(res, 3.0) == 1
    assert "'simd, 4 lanes'" in capsys.readouterr().out


def test_the_guard_counts_a_simd_cell_once_for_all_its_lanes(bench):
    # one short sample of the real measurement: with four lanes at one window (one band) the walked-cell ratio
    # is four times the useful-cell one; with one lane, and for the banded kernels, the two are the same
    res = bench.measure_kernels(bench.load_trials(), samples=1, target_s=0.0005, quiet=True)
    _v, useful, walked = res["simd, 4 lanes"]
    assert walked == pytest.approx(4 * useful, rel=1e-9)
    for name in ("minimal full DTW", "banded, 1 lane", "banded, 4 lanes", "simd, 1 lane"):
        assert res[name][1] == pytest.approx(res[name][2], rel=1e-12)
