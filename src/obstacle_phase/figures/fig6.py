"""The paper's Fig. 6: progress RMSE of the estimator per noise level, inset the worst match at 2.825 deg.

Plotting only: the per-level summary comes from :func:`obstacle_phase.sim.experiments.summarise_noise` and
the inset's arrays from :func:`obstacle_phase.sim.experiments.worst_match_inset`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from obstacle_phase.figures.common import apply_style, plt, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/fig6.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Reproduces the paper's Fig. 6: effect of noise on gait phase prediction. Bars: the estimator's "
           "progress RMSE per noise level (mean over noise seeds, +-1 SD); inset: the match with the largest "
           "error at the inset's level, sigma 2.825 deg or the nearest level of a coarser sweep: the current "
           "sequence CS (the thigh angles streamed so far, with noise, and without), the reference sequence RS "
           "(the network's predicted thigh) and the part of RS matched to CS, over gait progress in % of the "
           "cycle as the bars.")


def plot_fig6(summary: pd.DataFrame, inset: dict, plot_cfg, *, png: Path, pdf: Path | None = None) -> None:
    """Bars of the estimator's progress RMSE (% of the cycle) per sigma with +-1 SD over noise seeds, and the
    inset: noisy CS, true CS, the matched part and RS at the worst update of the inset's level.

    Parameters
    ----------
    summary
        Rows per (sigma_deg, method) with ``progress_rmse`` and ``progress_rmse_sd`` (progress units).
    inset
        ``cs_progress``, ``cs_noisy_deg``, ``cs_true_deg``, ``matched_progress``, ``matched_deg``,
        ``rs_progress``, ``rs_deg`` (degrees over progress in [0, 1]) and ``sigma_deg``, ``trial_id``,
        ``update_error``.
    """
    apply_style(plot_cfg)
    est = summary[summary["method"] == "estimator"].sort_values("sigma_deg")
    sig = est["sigma_deg"].to_numpy(float)
    width = 0.8 * (np.min(np.diff(sig)) if sig.size > 1 else 0.1)
    fig, ax = plt.subplots(figsize=(plot_cfg.width_in, 0.6 * plot_cfg.width_in))
    ax.bar(sig, 100 * est["progress_rmse"], width=width, color="tab:blue", label="progress RMSE (mean over seeds)")
    ax.errorbar(sig, 100 * est["progress_rmse"], yerr=100 * est["progress_rmse_sd"], fmt="none",
                ecolor="0.3", elinewidth=0.6, capsize=0, label="$\\pm$1 SD over noise seeds")
    ax.set_xlabel("noise level: Gaussian noise standard deviation on the thigh angle (deg)")
    ax.set_ylabel("gait progress RMSE (% of cycle)")
    ax.set_xlim(sig.min() - width, sig.max() + width)
    top = float(np.nanmax(100 * (est["progress_rmse"] + est["progress_rmse_sd"]))) if len(est) else 1.0
    ax.set_ylim(0, max(top, 1e-3) * 2.8)  # headroom: the inset and its labels stay above the bars
    ax.legend(loc="upper left", fontsize=7)

    ins = ax.inset_axes([0.45, 0.52, 0.53, 0.45])
    pct = 100.0  # progress in % of the cycle, as the main axis
    ins.plot(pct * np.asarray(inset["cs_progress"]), inset["cs_noisy_deg"], ".", ms=2.5, color="tab:red",
             label="CS (current sequence), with noise")
    ins.plot(pct * np.asarray(inset["cs_progress"]), inset["cs_true_deg"], "-", lw=1.2, color="k",
             label="CS without noise (real data)")
    ins.plot(pct * np.asarray(inset["matched_progress"]), inset["matched_deg"], "--", lw=1.4, color="tab:green",
             label="part of RS matched to CS")
    ins.plot(pct * np.asarray(inset["rs_progress"]), inset["rs_deg"], "-", lw=1.0, color="tab:blue", alpha=0.7,
             label="RS (reference sequence): predicted thigh")
    ins.axvline(0.0, color="0.5", lw=0.6, ls=":")  # the true onset; CS before it is the pre-window
    ins.set_xlabel("gait progress (% of cycle; < 0: before the true onset)", fontsize=6)
    ins.set_ylabel("thigh angle (deg)", fontsize=6)
    ins.tick_params(labelsize=6)
    ins.set_title(f"worst match at sigma {float(inset['sigma_deg']):g} deg: trial {inset['trial_id']}, "
                  f"error {100 * float(inset['update_error']):.1f} %", fontsize=6)
    # beside the inset, under the bars' legend: inside the inset it would cover the curves
    ins.legend(fontsize=5, loc="upper right", bbox_to_anchor=(-0.16, 0.72), borderaxespad=0.0)
    save_figure(fig, plot_cfg, png=png, pdf=pdf,
                caption=CAPTION)
