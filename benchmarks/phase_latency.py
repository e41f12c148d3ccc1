"""Per-update latency of the progress estimators at 150 Hz, the DTW kernel's speed per cell, and tslearn.

Everything below is printed by one run (``python benchmarks/phase_latency.py``), with a fresh numba cache
directory (so the code measured is the code in the tree, compiled now) unless ``--warm-cache``:

1. **Estimators**: the default test trials (``obstacle_phase.pipeline.default_data()``: synthetic, segmented,
   m = 100) interpolated onto a 150 Hz clock and streamed through every progress method the tree offers
   (``paper``: :class:`obstacle_phase.phase.PhaseEstimator`; any other method of
   ``obstacle_phase.phase.make_estimator`` / ``PhaseConfig.method``, side by side): per-update wall-clock and
   thread CPU time of the in-swing updates (p50 / p99) and of all updates, and DTW passes per update. Wall
   clock includes every preemption by other processes; the thread CPU time is the estimator's own work.
2. **Accuracy**: the heuristic search's progress RMSE beside the exhaustive grid's, on the same trials.
3. **Kernel**: nanoseconds per visited band cell of the DTW kernels (one lane, four lanes fused, and the
   lane-parallel SIMD kernel with one lane, four lanes at one window and four at the start points' windows, its
   cells counted per lane) on the estimator's own inputs (CS', RS' and n' of in-swing updates), beside a
   minimal full DTW (the textbook recursion on a full accumulated matrix, as tslearn computes it: absolute
   cost, no band, no transform, no path length) on the same sequences, timed back to back in this process; the ratio is the kernel's overhead per cell over the
   minimum. Thread CPU time, median of several repeats.
4. **tslearn, naive twin**: interpreted-Python search (the search's Python source, re-bound) with one full
   tslearn DTW (``dtw_path_from_metric`` on the banded local-cost matrix) per candidate END: it measures
   interpretation plus an O(m) algorithm, not tslearn itself. Default configuration; results checked equal.
5. **tslearn, fair**: the same interpreted search with one ``tslearn.metrics.dtw_accumulated_matrix`` call per
   candidate, whose mask is the candidate's band (a Sakoe-Chiba band of the kernel's half width around the
   window's line) and whose last row gives every prefix end at once, as a user would write the method with
   tslearn. tslearn's DTW has the squared point cost and no soft band or path length, so this comparison runs
   both sides with ``local_cost="squared"``, ``warp_penalty_deg=0``, ``normalisation="sum"``: the same
   candidates, and the progress of every update checked equal to the compiled estimator's.

The last line is exactly ``phase_latency p50_us=<x> p99_us=<y> tslearn_p99_us=<z> speedup_p99=<z/y>``:
in-swing wall-clock of the default estimator, and the FAIR tslearn comparison (its p99 over the compiled
estimator's p99 in the same configuration on the same trials).

``--estimators-only`` prints section 1 alone through the public API (so it runs on older trees too: the
before/after figures); with ``--min-of N`` also each in-swing update's fastest thread CPU time over N streams.
``--check`` (~10 s, for CI) runs section 3 only and exits 1 when any kernel's ns per WALKED cell exceeds
``--check-ratio`` (6) times the minimal kernel's: a ratio measured in one process, so it holds across
machines; it catches a kernel that does per-cell work it should not (a75296f's reference counting: 10-18x the
minimal kernel; the real kernels 1.8-4.3x on two CPU models). The lane-parallel kernel walks each cell once
for all its live lanes (one vector of ``LANES``), so its guard counts the walked cells, the widest lane's band
(an upper bound of the ratio where the lanes' windows differ), while the printed ns/cell count each lane's own
band cells, the useful work.

Latencies are wall-clock on a shared machine: pin to one core (``taskset -c 1``) and re-run when it is quiet
before quoting absolute figures; the ratios are robust to load.
"""

from __future__ import annotations

import argparse
import atexit
import functools
import importlib
import os
import shutil
import sys
import tempfile
import time
import types

import numpy as np


def _fresh_numba_cache() -> str:
    """Point numba at a new, empty cache directory (before it is imported); removed at exit."""
    d = tempfile.mkdtemp(prefix="phase_latency_numba_")
    os.environ["NUMBA_CACHE_DIR"] = d
    atexit.register(shutil.rmtree, d, True)
    return d


def load_trials(rate_hz: float = 150.0):
    """Default test trials as (trial_id, ref_thigh, ref_knee, t_s, thigh_deg, true_progress)."""
    from obstacle_phase.pipeline import default_data
    from obstacle_phase.segmentation import swing_stream

    ds, seg, ang = default_data()
    index = {tid: i for i, tid in enumerate(ds.trial_id)}
    out = []
    for _, row in seg[seg["split"] == "test"].iterrows():
        sw = swing_stream(ang, row)
        t = np.arange(sw.t_s[0], sw.t_s[-1] + 1e-9, 1.0 / rate_hz)
        y = np.interp(t, sw.t_s, sw.thigh_deg)
        p = np.clip((t - sw.onset_t_s) / (sw.end_t_s - sw.onset_t_s), 0.0, 1.0)
        i = index[row["trial_id"]]
        out.append((str(row["trial_id"]), ds.thigh_deg[i].astype(float), ds.knee_deg[i].astype(float), t, y, p))
    return out


def pct(x, q):
    return float(np.percentile(x, q))


# ----------------------------------------------------------------------------------- 1. the estimators
def estimator_factories():
    """name -> factory(ref_thigh, ref_knee, **config overrides): every progress method the tree offers.

    ``paper`` is :class:`PhaseEstimator`; with ``obstacle_phase.phase.make_estimator`` (``PhaseConfig.method``)
    every other method it accepts is one more entry, printed side by side."""
    from obstacle_phase import phase
    from obstacle_phase.phase import PhaseConfig, PhaseEstimator

    out = {"paper": lambda rt, rk, **kw: PhaseEstimator(reference_thigh_deg=rt, reference_knee_deg=rk,
                                                        config=PhaseConfig(**kw))}
    make_any = getattr(phase, "make_estimator", None)

    def make(rt, rk, cfg):  # keyword-only since eaf2af0; positional on older trees (before/after figures)
        try:
            return make_any(reference_thigh_deg=rt, reference_knee_deg=rk, config=cfg)
        except TypeError:
            return make_any(rt, rk, cfg)

    if make_any is not None and "method" in PhaseConfig.__dataclass_fields__:
        for name in ("tracker",):
            try:
                make(np.linspace(0, 40, 20), np.linspace(0, 40, 20), PhaseConfig(method=name))
            except Exception as exc:  # noqa: BLE001 - a method the tree does not offer (yet): said, not measured
                print(f"method {name}: not measured ({type(exc).__name__}: {exc})")
                continue
            out[name] = lambda rt, rk, _n=name, **kw: make(rt, rk, PhaseConfig(method=_n, **kw))
    return out


def stream(est, trials, repeats=1):
    """Per-update wall and thread-CPU microseconds, in-swing mask, passes and progress error (every update)."""
    wall, cpu, swing, passes, err = [], [], [], [], []
    pc, tc = time.perf_counter_ns, time.thread_time_ns
    for _ in range(repeats):
        for _tid, _rt, _rk, t, y, p in trials:
            est.reset()
            for a, b, q in zip(t.tolist(), y.tolist(), p.tolist()):
                c0 = tc()
                w0 = pc()
                e = est.update(a, b)
                w1 = pc()
                c1 = tc()
                wall.append(w1 - w0)
                cpu.append(c1 - c0)
                swing.append(e.onset)
                passes.append(getattr(e, "evaluations", 0))
                err.append(e.progress - q)
    return (np.array(wall) / 1e3, np.array(cpu) / 1e3, np.array(swing, bool), np.array(passes),
            np.array(err))


def measure_estimators(trials, factories, repeats):
    """Print one line per method; return {name: (in-swing wall us, in-swing cpu us, progress errors)}."""
    res = {}
    print(f"{'method':<10} {'in-swing wall p50/p99 us':>25} {'thread CPU p50/p99 us':>22} "
          f"{'all updates wall p50/p99 us':>28} {'DTW passes p50/p99':>19} {'RMSE %':>7}")
    for name, make in factories.items():
        ests = [make(rt, rk) for _tid, rt, rk, *_ in trials]
        cols = [[] for _ in range(5)]
        for _ in range(repeats):
            for e, tr in zip(ests, trials):
                for c, v in zip(cols, stream(e, [tr])):
                    c.append(v)
        wall, cpu, sw, ps, err = (np.concatenate(c) for c in cols)
        err = err[: err.size // repeats]
        print(f"{name:<10} {pct(wall[sw], 50):>12.1f} / {pct(wall[sw], 99):<10.1f} "
              f"{pct(cpu[sw], 50):>9.1f} / {pct(cpu[sw], 99):<10.1f} {pct(wall, 50):>13.1f} / {pct(wall, 99):<12.1f} "
              f"{pct(ps[sw], 50):>8.0f} / {pct(ps[sw], 99):<8.0f} {100 * np.sqrt(np.mean(err ** 2)):>7.2f}")
        res[name] = (wall[sw], cpu[sw], err)
    print(f"  ({int(sw.sum())} in-swing updates of {sw.size} per method; repeats={repeats})")
    kernel_calls(trials)
    return res


def kernel_calls(trials):
    """Print the paper estimator's DTW kernel calls and lanes computed per in-swing update (its search's
    ``Match.sweeps`` / ``Match.lanes_computed``, beside ``evaluations``: the passes of the search run one candidate
    after another); silent on a tree whose search does not report them."""
    from obstacle_phase.phase import PhaseConfig, PhaseEstimator

    try:
        from obstacle_phase.phase.search import Match
    except ImportError:  # an older tree
        return
    if "sweeps" not in Match._fields:
        return
    i_lanes, i_calls = Match._fields.index("lanes_computed"), Match._fields.index("sweeps")
    lanes, calls = [], []
    for _tid, rt, rk, t, y, _p in trials:
        est = PhaseEstimator(reference_thigh_deg=rt, reference_knee_deg=rk, config=PhaseConfig())
        for a, b in zip(t.tolist(), y.tolist()):
            e = est.update(a, b)
            if e.onset and e.valid and e.reason == "":
                lanes.append(est._out[i_lanes])
                calls.append(est._out[i_calls])
    print(f"  paper: DTW kernel calls per in-swing update p50 {pct(calls, 50):.0f} / p99 {pct(calls, 99):.0f}, "
          f"lanes computed mean {np.mean(lanes):.2f} (speculative ones included)")


# -------------------------------------------------------------------------------------- 3. the kernel
@functools.lru_cache(maxsize=1)
def _compile_drivers():
    """The timing drivers (compiled here, not cached): ``reps`` calls in a loop inside compiled code, so the
    figure is the kernel's own time without the Python-to-numba call."""
    import numba as nb

    @nb.njit(nogil=True)
    def minimal_dtw(x, y, d):
        # the textbook recursion on the full accumulated matrix (an infinite border row and column), absolute
        # cost, no band, no path length, no transform: what every DTW library computes per cell
        n = x.shape[0]
        m = y.shape[0]
        for i in range(n):
            xi = x[i]
            for j in range(m):
                d[i + 1, j + 1] = abs(xi - y[j]) + min(d[i, j + 1], d[i + 1, j], d[i, j])
        return d[n, m]

    @nb.njit(nogil=True)
    def drive_minimal(reps, cs, rs, d):
        d[:, :] = np.inf
        d[0, 0] = 0.0
        s = 0.0
        for _ in range(reps):
            for k in range(len(cs)):
                s += minimal_dtw(cs[k], rs[k], d)
        return s

    @nb.njit(nogil=True)
    def drive_kernel(kernel, reps, cs, rs, nms, l1, n_lanes, sy, ty, band, work):
        s = 0.0
        for _ in range(reps):
            for k in range(len(cs)):
                e = rs[k].shape[0] - 1
                if n_lanes == 1:  # one lane as the search calls it: the lane count a compile-time constant
                    r = kernel(cs[k], rs[k], l1, sy, ty, 1, nms[k], band, l1, e, np.inf, work)
                else:
                    r = kernel(cs[k], rs[k], l1, sy, ty, n_lanes, nms[k], band, l1, e, np.inf, work)
                s += r.cost
        return s

    @nb.njit(nogil=True)
    def drive_simd(kernel, reps, cs, rs, nms, spread, l1, n_lanes, sy, ty, band, work, lane_nm):
        # the lane-parallel kernel: lane q's window nms[k] + spread[q] (spread 0: one window, as the compass)
        s = 0.0
        m = rs[0].shape[0] - l1
        for _ in range(reps):
            for k in range(len(cs)):
                e = rs[k].shape[0] - 1
                for q in range(lane_nm.shape[0]):
                    lane_nm[q] = min(max(nms[k] + spread[q], 1.0), float(m))
                s += kernel(cs[k], rs[k], l1, sy, ty, lane_nm, n_lanes, band, l1, e, np.inf, work).cost
        return s

    return drive_minimal, drive_kernel, drive_simd


def kernel_inputs(trials, n_inputs=6):
    """(CS', RS', n') as the search sees them at ``n_inputs`` points of the first trial's swing (15-90 %): CS the
    thigh since onset resampled by time to n points, RS the reference, both behind a flat extension of l1, n'
    the matched span at that progress. Built in NumPy (no estimator: ``--check`` compiles the kernel only)."""
    from obstacle_phase.phase import PhaseConfig

    cfg = PhaseConfig()
    l1, n = int(cfg.l1), int(cfg.n)
    _tid, rt, _rk, t, y, p = trials[0]
    m = rt.size
    onset = int(np.argmax(p > 0.0)) - 1
    rs = np.concatenate([np.full(l1, rt[0]), rt])
    out = []
    for f in np.linspace(0.15, 0.9, n_inputs):
        k = int(np.argmax(p >= f))
        tq = np.linspace(t[onset], t[k], n)
        cs = np.concatenate([np.full(l1, y[onset]), np.interp(tq, t[onset: k + 1], y[onset: k + 1])])
        out.append((cs, rs, 1.0 + f * (m - 1.0)))
    return out


def measure_kernels(trials, samples=9, target_s=0.004, extra=None, quiet=False):
    """ns per visited cell of each kernel and of the minimal full DTW, timed back to back; returns
    {name: (median ns per useful cell, its median ratio to the minimal kernel, the median ratio per walked
    cell)}: the two ratios differ for the lane-parallel kernel with several live lanes only (one walked cell
    serves them all; counted as the widest lane's band, so the walked-cell ratio is an upper bound where the
    lanes' windows differ).

    ``extra``: {name: kernel} with :func:`obstacle_phase.phase.dtw.banded_open_end_lanes`'s signature, timed like
    the real one (one lane); the check's own test passes a deliberately slow kernel through it."""
    from obstacle_phase.phase import PhaseConfig
    from obstacle_phase.phase.dtw import (
        COST_SEGMENT,
        LANES,
        NORM_PATH,
        Band,
        band_cells,
        banded_open_end_lanes,
        banded_open_end_simd,
        make_simd_work,
        make_work,
    )

    cfg = PhaseConfig()
    drive_minimal, drive_kernel, drive_simd = _compile_drivers()
    from numba.typed import List

    inputs = kernel_inputs(trials)
    cs = List([c for c, _, _ in inputs])
    rs = List([r for _, r, _ in inputs])
    nms = np.array([nm for _, _, nm in inputs])
    l1 = int(cfg.l1)
    band = Band(float(cfg.band_min_samples), float(cfg.band_fraction), float(cfg.warp_penalty_deg), COST_SEGMENT,
                NORM_PATH)
    m_cols = rs[0].size
    full_cells = sum(c.size * r.size for c, r in zip(cs, rs))
    cells = sum(int(band_cells(c.size, r.size, l1, nm, band.band_min_samples, band.band_fraction))
                for c, r, nm in zip(cs, rs, nms))
    sy = np.array([1.0, 1.04, 0.96, 1.0])
    ty = np.array([0.0, 0.0, 0.0, 1.5])
    full = np.empty((cs[0].size + 1, m_cols + 1))
    kernels = {"banded, 1 lane": (banded_open_end_lanes, 1), "banded, 4 lanes": (banded_open_end_lanes, 4)}
    for name, k in (extra or {}).items():
        kernels[name] = (k, 1)
    work = make_work(4, m_cols)
    # compile and size each timing sample to ~target_s
    drive_minimal(1, cs, rs, full)
    clock = time.thread_time_ns

    def reps_for(f):
        t0 = clock()
        f(3)
        per = max((clock() - t0) / 3, 1.0)
        return max(1, int(target_s * 1e9 / per))

    runs = {"minimal full DTW": (lambda r: drive_minimal(r, cs, rs, full), full_cells)}
    walked = {"minimal full DTW": full_cells}
    for name, (k, lanes) in kernels.items():
        drive_kernel(k, 1, cs, rs, nms, l1, lanes, sy, ty, band, work)
        runs[name] = ((lambda r, _k=k, _l=lanes: drive_kernel(_k, r, cs, rs, nms, l1, _l, sy, ty, band, work)),
                      cells * lanes)
        walked[name] = cells * lanes
    # the lane-parallel kernel (the search's sweeps): one lane; four lanes at one window (the compass
    # directions); four lanes at the start points' windows (n', n' -+ 4, n' + 10, one transform). Cells: the
    # lanes' own band cells (useful work), not the union the kernel walks
    swork = make_simd_work(m_cols)
    lane_nm = np.empty(LANES)
    m = m_cols - l1
    probe = float(cfg.sx_probe_samples)
    starts = np.array([0.0, -probe, probe, 2.5 * probe])
    for name, lanes, spread, sy_l in (("simd, 1 lane", 1, np.zeros(LANES), sy), ("simd, 4 lanes", 4, np.zeros(LANES), sy),
                                      ("simd, 4 windows", 4, starts, np.ones(LANES))):
        per_lane = [[int(band_cells(c.size, r.size, l1, min(max(nm + d, 1.0), float(m)), band.band_min_samples,
                                    band.band_fraction)) for d in spread[:lanes]] for c, r, nm in zip(cs, rs, nms)]
        lane_cells = sum(sum(v) for v in per_lane)
        walked[name] = sum(max(v) for v in per_lane)

        def run(r, _l=lanes, _d=spread, _s=sy_l):
            return drive_simd(banded_open_end_simd, r, cs, rs, nms, _d, l1, _l, _s, ty, band, swork, lane_nm)

        run(1)
        runs[name] = (run, lane_cells)
    reps = {name: reps_for(f) for name, (f, _c) in runs.items()}
    ns = {name: [] for name in runs}
    for _ in range(samples):  # interleaved: every sample of every kernel under the same load
        for name, (f, c) in runs.items():
            t0 = clock()
            f(reps[name])
            ns[name].append((clock() - t0) / (reps[name] * c))
    base = np.array(ns["minimal full DTW"])
    out = {}
    for name, v in ns.items():
        v = np.array(v)
        useful = runs[name][1]
        out[name] = (float(np.median(v)), float(np.median(v / base)),
                     float(np.median(v * useful / walked[name] / base)))
    if not quiet:
        print(f"kernel ns per visited cell (thread CPU, median of {samples}; {len(inputs)} in-swing inputs of "
              f"trial {trials[0][0]}, n' {nms.min():.0f}-{nms.max():.0f}, {cells} band cells per lane, "
              f"{full_cells} full cells):")
        for name, (v, r, rc) in out.items():
            # only where the walked cells are not the useful ones (several live SIMD lanes): the counts decide,
            # not the two ratios, which may differ by rounding where the counts are equal
            extra_txt = f"   per walked cell {rc:5.2f}" if walked[name] != runs[name][1] else ""
            print(f"  {name:<22} {v:6.2f} ns/cell   ratio to minimal {r:5.2f}{extra_txt}")
    return out


# ------------------------------------------------------------------------------------- 4./5. tslearn
def _band_rows(n_rows, m_cols, l1, n_matched, band):
    """(lo, hi) arrays of every row of the kernel's band, in NumPy (as a tslearn user would build the mask),
    and the band's slope (the fair twin's results are checked equal to the kernel's, update by update)."""
    from obstacle_phase.phase.dtw import band_geometry

    slope, h, _hi0, _ = band_geometry(n_rows, m_cols, l1, n_matched, band.band_min_samples, band.band_fraction)
    i = np.arange(n_rows)
    centre = np.where(i < l1, i.astype(float), l1 + (i - l1) * slope)
    lo = np.maximum.accumulate(np.maximum(np.floor(centre - h), 0.0).astype(np.int64))
    lo[0] = 0
    lo = np.maximum.accumulate(lo)
    hi = np.minimum(np.ceil(centre + h).astype(np.int64), m_cols - 1)
    return lo, hi, slope


def _naive_pass(cs, rs, l1, s_y, t_y, n_matched, band, end_lo, end_hi):
    """One pass, the obvious way with tslearn: the banded local-cost matrix in NumPy, then one full
    ``dtw_path_from_metric(..., metric="precomputed")`` per admissible END."""
    from tslearn.metrics import dtw_path_from_metric

    from obstacle_phase.phase.dtw import (
        COST_SEGMENT,
        COST_SQUARED,
        NO_MATCH,
        NORM_NONE,
        NORM_PATH,
        PassResult,
    )

    _bmin, _bfrac, warp_penalty, cost_mode, norm = band
    n_rows, m_cols = cs.size, rs.size
    los, his, slope = _band_rows(n_rows, m_cols, l1, n_matched, band)
    f = s_y * (rs - t_y)
    d = np.full((n_rows, m_cols), np.inf)
    for i, (lo, hi) in enumerate(zip(los.tolist(), his.tolist())):
        if lo > hi:
            return NO_MATCH
        centre = float(i) if i < l1 else l1 + (i - l1) * slope
        j = np.arange(lo, hi + 1)
        if cost_mode == COST_SEGMENT:
            a = f[j]
            b = np.where(j + 1 < m_cols, f[np.minimum(j + 1, m_cols - 1)], a)
            lo_v, hi_v = np.minimum(a, b), np.maximum(a, b)
            c = np.where(cs[i] < lo_v, lo_v - cs[i], np.where(cs[i] > hi_v, cs[i] - hi_v, 0.0))
            off = np.abs(j + 0.5 - centre) - 0.5
        else:
            dv = cs[i] - f[j]
            c = dv * dv if cost_mode == COST_SQUARED else np.abs(dv)
            off = np.abs(j - centre) - 0.5
        d[i, lo: hi + 1] = c + warp_penalty * np.maximum(off, 0.0)
    plo = int(los[-1])
    best = (np.inf, -1, np.inf)
    for e in range(max(plo, end_lo), min(m_cols - 1, end_hi) + 1):
        if not np.isfinite(d[-1, e]):
            continue
        path, raw = dtw_path_from_metric(d[:, : e + 1], metric="precomputed")  # one full DTW per end
        v = raw / len(path) if norm == NORM_PATH else (raw if norm == NORM_NONE else raw / (n_rows + e + 1))
        if v < best[0]:
            best = (v, e, raw)
    frac = 0.0
    e = best[1]
    if cost_mode == COST_SEGMENT and 0 <= e < m_cols - 1 and f[e + 1] != f[e]:
        frac = float(np.clip((cs[-1] - f[e]) / (f[e + 1] - f[e]), 0.0, 1.0))
    return PassResult(best[0], e, best[2], frac)


def _fair_pass(cs, rs, l1, s_y, t_y, n_matched, band, end_lo, end_hi):
    """One pass with ONE ``tslearn.metrics.dtw_accumulated_matrix`` call: the candidate's band as the mask,
    every prefix end read off the last row (squared point cost, no soft band, sum normalisation only)."""
    from tslearn.metrics import dtw_accumulated_matrix

    from obstacle_phase.phase.dtw import COST_SQUARED, NO_MATCH, NORM_SUM, PassResult

    _bmin, _bfrac, warp_penalty, cost_mode, norm = band
    if cost_mode != COST_SQUARED or warp_penalty != 0.0 or norm != NORM_SUM:
        raise ValueError("the fair tslearn twin computes the squared cost, no warp penalty, sum normalisation")
    n_rows, m_cols = cs.size, rs.size
    lo, hi, _slope = _band_rows(n_rows, m_cols, l1, n_matched, band)
    if np.any(lo > hi):
        return NO_MATCH
    lo, hi = lo[:, None], hi[:, None]
    j = np.arange(m_cols)[None, :]
    mask = (j >= lo) & (j <= hi)
    acc = dtw_accumulated_matrix(cs, s_y * (rs - t_y), mask=mask)
    last = acc[-1]
    a, b = max(end_lo, int(lo[-1, 0])), min(end_hi, int(hi[-1, 0]))
    if a > b:
        return NO_MATCH
    e = np.arange(a, b + 1)
    v = last[a: b + 1] / (n_rows + e + 1)
    k = int(np.argmin(v))
    if not np.isfinite(v[k]):
        return NO_MATCH
    return PassResult(float(v[k]), int(e[k]), float(last[a + k]), 0.0)


def twin_search_functions(one_pass):
    """(heuristic_search, grid_search): the search module's Python source with every DTW pass ``one_pass``."""
    from obstacle_phase.phase import search

    env = dict(vars(search))

    def lanes(cs, rs, l1, s_y, t_y, n_lanes, n_matched, band, end_lo, end_hi, abandon_at, work):
        # no lower bound in the obvious implementation: full passes (the scan picks the same candidate)
        first = None
        for q in range(n_lanes):
            r = one_pass(cs, rs, l1, s_y[q], t_y[q], n_matched, band, end_lo, end_hi)
            work.res[q, :] = r
            first = r if first is None else first
        return first

    env["banded_open_end_lanes"] = lanes

    def simd(cs, rs, l1, s_y, t_y, n_matched, n_lanes, band, end_lo, end_hi, abandon_at, work):
        # the lane-parallel kernel's lanes, one pass each (each lane has its own window)
        first = None
        for q in range(work.res.shape[0]):
            r = (one_pass(cs, rs, l1, s_y[q], t_y[q], n_matched[q], band, end_lo, end_hi) if q < n_lanes
                 else (np.inf, -1, np.inf, 0.0))
            work.res[q, :] = r
            first = r if first is None else first
        return first

    env["banded_open_end_simd"] = simd

    def rebind(fn):
        py = fn.py_func
        return types.FunctionType(py.__code__, env, py.__name__, py.__defaults__, py.__closure__)

    for name in ("_one_pass", "_eval_tied", "_tie_continue", "_ties_lockstep", "_compass_lanes", "_first_passes", "_ty",
                 "_clip"):
        env[name] = rebind(getattr(search, name))
    return rebind(search.heuristic_search), rebind(search.grid_search)


def compare_twin(label, trials, one_pass, cfg_kw, repeats):
    """Stream ``trials`` through the compiled estimator and its twin (both with ``cfg_kw``); print and return
    (twin in-swing wall us, compiled in-swing wall us, max |progress difference|)."""
    from obstacle_phase.phase import PhaseConfig, PhaseEstimator

    heur, grid = twin_search_functions(one_pass)
    # compile tslearn's functions (and the kernel geometry) before timing, as the compiled estimator's
    # construction does for it
    from obstacle_phase.phase.dtw import Band
    from obstacle_phase.phase.estimator import _COST_CODES, _NORM_CODES

    c = PhaseConfig(**cfg_kw)
    band = Band(c.band_min_samples, c.band_fraction, c.warp_penalty_deg, _COST_CODES[c.local_cost],
                _NORM_CODES[c.normalisation])
    x = np.linspace(0.0, 40.0, c.l1 + c.n)
    one_pass(x, np.linspace(0.0, 60.0, c.l1 + 100), c.l1, 1.0, 0.0, 30.0, band, c.l1, c.l1 + 99)
    tw, co, diff = [], [], 0.0
    for tr in trials:
        twin = PhaseEstimator(reference_thigh_deg=tr[1], reference_knee_deg=tr[2],
                              config=PhaseConfig(**cfg_kw))
        twin._heuristic_search, twin._grid_search = heur, grid
        wall_t, _c, sw_t, _p, err_t = stream(twin, [tr])
        comp = PhaseEstimator(reference_thigh_deg=tr[1], reference_knee_deg=tr[2],
                              config=PhaseConfig(**cfg_kw))
        wall_c, _c, sw_c, _p, err_c = stream(comp, [tr], repeats=repeats)
        n = err_t.size
        diff = max(diff, float(np.max(np.abs(err_t - err_c[:n]))))
        tw.append(wall_t[sw_t])
        co.append(wall_c[sw_c])
    tw, co = np.concatenate(tw), np.concatenate(co)
    print(f"{label}: {len(trials)} trials, {tw.size} in-swing updates: twin p50={pct(tw, 50):.0f} us "
          f"p99={pct(tw, 99):.0f} us; compiled, same configuration and trials, p50={pct(co, 50):.1f} us "
          f"p99={pct(co, 99):.1f} us; speedup p50 {pct(tw, 50) / pct(co, 50):.0f}x p99 "
          f"{pct(tw, 99) / pct(co, 99):.0f}x; max |progress difference| twin vs compiled {diff:.2e}")
    return tw, co, diff


# ------------------------------------------------------------------------------------------- main
def check(trials, ratio_max, extra=None, samples=9):
    """The CI guard: ``(1, results)`` when any kernel's ns per walked cell is above ``ratio_max`` times the
    minimal kernel's, else ``(0, results)``; ``results`` as :func:`measure_kernels` returns them."""
    res = measure_kernels(trials, samples=samples, extra=extra)
    return verdict(res, ratio_max), res


def verdict(res, ratio_max):
    """1 (and a line naming every kernel above ``ratio_max``, quoted) or 0, from :func:`measure_kernels`'s
    results: the guard's rule, apart from the timing that feeds it."""
    bad = [name for name, (_v, _r, r_walked) in res.items() if r_walked > ratio_max]
    if bad:
        print(f"phase_latency --check FAILED: {', '.join(repr(b) for b in bad)} above {ratio_max:g}x the minimal "
              f"kernel's ns per walked cell")
        return 1
    print(f"phase_latency --check ok: every kernel within {ratio_max:g}x the minimal kernel's ns per walked cell")
    return 0


def _load_extra(specs):
    """``module_path.py:function`` -> {label: compiled kernel} (benchmark-internal: the check's test)."""
    out = {}
    for spec in specs or []:
        path, _, fn = spec.rpartition(":")
        name = os.path.splitext(os.path.basename(path))[0]
        sys.path.insert(0, os.path.dirname(os.path.abspath(path)))
        try:
            out[f"{name}.{fn}"] = getattr(importlib.import_module(name), fn)
        finally:
            sys.path.pop(0)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="times each trial is streamed (compiled estimators)")
    ap.add_argument("--tslearn-trials", type=int, default=2, help="trials streamed through the fair tslearn twin")
    ap.add_argument("--naive-trials", type=int, default=1, help="trials streamed through the naive tslearn twin")
    ap.add_argument("--warm-cache", action="store_true",
                    help="use numba's usual cache (default: a fresh cache directory, compiled now)")
    ap.add_argument("--check", action="store_true", help="kernel ratio guard only; exit 1 above --check-ratio")
    ap.add_argument("--check-ratio", type=float, default=6.0,
                    help="--check's limit on a kernel's ns per walked cell over the minimal DTW's (default 6)")
    ap.add_argument("--estimators-only", action="store_true",
                    help="section 1 only (public API only: runs on older trees too, for before/after figures)")
    ap.add_argument("--kernel-samples", type=int, default=9, help="repeats of the kernel timing (median)")
    ap.add_argument("--min-of", type=int, default=0, metavar="N",
                    help="with --estimators-only: also each in-swing update's fastest thread CPU time over N "
                         "streams of every trial (robust to other jobs' bursts on a loaded machine)")
    ap.add_argument("--extra-kernel", action="append", help=argparse.SUPPRESS)  # path.py:function (tests)
    args = ap.parse_args(argv)

    if not args.warm_cache:
        if "numba" in sys.modules:
            print("numba already imported: its cache directory is left as it is")
        else:
            print(f"numba cache: fresh directory {_fresh_numba_cache()} (everything compiles now)")
    if hasattr(os, "sched_setaffinity") and not os.environ.get("PHASE_LATENCY_NO_PIN"):
        try:  # one core, as the goal is stated (taskset -c N does the same from outside)
            cores = os.sched_getaffinity(0)
            if len(cores) > 1:
                os.sched_setaffinity(0, {max(cores)})
        except OSError:
            pass

    t0 = time.perf_counter()
    trials = load_trials()
    from obstacle_phase.phase import PhaseConfig, PhaseEstimator

    if args.check:
        rc, _res = check(trials, args.check_ratio, extra=_load_extra(args.extra_kernel), samples=args.kernel_samples)
        print(f"({time.perf_counter() - t0:.1f} s)")
        return rc

    cfg = PhaseConfig()
    print(f"phase_latency: {len(trials)} default test trials at 150 Hz, m={trials[0][1].size}, n={cfg.n}, "
          f"search={cfg.search}; cores {sorted(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else '?'}, "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs", flush=True)
    t1 = time.perf_counter()
    PhaseEstimator(reference_thigh_deg=trials[0][1], reference_knee_deg=trials[0][2],
                   config=cfg)  # the first construction compiles or loads the cache
    print(f"construction (compile or cache load + warm-up): {time.perf_counter() - t1:.1f} s")

    print("\n1. estimators, default configuration")
    est = measure_estimators(trials, estimator_factories(), args.repeats)
    if "tracker" in est:  # issue 11: the tracker's p99 stays under 1 % of the 150 Hz period
        goal_us, tp99 = 0.01 * 1e6 / 150.0, pct(est["tracker"][0], 99)
        print(f"tracker in-swing wall p99 {tp99:.1f} us: goal <= {goal_us:.0f} us "
              + ("met" if tp99 <= goal_us else f"NOT met, {tp99 - goal_us:.1f} us over"))
    if args.estimators_only:
        if args.min_of > 0:
            for name, make in estimator_factories().items():
                fastest, swing = [], []
                for tr in trials:
                    e = make(tr[1], tr[2])
                    runs = [stream(e, [tr]) for _ in range(args.min_of)]
                    fastest.append(np.min([r[1] for r in runs], axis=0))
                    swing.append(runs[0][2])
                f = np.concatenate(fastest)[np.concatenate(swing)]
                print(f"{name}: in-swing thread CPU, fastest of {args.min_of} streams per update: p50 "
                      f"{pct(f, 50):.1f} us, p99 {pct(f, 99):.1f} us")
        wall = est["paper"][0]
        print(f"phase_latency p50_us={pct(wall, 50):.1f} p99_us={pct(wall, 99):.1f} (estimators only)")
        return 0

    print("\n2. accuracy")
    g = [stream(PhaseEstimator(reference_thigh_deg=rt, reference_knee_deg=rk,
                               config=PhaseConfig(search="grid")), [(tid, rt, rk, t, y, p)])[4]
         for tid, rt, rk, t, y, p in trials]
    print(f"progress RMSE, reference = true trajectory: heuristic {100 * np.sqrt(np.mean(est['paper'][2] ** 2)):.2f} "
          f"% grid {100 * np.sqrt(np.mean(np.concatenate(g) ** 2)):.2f} % of the cycle")

    print("\n3. kernel")
    measure_kernels(trials, samples=args.kernel_samples, extra=_load_extra(args.extra_kernel))

    k = max(1, min(args.naive_trials, len(trials)))
    print("\n4. tslearn, naive twin (interpreted-Python search + one full tslearn DTW per candidate END; default "
          "configuration)")
    compare_twin("naive twin", trials[:k], _naive_pass, {}, args.repeats)
    print("\n5. tslearn, fair (the same interpreted search + ONE dtw_accumulated_matrix per candidate, band mask, "
          "every prefix end from its last row; both sides local_cost=squared, warp_penalty_deg=0, "
          "normalisation=sum)")
    fair_kw = {"local_cost": "squared", "warp_penalty_deg": 0.0, "normalisation": "sum"}
    k = max(1, min(args.tslearn_trials, len(trials)))
    tw, co, diff = compare_twin("fair twin", trials[:k], _fair_pass, fair_kw, args.repeats)
    if diff > 1e-9:
        print(f"WARNING: the fair twin's progress differs from the compiled estimator's by {diff:.2e}")

    wall = est["paper"][0]
    p50, p99 = pct(wall, 50), pct(wall, 99)
    z = pct(tw, 99)
    print(f"\n({time.perf_counter() - t0:.0f} s)")
    print(f"phase_latency p50_us={p50:.1f} p99_us={p99:.1f} tslearn_p99_us={z:.0f} "
          f"speedup_p99={z / pct(co, 99):.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
