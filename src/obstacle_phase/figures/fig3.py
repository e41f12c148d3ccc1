"""The paper's Fig. 3: thigh vs knee angle of the trailing leg during obstacle crossing, one line per trial.

Paper section II-A, Fig. 3: "The magenta-colored angle data represents the data from the phase prior to the
obstacle-crossing stage, while the green-colored angle data corresponds to the phase during the
obstacle-crossing stage, which is the target data for prediction." The pre-angle and target windows are those
of ``segments.parquet`` (METHOD section 3); the angles are the unsmoothed ones of ``angles.parquet``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D

from obstacle_phase.errors import DataError
from obstacle_phase.figures.common import apply_style, save_figure

PRE_COLOUR = "#d62ad6"  # magenta, as the paper
TARGET_COLOUR = "#1a9a3a"  # green, as the paper

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/fig3.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Reproduces the paper's Fig. 3: hip (thigh) against knee angle of the trailing leg during obstacle "
           "crossing, one line per trial, each loop running clockwise from its swing-onset circle (the thigh "
           "minimum). Magenta: the pre-angle, the thigh before that minimum over segment.pre_fraction of the "
           "target's length; green: the target 'Angle' segment from that minimum to the next knee minimum, the "
           "network's prediction target (METHOD sections 2-3).")


def plot_fig3(angles_path: Path, segments_path: Path, plot_cfg, png: Path | None = None,
              pdf: Path | None = None):
    """Draw Fig. 3 from ``angles.parquet`` and ``segments.parquet`` and save it (PNG and/or PDF).

    Each trial contributes its pre-angle window (``pre_start_t_s`` .. ``onset_t_s``, magenta) and its target
    segment (``onset_t_s`` .. ``end_t_s``, green) as one line in the thigh (x, deg) - knee (y, deg) plane; the
    swing onset (thigh minimum) is marked with a dot. Returns the figure's caption.
    """
    angles = pd.read_parquet(angles_path)
    segments = pd.read_parquet(segments_path)
    if segments.empty:
        raise DataError(f"{segments_path}: no segments; expected at least one trial to plot")
    apply_style(plot_cfg)
    w = float(plot_cfg.width_in)
    fig, ax = plt.subplots(figsize=(w * 0.75, w * 0.65))
    groups = dict(tuple(angles.groupby("trial_id", sort=False)))
    onsets = []
    for row in segments.itertuples(index=False):
        g = groups.get(row.trial_id)
        if g is None:
            raise DataError(f"{angles_path}: trial {row.trial_id} of {segments_path} has no angles")
        t = g["t_s"].to_numpy(float)
        th = g["thigh_deg"].to_numpy(float)
        kn = g["knee_deg"].to_numpy(float)
        # the short pre-angle is drawn thicker and on top, or the many target lines would hide it
        for t0, t1, colour, lw, z in ((row.pre_start_t_s, row.onset_t_s, PRE_COLOUR, 1.6, 3),
                                      (row.onset_t_s, row.end_t_s, TARGET_COLOUR, 0.8, 2)):
            # the window's bounds are sub-frame: draw the frames inside plus the interpolated end points
            inside = (t > t0) & (t < t1)
            tt = np.concatenate([[t0], t[inside], [t1]])
            ax.plot(np.interp(tt, t, th), np.interp(tt, t, kn), color=colour, lw=lw, alpha=0.7, zorder=z)
        onsets.append((np.interp(row.onset_t_s, t, th), np.interp(row.onset_t_s, t, kn)))
    onsets = np.asarray(onsets)
    ax.scatter(onsets[:, 0], onsets[:, 1], s=10, facecolors="none", edgecolors="black", linewidths=0.6,
               zorder=4)
    n = len(segments)
    subjects = sorted(segments["subject"].astype(str).unique())
    pre_pct = _pre_percent(segments)
    handles = [
        Line2D([], [], color=PRE_COLOUR, lw=1.5, label=f"Pre-angle ({pre_pct:g} % of target, before onset)"),
        Line2D([], [], color=TARGET_COLOUR, lw=1.5, label="Target 'Angle' (thigh min. to next knee min.)"),
        Line2D([], [], color="black", marker="o", ms=4, mfc="none", lw=0, label="Swing onset (thigh minimum)"),
    ]
    # headroom above the loops so the legend never covers a line
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.28 * (hi - lo))
    ax.legend(handles=handles, loc="upper left", fontsize=7, frameon=True)
    ax.set_xlabel("Thigh angle, trailing leg (deg, flexion +)")
    ax.set_ylabel("Knee angle, trailing leg (deg, flexion +)")
    ax.set_title(f"Trailing leg during obstacle crossing: {n} trials, subject{'s' if len(subjects) > 1 else ''} "
                 f"{', '.join(subjects)}", fontsize=9)
    sources = sorted({"synthetic" if s == "synthetic" else "real" for s in segments["source"].astype(str)})
    caption = (f"{CAPTION} This run: {n} trials, {' + '.join(sources)} data, pre-angle {pre_pct:g} % of the "
               "target's length.")
    fig.tight_layout()
    # room below the axis label for the four-line caption that save_figure adds at the bottom
    fig.subplots_adjust(bottom=0.27)
    save_figure(fig, plot_cfg, png=png, pdf=pdf, caption=caption)
    return caption


def _pre_percent(segments: pd.DataFrame) -> float:
    """The pre-angle window as % of the target's length, read back from the segment times."""
    pct = 100 * (segments["onset_t_s"] - segments["pre_start_t_s"]) / (segments["end_t_s"]
                                                                      - segments["onset_t_s"])
    return float(np.round(np.median(pct), 1))
