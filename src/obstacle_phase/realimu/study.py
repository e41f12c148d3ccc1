"""What the sound leg's crossing tells of the trailing one on the Awinda laps (docs/awinda.md): the inputs
tried with a ridge regression, and the network's learning curve over the train tests.

Ridge (closed form, NumPy): features standardised on the train pairs; the penalty chosen by
leave-one-train-test-out cross-validation (train tests only, never the held-out ones); the target is the
trailing thigh and knee curves (``out_length`` points each) minus their train mean. Feature sets:

- ``ankle``: the sound foot's height window (the network's main input);
- ``lead_angles``: the leading swing's thigh and knee curves (onset to end, 20 points each);
- ``pre``: the trailing thigh's pre-swing window (the network's second input);
- ``timing``: the leading swing's duration and the lead -> trail delay;
- their union ``all``. ``none`` is the mean trajectory.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from obstacle_phase.model.stages import trajectory_metrics
from obstacle_phase.segmentation import resample

FEATURE_SETS = ("none", "ankle", "lead_angles", "pre", "timing", "ankle+pre", "all")
ALPHAS = (0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0)


def features(sessions: dict, rows: pd.DataFrame, ds) -> dict[str, np.ndarray]:
    """Per feature kind an (N, F) matrix in the row order of ``rows`` / ``ds``."""
    lead = []
    for r in rows.itertuples(index=False):
        a = sessions[r.test]
        t = a["t_s"].to_numpy(float)
        lead.append(np.concatenate([resample(t, a[f"{r.sound}_{j}_deg"].to_numpy(float), r.lead_onset_t_s,
                                             r.lead_end_t_s, 20) for j in ("thigh", "knee")]))
    timing = np.stack([(rows["lead_end_t_s"] - rows["lead_onset_t_s"]).to_numpy(float),
                       rows["delay_s"].to_numpy(float)], axis=1)
    return {"ankle": ds.ankle_height_mm, "lead_angles": np.asarray(lead), "pre": ds.pre_thigh_deg, "timing": timing}


def _design(feats: dict, name: str, idx) -> np.ndarray:
    if name == "none":
        return np.zeros((len(idx), 0))
    kinds = list(feats) if name == "all" else name.split("+")
    return np.concatenate([feats[k][idx] for k in kinds], axis=1)


def _fit_predict(x_tr, y_tr, x_te, alpha):
    mu_y = y_tr.mean(axis=0)
    if x_tr.shape[1] == 0:
        return np.broadcast_to(mu_y, (len(x_te), y_tr.shape[1]))
    mu, sd = x_tr.mean(axis=0), x_tr.std(axis=0)
    sd[sd < 1e-9] = 1.0
    a, b = (x_tr - mu) / sd, (x_te - mu) / sd
    w = np.linalg.solve(a.T @ a + alpha * np.eye(a.shape[1]), a.T @ (y_tr - mu_y))
    return mu_y + b @ w


def _scores(pred, th, kn):
    n = th.shape[1]
    return trajectory_metrics(pred[:, n:], kn)["nrmse_pct"], trajectory_metrics(pred[:, :n], th)["nrmse_pct"]


def ridge_study(sessions: dict, rows: pd.DataFrame, ds) -> pd.DataFrame:
    """Per feature set: the held-out knee / thigh normalised RMSE and its ratio to the mean trajectory's, with
    the penalty the train tests' cross-validation chose."""
    feats = features(sessions, rows, ds)
    y = np.concatenate([ds.thigh_deg, ds.knee_deg], axis=1)
    tr, te = np.flatnonzero(ds.split == "train"), np.flatnonzero(ds.split == "test")
    groups = ds.subject[tr]
    out = []
    base = None
    for name in FEATURE_SETS:
        best_alpha, best = ALPHAS[0], np.inf
        for alpha in ALPHAS if name != "none" else ALPHAS[:1]:
            errs = []
            for g in np.unique(groups):
                fit, val = tr[groups != g], tr[groups == g]
                p = _fit_predict(_design(feats, name, fit), y[fit], _design(feats, name, val), alpha)
                errs.append(sum(_scores(p, ds.thigh_deg[val], ds.knee_deg[val])))
            if np.mean(errs) < best:
                best_alpha, best = alpha, float(np.mean(errs))
        p = _fit_predict(_design(feats, name, tr), y[tr], _design(feats, name, te), best_alpha)
        knee, thigh = _scores(p, ds.thigh_deg[te], ds.knee_deg[te])
        if name == "none":
            base = (knee, thigh)
        out.append({"features": name, "alpha": best_alpha, "knee_nrmse_pct": knee, "thigh_nrmse_pct": thigh,
                    "knee_ratio_to_mean": knee / base[0], "thigh_ratio_to_mean": thigh / base[1],
                    "n_train": len(tr), "n_test": len(te)})
    return pd.DataFrame(out)


def learning_curve(ds, genome, model_cfg, train_cfg, seed: int, n_seeds: int, order: list[str]) -> pd.DataFrame:
    """The network (fixed genome, raw output, no knee blend) trained on the first n train tests of ``order``
    (n = 1 .. len), scored on the held-out pairs beside the mean trajectory of the same train pairs."""
    from obstacle_phase.model.stages import train_final

    test = ds.take(ds.split == "test")
    rows = []
    for n in range(1, len(order) + 1):
        train = ds.take((ds.split == "train") & np.isin(ds.subject, order[:n]))
        if len(train) < 4:
            continue
        k, th = [], []
        for s in range(n_seeds):
            p = train_final(train, genome, model_cfg, train_cfg, seed, s)
            pt, pk = p.predict(test.ankle_height_mm, test.pre_thigh_deg, test.leg_length_mm)
            k.append(trajectory_metrics(pk, test.knee_deg)["nrmse_pct"])
            th.append(trajectory_metrics(pt, test.thigh_deg)["nrmse_pct"])
        mk = trajectory_metrics(np.broadcast_to(train.knee_deg.mean(0), test.knee_deg.shape), test.knee_deg)
        mt = trajectory_metrics(np.broadcast_to(train.thigh_deg.mean(0), test.thigh_deg.shape), test.thigh_deg)
        rows.append({"train_tests": "+".join(order[:n]), "n_train_pairs": len(train),
                     "knee_nrmse_pct": float(np.mean(k)), "thigh_nrmse_pct": float(np.mean(th)),
                     "mean_knee_nrmse_pct": mk["nrmse_pct"], "mean_thigh_nrmse_pct": mt["nrmse_pct"],
                     "knee_ratio": float(np.mean(k)) / mk["nrmse_pct"], "thigh_ratio": float(np.mean(th)) / mt["nrmse_pct"]})
    return pd.DataFrame(rows)
