"""The model stage's steps as library calls (rules ``train``, ``predict``, ``evaluate``; METHOD sections 4, 7).

- :func:`train_final`: the winning genome retrained on all training trials (35 % of them drawn for early
  stopping), one model per seed; seed ``s`` draws its split from ``(seed, "final", s)`` and its weights from
  ``stage_int_seed(seed, "train", s)``. Training runs on one torch thread: the networks are small, and one
  thread gives the same weights whatever the job's thread count.
- :func:`predict_test`: every seed's predictions for the held-out test trials (knee locally adjusted).
- :func:`angle_accuracy`: the angle table of METHOD section 7.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.model.adjust import adjust_knee
from obstacle_phase.model.checks import input_ranges_of
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import Dataset, from_dataset
from obstacle_phase.model.genome import Genome
from obstacle_phase.model.predictor import Predictor
from obstacle_phase.rng import stage_int_seed


def train_final(trials: Dataset, genome: Genome, model_cfg: ModelConfig, train_cfg: TrainConfig, seed: int,
                model_seed: int) -> Predictor:
    """The model of seed ``model_seed`` trained on ``trials`` (the training split)."""
    import torch

    from obstacle_phase.model.train import train_network

    prev = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        res = train_network(genome, trials, model_cfg, train_cfg, torch_seed=stage_int_seed(seed, "train", model_seed),
                            split_seed=seed, split_keys=("final", int(model_seed)))
    finally:
        torch.set_num_threads(prev)
    meta = {"model_seed": int(model_seed), "root_seed": int(seed), "best_epoch": int(res.best_epoch),
            "epochs_run": int(res.epochs_run), "best_val_loss": float(res.best_val_loss),
            "n_train": len(res.train_idx), "n_val": len(res.val_idx),
            "train_trials": [str(x) for x in trials.trial_id[res.train_idx]],
            "val_trials": [str(x) for x in trials.trial_id[res.val_idx]]}
    # the training split (the trials fitted on and those validated on): what the model has seen
    ranges = input_ranges_of(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm)
    return Predictor(res.net, model_cfg, meta, input_ranges=ranges)


def predict_test(test: Dataset, predictors: list[Predictor], model_seeds: list[int]) -> dict[str, np.ndarray]:
    """The arrays of ``predictions.npz`` (docs/ARCHITECTURE.md) for the test trials, one slice per seed.

    ``knee_pred_deg`` is locally adjusted onto each trial's measured onset knee (when ``model.knee_adjust``);
    ``knee_pred_raw_deg`` is the network's output before the adjustment.
    """
    if len(test) == 0:
        raise DataError("dataset: no test trials; expected at least one trial with split == 'test'")
    th, kn, raw = [], [], []
    for p in predictors:
        t, k = p.predict(test.ankle_height_mm, test.pre_thigh_deg, test.leg_length_mm)
        raw.append(k)
        kn.append(adjust_knee(k, test.onset_knee_deg, p.model_cfg.knee_blend_fraction)
                  if p.model_cfg.knee_adjust else k)
        th.append(t)
    return {"trial_id": np.asarray(test.trial_id).astype(str), "model_seeds": np.asarray(model_seeds, dtype=np.int64),
            "thigh_pred_deg": np.stack(th), "knee_pred_deg": np.stack(kn), "knee_pred_raw_deg": np.stack(raw),
            "thigh_true_deg": test.thigh_deg, "knee_true_deg": test.knee_deg}


def write_predictions(path: Path | str, arrays: dict[str, np.ndarray]) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


def read_predictions(path: Path | str) -> dict[str, np.ndarray]:
    path = Path(path)
    keys = ("trial_id", "model_seeds", "thigh_pred_deg", "knee_pred_deg", "thigh_true_deg", "knee_true_deg")
    with np.load(path, allow_pickle=False) as z:
        missing = [k for k in keys if k not in z.files]
        if missing:
            raise DataError(f"{path}: missing key(s) {missing}; expected {list(keys)}")
        return {k: z[k] for k in z.files}


def trajectory_metrics(pred_deg: np.ndarray, true_deg: np.ndarray) -> dict[str, float]:
    """Per-trial metrics of (N, L) trajectories, averaged over trials (METHOD section 7).

    ``nrmse_pct``: RMSE over the trajectory as % of the true trajectory's range (max - min); ``rmse_deg``;
    ``r``: Pearson correlation of predicted and true trajectory; ``r2``: its square (the paper writes r^2 but
    reports r-like values, so both are given).
    """
    err = pred_deg - true_deg
    rmse = np.sqrt(np.mean(err ** 2, axis=1))
    rng = np.ptp(true_deg, axis=1)
    if np.any(rng <= 0):
        raise DataError("predictions: a true trajectory is constant; normalised RMSE needs a range > 0")
    pc = pred_deg - pred_deg.mean(axis=1, keepdims=True)
    tc = true_deg - true_deg.mean(axis=1, keepdims=True)
    r = np.sum(pc * tc, axis=1) / np.sqrt(np.sum(pc ** 2, axis=1) * np.sum(tc ** 2, axis=1))
    return {"nrmse_pct": float(np.mean(100.0 * rmse / rng)), "rmse_deg": float(np.mean(rmse)),
            "r": float(np.mean(r)), "r2": float(np.mean(r ** 2))}


def angle_accuracy(pred: dict[str, np.ndarray], paper_cfg,
                   train_mean_deg: dict[str, np.ndarray] | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(table, per_seed): per joint, mean and spread (sample SD over seeds) of each metric beside the paper.

    The spread is 0 with one seed. Columns of the table: ``joint, nrmse_pct_mean, nrmse_pct_sd, rmse_deg_mean,
    rmse_deg_sd, r_mean, r_sd, r2_mean, r2_sd, paper_nrmse_pct, paper_r, n_test_trials, n_seeds``, and the
    spread of the trials' peaks, ``pred_peak_sd_deg`` (predicted, mean over seeds) and ``true_peak_sd_deg``.
    With ``train_mean_deg`` (per joint the mean trajectory of the training trials, the baseline every
    prediction must beat: it predicts the same curve for every trial) also ``mean_nrmse_pct``,
    ``mean_rmse_deg`` and ``mean_r``: the same metrics of that curve on the test trials.
    """
    seeds = pred["model_seeds"]
    per_seed = []
    for j, joint in enumerate(("knee", "thigh")):
        for s_i, s in enumerate(seeds):
            m = trajectory_metrics(pred[f"{joint}_pred_deg"][s_i], pred[f"{joint}_true_deg"])
            per_seed.append({"joint": joint, "model_seed": int(s), **m})
    per = pd.DataFrame(per_seed)
    paper = {"knee": (paper_cfg.knee_nrmse_pct, paper_cfg.knee_r),
             "thigh": (paper_cfg.thigh_nrmse_pct, paper_cfg.thigh_r)}
    rows = []
    for joint, df in per.groupby("joint", sort=False):
        row = {"joint": joint}
        for k in ("nrmse_pct", "rmse_deg", "r", "r2"):
            v = df[k].to_numpy(float)
            row[f"{k}_mean"] = float(v.mean())
            row[f"{k}_sd"] = float(v.std(ddof=1)) if v.size > 1 else 0.0
        row.update(paper_nrmse_pct=paper[joint][0], paper_r=paper[joint][1],
                   n_test_trials=int(pred["thigh_true_deg"].shape[0]), n_seeds=len(seeds))
        true = pred[f"{joint}_true_deg"]
        row["pred_peak_sd_deg"] = float(np.mean([np.std(p.max(axis=1), ddof=1) if len(p) > 1 else 0.0
                                                 for p in pred[f"{joint}_pred_deg"]]))
        row["true_peak_sd_deg"] = float(np.std(true.max(axis=1), ddof=1)) if len(true) > 1 else 0.0
        if train_mean_deg is not None:
            mean = np.asarray(train_mean_deg[joint], dtype=float)
            if mean.shape != true.shape[1:]:
                raise DataError(f"training-mean {joint} trajectory: expected {true.shape[1]} samples (the "
                                f"predictions'), got {mean.shape}")
            m = trajectory_metrics(np.broadcast_to(mean, true.shape), true)
            row.update(mean_nrmse_pct=m["nrmse_pct"], mean_rmse_deg=m["rmse_deg"], mean_r=m["r"])
        rows.append(row)
    return pd.DataFrame(rows), per


def trials_of(ds, split: str, where: str) -> Dataset:
    arr = from_dataset(ds, split, where=where)
    if len(arr) == 0:
        raise DataError(f"{where}: no trials with split == {split!r}")
    return arr
