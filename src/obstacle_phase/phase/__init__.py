"""Real-time gait-progress estimation of the trailing-leg crossing swing (paper II-C, METHOD section 6).

Imports NumPy and numba only (no torch, Snakemake or Hydra), so a control loop can take it alone::

    from obstacle_phase.phase import PhaseEstimator
    est = PhaseEstimator(reference_thigh_deg=reference_thigh_deg, reference_knee_deg=reference_knee_deg)
    e = est.update(t_s, thigh_deg)   # e.progress, e.knee_command_deg, e.valid, e.match_end, e.params, ...

:func:`make_estimator` builds the method ``config.method`` names: ``"paper"`` (:class:`PhaseEstimator`, the
paper's DTW feature match) or ``"tracker"`` (:class:`obstacle_phase.phase.tracker.ProgressTracker`).
"""

from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.estimator import PhaseEstimator
from obstacle_phase.phase.method import Estimate, PhaseMethod
from obstacle_phase.phase.stream import run_stream


def make_estimator(*, reference_thigh_deg, reference_knee_deg, expected_swing_s: float | None = None,
                   config: PhaseConfig | None = None):
    """The progress estimator ``config.method`` names (``"paper"`` or ``"tracker"``), on this reference.

    ``expected_swing_s`` (s) centres the tracker's rate prior (None: ``config.tracker.expected_swing_s``); the
    paper's estimator does not use it. Both have ``reset()`` and ``update(t_s, thigh_deg) -> Estimate``.
    """
    c = config or PhaseConfig()
    if c.method == "tracker":
        from obstacle_phase.phase.tracker import ProgressTracker

        return ProgressTracker(reference_thigh_deg=reference_thigh_deg, reference_knee_deg=reference_knee_deg,
                               expected_swing_s=expected_swing_s, config=c)
    return PhaseEstimator(reference_thigh_deg=reference_thigh_deg, reference_knee_deg=reference_knee_deg,
                          config=c)


__all__ = ["Estimate", "PhaseConfig", "PhaseEstimator", "PhaseMethod", "make_estimator", "run_stream"]
