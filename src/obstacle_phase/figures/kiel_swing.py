"""Fig. 3 on a real crossing: the Kiel recording's trailing-leg swing (thigh and knee), pre-angle and target apart.

Left: thigh and knee angle against time around the crossing, the pre-angle window and the target segment
shaded; right: the paper's Fig. 3 plane (thigh vs knee) of the same swing. Colours as :mod:`figures.fig3`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.figures.common import apply_style, save_figure
from obstacle_phase.figures.fig3 import PRE_COLOUR, TARGET_COLOUR

#: the figure's caption, written once: the footer of the saved figure and the report's
#: ``workflow/report/real_kiel_swing.rst`` (tests/workflow/test_captions.py keeps them equal)
CAPTION = ("Fig. 3 reproduced on a real crossing: the trailing (left) leg of the Kiel validation recording "
           "(Warmerdam et al. 2021, BIDS-motion, optical markers, mocap only). Thigh = iliac (ASIS) marker to a "
           "virtual knee point (functional knee centre of the thigh and shank clusters: the set has no knee "
           "marker); knee = thigh minus shank (knee point to malleolus). Magenta: pre-angle window before the "
           "thigh minimum; green: target from that minimum to the next knee minimum. Left: against time; right: "
           "the thigh-knee plane of Fig. 3. Knee angles below 0 (at the swing's end, the heel strike, and a few "
           "degrees in stance) are the marker model's, not a hyperextended knee: the thigh line starts at the iliac marker, in front of and above the hip joint, "
           "and both lines meet at a computed knee point, so the thigh cluster's motion on soft tissue at the "
           "fast knee extension and heel strike reads as extension.")


def plot_kiel_swing(angles_path: Path, segments_path: Path, trials_path: Path, plot_cfg,
                    png: Path) -> str:
    """Draw the figure from the Kiel ``angles.parquet``, ``segments.parquet`` and ``trials.csv``; returns
    the caption."""
    angles = pd.read_parquet(angles_path)
    seg = pd.read_parquet(segments_path)
    if seg.empty:
        raise DataError(f"{segments_path}: no segments; expected the Kiel crossing")
    row = seg.iloc[0]
    a = angles[angles["trial_id"] == row["trial_id"]].sort_values("t_s")
    if a.empty:
        raise DataError(f"{angles_path}: trial {row['trial_id']}: no angles")
    t, th, kn = (a[c].to_numpy(float) for c in ("t_s", "thigh_deg", "knee_deg"))
    apply_style(plot_cfg)
    w = float(plot_cfg.width_in)
    fig, (ax_t, ax_p) = plt.subplots(1, 2, figsize=(w, w * 0.5), gridspec_kw={"width_ratios": [1.4, 1.0]})
    t0, t_on, t1 = float(row["pre_start_t_s"]), float(row["onset_t_s"]), float(row["end_t_s"])
    span = t1 - t0
    view = (t >= t0 - 1.0 * span) & (t <= t1 + 0.6 * span)
    ax_t.plot(t[view], th[view], color="0.25", lw=1.2, label="Thigh angle (iliac to virtual knee)")
    ax_t.plot(t[view], kn[view], color="0.25", lw=1.2, ls="--", label="Knee angle (thigh - shank)")
    ax_t.axvspan(t0, t_on, color=PRE_COLOUR, alpha=0.18, lw=0, label="Pre-angle window")
    ax_t.axvspan(t_on, t1, color=TARGET_COLOUR, alpha=0.15, lw=0, label="Target 'Angle' segment")
    ax_t.set_xlabel("Time (s, mocap clock)")
    ax_t.set_ylabel("Angle (deg, flexion +)")
    lo, hi = ax_t.get_ylim()
    ax_t.set_ylim(lo, hi + 0.6 * (hi - lo))  # headroom: the legend never covers a curve
    ax_t.legend(loc="upper left", fontsize=6.5, frameon=True, ncol=2)
    for lo, hi, colour, lw, label in ((t0, t_on, PRE_COLOUR, 1.8, "Pre-angle"),
                                      (t_on, t1, TARGET_COLOUR, 1.4, "Target 'Angle'")):
        inside = (t > lo) & (t < hi)
        tt = np.concatenate([[lo], t[inside], [hi]])
        ax_p.plot(np.interp(tt, t, th), np.interp(tt, t, kn), color=colour, lw=lw, label=label)
    ax_p.plot([np.interp(t_on, t, th)], [np.interp(t_on, t, kn)], "o", mfc="none", mec="black", ms=5,
              label="Swing onset (thigh minimum)")
    ax_p.set_xlabel("Thigh angle, trailing leg (deg)")
    ax_p.set_ylabel("Knee angle, trailing leg (deg)")
    ax_p.legend(loc="upper left", fontsize=6.5, frameon=True)
    lo, hi = ax_p.get_ylim()
    ax_p.set_ylim(lo, hi + 0.35 * (hi - lo))
    trials = pd.read_csv(trials_path)
    height = float(row["obstacle_height_mm"])
    fig.suptitle(f"Kiel validation set, sub-{row['subject']} obstacleHigh: trailing (left) leg over a "
                 f"{height:.0f} mm obstacle", fontsize=9)
    caption = (f"{CAPTION} This recording: {trials['source'].iloc[0] if len(trials) else ''}, "
               f"{float(row['mocap_rate_hz']):.2f} Hz; pre-angle {t_on - t0:.2f} s, swing {t1 - t_on:.2f} s; knee "
               f"{float(np.interp(t1, t, kn)):.0f} deg at the swing's end, {float(np.interp(t1 + 0.15, t, kn)):.0f} "
               f"deg 0.15 s later.")
    fig.tight_layout(rect=(0, 0.17, 1, 0.95))
    save_figure(fig, plot_cfg, png=png, caption=caption)
    return caption
