"""The real-IMU run's headline rows and figures (results/awinda/; docs/awinda.md)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from obstacle_phase.sim.headline import COLUMNS

CAPTION = "real IMU crossings (Awinda laps), held-out subjects"
#: the premise's goal: the network's normalised RMSE at most this share of the mean trajectory's
GOAL_RATIO = 0.85


def headline(angle: pd.DataFrame, rate: pd.DataFrame, noise: pd.DataFrame, trigger: pd.DataFrame, paper,
             tests: str) -> pd.DataFrame:
    src = f"awinda {tests}"
    rows = []
    for joint in ("knee", "thigh"):
        r = angle[angle["joint"] == joint].iloc[0]
        pv = getattr(paper, f"{joint}_nrmse_pct")
        # a prediction holds only when it is at least as good as the paper AND beats the mean trajectory of
        # the train pairs (the same curve for every crossing says nothing about the method)
        beats = bool(r["nrmse_pct_mean"] < r["mean_traj_nrmse_pct"])
        rows.append({"claim": f"{joint} normalised RMSE (network)", "paper_value": pv,
                     "project_value": r["nrmse_pct_mean"], "project_sd": r["nrmse_pct_sd"],
                     "baseline_value": r["mean_traj_nrmse_pct"], "unit": "%",
                     "holds": bool(r["nrmse_pct_mean"] <= pv) and beats, "source": src,
                     "detail": (f"{int(r['n_test_pairs'])} test pairs, {int(r['n_seeds'])} seeds; mean trajectory "
                                f"{r['mean_traj_nrmse_pct']:.3g} %: the network "
                                f"{'beats' if beats else 'does NOT beat'} it")})
        rows.append({"claim": f"{joint} normalised RMSE (mean trajectory, no inputs)", "paper_value": np.nan,
                     "project_value": r["mean_traj_nrmse_pct"], "project_sd": 0.0, "unit": "%", "holds": np.nan,
                     "source": src, "detail": "mean of the train pairs: the figure the network must beat"})
        rows.append({"claim": f"{joint}: network / mean trajectory RMSE ratio <= {GOAL_RATIO:g}",
                     "paper_value": GOAL_RATIO, "project_value": r["ratio_to_mean"], "project_sd": np.nan,
                     "unit": "ratio", "holds": bool(r["ratio_to_mean"] <= GOAL_RATIO), "source": src,
                     "detail": (f"the premise; like to like (both blended onto the measured onset knee): "
                                f"{r['ratio_adjusted']:.3f}, raw network / mean: {r['ratio_raw']:.3f}")})
        pr = getattr(paper, f"{joint}_r")
        beats_r = bool(r["r_mean"] > r["mean_traj_r"])
        rows.append({"claim": f"{joint} Pearson r (network)", "paper_value": pr, "project_value": r["r_mean"],
                     "project_sd": r["r_sd"], "baseline_value": r["mean_traj_r"], "unit": "",
                     "holds": bool(r["r_mean"] >= pr) and beats_r, "source": src,
                     "detail": (f"mean trajectory r {r['mean_traj_r']:.3f}: the network "
                                f"{'beats' if beats_r else 'does NOT beat'} it")})
    r40 = rate[(rate["rate_hz"] >= 40 - 1e-9) & (rate["reference"] == "network")]
    best = r40.sort_values(["accuracy", "progress_rmse"], ascending=[False, True]).iloc[0]
    rows.append({"claim": "best method, network reference, 40 Hz: updates within 5 % >= 90 %",
                 "paper_value": 90.0, "project_value": 100 * best["accuracy"], "project_sd": np.nan, "unit": "%",
                 "holds": bool(best["accuracy"] >= 0.9), "source": src, "detail": f"method {best['method']}"})
    rows.append({"claim": "best method, network reference, 40 Hz: progress RMSE <= 4 %", "paper_value": 4.0,
                 "project_value": 100 * best["progress_rmse"], "project_sd": np.nan, "unit": "%",
                 "holds": bool(best["progress_rmse"] <= 0.04), "source": src, "detail": f"method {best['method']}"})
    est = rate[(rate["method"] == "estimator") & (rate["reference"] == "network")]
    w = est.sort_values("accuracy").iloc[0]
    rows.append({"claim": f"estimator accuracy at every rate {est['rate_hz'].min():g}-{est['rate_hz'].max():g} Hz "
                 "(worst rate)", "paper_value": 100.0, "project_value": 100 * w["accuracy"], "project_sd": np.nan,
                 "unit": "%", "holds": bool(w["accuracy"] >= 1.0 - 1e-12), "source": src,
                 "detail": f"worst at {w['rate_hz']:g} Hz; lower rates down-sampled from 40 Hz, never up-sampled"})
    ns = noise[(noise["method"] == "estimator") & (noise["reference"] == "network")]
    top = ns.sort_values("sigma_deg").iloc[-1]
    rows.append({"claim": f"estimator progress RMSE within {100 * paper.noise_progress_rmse_max:g} % up to sigma "
                 f"{top['sigma_deg']:g} deg", "paper_value": 100 * paper.noise_progress_rmse_max,
                 "project_value": 100 * ns["progress_rmse"].max(), "project_sd": np.nan, "unit": "%",
                 "holds": bool(ns["progress_rmse"].max() <= paper.noise_progress_rmse_max), "source": src,
                 "detail": "40 Hz, noise on top of the sensors' own"})
    tot = trigger[trigger["test"] == "all"].iloc[0]
    rows.append({"claim": f"thigh trigger: crossings entered ({int(tot['crossings'])} trailing swings)",
                 "paper_value": np.nan, "project_value": float(tot["entered"]), "project_sd": np.nan, "unit": "count",
                 "holds": np.nan, "source": src, "detail": f"missed {int(tot['missed'])}"})
    rows.append({"claim": f"thigh trigger: false entries ({int(tot['level_strides'])} level strides)",
                 "paper_value": np.nan, "project_value": float(tot["false_entries"]), "project_sd": np.nan,
                 "unit": "count", "holds": np.nan, "source": src, "detail": "controller replayed over the test sessions"})
    return pd.DataFrame(rows, columns=COLUMNS)


def markdown(df: pd.DataFrame) -> str:
    lines = [f"# Headline on {CAPTION}", "", "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for r in df.itertuples(index=False):
        cells = [f"{v:.4g}" if isinstance(v, float) and np.isfinite(v) else ("" if isinstance(v, float) else str(v))
                 for v in r]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _save(fig, path):
    from pathlib import Path

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def fig_prediction(test, pred: dict, mean_th, mean_kn, path, n_show: int = 4) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    u = np.linspace(0, 100, test.thigh_deg.shape[1])
    idx = np.linspace(0, len(test) - 1, min(n_show, len(test))).round().astype(int)
    fig, axes = plt.subplots(2, len(idx), figsize=(3.2 * len(idx), 5.5), sharex=True, squeeze=False)
    for c, i in enumerate(idx):
        for r, (joint, mean) in enumerate((("thigh", mean_th), ("knee", mean_kn))):
            ax = axes[r, c]
            ax.plot(u, getattr(test, f"{joint}_deg")[i], "k", label="measured")
            ax.plot(u, pred[f"{joint}_pred_deg"][0][i], "C0", label="network (seed 0)")
            ax.plot(u, mean, "C1--", label="mean trajectory")
            ax.set_title(f"{test.trial_id[i]}", fontsize=8)
            ax.set_ylabel(f"{joint} angle (deg)")
            if r == 1:
                ax.set_xlabel("trailing swing (%)")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Fig. 5 reproduced on {CAPTION}: predicted trailing thigh and knee", fontsize=9)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)


def _method_lines(df: pd.DataFrame, x: str, y: str, xlabel: str, ylabel: str, title: str, path) -> None:
    """One line per (method, reference): network reference solid, mean reference dotted."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4))
    for (method, ref), g in df.groupby(["method", "reference"], sort=False):
        g = g.sort_values(x)
        ax.plot(g[x], 100 * g[y], "-o" if ref == "network" else ":x", ms=3, label=f"{method} ({ref} reference)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)


def fig_noise(summary: pd.DataFrame, path) -> None:
    _method_lines(summary, "sigma_deg", "progress_rmse", "added thigh noise sigma (deg)", "progress RMSE (%)",
                  f"Fig. 6 reproduced on {CAPTION}, 40 Hz", path)


def fig_rate(rate: pd.DataFrame, path) -> None:
    _method_lines(rate, "rate_hz", "accuracy", "sampling rate (Hz; 25 and 20 down-sampled from 40)",
                  "updates within 5 % of true progress (%)",
                  f"Phase accuracy against sampling rate, {CAPTION}", path)
