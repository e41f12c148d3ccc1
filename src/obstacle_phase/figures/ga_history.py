"""The GA history: best and mean fitness per generation (paper section II-B's genetic search, METHOD section 5).

Plotting only: the per-generation summary comes from ``history.csv`` via ``search.ga.history_summary``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.ticker import MaxNLocator

from obstacle_phase.figures.common import apply_style, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/ga_history.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("GA history of the paper's genetic architecture search (section II-B; METHOD section 5): best and "
           "mean fitness per generation (w1 progress RMSE % + w2 angle RMSE deg + w3 modelled inference cost "
           "ms, lower is better); right: the best candidate's three terms per generation.")


def plot_ga_history(history: pd.DataFrame, plot_cfg, png: Path | None = None, pdf: Path | None = None) -> str:
    """Draw best and mean fitness per generation (and the best candidate's terms) from ``history.csv``."""
    from obstacle_phase.search.ga import history_summary

    summary = history_summary(history)
    apply_style(plot_cfg)
    w = float(plot_cfg.width_in)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(w, w * 0.48))
    g = summary.generation.to_numpy() + 1
    ax.plot(g, summary.best_fitness, marker="o", ms=3, label="best")
    ax.plot(g, summary.mean_fitness, marker="s", ms=3, label="mean")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (% + deg + ms, weighted)")
    ax.set_title("Fitness per generation", fontsize=9)
    ax.legend(fontsize=8)
    best = history.loc[history.groupby("generation").fitness.idxmin()]
    ax2.plot(g, best.progress_rmse_pct.to_numpy(), marker="o", ms=3, label="progress RMSE (%)")
    ax2.plot(g, best.angle_rmse_deg.to_numpy(), marker="s", ms=3, label="angle RMSE (deg)")
    ax2.plot(g, best.inference_cost_ms.to_numpy(), marker="^", ms=3, label="inference cost (ms)")
    ax2.set_xlabel("generation")
    for a in (ax, ax2):
        a.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax2.set_ylabel("term value (%, deg or ms)")
    ax2.set_title("Fitness terms of the best candidate", fontsize=9)
    ax2.legend(fontsize=7)
    fig.tight_layout(rect=(0, 0.1, 1, 1))  # room for the two-line caption below
    pop = int(history.groupby("generation").size().max())
    caption = f"{CAPTION} This run: population {pop}, {len(g)} generations."
    save_figure(fig, plot_cfg, png=png, pdf=pdf, caption=caption)
    return caption
