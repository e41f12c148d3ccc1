"""The paper's real-time experiments (section IV, METHOD section 7): sampling rates and the noise sweep.

Each test trial is streamed (:mod:`obstacle_phase.sim.streaming`) to the phase estimator, whose reference is
the network's predicted thigh (and knee) for that trial, and to each baseline on the same samples. The rate
simulation runs every rate of ``rate.rates_hz`` with every trained model seed; the noise sweep runs each sigma
level with ``noise.seeds_per_level`` noise seeds at ``noise.rate_hz``, noise seed ``j`` using model seed
``j mod S`` so that the spread over seeds covers both the noise and the network's training.

Every random draw comes from ``stage_rng(seed, "noise", <sigma>, <noise seed>, <trial>)``: a level's noise
depends neither on the sweep's step nor on the chunk that runs it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.rng import stage_rng
from obstacle_phase.sim.levels import nearest_level, sigma_key
from obstacle_phase.sim.metrics import pooled_rmse, score_stream
from obstacle_phase.sim.streaming import (
    add_thigh_noise,
    resample_swing,
    simulate_stream,
    warm_up,
)

#: columns of the per-trial tables (rate and noise), after the keys
SCORE_COLUMNS = ["progress_rmse", "progress_max_error", "accuracy", "knee_rmse_deg", "n_updates"]
NOISE_COLUMNS = ["sigma_deg", "seed", "trial_id", "method", "model_seed", *SCORE_COLUMNS]


@dataclass
class SimTrial:
    """One test trial: its native-rate swing and the network's predictions for it, one row per model seed.

    ``thigh_ref_deg``, ``knee_ref_deg``: shape (S, L), degrees, over the target segment (METHOD section 4).
    """

    trial_id: str
    swing: object
    thigh_ref_deg: np.ndarray
    knee_ref_deg: np.ndarray
    #: the trial's whole recording (``t_s``, ``thigh_deg``, ``knee_deg``, ``ankle_height_mm``) and its row of
    #: the segments table: what :func:`predict_at_rate` reads the network's inputs from
    angles: pd.DataFrame | None = None
    segment: pd.Series | None = None


@dataclass
class SimInputs:
    trials: list[SimTrial]
    model_seeds: np.ndarray
    #: mean swing duration of the training trials, s (the time-based baseline's only knowledge)
    mean_train_duration_s: float


def load_sim_inputs(angles_path: Path, segments_path: Path, predictions_path: Path) -> SimInputs:
    """Read the test trials' swings (angles + segments) and their predictions (``predictions.npz``)."""
    from obstacle_phase.segmentation import swing_stream

    segments = pd.read_parquet(segments_path)
    for col in ("trial_id", "split", "swing_duration_s"):
        if col not in segments.columns:
            raise DataError(f"{segments_path}: column '{col}' missing (expected the segments table)")
    with np.load(predictions_path, allow_pickle=False) as z:
        for key in ("trial_id", "model_seeds", "thigh_pred_deg", "knee_pred_deg"):
            if key not in z.files:
                raise DataError(f"{predictions_path}: array '{key}' missing (expected the predictions file)")
        pred_ids = [str(t) for t in z["trial_id"]]
        seeds = np.asarray(z["model_seeds"]).astype(int)
        thigh, knee = np.asarray(z["thigh_pred_deg"], float), np.asarray(z["knee_pred_deg"], float)
    if thigh.ndim != 3 or thigh.shape != knee.shape or thigh.shape[:2] != (seeds.size, len(pred_ids)):
        raise DataError(f"{predictions_path}: thigh_pred_deg/knee_pred_deg: expected shape (S, N, L) with "
                        f"S={seeds.size}, N={len(pred_ids)}, got {thigh.shape} and {knee.shape}")
    train = segments[segments["split"] == "train"]
    if train.empty:
        raise DataError(f"{segments_path}: split: expected some 'train' rows (the time baseline's duration)")
    test = segments[segments["split"] == "test"].set_index("trial_id")
    missing = sorted(set(pred_ids) - set(test.index))
    if missing:
        raise DataError(f"{predictions_path}: trial_id {missing[:3]} not among the test trials of {segments_path}")
    if not pred_ids:
        raise DataError(f"{predictions_path}: trial_id: expected at least one test trial, got none")
    angles = pd.read_parquet(angles_path, columns=["trial_id", "t_s", "thigh_deg", "knee_deg", "ankle_height_mm"])
    by_trial = {k: g for k, g in angles.groupby("trial_id", sort=False)}
    trials = []
    for i, tid in enumerate(pred_ids):
        if tid not in by_trial:
            raise DataError(f"{angles_path}: trial_id '{tid}' has no samples")
        row = test.loc[tid].copy()
        row["trial_id"] = tid
        g = by_trial[tid].sort_values("t_s").reset_index(drop=True)
        trials.append(SimTrial(tid, swing_stream(g, row), thigh[:, i, :], knee[:, i, :], g, row))
    return SimInputs(trials, seeds, float(train["swing_duration_s"].mean()))


def make_method(name: str, thigh_ref_deg: np.ndarray, knee_ref_deg: np.ndarray, *, phase_cfg,
                mean_train_duration_s: float):
    """A fresh estimator of method ``name`` with the trial's predicted trajectories as reference."""
    from obstacle_phase.phase import PhaseEstimator

    if name == "estimator":
        return PhaseEstimator(reference_thigh_deg=thigh_ref_deg, reference_knee_deg=knee_ref_deg,
                              config=phase_cfg)
    if name == "tracker":
        from obstacle_phase.phase.tracker import ProgressTracker

        return ProgressTracker(reference_thigh_deg=thigh_ref_deg, reference_knee_deg=knee_ref_deg,
                               expected_swing_s=mean_train_duration_s, config=phase_cfg)
    from obstacle_phase.phase import baselines as B

    # the baselines share the estimator's onset detection and sample checks through its PhaseConfig
    if name == "time_based":
        return B.TimeBasedEstimator(reference_knee_deg=knee_ref_deg,
                                    mean_swing_duration_s=mean_train_duration_s,
                                    config=phase_cfg)
    if name == "piecewise_linear":
        return B.PiecewiseLinearEstimator(reference_thigh_deg=thigh_ref_deg, reference_knee_deg=knee_ref_deg,
                                          config=phase_cfg)
    if name == "phase_portrait":
        return B.PhasePortraitEstimator(reference_thigh_deg=thigh_ref_deg, reference_knee_deg=knee_ref_deg,
                                        mean_swing_duration_s=mean_train_duration_s, config=phase_cfg)
    raise ValueError(f"method: expected one of estimator, tracker, time_based, piecewise_linear, phase_portrait, "
                     f"got {name!r}")


class _Methods:
    """Builds each method for a trial, and warms each method up once per process (numba compiles)."""

    def __init__(self, names, inputs: SimInputs, phase_cfg):
        self.names, self.inputs, self.phase_cfg = list(names), inputs, phase_cfg
        self._warm: set[str] = set()

    def build(self, name: str, trial: SimTrial, seed_index: int, stream):
        est = make_method(name, trial.thigh_ref_deg[seed_index], trial.knee_ref_deg[seed_index],
                          phase_cfg=self.phase_cfg, mean_train_duration_s=self.inputs.mean_train_duration_s)
        if name not in self._warm:
            warm_up(est, stream)
            self._warm.add(name)
        return est


def _row(scores) -> dict:
    return {
        "progress_rmse": scores.progress_rmse,
        "progress_max_error": scores.progress_max_error,
        "accuracy": scores.accuracy,
        "knee_rmse_deg": scores.knee_rmse_deg,
        "n_updates": scores.n_updates,
    }


def predict_at_rate(inputs: SimInputs, predictors: dict, rate_hz: float) -> SimInputs:
    """The inputs with each trial's references re-predicted from its sensors sampled at ``rate_hz``.

    Paper section IV streams "IMU data and joint data" at 25-150 Hz. The network's inputs (METHOD section 3:
    the sound ankle's height over its crossing, the trailing thigh's pre-angle window, and the onset knee the
    predicted knee is blended onto) are read from the trial's signals sampled on the same grid as the thigh
    stream (``pre_start_t_s + k / rate_hz``, linear interpolation of the recording) and resampled to the
    network's input lengths, then every model seed predicts again. ``predictors`` maps model seed ->
    :class:`obstacle_phase.model.predictor.Predictor`.
    """
    from obstacle_phase.segmentation import resample

    missing = [int(s) for s in inputs.model_seeds if int(s) not in predictors]
    if missing:
        raise DataError(f"rate_sim: no trained model for model seed(s) {missing}")
    out = []
    for tr in inputs.trials:
        if tr.angles is None or tr.segment is None:
            raise DataError(f"rate_sim: trial {tr.trial_id} carries no recording to sample the inputs from")
        a, seg = tr.angles, tr.segment
        t = a["t_s"].to_numpy(float)
        t0 = float(seg["pre_start_t_s"])
        k = np.arange(np.ceil((t[0] - t0) * rate_hz - 1e-9), np.floor((t[-1] - t0) * rate_hz + 1e-9) + 1)
        tr_s = t0 + k / float(rate_hz)
        ankle = np.interp(tr_s, t, a["ankle_height_mm"].to_numpy(float))
        thigh = np.interp(tr_s, t, a["thigh_deg"].to_numpy(float))
        knee = np.interp(tr_s, t, a["knee_deg"].to_numpy(float))
        onset = float(seg["onset_t_s"])
        th, kn = [], []
        for s in inputs.model_seeds:
            p = predictors[int(s)]
            ankle_in = resample(tr_s, ankle, float(seg["ankle_start_t_s"]), float(seg["ankle_end_t_s"]),
                                p.shapes.ankle_length)
            pre_in = resample(tr_s, thigh, float(seg["pre_start_t_s"]), onset, p.shapes.pre_length)
            t_hat, k_hat = p.predict(ankle_in, pre_in, float(seg["leg_length_mm"]),
                                     onset_knee_deg=float(np.interp(onset, tr_s, knee)))
            th.append(np.asarray(t_hat, float))
            kn.append(np.asarray(k_hat, float))
        out.append(SimTrial(tr.trial_id, tr.swing, np.stack(th), np.stack(kn), tr.angles, tr.segment))
    return SimInputs(out, inputs.model_seeds, inputs.mean_train_duration_s)


def run_rate_sim(inputs: SimInputs, rate_cfg, phase_cfg, progress: Callable | None = None,
                 inputs_at_rate: Callable[[float], SimInputs] | None = None):
    """Sampling-rate simulation: every rate x model seed x test trial x method (section IV).

    ``inputs_at_rate(rate_hz)``, when given, supplies the trials with references predicted from inputs
    sampled at that rate (:func:`predict_at_rate`); otherwise every rate uses ``inputs``' references.

    Returns
    -------
    trials : DataFrame
        One row per (rate_hz, method, model_seed, trial_id): the scores of :func:`score_stream`, plus
        ``n_samples`` (streamed) and ``n_skipped`` (superseded while the estimator was busy).
    latency : DataFrame
        One row per (rate_hz, method): measured update latency (median, 95th percentile, max, ms) and the
        share of updates slower than a sample period. Wall-clock measurements: machine dependent.
    """
    methods = _Methods(rate_cfg.methods, inputs, phase_cfg)
    per_rate = {float(r): (inputs_at_rate(float(r)) if inputs_at_rate else inputs) for r in rate_cfg.rates_hz}
    jobs = [(r, s, t) for r in per_rate for s in range(inputs.model_seeds.size) for t in per_rate[r].trials]
    it = progress(jobs, desc="rate_sim") if progress else jobs
    rows, lat = [], {}
    for rate_hz, si, trial in it:
        stream = resample_swing(trial.swing, rate_hz)
        for name in rate_cfg.methods:
            est = methods.build(name, trial, si, stream)
            res = simulate_stream(est, stream, latency_mode=rate_cfg.latency_mode,
                                  fixed_latency_s=rate_cfg.fixed_latency_s)
            rows.append({"rate_hz": float(rate_hz), "method": name, "model_seed": int(inputs.model_seeds[si]),
                         "trial_id": trial.trial_id, **_row(score_stream(res, rate_cfg.tolerance)),
                         "n_samples": res.n_samples, "n_skipped": res.n_skipped})
            lat.setdefault((float(rate_hz), name), []).append(res.measured_latency_s)
    latency_rows = []
    for (rate_hz, name), parts in lat.items():
        ms = np.concatenate(parts) * 1e3
        latency_rows.append({"rate_hz": rate_hz, "method": name, "latency_median_ms": float(np.median(ms)),
                             "latency_p95_ms": float(np.percentile(ms, 95)), "latency_max_ms": float(ms.max()),
                             "share_slower_than_period": float(np.mean(ms > 1e3 / rate_hz)),
                             "n_updates": int(ms.size)})
    return pd.DataFrame(rows), pd.DataFrame(latency_rows)


def _sd(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.std(x, ddof=1)) if x.size > 1 else 0.0


def _pool(g: pd.DataFrame) -> dict:
    """Scores of a group of trial rows pooled over their updates (RMSE of the union, accuracy by count)."""
    n = g["n_updates"].to_numpy(float)
    return {
        "progress_rmse": pooled_rmse(g["progress_rmse"], n),
        "progress_max_error": float(g["progress_max_error"].max()),
        "accuracy": float(np.sum(g["accuracy"] * n) / n.sum()),
        "knee_rmse_deg": pooled_rmse(g["knee_rmse_deg"], n),
    }


def summarise_rate(trials: pd.DataFrame, latency_mode: str, tolerance: float,
                   inputs_streamed: bool = False) -> pd.DataFrame:
    """The rate table: per (rate_hz, method), scores pooled over the test trials of each model seed, then
    mean and sample SD over the model seeds. ``accuracy_min_trial`` is the worst single trial's accuracy."""
    out = []
    for (rate_hz, method), g in trials.groupby(["rate_hz", "method"], sort=False):
        per_seed = pd.DataFrame([_pool(gs) for _, gs in g.groupby("model_seed", sort=True)])
        out.append({
            "rate_hz": rate_hz, "method": method,
            "progress_rmse": per_seed["progress_rmse"].mean(), "progress_rmse_sd": _sd(per_seed["progress_rmse"]),
            "progress_max_error": float(g["progress_max_error"].max()),
            "accuracy": per_seed["accuracy"].mean(), "accuracy_sd": _sd(per_seed["accuracy"]),
            "accuracy_min_trial": float(g["accuracy"].min()),
            "knee_rmse_deg": per_seed["knee_rmse_deg"].mean(), "knee_rmse_deg_sd": _sd(per_seed["knee_rmse_deg"]),
            "n_trials": int(g["trial_id"].nunique()), "n_model_seeds": int(g["model_seed"].nunique()),
            "n_updates": int(g["n_updates"].sum()), "n_skipped": int(g["n_skipped"].sum()),
            "latency_mode": latency_mode, "tolerance": float(tolerance), "inputs_streamed": bool(inputs_streamed),
        })
    return pd.DataFrame(out).sort_values(["method", "rate_hz"], kind="stable").reset_index(drop=True)


def _noisy_stream(trial: SimTrial, sigma_deg: float, noise_seed: int, rate_hz: float, seed: int):
    rng = stage_rng(seed, "noise", sigma_key(sigma_deg), int(noise_seed), trial.trial_id)
    return add_thigh_noise(resample_swing(trial.swing, rate_hz), sigma_deg, rng)


def run_noise_levels(inputs: SimInputs, noise_cfg, phase_cfg, sigmas_deg, seed: int,
                     progress: Callable | None = None) -> pd.DataFrame:
    """Noise sweep over the levels ``sigmas_deg`` (one chunk): rows of :data:`NOISE_COLUMNS`.

    Every method sees the same noisy samples of a (level, noise seed, trial).
    """
    methods = _Methods(noise_cfg.methods, inputs, phase_cfg)
    n_models = inputs.model_seeds.size
    jobs = [(float(s), j, t) for s in sigmas_deg for j in range(noise_cfg.seeds_per_level) for t in inputs.trials]
    it = progress(jobs, desc="noise") if progress else jobs
    rows = []
    for sigma, j, trial in it:
        stream = _noisy_stream(trial, sigma, j, noise_cfg.rate_hz, seed)
        for name in noise_cfg.methods:
            est = methods.build(name, trial, j % n_models, stream)
            res = simulate_stream(est, stream, latency_mode=noise_cfg.latency_mode,
                                  fixed_latency_s=noise_cfg.fixed_latency_s)
            rows.append({"sigma_deg": sigma, "seed": j, "trial_id": trial.trial_id, "method": name,
                         "model_seed": int(inputs.model_seeds[j % n_models]),
                         **_row(score_stream(res, noise_cfg.tolerance))})
    return pd.DataFrame(rows, columns=NOISE_COLUMNS)


def gather_noise(chunks: list[pd.DataFrame]) -> pd.DataFrame:
    """The chunks' rows as one table in a fixed order (sigma, seed, trial, method)."""
    df = pd.concat(chunks, ignore_index=True)
    if df.duplicated(["sigma_deg", "seed", "trial_id", "method"]).any():
        raise DataError("noise chunks: a (sigma_deg, seed, trial_id, method) appears in two chunks")
    order = {m: i for i, m in enumerate(pd.unique(df["method"]))}
    df = df.assign(_m=df["method"].map(order))
    return df.sort_values(["sigma_deg", "seed", "trial_id", "_m"], kind="stable").drop(columns="_m") \
             .reset_index(drop=True)


def summarise_noise(sweep: pd.DataFrame, tolerance: float) -> pd.DataFrame:
    """Per (sigma_deg, method): scores pooled over trials for each noise seed, then mean and SD over seeds.

    The bar of Fig. 6 is ``progress_rmse`` of the estimator at each sigma. ``tolerance`` (of the accuracy) is
    carried as a column so that the plotting rules need no simulation parameter.
    """
    out = []
    for (sigma, method), g in sweep.groupby(["sigma_deg", "method"], sort=True):
        per_seed = pd.DataFrame([_pool(gs) for _, gs in g.groupby("seed", sort=True)])
        out.append({"sigma_deg": sigma, "method": method,
                    "progress_rmse": per_seed["progress_rmse"].mean(),
                    "progress_rmse_sd": _sd(per_seed["progress_rmse"]),
                    "progress_max_error": float(g["progress_max_error"].max()),
                    "accuracy": per_seed["accuracy"].mean(), "accuracy_sd": _sd(per_seed["accuracy"]),
                    "n_seeds": int(g["seed"].nunique()), "n_trials": int(g["trial_id"].nunique()),
                    "tolerance": float(tolerance)})
    return pd.DataFrame(out)


def worst_match_inset(inputs: SimInputs, noise_cfg, phase_cfg, sweep: pd.DataFrame, seed: int) -> dict:
    """What Fig. 6's inset draws: the estimator's worst match at the level nearest ``noise.inset_sigma_deg``.

    The (noise seed, trial) with the largest progress error at that level is streamed again (the same noise:
    the generator is keyed by level, seed and trial) keeping every estimate; the in-swing update with the
    largest error is the one drawn. Returns arrays (degrees; progress as a share of the cycle):
    ``cs_progress``/``cs_noisy_deg``/``cs_true_deg``: every sample the estimator had taken up to that update,
    pre-window included, at its true progress (not clipped: negative before the true onset, so that a swing
    the noise made the estimator start early shows where it started); ``rs_progress``/``rs_deg``: the reference (predicted thigh); ``matched_progress``/
    ``matched_deg``: the reference prefix the match ended on (``match_end``), transformed by the match's
    ``params`` (t_y, s_y); and the scalars of that update.
    """
    est_rows = sweep[sweep["method"] == "estimator"]
    if est_rows.empty:
        raise DataError("noise sweep: no 'estimator' rows to draw the inset from")
    sigma = nearest_level(est_rows["sigma_deg"].unique(), noise_cfg.inset_sigma_deg)
    at = est_rows[est_rows["sigma_deg"] == sigma]
    worst = at.loc[at["progress_max_error"].idxmax()]
    trial = next(t for t in inputs.trials if t.trial_id == worst["trial_id"])
    j = int(worst["seed"])
    si = j % inputs.model_seeds.size
    stream = _noisy_stream(trial, sigma, j, noise_cfg.rate_hz, seed)
    methods = _Methods(["estimator"], inputs, phase_cfg)
    est = methods.build("estimator", trial, si, stream)
    res = simulate_stream(est, stream, latency_mode=noise_cfg.latency_mode,
                          fixed_latency_s=noise_cfg.fixed_latency_s, keep_estimates=True)
    err = np.where(res.in_swing, np.abs(res.progress - res.true_progress), -1.0)
    u = int(np.argmax(err))
    e = res.estimates[u]
    taken = res.sample_index[: u + 1]
    cs_progress = (stream.t_s[taken] - stream.onset_t_s) / (stream.end_t_s - stream.onset_t_s)
    rs = np.asarray(trial.thigh_ref_deg[si], dtype=float)
    m = rs.size
    rs_prog = np.arange(m) / (m - 1)
    matched_prog, matched = _matched_part(e, rs, rs_prog, int(phase_cfg.l1))
    return {
        "sigma_deg": np.float64(sigma), "noise_seed": np.int64(j), "trial_id": np.str_(trial.trial_id),
        "model_seed": np.int64(inputs.model_seeds[si]),
        "update_progress": np.float64(res.progress[u]), "update_true_progress": np.float64(res.true_progress[u]),
        "update_error": np.float64(err[u]),
        "cs_progress": cs_progress,
        "cs_noisy_deg": stream.thigh_deg[taken], "cs_true_deg": stream.thigh_true_deg[taken],
        "rs_progress": rs_prog, "rs_deg": rs, "matched_progress": matched_prog, "matched_deg": matched,
    }


def _matched_part(estimate, rs: np.ndarray, rs_prog: np.ndarray, l1: int) -> tuple[np.ndarray, np.ndarray]:
    """The reference prefix the match ended on, in the measured signal's values.

    METHOD section 6: the match compares ``f = s_y (RS' - t_y)`` with CS', ending at ``match_end`` (0-based in
    RS', whose first ``l1`` samples are the extension); ``estimate.params`` is ``(t_y, s_y, s_x)``. Without a
    match yet (``match_end < 0``) the prefix is RS's first sample, untransformed.
    """
    match_end = int(estimate.match_end)
    if match_end < 0:
        return rs_prog[:1], rs[:1].copy()
    t_y, s_y = float(estimate.params[0]), float(estimate.params[1])
    end = int(np.clip(match_end - l1, 0, rs.size - 1))
    return rs_prog[: end + 1], s_y * (rs[: end + 1] - t_y)
