"""The real-crossing table (``results/tables/real_phase.csv``) as a figure: the paper's rate and noise claims
tested on the Xu 2025 crossings, every method, both reference kinds, all subjects and the held-out ones."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from obstacle_phase.figures._methods import label, method_colours, method_style
from obstacle_phase.figures.common import apply_style, plt, save_figure

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/real_phase_figure.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Tests the paper's section IV claims (100 % phase accuracy at 25-150 Hz; progress RMSE within 2.4 % "
           "up to sigma 3 deg) on real crossings: Xu et al. 2025 hip angles, 75-300 mm obstacles, each swing "
           "streamed with its preceding stance on a drawn clock. Accuracy and progress RMSE of every method per "
           "sampling rate and per noise level, for both reference kinds; the paper's claims in grey; thin dotted "
           "lines: the held-out subjects alone.")

REFERENCE_LABELS = {"loo_mean": "reference: leave-one-out mean (good predictor)",
                    "loo_perturbed": "reference: that mean perturbed as a network errs"}


def plot_real_phase(table: pd.DataFrame, plot_cfg, *, png: Path, paper_accuracy_pct: float = 100.0,
                    paper_rmse_pct: float = 2.4) -> None:
    """One row per reference kind; columns: phase accuracy (% of updates within the table's tolerance) and
    progress RMSE (% of swing) over the rate (Hz) at sigma 0, and progress RMSE over the noise sigma (deg) at
    the noise rate. Thick lines: all subjects; thin dotted: the held-out subjects only. Grey lines: the paper's
    claims (100 % accuracy at 25-150 Hz, RMSE within 2.4 % up to sigma 3 deg)."""
    apply_style(plot_cfg)
    tolerance = float(table["tolerance"].iloc[0])
    methods = list(dict.fromkeys(table["method"]))
    refs = list(dict.fromkeys(table["reference"]))
    col = method_colours(methods, plot_cfg)
    rate_sigma = float(table["sigma_deg"].min())
    per_sigma = table.groupby("rate_hz")["sigma_deg"].nunique()
    noise_rate = float(per_sigma.idxmax())
    fig, axes = plt.subplots(len(refs), 3, figsize=(plot_cfg.width_in * 1.6, 0.5 * plot_cfg.width_in * len(refs)
                                                    + 0.6), squeeze=False)
    held = table.loc[table["split"] == "held_out", "subjects"]
    held_name = f" ({held.iloc[0]})" if len(held) else ""
    for i, ref in enumerate(refs):
        t = table[table["reference"] == ref]
        for split, lw, extra in (("all", 1.4, {}), ("held_out", 0.8, {"linestyle": ":", "marker": None})):
            s = t[t["split"] == split]
            if s.empty:
                continue
            for m in methods:
                g = s[s["method"] == m]
                style = {**method_style(m), **extra}
                lab = label(m) if split == "all" else None
                r = g[g["sigma_deg"] == rate_sigma].sort_values("rate_hz")
                axes[i, 0].plot(r["rate_hz"], 100 * r["accuracy"], color=col[m], lw=lw, ms=3, label=lab, **style)
                axes[i, 1].plot(r["rate_hz"], 100 * r["progress_rmse"], color=col[m], lw=lw, ms=3, **style)
                n = g[g["rate_hz"] == noise_rate].sort_values("sigma_deg")
                axes[i, 2].plot(n["sigma_deg"], 100 * n["progress_rmse"], color=col[m], lw=lw, ms=3, **style)
        axes[i, 0].axhline(paper_accuracy_pct, color="0.5", lw=0.8, label="paper's claim")
        axes[i, 2].axhline(paper_rmse_pct, color="0.5", lw=0.8)
        axes[i, 0].set_ylabel(f"accuracy (% within {100 * tolerance:g} %)")
        axes[i, 1].set_ylabel("progress RMSE (% of swing)")
        axes[i, 2].set_ylabel("progress RMSE (% of swing)")
        axes[i, 0].set_title(REFERENCE_LABELS.get(ref, ref), fontsize=8, loc="left")
        for ax in axes[i]:
            ax.set_ylim(bottom=0)
        axes[i, 0].set_xlabel(f"sampling rate (Hz), sigma {rate_sigma:g} deg")
        axes[i, 1].set_xlabel(f"sampling rate (Hz), sigma {rate_sigma:g} deg")
        axes[i, 2].set_xlabel(f"noise sigma on the thigh (deg), {noise_rate:g} Hz")
    axes[0, 0].plot([], [], color="0.3", lw=0.8, linestyle=":", label=f"held-out subjects{held_name}")
    axes[0, 0].legend(fontsize=5.5, loc="lower left")
    fig.tight_layout(rect=(0, 0.09, 1, 1))  # room for the three-line caption below
    save_figure(fig, plot_cfg, png=png,
                caption=CAPTION)
