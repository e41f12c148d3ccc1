"""The lane-parallel DTW kernel (dtw.banded_open_end_simd): every lane bit for bit its own one-lane pass."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from obstacle_phase.phase.dtw import (
    COST_ABS,
    COST_SEGMENT,
    COST_SQUARED,
    LANES,
    NORM_NONE,
    NORM_PATH,
    NORM_SUM,
    Band,
    banded_open_end_lanes,
    banded_open_end_simd,
    make_simd_work,
    make_work,
)


def _one(cs, rs, l1, s_y, t_y, nm, band, end_lo, end_hi, abandon_at=np.inf):
    work = make_work(1, rs.size)
    r = banded_open_end_lanes(cs, rs, l1, np.full(1, s_y), np.full(1, t_y), 1, nm, band, end_lo, end_hi,
                              abandon_at, work)
    return (r.cost, float(r.end), r.raw, r.frac)


def _case(seed):
    rng = np.random.default_rng(700 + seed)
    l1, n, m = int(rng.integers(0, 12)), int(rng.integers(4, 60)), int(rng.integers(8, 110))
    if seed % 2:  # a short reference: the union of the bands spans it
        m = int(rng.integers(8, 16))
    cs = np.cumsum(rng.normal(0.5, 1, l1 + n))
    rs = np.cumsum(rng.normal(0.5, 1, l1 + m))
    s_y, t_y = rng.uniform(0.8, 1.25, LANES), rng.uniform(-3, 3, LANES)
    if seed % 3 == 0:  # the compass search's case: one window for every lane
        nm = np.full(LANES, rng.uniform(1, m))
    elif seed % 3 == 1:  # the start points': windows a few samples apart
        nm = np.clip(rng.uniform(1, m) + np.array([0.0, -4.0, 4.0, 10.0, 0.0, 1.0, -1.0, 2.0][:LANES]), 1, m)
    else:  # anywhere
        nm = rng.uniform(1, m, LANES)
    if seed % 4 == 3:  # bands that reach the reference's last column (the end of a swing)
        nm[: LANES // 2] = m
    band = (rng.uniform(1, 3), rng.uniform(0, 0.1), rng.uniform(0, 2))
    end_lo = l1 + int(rng.integers(0, 3))
    end_hi = int(rng.integers(end_lo, l1 + m))
    return rng, l1, cs, rs, s_y, t_y, nm, band, end_lo, end_hi


@pytest.mark.parametrize("mode", [COST_ABS, COST_SEGMENT, COST_SQUARED])
@pytest.mark.parametrize("norm", [NORM_PATH, NORM_SUM, NORM_NONE])
@pytest.mark.parametrize("seed", range(16))
def test_every_lane_is_bit_for_bit_its_own_one_lane_pass(mode, norm, seed):
    # each lane has its own transform AND its own window (so its own band); the kernel walks the union of the
    # bands, so a lane's cells outside its band must be exactly its sentinels for this to hold
    _rng, l1, cs, rs, s_y, t_y, nm, (bmin, bfrac, pen), end_lo, end_hi = _case(seed)
    band = Band(bmin, bfrac, pen, mode, norm)
    work = make_simd_work(rs.size)
    last = rs.size - 1
    # the search's end window, and single ends (the last column: where the bands of a swing's end meet the
    # buffers' end) so that a wrong cell anywhere in the last row shows
    for lo_e, hi_e in ((end_lo, end_hi), (last, last), (end_hi, end_hi)):
        for n_lanes in range(1, LANES + 1):
            first = banded_open_end_simd(cs, rs, l1, s_y, t_y, nm, n_lanes, band, lo_e, hi_e, np.inf, work)
            for q in range(LANES):
                got = tuple(work.res[q])
                if q < n_lanes:
                    assert got == _one(cs, rs, l1, s_y[q], t_y[q], nm[q], band, lo_e, hi_e), (n_lanes, q)
                else:  # lanes left off: no match
                    assert got == (np.inf, -1.0, np.inf, 0.0)
            assert tuple(first) == _one(cs, rs, l1, s_y[0], t_y[0], nm[0], band, lo_e, hi_e)


@pytest.mark.parametrize("mode", [COST_ABS, COST_SEGMENT, COST_SQUARED])
@pytest.mark.parametrize("seed", range(12))
def test_abandon_bound_cuts_only_when_no_lane_can_beat_it(mode, seed):
    # with the bound, a sweep either gives every lane's full result or (when no lane can fall below the bound)
    # no match for every lane; a bound above every lane's cost never cuts
    rng, l1, cs, rs, s_y, t_y, nm, (bmin, bfrac, pen), end_lo, end_hi = _case(seed)
    band = Band(bmin, bfrac, pen, mode, NORM_PATH)
    full = [_one(cs, rs, l1, s_y[q], t_y[q], nm[q], band, end_lo, end_hi) for q in range(LANES)]
    best = min(f[0] for f in full)
    work = make_simd_work(rs.size)
    above = banded_open_end_simd(cs, rs, l1, s_y, t_y, nm, LANES, band, end_lo, end_hi, best * 1.0001 + 1e-12,
                                 work)
    assert tuple(above) == full[0] and [tuple(r) for r in work.res] == full
    for bound in (best * rng.uniform(0.3, 1.0), best * 0.5):
        banded_open_end_simd(cs, rs, l1, s_y, t_y, nm, LANES, band, end_lo, end_hi, bound, work)
        got = [tuple(r) for r in work.res]
        if got != full:
            assert all(g == (np.inf, -1.0, np.inf, 0.0) for g in got)
            assert all(f[0] >= bound for f in full)  # the cut was exact: no lane could have beaten it
    # every local cost far above the bound: cut for every lane
    far = cs + 100.0 + np.ptp(rs)
    cut = banded_open_end_simd(far, rs, l1, s_y, t_y, nm, LANES, band, end_lo, end_hi, 1.0, work)
    assert cut.end == -1 and all(work.res[:, 1] == -1)


_VECTOR_IR_PROBE = """
import json
import numpy as np
from obstacle_phase.phase.dtw import COST_SEGMENT, LANES, NORM_PATH, Band, banded_open_end_simd, make_simd_work
cs, rs = np.linspace(0, 30, 40), np.linspace(0, 40, 80)
work = make_simd_work(rs.size)
band = Band(2.0, 0.05, 1.0, COST_SEGMENT, NORM_PATH)
banded_open_end_simd(cs, rs, 10, np.ones(LANES), np.zeros(LANES), np.full(LANES, 30.0), LANES, band, 10, 79,
                     np.inf, work)
# this call's signature: n_lanes a run-time int64 (numba also compiles the search's calls with a literal lane
# count, where LLVM drops the unused width)
sig = next(s for s in banded_open_end_simd.signatures if str(s[6]) == "int64")
ir = banded_open_end_simd.inspect_llvm(sig)
out = {}
for width in (4, LANES):  # the narrow form (passes of up to 4 lanes) and the full one
    vec = f"<{width} x double>"
    out[width] = [f"fadd {vec}" in ir, f"select <{width} x i1>" in ir,
                  any(f"fcmp {pred} {vec}" in ir for pred in ("ole", "oge", "olt", "ogt"))]
print(json.dumps({"bytes": len(ir), "checks": out}))
"""


def test_the_row_kernel_is_vector_code(tmp_path):
    # the point of the kernel: one vector operation per cell for every lane (numba would otherwise emit scalar
    # code: its SLP vectoriser is off), visible in the optimised LLVM IR. numba gives no IR for a function it
    # loaded from its on-disk cache (an empty module and a warning), so the kernel is compiled in a child
    # process with a cache directory of its own
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    run = subprocess.run([sys.executable, "-c", _VECTOR_IR_PROBE], env=env, capture_output=True, text=True,
                         timeout=600, check=False)
    assert run.returncode == 0, run.stderr[-2000:]
    got = json.loads(run.stdout.strip().splitlines()[-1])
    assert got["bytes"] > 10_000  # a compiled module, not the cached function's empty one
    for width, (fadd, select, fcmp) in got["checks"].items():
        assert fadd and select and fcmp, (width, got["checks"])
