"""Gait-progress estimation on real obstacle crossings: the Xu 2025 swings and the Awinda laps.

Xu 2025 (``obstacle_phase.datasets.xu.load_xu_swings``): each crossing trial of heights ``real.heights_mm``
is one gait cycle of 101 time-normalised points (heel strike to heel strike) of the crossing limb's hip, knee
and ankle angles. The experiment streams it the way the paper's simulation (section IV) streams a trial:

- **Clock.** The curves carry no absolute time, so each trial gets a cycle duration drawn uniformly from
  ``[real.cycle_duration_s_min, real.cycle_duration_s_max]`` (1.1-1.6 s by default, the range and its
  sources in :class:`obstacle_phase.sim.config.RealConfig`) from ``stage_rng(seed, "real", "cycle", key)``.
  Point ``i`` of the cycle lies at ``i / 100`` of it; a cubic spline through the 101 points gives the signal
  between them (a linear interpolation would put a kink at every point, which the estimator's DTW sees at
  150 Hz where a 1.3 s cycle has only 77 points per second).
- **Stream.** The thigh stream is the crossing limb's **hip angle** (Helen Hayes model: the thigh relative
  to the pelvis, not to the vertical; the pelvis tilt the paper's IMU thigh angle would include is absent)
  from heel strike, so the estimator sees the whole preceding stance and must find the swing onset itself,
  to the swing's end. It is sampled (phase 0: sample 0 at heel strike) at each rate of ``real.rates_hz``
  with each noise level of ``real.rate_sigmas_deg``, and at ``real.noise_rate_hz`` with each level of
  ``real.sigmas_deg`` (:func:`conditions`); the Gaussian noise comes from ``stage_rng(seed, "real", "noise",
  sigma, noise seed, key)``, ``real.seeds_per_level`` draws. Each stream goes through
  :func:`obstacle_phase.sim.streaming.simulate_stream` (latency as in ``rate_sim``: ``real.latency_mode``).
- **Truth.** Progress = elapsed share of the swing from the hip minimum (``swing_start_idx``) to the knee
  minimum (``swing_end_idx``), both on the trial's clock.
- **References.** ``loo_mean``: the leave-one-out mean swing (thigh and knee, ``real.reference_length`` points
  from hip minimum to knee minimum) of the other trials of the same subject, limb and height (a good
  predictor: what a network could at best learn of that person). ``loo_perturbed``: that mean perturbed the
  way a network errs, one draw per trial and joint: amplitude factor ``N(1, perturb_amplitude_sd)`` about the
  start value, offset ``N(0, perturb_offset_sd_deg)`` deg, and a timing warp ``u + d sin(pi u)`` with
  ``d ~ N(0, perturb_timing_sd)`` (the peak moves by about ``d`` of the swing; ends kept). The sizes are set
  so that the perturbed reference's normalised RMSE against the true swing comes near the paper's network
  errors (thigh 8.71 %, knee 6.78 %); the table reports what each reference kind reaches.
- **Baselines' knowledge.** The time-based and phase-portrait baselines need an expected swing duration:
  the leave-one-out mean swing share of the group times the middle of the cycle-duration range (what a
  controller would know of that person at that height, without the trial's own duration).

Which trials stream: ``real.trials_per_group`` per (subject, limb, height), drawn with the seed
(``stage_rng(seed, "real", "select", group)``); every trial of the group enters the others' references.
Subjects ``real.held_out_subjects`` (AB07, AB08) are reported as their own split, ``held_out``; ``tuning`` is
the rest and ``all`` the union.

Awinda laps (:func:`awinda_cases`): crossing strides are found in the 40 Hz thigh angle of each leg (a thigh
peak above ``real.awinda_thigh_peak_min_deg``, where level walking peaks at 20-40 deg), each with its
preceding stance; the leg whose crossing peak comes first in a crossing pair leads. The methods get the raw
40 Hz samples (real sensor noise, no added noise); the reference is the leave-one-out mean of the other
crossings of the same leg and role.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.rng import stage_rng
from obstacle_phase.segmentation import Swing
from obstacle_phase.sim.levels import sigma_key
from obstacle_phase.sim.metrics import pooled_rmse, score_stream
from obstacle_phase.sim.streaming import (
    SampledStream,
    add_thigh_noise,
    resample_swing,
    simulate_stream,
    warm_up,
)
from obstacle_phase.swings import AwindaCrossing, detect_awinda_crossings

#: keys of a per-stream row of the real-crossing table, then the scores
TRIAL_KEYS = ["key", "subject", "limb", "leg", "trial", "height_mm", "role", "pass", "split", "rate_hz",
              "sigma_deg", "seed", "reference", "reference_pool", "n_reference", "method"]
SCORE_COLUMNS = ["progress_rmse", "progress_max_error", "accuracy", "knee_rmse_deg", "n_updates", "n_skipped",
                 "ref_thigh_nrmse_pct", "ref_knee_nrmse_pct", "cycle_duration_s", "swing_duration_s", "peak_t_s",
                 "thigh_peak_deg", "knee_peak_deg"]
SPLITS = ("all", "tuning", "held_out")
#: sampling of the spline-interpolated clocked curve the streams are resampled from, Hz
FINE_RATE_HZ = 1000.0


@dataclass
class StreamCase:
    """One swing ready to stream: its clocked signals, a reference, and what the baselines know.

    ``swing``: native samples from the stream's first sample (heel strike) to the swing's end with the onset
    and end times; ``thigh_ref_deg`` / ``knee_ref_deg`` (L,) the reference over the swing;
    ``expected_swing_s`` the expected swing duration (time-based and phase-portrait baselines);
    ``info``: the table's key columns of this case (subject, limb, trial, height_mm, role, split, reference,
    ...). ``stream``, when given, is streamed as is (the raw Awinda samples) instead of resampling ``swing``.
    """

    swing: Swing
    thigh_ref_deg: np.ndarray
    knee_ref_deg: np.ndarray
    expected_swing_s: float
    info: dict
    stream: SampledStream | None = None


# --------------------------------------------------------------------------- Xu swings: selection, clock, refs


def _check_swings(df: pd.DataFrame) -> None:
    need = ["subject", "limb", "trial", "height_mm", "hip_deg", "knee_deg", "swing_start_idx", "swing_end_idx"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise DataError(f"Xu swings: column(s) {missing} missing (expected the table of load_xu_swings)")


def split_of(subject: str, held_out: Iterable[str]) -> str:
    return "held_out" if str(subject) in set(held_out) else "tuning"


def swing_curve(values: np.ndarray, start_idx: int, end_idx: int, length: int) -> np.ndarray:
    """``values`` (101 points of the cycle) over the swing ``start_idx..end_idx`` as ``length`` points.

    A cubic spline through the cycle's points is evaluated at ``length`` evenly spaced positions from the
    start to the end index (the same interpolation as the streams, so a reference equal to a trial's own
    swing matches its stream exactly).
    """
    from scipy.interpolate import CubicSpline

    v = np.asarray(values, dtype=float)
    pos = np.linspace(float(start_idx), float(end_idx), int(length))
    return CubicSpline(np.arange(v.size, dtype=float), v)(pos)


def select_trials(df: pd.DataFrame, cfg, seed: int) -> pd.DataFrame:
    """The rows that stream: ``cfg.trials_per_group`` per (subject, limb, height) of ``cfg.heights_mm``,
    drawn with the seed among groups holding at least two trials (the leave-one-out reference needs one
    other). Sorted by subject, limb, height, trial."""
    _check_swings(df)
    d = df[df["height_mm"].isin(list(cfg.heights_mm))]
    picked = []
    for (subject, limb, height), g in d.groupby(["subject", "limb", "height_mm"], sort=True):
        if len(g) < 2:
            continue
        rng = stage_rng(seed, "real", "select", f"{subject}_{limb}_{int(height)}")
        k = min(int(cfg.trials_per_group), len(g))
        picked.append(g.iloc[np.sort(rng.choice(len(g), size=k, replace=False))])
    if not picked:
        raise DataError(f"Xu swings: no (subject, limb, height) group of heights {list(cfg.heights_mm)} mm "
                        "holds two trials or more")
    return pd.concat(picked).sort_values(["subject", "limb", "height_mm", "trial"], kind="stable")


def trial_key(row) -> str:
    return f"{row['subject']}_{row['limb']}_h{int(row['height_mm'])}_t{int(row['trial'])}"


def loo_reference(group: pd.DataFrame, trial: int, length: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Leave-one-out mean swing of ``group`` (one subject, limb, height) without trial ``trial``.

    Returns thigh and knee (``length``,) degrees and the mean swing share of the cycle of the other trials.
    """
    others = group[group["trial"] != trial]
    if others.empty:
        raise DataError(f"Xu swings: trial {trial}: no other trial of its subject, limb and height")
    th = [swing_curve(r.hip_deg, r.swing_start_idx, r.swing_end_idx, length) for r in others.itertuples()]
    kn = [swing_curve(r.knee_deg, r.swing_start_idx, r.swing_end_idx, length) for r in others.itertuples()]
    share = float(np.mean((others["swing_end_idx"] - others["swing_start_idx"]).to_numpy(float) / 100.0))
    return np.mean(th, axis=0), np.mean(kn, axis=0), share


def perturb(curve: np.ndarray, amplitude: float, offset_deg: float, timing: float) -> np.ndarray:
    """``curve`` (L,) warped in time by ``u + timing sin(pi u)`` (ends kept), scaled by ``amplitude`` about its
    start value and shifted by ``offset_deg``."""
    c = np.asarray(curve, dtype=float)
    u = np.linspace(0.0, 1.0, c.size)
    warped = np.interp(np.clip(u + timing * np.sin(np.pi * u), 0.0, 1.0), u, c)
    return warped[0] + amplitude * (warped - warped[0]) + offset_deg


def perturbed_reference(thigh: np.ndarray, knee: np.ndarray, cfg, rng: np.random.Generator):
    """The reference perturbed as the network errs (module docstring): one timing draw shared by both joints
    (a network that mistimes the swing mistimes both), amplitude and offset drawn per joint."""
    timing = float(np.clip(rng.normal(0.0, cfg.perturb_timing_sd), -0.25, 0.25))
    out = []
    for c in (thigh, knee):
        a = float(rng.normal(1.0, cfg.perturb_amplitude_sd))
        o = float(rng.normal(0.0, cfg.perturb_offset_sd_deg))
        out.append(perturb(c, a, o, timing))
    return out[0], out[1]


def nrmse_pct(ref: np.ndarray, true: np.ndarray) -> float:
    """RMSE of ``ref`` against ``true`` as % of ``true``'s range (the paper's normalised RMSE)."""
    ref, true = np.asarray(ref, float), np.asarray(true, float)
    return float(100.0 * np.sqrt(np.mean((ref - true) ** 2)) / max(np.ptp(true), 1e-9))


def clocked_swing(row, cycle_duration_s: float, key: str) -> Swing:
    """The trial on its clock: hip (as thigh) and knee from heel strike (t = 0) to the swing's end, sampled at
    :data:`FINE_RATE_HZ` from a cubic spline through the cycle's points; onset and end at the hip minimum and
    knee minimum."""
    from scipy.interpolate import CubicSpline

    hip = np.asarray(row["hip_deg"], dtype=float)
    knee = np.asarray(row["knee_deg"], dtype=float)
    if hip.shape != (101,) or knee.shape != (101,):
        raise DataError(f"Xu swings: {key}: hip_deg/knee_deg: expected 101 points, got {hip.shape}, {knee.shape}")
    s, e = int(row["swing_start_idx"]), int(row["swing_end_idx"])
    if not 0 < s < e <= 100:
        raise DataError(f"Xu swings: {key}: swing_start_idx/swing_end_idx: expected 0 < start < end <= 100, "
                        f"got {s}, {e}")
    pts_t = np.arange(101) / 100.0 * float(cycle_duration_s)
    end_t = e / 100.0 * float(cycle_duration_s)
    n = int(np.floor(end_t * FINE_RATE_HZ + 1e-9)) + 1
    t = np.arange(n) / FINE_RATE_HZ
    if t[-1] < end_t - 1e-12:
        t = np.append(t, end_t)
    return Swing(key, t, CubicSpline(pts_t, hip)(t), CubicSpline(pts_t, knee)(t), s / 100.0 * cycle_duration_s,
                 end_t)


def xu_cases(df: pd.DataFrame, cfg, seed: int) -> list[StreamCase]:
    """Every (streamed trial, reference kind) of the Xu swings ``df`` as a :class:`StreamCase`."""
    _check_swings(df)
    sel = select_trials(df, cfg, seed)
    groups = {k: g for k, g in df.groupby(["subject", "limb", "height_mm"], sort=False)}
    mid_cycle_s = 0.5 * (cfg.cycle_duration_s_min + cfg.cycle_duration_s_max)
    cases = []
    for _, row in sel.iterrows():
        key = trial_key(row)
        cyc = float(stage_rng(seed, "real", "cycle", key).uniform(cfg.cycle_duration_s_min,
                                                                   cfg.cycle_duration_s_max))
        swing = clocked_swing(row, cyc, key)
        g = groups[(row["subject"], row["limb"], row["height_mm"])]
        th, kn, share = loo_reference(g, int(row["trial"]), cfg.reference_length)
        true_th = swing_curve(row["hip_deg"], row["swing_start_idx"], row["swing_end_idx"], cfg.reference_length)
        true_kn = swing_curve(row["knee_deg"], row["swing_start_idx"], row["swing_end_idx"], cfg.reference_length)
        base = {"key": key, "subject": str(row["subject"]), "limb": str(row["limb"]), "trial": int(row["trial"]),
                "height_mm": int(row["height_mm"]), "role": str(row.get("role", "unknown")),
                "split": split_of(row["subject"], cfg.held_out_subjects), "cycle_duration_s": cyc,
                "swing_duration_s": swing.end_t_s - swing.onset_t_s}
        for kind in cfg.references:
            if kind == "loo_mean":
                rth, rkn = th, kn
            else:
                rth, rkn = perturbed_reference(th, kn, cfg, stage_rng(seed, "real", "perturb", key))
            info = {**base, "reference": kind, "ref_thigh_nrmse_pct": nrmse_pct(rth, true_th),
                    "ref_knee_nrmse_pct": nrmse_pct(rkn, true_kn)}
            cases.append(StreamCase(swing, rth, rkn, share * mid_cycle_s, info))
    return cases


# --------------------------------------------------------------------------- streaming every method


def _make(name: str, case: StreamCase, phase_cfg):
    from obstacle_phase.sim.experiments import make_method

    return make_method(name, case.thigh_ref_deg, case.knee_ref_deg, phase_cfg=phase_cfg,
                       mean_train_duration_s=case.expected_swing_s)


def conditions(cfg) -> list[tuple[float, float]]:
    """The (rate_hz, sigma_deg) pairs streamed: every rate at every ``rate_sigmas_deg``, and every
    ``sigmas_deg`` at ``noise_rate_hz``; sorted by sigma then rate, each once."""
    pairs = {(float(r), float(s)) for r in cfg.rates_hz for s in cfg.rate_sigmas_deg}
    pairs |= {(float(cfg.noise_rate_hz), float(s)) for s in cfg.sigmas_deg}
    return sorted(pairs, key=lambda p: (p[1], p[0]))


def chunk_conditions(cfg, chunk: int) -> list[tuple[float, float]]:
    """Chunk ``chunk`` of ``cfg.n_chunks`` of :func:`conditions`, balanced by streamed samples (~ rate)."""
    if not 0 <= int(chunk) < int(cfg.n_chunks):
        raise ValueError(f"chunk: expected 0..{cfg.n_chunks - 1}, got {chunk!r}")
    load = [0.0] * int(cfg.n_chunks)
    parts: list[list] = [[] for _ in range(int(cfg.n_chunks))]
    for p in sorted(conditions(cfg), key=lambda p: (-p[0], p[1])):  # greedy: largest first to the lightest
        i = int(np.argmin(load))
        parts[i].append(p)
        load[i] += p[0]
    return sorted(parts[int(chunk)], key=lambda p: (p[1], p[0]))


def run_cases(cases: list[StreamCase], cfg, phase_cfg, *, pairs, seed: int,
              progress: Callable | None = None) -> pd.DataFrame:
    """Stream every case at every (rate_hz, sigma_deg) of ``pairs`` (``seeds_per_level`` noise draws) to
    every method.

    A case with its own ``stream`` (raw samples) streams that once, at its own rate, without added noise
    (``pairs`` is ignored for it). Returns one row per (case, rate, sigma, noise seed, method):
    :data:`TRIAL_KEYS` (those the case's info has) and :data:`SCORE_COLUMNS`.
    """
    if not cases:
        raise DataError("real crossings: no swing to stream")
    warmed: set[str] = set()
    jobs = []
    for c in cases:
        if c.stream is not None:
            jobs.append((c, c.stream.rate_hz, 0.0, 0))
        else:
            jobs.extend((c, float(r), float(s), j) for r, s in pairs
                        for j in range(int(cfg.seeds_per_level) if s > 0 else 1))
    it = progress(jobs, desc="real") if progress else jobs
    rows = []
    for case, rate_hz, sigma, j in it:
        if case.stream is not None:
            stream = case.stream
        else:
            stream = resample_swing(case.swing, rate_hz)
            if sigma > 0:
                rng = stage_rng(seed, "real", "noise", sigma_key(sigma), j, case.info["key"])
                stream = add_thigh_noise(stream, sigma, rng)
        for name in cfg.methods:
            est = _make(name, case, phase_cfg)
            if name not in warmed:  # numba compiles once per process, outside the measured latency
                warm_up(est, stream)
                warmed.add(name)
            res = simulate_stream(est, stream, latency_mode=cfg.latency_mode, fixed_latency_s=cfg.fixed_latency_s)
            sc = score_stream(res, cfg.tolerance)
            rows.append({**case.info, "rate_hz": float(rate_hz), "sigma_deg": float(sigma), "seed": int(j),
                         "method": name, "progress_rmse": sc.progress_rmse,
                         "progress_max_error": sc.progress_max_error, "accuracy": sc.accuracy,
                         "knee_rmse_deg": sc.knee_rmse_deg, "n_updates": sc.n_updates,
                         "n_skipped": res.n_skipped})
    df = pd.DataFrame(rows)
    return df[[c for c in TRIAL_KEYS + SCORE_COLUMNS if c in df.columns]]


def run_real_chunk(swings: pd.DataFrame, cfg, phase_cfg, chunk: int, seed: int,
                   progress: Callable | None = None) -> pd.DataFrame:
    """The Xu experiment's share ``chunk`` of the (rate, sigma) conditions (:func:`chunk_conditions`)."""
    return run_cases(xu_cases(swings, cfg, seed), cfg, phase_cfg, pairs=chunk_conditions(cfg, chunk),
                     seed=seed, progress=progress)


def _pool(g: pd.DataFrame) -> dict:
    n = g["n_updates"].to_numpy(float)
    return {"progress_rmse": pooled_rmse(g["progress_rmse"], n),
            "accuracy": float(np.sum(g["accuracy"] * n) / n.sum()),
            "progress_max_error": float(g["progress_max_error"].max()),
            "accuracy_min_trial": float(g["accuracy"].min()),
            "knee_rmse_deg": pooled_rmse(g["knee_rmse_deg"], n),
            "progress_rmse_median_trial": float(g["progress_rmse"].median()),
            "ref_thigh_nrmse_pct": float(g["ref_thigh_nrmse_pct"].mean()),
            "ref_knee_nrmse_pct": float(g["ref_knee_nrmse_pct"].mean()),
            "n_trials": int(g["key"].nunique()), "n_subjects": int(g["subject"].nunique()),
            "n_updates": int(n.sum()), "n_skipped": int(g["n_skipped"].sum())}


def summarise_real(trials: pd.DataFrame, cfg, by: tuple[str, ...] = ("rate_hz", "sigma_deg", "reference")) \
        -> pd.DataFrame:
    """The real-crossing table: per split (``all``, ``tuning``, ``held_out``), ``by`` and method, the scores
    pooled over the updates of every stream (RMSE of the union, accuracy by count), the worst trial's
    accuracy, the median trial RMSE and the references' mean normalised RMSE; ``subjects`` names the split's
    subjects. Methods keep the config's order."""
    order = {m: i for i, m in enumerate(dict.fromkeys(trials["method"]))}
    out = []
    for split in SPLITS:
        part = trials if split == "all" else trials[trials["split"] == split]
        if part.empty:
            continue
        subs = sorted(part["subject"].unique())
        subjects = subs[0] if len(subs) == 1 else f"{subs[0]}-{subs[-1]}" if len(subs) > 2 else "+".join(subs)
        for keys, g in part.groupby([*by, "method"], sort=True):
            out.append({"split": split, "subjects": subjects, **dict(zip([*by, "method"], keys)), **_pool(g),
                        "tolerance": float(cfg.tolerance), "latency_mode": cfg.latency_mode})
    df = pd.DataFrame(out)
    df["_m"] = df["method"].map(order)
    sort = ["split", *by, "_m"]
    df["split"] = pd.Categorical(df["split"], categories=list(SPLITS), ordered=True)
    df = df.sort_values(sort, kind="stable").drop(columns="_m").reset_index(drop=True)
    df["split"] = df["split"].astype(str)
    return df


def gather_chunks(parts: list[pd.DataFrame], cfg) -> pd.DataFrame:
    """The chunks' rows in one table, sorted by condition, trial, reference and method (config order); every
    condition of :func:`conditions` must be present."""
    parts = [p for p in parts if len(p)]
    if not parts:
        raise DataError("real crossings: the chunks hold no rows")
    df = pd.concat(parts, ignore_index=True)
    have = set(zip(df["rate_hz"].astype(float), df["sigma_deg"].astype(float)))
    missing = [p for p in conditions(cfg) if p not in have]
    if missing:
        raise DataError(f"real crossings: chunks: conditions (rate_hz, sigma_deg) {missing[:3]} missing "
                        "(expected every condition of the real config)")
    order = {m: i for i, m in enumerate(cfg.methods)}
    df = df.assign(_m=df["method"].map(order))
    return df.sort_values(["sigma_deg", "rate_hz", "key", "seed", "reference", "_m"], kind="stable") \
             .drop(columns="_m").reset_index(drop=True)


# --------------------------------------------------------------------------- Awinda laps


def awinda_cases(angles: pd.DataFrame, cfg, source: str = "awinda") -> list[StreamCase]:
    """Every Awinda crossing as a :class:`StreamCase` streaming the raw samples (native rate, real noise).

    Reference: the leave-one-out mean swing (thigh and knee, ``reference_length`` points, onset to end) of the
    other crossings of the same leg and role, and their mean duration as the baselines' expected swing
    duration; a (leg, role) with no other crossing uses the leg's other crossings (``reference_pool`` says
    which)."""
    crossings = detect_awinda_crossings(angles, cfg)
    if len(crossings) < 2:
        raise DataError(f"{source}: found {len(crossings)} crossing swing(s); expected at least two (thigh "
                        f"peaks {cfg.awinda_thigh_peak_min_deg:g}-{cfg.awinda_thigh_peak_max_deg:g} deg)")
    t = angles["t_s"].to_numpy(float)
    rate = round(1.0 / float(np.median(np.diff(t))), 6)
    u = np.linspace(0.0, 1.0, int(cfg.reference_length))

    def curve(c: AwindaCrossing, joint: str) -> np.ndarray:
        m = (t >= c.onset_t_s - 1e-9) & (t <= c.end_t_s + 1e-9)
        x = angles[f"{c.leg}_{joint}_deg"].to_numpy(float)[m]
        return np.interp(u, (t[m] - c.onset_t_s) / (c.end_t_s - c.onset_t_s), x)

    cases = []
    for i, c in enumerate(crossings):
        others = [o for j, o in enumerate(crossings) if j != i and o.leg == c.leg and o.role == c.role]
        pool = "leg_and_role"
        if not others:
            others = [o for j, o in enumerate(crossings) if j != i and o.leg == c.leg]
            pool = "leg"
        if not others:
            continue
        th = np.mean([curve(o, "thigh") for o in others], axis=0)
        kn = np.mean([curve(o, "knee") for o in others], axis=0)
        m = (t >= c.stream_start_t_s - 1e-9) & (t <= c.end_t_s + 1e-9)
        ts = t[m]
        thigh = angles[f"{c.leg}_thigh_deg"].to_numpy(float)[m]
        knee = angles[f"{c.leg}_knee_deg"].to_numpy(float)[m]
        stream = SampledStream(ts, thigh, thigh.copy(), knee, c.onset_t_s, c.end_t_s, float(rate))
        swing = Swing(f"{source}_{c.leg}_{c.peak_t_s:.2f}", ts, thigh, knee, c.onset_t_s, c.end_t_s)
        info = {"key": swing.trial_id, "subject": source, "leg": c.leg, "role": c.role, "pass": c.pass_index,
                "peak_t_s": c.peak_t_s, "thigh_peak_deg": c.thigh_peak_deg, "knee_peak_deg": c.knee_peak_deg,
                "reference": "loo_mean", "reference_pool": pool, "n_reference": len(others),
                "ref_thigh_nrmse_pct": nrmse_pct(th, curve(c, "thigh")),
                "ref_knee_nrmse_pct": nrmse_pct(kn, curve(c, "knee")),
                "swing_duration_s": c.end_t_s - c.onset_t_s}
        cases.append(StreamCase(swing, th, kn, float(np.mean([o.end_t_s - o.onset_t_s for o in others])), info,
                                stream))
    return cases


def run_awinda(angles: pd.DataFrame, cfg, phase_cfg, source: str = "awinda") -> pd.DataFrame:
    """Every method on every Awinda crossing (raw samples): one row per (crossing, method)."""
    rows = run_cases(awinda_cases(angles, cfg, source), cfg, phase_cfg, pairs=[], seed=0)
    return rows


def summarise_awinda(trials: pd.DataFrame, cfg) -> pd.DataFrame:
    """The Awinda table: per (leg, role) and over every crossing (``leg = role = "all"``), per method: the
    scores pooled over the crossings' updates."""
    order = {m: i for i, m in enumerate(dict.fromkeys(trials["method"]))}
    out = []
    groups = [("all", "all", trials)] + [(leg, role, g) for (leg, role), g in
                                         trials.groupby(["leg", "role"], sort=True)]
    for leg, role, part in groups:
        for method, g in part.groupby("method", sort=False):
            pooled = _pool(g.assign(subject=g["subject"]))
            pooled.pop("n_subjects")
            out.append({"leg": leg, "role": role, "method": method, **pooled,
                        "swing_duration_s_mean": float(g["swing_duration_s"].mean()),
                        "rate_hz": float(g["rate_hz"].iloc[0]), "tolerance": float(cfg.tolerance)})
    df = pd.DataFrame(out)
    df["_m"] = df["method"].map(order)
    return df.sort_values(["leg", "role", "_m"], kind="stable").drop(columns="_m").reset_index(drop=True)
