"""Synthetic crossing swings beside the real ones (no paper figure: a check of the data
every paper figure here rests on)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from obstacle_phase.figures.common import apply_style, plt, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/realism_figure.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Realism of the synthetic swings (not a paper figure): mean +- between-trial SD of the synthetic "
           "trailing and leading swings beside the real Xu 2025 crossings, one column per obstacle height (both "
           "limbs pooled; roles not labelled). Table: results/tables/realism.csv.")

COLORS = {"real": "0.2", "trailing": "tab:blue", "leading": "tab:orange"}


def plot_realism(curves: dict, plot_cfg, png: Path, group: str = "calibration") -> None:
    """Mean +- between-trial SD of thigh (offset removed: curves minus their mean) and knee over the swing,
    per obstacle height, real (``group`` subjects) beside each synthetic role. ``curves``: the second value of
    :func:`obstacle_phase.sim.realism.realism_table`."""
    apply_style(plot_cfg)
    heights = sorted(curves)
    fig, axes = plt.subplots(2, len(heights), figsize=(4.2 * len(heights), 6.5), sharex=True, squeeze=False)
    share = np.linspace(0.0, 100.0, 101)
    for col, h in enumerate(heights):
        sources = {"real": curves[h]["real"].get(group)} | curves[h]["synthetic"]
        for row, joint in enumerate(("thigh", "knee")):
            ax = axes[row, col]
            for name, data in sources.items():
                if data is None or len(data[joint]) == 0:
                    continue
                c = data[joint]
                if joint == "thigh":
                    c = c - c.mean(axis=1, keepdims=True)
                m, sd = c.mean(axis=0), c.std(axis=0, ddof=1) if len(c) > 1 else np.zeros(c.shape[1])
                label = (f"real Xu 2025 ({group}, n={len(c)})" if name == "real"
                         else f"synthetic {name} (n={len(c)})")
                ax.plot(share, m, color=COLORS[name], label=label, lw=1.6)
                ax.fill_between(share, m - sd, m + sd, color=COLORS[name], alpha=0.18, lw=0)
            ax.set_title(f"{joint}, obstacle {h} mm", fontsize=10)
            ax.set_ylabel("thigh angle minus trial mean (deg)" if joint == "thigh" else "knee flexion (deg)")
            if row == 1:
                ax.set_xlabel("share of swing, thigh minimum to knee minimum (%)")
    axes[0, 0].legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    save_figure(fig, plot_cfg, png=png,
                caption=CAPTION)
