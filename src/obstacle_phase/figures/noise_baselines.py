"""The noise sweep for every method: the estimator beside the paper's unmeasured baselines over sigma."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from obstacle_phase.figures._methods import label, method_colours, method_style
from obstacle_phase.figures.common import apply_style, plt, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/noise_baselines.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Extends the paper's Fig. 6 to the baselines it names but never measures: progress RMSE and phase "
           "accuracy over the noise sigma for the paper's feature-matching estimator, this project's progress "
           "tracker (phase.method=tracker, the controller's default), the time-based estimate, piecewise linear "
           "between thigh extrema and the thigh phase portrait, on the same noisy streams (band: +-1 SD over "
           "noise seeds).")


def plot_noise_baselines(summary: pd.DataFrame, plot_cfg, *, png: Path) -> None:
    """Progress RMSE (% of cycle) and phase accuracy (% of updates within the table's ``tolerance``) over the noise
    sigma (deg), one line per method with a +-1 SD band over noise seeds (rows of ``summarise_noise``)."""
    apply_style(plot_cfg)
    tolerance = float(summary['tolerance'].iloc[0])  # the simulation's, carried in the table
    methods = list(dict.fromkeys(summary["method"]))
    col = method_colours(methods, plot_cfg)
    fig, axes = plt.subplots(1, 2, figsize=(plot_cfg.width_in * 1.3, 0.55 * plot_cfg.width_in))
    for ax, (key, ylab) in zip(axes, [("progress_rmse", "gait progress RMSE (% of cycle)"),
                                      ("accuracy", f"phase accuracy (% within {100 * tolerance:g} %)")]):
        for m in methods:
            g = summary[summary["method"] == m].sort_values("sigma_deg")
            y, sd = 100 * g[key], 100 * g[f"{key}_sd"]
            ax.plot(g["sigma_deg"], y, ms=3, color=col[m], label=label(m), **method_style(m))
            ax.fill_between(g["sigma_deg"], y - sd, y + sd, color=col[m], alpha=0.2, lw=0)
        ax.set_xlabel("noise sigma on the thigh angle (deg)")
        ax.set_ylabel(ylab)
    axes[0].set_ylim(bottom=0)
    axes[1].legend(fontsize=6, loc="lower left")
    fig.subplots_adjust(bottom=0.24, wspace=0.3)  # room for the axis labels and the caption below them
    save_figure(fig, plot_cfg, png=png,
                caption=CAPTION)
