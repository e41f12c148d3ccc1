"""The sampling-rate table as a figure (paper section IV: accuracy at 25-150 Hz), estimator and baselines."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from obstacle_phase.figures._methods import label, method_colours, method_style
from obstacle_phase.figures.common import apply_style, plt, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/rate_figure.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Reproduces the paper's sampling-rate test (section IV, 25-150 Hz): phase accuracy, progress RMSE "
           "and knee-command RMSE per sensor rate of the paper's feature-matching estimator, of this project's "
           "progress tracker (phase.method=tracker, the controller's default) and of each baseline, error bars "
           "one SD over model seeds.")


def plot_rate(rate_acc: pd.DataFrame, plot_cfg, *, png: Path) -> None:
    """Three panels over the sensor rate (Hz): phase accuracy (% of updates within the table's ``tolerance``), progress
    RMSE (% of cycle) and knee-command RMSE (deg), one line per method, +-1 SD over model seeds."""
    apply_style(plot_cfg)
    tolerance = float(rate_acc['tolerance'].iloc[0])  # the simulation's, carried in the table
    methods = list(dict.fromkeys(rate_acc["method"]))
    col = method_colours(methods, plot_cfg)
    fig, axes = plt.subplots(1, 3, figsize=(plot_cfg.width_in * 1.5, 0.5 * plot_cfg.width_in))
    panels = [("accuracy", 100, f"phase accuracy (% of updates within {100 * tolerance:g} %)"),
              ("progress_rmse", 100, "gait progress RMSE (% of cycle)"),
              ("knee_rmse_deg", 1, "knee command RMSE (deg)")]
    for ax, (key, scale, ylab) in zip(axes, panels):
        for m in methods:
            g = rate_acc[rate_acc["method"] == m].sort_values("rate_hz")
            ax.errorbar(g["rate_hz"], scale * g[key], yerr=scale * g[f"{key}_sd"], ms=3,
                        capsize=2, color=col[m], label=label(m), **method_style(m))
        ax.set_xlabel("sampling rate (Hz)")
        ax.set_ylabel(ylab)
    axes[0].set_ylim(bottom=0)
    axes[0].legend(fontsize=6, loc="lower right")
    fig.subplots_adjust(bottom=0.24, wspace=0.35)  # room for the axis labels and the caption below them
    save_figure(fig, plot_cfg, png=png,
                caption=CAPTION)
