"""Figure of a controller replay: the recording's signals and every decision on one time axis.

Plotting only: it takes the inputs and the controller's commands already computed by
:func:`obstacle_phase.control.replay.replay_recording`. For readers without Foxglove.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from obstacle_phase.figures.common import apply_style, headroom, plt, save_figure

_COLORS = {"stance": "#dddddd", "level_swing": "#b9d7ea", "crossing": "#f6c28b", "fault": "#f08080"}

#: the crossing's progress method by ``phase.method`` (the controller's ``ControllerConfig.phase``)
PROGRESS_METHODS = {"tracker": "the progress tracker (phase.method=tracker)",
                    "paper": "the paper's DTW feature-matching estimator (phase.method=paper)"}

#: the figure's caption; the footer adds the progress method this replay ran
CAPTION = ("Continuous-gait controller replayed over one recording. Extends the paper's Fig. 6 (gait progress of "
           "one crossing swing) to the whole recording: shaded spans are the controller's states; the knee set "
           "point follows the level-walking reference (thigh phase portrait) in level swings and, in the "
           "crossing, the predicted knee at the progress estimated along the predicted thigh.")


def _shade(ax, t, states) -> None:
    """Background spans per controller state."""
    start = 0
    for i in range(1, len(states) + 1):
        if i == len(states) or states[i] != states[start]:
            if states[start] != "stance":
                ax.axvspan(t[start], t[min(i, len(t) - 1)], color=_COLORS[states[start]], alpha=0.5, lw=0)
            start = i


def plot_replay(inputs: dict, commands: list, predictions: list, trial_id: str, png: Path, plot_cfg=None,
                method: str | None = None) -> Path:
    """Three panels (thigh and sound ankle, knee measured and commanded, progress) to ``png``; returns it.

    ``method``: the crossing's ``phase.method`` the controller ran (default: ``ControllerConfig``'s), named in
    the caption.
    """
    from matplotlib.patches import Patch

    from obstacle_phase.config import PlotConfig

    plot_cfg = plot_cfg or PlotConfig()
    if method is None:
        from obstacle_phase.control.config import ControllerConfig

        method = ControllerConfig().phase.method
    method = str(getattr(method, "value", method))
    apply_style(plot_cfg)
    t = np.asarray(inputs["t_s"], float)
    states = [c.state for c in commands]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(plot_cfg.width_in, 7.0))
    ax = axes[0]
    ax.plot(t, inputs["thigh_deg"], color="C0", label="trailing thigh (measured)")
    ax.set_ylabel("thigh angle (deg)")
    ax2 = ax.twinx()
    ax2.plot(t, inputs["ankle_height_mm"], color="C2", ls="--", label="sound ankle height (IMU)")
    ax2.set_ylabel("ankle height (mm)")
    ax2.grid(False)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax = axes[1]
    ax.plot(t, inputs["knee_deg"], color="C0", label="knee (measured)")
    ax.plot(t, [c.knee_set_point_deg for c in commands], color="C3", label="knee set point (controller)")
    ax.set_ylabel("knee angle (deg)")
    headroom(ax, 0.45)
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    ax = axes[2]
    ax.plot(t, [100.0 * c.progress for c in commands], color="C1", label="estimated progress")
    ax.set_ylabel("swing progress (%)")
    ax.set_xlabel("time (s, mocap clock)")
    for a in axes:
        _shade(a, t, states)
    patches = [Patch(color=_COLORS[s], alpha=0.5, label=s.replace("_", " ")) for s in ("level_swing", "crossing",
                                                                                        "fault")]
    for a in (axes[0], ax2, axes[2]):  # room above the curves for the legends
        headroom(a, 0.6 if a is not axes[2] else 0.35)
    axes[0].legend(h1 + h2 + patches, l1 + l2 + [p.get_label() for p in patches], loc="upper left", fontsize=7,
                   ncol=3)
    axes[2].legend(loc="upper left", fontsize=7)
    n_faults = sum(1 for a, b in itertools.pairwise(states) if b == "fault" and a != "fault")
    fig.suptitle(f"Controller replay of {trial_id}: {len(predictions)} crossing(s) entered, {n_faults} fault(s)")
    fig.tight_layout()
    caption = f"{CAPTION} Crossing progress by {PROGRESS_METHODS.get(method, f'phase.method={method}')}."
    save_figure(fig, plot_cfg, png=Path(png), caption=caption)
    return Path(png)
