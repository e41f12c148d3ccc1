"""The paper's Fig. 5: predicted vs true trailing thigh and knee trajectories over the crossing, per test trial.

Paper section III, Fig. 5 (METHOD sections 4, 7): each held-out test trial in its own shade; the true trajectory
solid, the prediction dashed (the mean over the model seeds; the knee after the local onset adjustment).
Plotting only: the arrays come from ``predictions.npz``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from obstacle_phase.figures.common import apply_style, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/fig5.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Reproduces the paper's Fig. 5: predicted (dashed) vs true (solid) trailing thigh and knee "
           "trajectories over the obstacle-crossing swing for every held-out test trial, one shade per trial. "
           "Prediction: the mean over the model seeds of the GA-selected network retrained on all training "
           "trials; knee after the local onset adjustment (METHOD section 4). Panel titles: normalised RMSE (% "
           "of the true range) and Pearson r, averaged over trials and seeds.")


def plot_fig5(pred: dict, plot_cfg, png: Path | None = None, pdf: Path | None = None,
              metrics: dict | None = None) -> str:
    """Draw Fig. 5 from the arrays of ``predictions.npz``; ``metrics`` {joint: (nrmse_pct, r)} go in titles.

    Returns the caption.
    """
    apply_style(plot_cfg)
    w = float(plot_cfg.width_in)
    fig, axes = plt.subplots(1, 2, figsize=(w, w * 0.5))
    n = pred["thigh_true_deg"].shape[0]
    L = pred["thigh_true_deg"].shape[1]
    x = np.linspace(0.0, 100.0, L)
    colours = plt.get_cmap("viridis")(np.linspace(0.05, 0.9, max(n, 1)))
    for ax, joint, label in ((axes[0], "thigh", "Thigh"), (axes[1], "knee", "Knee")):
        true = pred[f"{joint}_true_deg"]
        mean_pred = pred[f"{joint}_pred_deg"].mean(axis=0)
        for i in range(n):
            ax.plot(x, true[i], color=colours[i], lw=1.2)
            ax.plot(x, mean_pred[i], color=colours[i], lw=1.2, ls="--")
        title = f"{label} angle"
        if metrics and joint in metrics:
            title += f" (NRMSE {metrics[joint][0]:.2f} %, r {metrics[joint][1]:.3f})"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("gait progress of the crossing swing (%)")
        ax.set_ylabel(f"{joint} angle (deg)")
        ax.set_xlim(0, 100)
    handles = [Line2D([], [], color="0.3", lw=1.2, label="true"),
               Line2D([], [], color="0.3", lw=1.2, ls="--", label="predicted")]
    lo, hi = axes[1].get_ylim()
    axes[1].set_ylim(lo, hi + 0.4 * (hi - lo))  # headroom: the legend above every curve, never over one
    axes[1].legend(handles=handles, loc="upper right", fontsize=7, ncol=2, title=f"{n} test trials, one shade each",
                   title_fontsize=7)
    fig.tight_layout(rect=(0, 0.14, 1, 1))  # room for the three-line caption below
    n_seeds = pred["thigh_pred_deg"].shape[0]
    caption = f"{CAPTION} This run: {n} test trials, {n_seeds} model seed(s)."
    save_figure(fig, plot_cfg, png=png, pdf=pdf, caption=caption)
    return caption
