"""The held-out experiments of the real-IMU system (docs/awinda.md): prediction beside the mean trajectory,
progress at 40/25/20 Hz, the noise sweep, and the controller replayed over the test sessions.

- **Mean trajectory.** The reference a network must beat: the mean trailing thigh / knee over the train pairs
  (so, for a held-out subject, a leave-the-subject-out mean; it is also the network's output offset).
- **Progress.** Each test pair's trailing thigh is streamed from the end of that leg's previous swing (heel
  strike: the estimator sees the whole stance and finds the onset itself) to the swing's end: the raw 40 Hz
  samples, or the same samples down-sampled to 25 / 20 Hz by linear interpolation onto the coarser clock (never
  up-sampled). Reference: each model seed's prediction for that pair (``reference = network``), and the mean
  trajectory (``reference = mean``); the baselines get the train pairs' mean trailing duration.
  :func:`obstacle_phase.sim.real.run_cases` streams every method (fixed latency: tables independent of load).
- **Noise.** At 40 Hz, Gaussian noise of each ``awinda.sigmas_deg`` on top of the sensors' own,
  ``awinda.noise_seeds`` draws from ``stage_rng(seed, "awinda", "noise", sigma, j, pair)``; noise seed j uses
  model seed j mod S.
- **Trigger.** A :class:`~obstacle_phase.control.CrossingController` (``awinda.trigger``) stepped over every
  sample of each test session, once per leg as the prosthesis (the other foot's height as the sound ankle):
  a trailing swing of that leg is *entered* when the controller is in ``crossing`` at its thigh peak, else
  *missed*; a level stride of that leg in ``crossing`` at its peak is a *false entry*.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd

from obstacle_phase.model.stages import trajectory_metrics
from obstacle_phase.rng import stage_rng
from obstacle_phase.segmentation import Swing
from obstacle_phase.sim.levels import sigma_key
from obstacle_phase.sim.real import StreamCase, nrmse_pct, run_cases
from obstacle_phase.sim.streaming import SampledStream, add_thigh_noise


def mean_trajectory(train) -> tuple[np.ndarray, np.ndarray]:
    return train.thigh_deg.mean(axis=0), train.knee_deg.mean(axis=0)


def angle_accuracy(test, pred: dict, train, knee_blend_fraction: float = 0.3) -> pd.DataFrame:
    """Per joint: the network's normalised RMSE and r (mean and SD over seeds) beside the mean trajectory's,
    and their ratio.

    The deployed knee prediction is blended onto the measured onset knee (``model.knee_adjust``), information
    the plain mean lacks; so the knee also gets the raw network (``raw_*``) and the mean trajectory blended the
    same way (``mean_traj_adjusted_*``), and the ratio of like to like (``ratio_adjusted``: adjusted network /
    adjusted mean; ``ratio_raw``: raw network / plain mean). For the thigh these equal the plain figures.
    """
    from obstacle_phase.model.adjust import adjust_knee

    mth, mkn = mean_trajectory(train)
    rows = []
    for joint, mean_curve in (("knee", mkn), ("thigh", mth)):
        true = getattr(test, f"{joint}_deg")
        per = [trajectory_metrics(p, true) for p in pred[f"{joint}_pred_deg"]]
        raw_key = "knee_pred_raw_deg" if joint == "knee" and "knee_pred_raw_deg" in pred else f"{joint}_pred_deg"
        raw = np.array([trajectory_metrics(p, true)["nrmse_pct"] for p in pred[raw_key]])
        mean_b = np.array(np.broadcast_to(mean_curve, true.shape))
        base = trajectory_metrics(mean_b, true)
        base_adj = trajectory_metrics(adjust_knee(mean_b, test.onset_knee_deg, knee_blend_fraction), true) \
            if joint == "knee" else base
        v = np.array([m["nrmse_pct"] for m in per])
        r = np.array([m["r"] for m in per])

        def sd(x):
            return float(x.std(ddof=1)) if x.size > 1 else 0.0

        rows.append({"joint": joint, "nrmse_pct_mean": float(v.mean()), "nrmse_pct_sd": sd(v),
                     "r_mean": float(r.mean()), "r_sd": sd(r), "raw_nrmse_pct_mean": float(raw.mean()),
                     "mean_traj_nrmse_pct": base["nrmse_pct"], "mean_traj_r": base["r"],
                     "mean_traj_adjusted_nrmse_pct": base_adj["nrmse_pct"],
                     "ratio_to_mean": float(v.mean() / base["nrmse_pct"]),
                     "ratio_raw": float(raw.mean() / base["nrmse_pct"]),
                     "ratio_adjusted": float(v.mean() / base_adj["nrmse_pct"]),
                     "n_test_pairs": int(true.shape[0]), "n_train_pairs": len(train), "n_seeds": int(v.size)})
    return pd.DataFrame(rows)


def _stream(angles: pd.DataFrame, row, rate_hz: float) -> SampledStream:
    t = angles["t_s"].to_numpy(float)
    m = (t >= row.stream_start_t_s - 1e-9) & (t <= row.end_t_s + 1e-9)
    ts, th = t[m], angles[f"{row.prosthesis}_thigh_deg"].to_numpy(float)[m]
    kn = angles[f"{row.prosthesis}_knee_deg"].to_numpy(float)[m]
    native = 1.0 / float(np.median(np.diff(t)))
    if rate_hz < native - 1e-6:
        n = int(np.floor((ts[-1] - ts[0]) * rate_hz + 1e-9)) + 1
        tt = ts[0] + np.arange(n) / rate_hz
        th, kn, ts = np.interp(tt, ts, th), np.interp(tt, ts, kn), tt
    else:
        rate_hz = native
    return SampledStream(ts, th, th.copy(), kn, float(row.onset_t_s), float(row.end_t_s), float(rate_hz))


def _cases(sessions, pairs, refs: dict, expected_s: float, rate_hz: float, sigma=0.0, noise_seed=0, seed=0):
    cases = []
    for i, row in enumerate(pairs.itertuples(index=False)):
        base = _stream(sessions[row.test], row, rate_hz)
        stream = base
        if sigma > 0:
            stream = add_thigh_noise(base, sigma, stage_rng(seed, "awinda", "noise", sigma_key(sigma), noise_seed,
                                                            row.pair_id))
        true_th = None
        for ref_name, (th_ref, kn_ref, true_th, true_kn) in refs.items():
            info = {"key": row.pair_id, "subject": row.test, "leg": row.prosthesis, "split": "test",
                    "reference": ref_name, "ref_thigh_nrmse_pct": nrmse_pct(th_ref[i], true_th[i]),
                    "ref_knee_nrmse_pct": nrmse_pct(kn_ref[i], true_kn[i]),
                    "swing_duration_s": float(row.swing_duration_s), "thigh_peak_deg": float(row.thigh_peak_deg),
                    "knee_peak_deg": float(row.knee_peak_deg)}
            swing = Swing(row.pair_id, stream.t_s, stream.thigh_true_deg, stream.knee_true_deg, row.onset_t_s,
                          row.end_t_s)
            cases.append(StreamCase(swing, th_ref[i], kn_ref[i], expected_s, info, stream))
    return cases


def _run_cfg(cfg):
    return SimpleNamespace(methods=[str(m) for m in cfg.methods], tolerance=cfg.tolerance, latency_mode="fixed",
                           fixed_latency_s=cfg.fixed_latency_s, seeds_per_level=1)


def progress_trials(sessions, pairs: pd.DataFrame, test, pred: dict, train, cfg, phase_cfg, seed: int,
                    progress=None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``(rate_trials, noise_trials)``: one row per (pair, rate or sigma, seed, reference, method)."""
    mth, mkn = mean_trajectory(train)
    n = len(test)
    expected = float(np.mean(train.swing_duration_s))
    run = _run_cfg(cfg)
    seeds = list(pred["model_seeds"])
    mean_ref = (np.broadcast_to(mth, (n, mth.size)), np.broadcast_to(mkn, (n, mkn.size)), test.thigh_deg,
                test.knee_deg)
    rate_rows, noise_rows = [], []
    jobs = [("rate", float(r), 0.0, s_i) for r in cfg.rates_hz for s_i in range(len(seeds))]
    jobs += [("noise", 40.0, float(sg), j) for sg in cfg.sigmas_deg for j in range(cfg.noise_seeds)]
    it = progress(jobs, desc="awinda progress") if progress else jobs
    for kind, rate, sigma, j in it:
        s_i = j % len(seeds)
        refs = {"network": (pred["thigh_pred_deg"][s_i], pred["knee_pred_deg"][s_i], test.thigh_deg, test.knee_deg)}
        if kind == "rate" and s_i == 0 or kind == "noise":
            refs["mean"] = mean_ref
        cases = _cases(sessions, pairs, refs, expected, rate, sigma, j, seed)
        df = run_cases(cases, run, phase_cfg, pairs=[], seed=seed)
        df["model_seed"] = int(seeds[s_i])
        df["rate_hz"] = rate
        df["sigma_deg"] = sigma
        df["seed"] = int(j) if kind == "noise" else 0
        (rate_rows if kind == "rate" else noise_rows).append(df)
    return pd.concat(rate_rows, ignore_index=True), pd.concat(noise_rows, ignore_index=True)


def _pooled(g: pd.DataFrame) -> dict:
    w = g["n_updates"].to_numpy(float)
    return {"progress_rmse": float(np.sqrt(np.sum(w * g["progress_rmse"] ** 2) / w.sum())),
            "accuracy": float(np.sum(w * g["accuracy"]) / w.sum()), "accuracy_min_trial": float(g["accuracy"].min()),
            "progress_max_error": float(g["progress_max_error"].max()),
            "knee_rmse_deg": float(np.sqrt(np.sum(w * g["knee_rmse_deg"] ** 2) / w.sum())),
            "n_trials": int(g["key"].nunique()), "n_updates": int(w.sum()), "n_skipped": int(g["n_skipped"].sum())}


def summarise(trials: pd.DataFrame, by: list[str], methods) -> pd.DataFrame:
    order = {str(m): i for i, m in enumerate(methods)}
    rows = [{**dict(zip([*by, "reference", "method"], k)), **_pooled(g)}
            for k, g in trials.groupby([*by, "reference", "method"], sort=True)]
    df = pd.DataFrame(rows)
    df["_m"] = df["method"].map(order)
    return df.sort_values([*by, "reference", "_m"]).drop(columns="_m").reset_index(drop=True)


def rate_table(trials: pd.DataFrame, cfg) -> pd.DataFrame:
    """Per rate, reference and method; ``sampling`` says native or down-sampled (no up-sampling)."""
    df = summarise(trials, ["rate_hz"], cfg.methods)
    df.insert(1, "sampling", np.where(df["rate_hz"] >= 40.0 - 1e-9, "native 40 Hz", "down-sampled from 40 Hz"))
    df["tolerance"] = float(cfg.tolerance)
    return df


# ------------------------------------------------------------------------------------------ trigger replay
def _n_crossing(state: np.ndarray, t: np.ndarray, at_t_s: np.ndarray) -> int:
    """How many of the times ``at_t_s`` find the controller in ``crossing``."""
    if at_t_s.size == 0:
        return 0
    return int(np.sum(state[np.clip(np.searchsorted(t, at_t_s), 0, len(t) - 1)] == "crossing"))


def trigger_counts(sessions: dict, pairs: pd.DataFrame, level: pd.DataFrame, predictor, cfg,
                   expected_swing_s: float) -> pd.DataFrame:
    """Per test session and prosthetic leg: crossings entered / missed and false entries (module docstring)."""
    from obstacle_phase.control.config import ControllerConfig
    from obstacle_phase.control.controller import CrossingController
    from obstacle_phase.control.replay import run_controller

    ccfg = ControllerConfig(leg_length_mm=float(cfg.leg_length_mm), trigger=cfg.trigger,
                            expected_crossing_swing_s=float(expected_swing_s))
    rows = []
    for test, a in sessions.items():
        t = a["t_s"].to_numpy(float)
        for leg in ("left", "right"):
            sound = "right" if leg == "left" else "left"
            ctl = CrossingController(predictor, ccfg)
            cmds, _ = run_controller(ctl, t, a[f"{leg}_thigh_deg"].to_numpy(float),
                                     a[f"{sound}_foot_height_mm"].to_numpy(float),
                                     knee_deg=a[f"{leg}_knee_deg"].to_numpy(float))
            state = np.array([c.state for c in cmds])
            cr = pairs[(pairs["test"] == test) & (pairs["prosthesis"] == leg)]
            lv = level[(level["test"] == test) & (level["leg"] == leg)]
            entered = _n_crossing(state, t, cr["peak_t_s"].to_numpy(float))
            false = _n_crossing(state, t, lv["peak_t_s"].to_numpy(float))
            rows.append({"test": test, "prosthesis": leg, "trigger": str(cfg.trigger), "crossings": len(cr),
                         "entered": entered, "missed": len(cr) - entered, "level_strides": len(lv),
                         "false_entries": false})
    df = pd.DataFrame(rows)
    tot = {"test": "all", "prosthesis": "both", "trigger": str(cfg.trigger),
           **{k: int(df[k].sum()) for k in ("crossings", "entered", "missed", "level_strides", "false_entries")}}
    return pd.concat([df, pd.DataFrame([tot])], ignore_index=True)
