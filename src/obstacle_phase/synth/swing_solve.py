"""The crossing swing's solve: clearance as a constraint, the real joint curves as the objective.

Per crossing swing (lead and trailing) the free parts of the crossing (:class:`CrossingFreeParts`: a change of
the drawn timing shift, a small mid-swing offset of thigh and knee, the pelvic tilt's amplitude, the pelvis's
forward path over the swing, its height following the stance leg) are solved with
:func:`scipy.optimize.minimize` (SLSQP, warm-started from the drawn curves, deterministic: no random draw
here) so that

- the toe passes above the obstacle's top by at least ``solve.toe_clearance_min_mm``, and by the drawn
  clearance (``SynthTrial.params`` ``*_clearance_target_mm``, drawn from the published clearances) as far as
  the objective allows: its shortfall is charged by ``solve.clearance_cost_deg2``,
- the whole sole (heel-toe line) passes above it by ``solve.sole_clearance_min_mm``,
- toe, heel and malleolus stay outside the obstacle's side-view box by ``solve.outside_margin_mm`` at every
  instant (also while the foot rises in front of it and lands behind it),
- the pelvis keeps moving forward,

while the hip and knee curves stay as close as possible (mean squared difference, deg^2) to the ones the
drawn gains and timing give (the Xu 2025 curves drawn for that trial), with the pelvis and tilt changes
charged by ``solve.pelvis_cost_deg2`` per 50 mm (per ``solve.tilt_scale_share`` of the tilt). Around it,
:func:`obstacle_phase.synth.generator.simulate` moves the lead swing along the pelvis's path (the lead foot
landing further ahead of or behind the pelvis, ``solve.lead_offset_changes_mm``, a placement) until both
swings clear, and :func:`obstacle_phase.synth.dataset.clearing_trial` draws a refused trial again. The solve runs on
every ``solve.grid_step``-th sample and is checked on the full grid; a swing that cannot clear raises
:class:`ClearanceError` (one line naming the swing and the obstacle), so the trial is never written.
"""

from __future__ import annotations

from dataclasses import astuple, dataclass

import numpy as np
from scipy.optimize import minimize

from obstacle_phase.synth.foot_box import ClearanceError, clearance_mm, foot_box_distance_mm

__all__ = ["ClearanceError", "CrossingFreeParts", "foot_box_distance_mm", "solve_crossing"]


@dataclass(frozen=True)
class CrossingFreeParts:
    """The free parts of one crossing swing (zero = the drawn curves on the planned pelvis)."""

    timing_shift_change: float = 0.0  # share of the swing, added to the drawn timing shift
    thigh_offset_deg: float = 0.0  # mid-swing C2 bump added to the hip angle
    knee_offset_deg: float = 0.0  # mid-swing C2 bump added to the knee angle
    tilt_scale: float = 1.0  # the configured pelvic tilt's amplitude times this
    pelvis_shift_mm: float = 0.0  # pelvis forward shift at mid-swing (symmetric C2 bump)
    pelvis_skew_mm: float = 0.0  # antisymmetric part of the shift (later / earlier in the swing)


#: scale of each free part in the solver's units (the parts are solved as multiples of these)
_SCALES = np.array([0.05, 5.0, 5.0, 0.5, 50.0, 50.0])
_ZERO = np.array(astuple(CrossingFreeParts()))


def _parts(x: np.ndarray) -> CrossingFreeParts:
    return CrossingFreeParts(*(_ZERO + x * _SCALES))


def solve_crossing(ctx, sw, cfg):
    """Solve one crossing swing (see module docstring). Returns (free parts, curves on the full grid, info)."""
    sc = cfg.solve
    if not sc.enabled:
        return CrossingFreeParts(), ctx.curves(sw.timing_shift, 0.0, 0.0, 1.0, (0.0, 0.0)), {}
    target = float(sw.clearance_target_mm)
    box = sw.box
    coarse = ctx.sub(sc.grid_step)

    def curves(x, c=coarse):
        p = _parts(x)
        shift = float(np.clip(sw.timing_shift + p.timing_shift_change, -0.2, 0.2))
        return c.curves(shift, p.thigh_offset_deg, p.knee_offset_deg, p.tilt_scale,
                                (p.pelvis_shift_mm, p.pelvis_skew_mm))

    ref = curves(np.zeros(6))
    ref_hip = np.rad2deg(ref.thigh_rad - ref.tilt_rad)
    ref_knee = np.rad2deg(ref.knee_rad)
    cache: dict = {}

    def ev(x):
        key = x.tobytes()
        if key not in cache:
            c = curves(x)
            toe_c, foot_c = clearance_mm(c.heel_xz, c.toe_xz, box)
            dist = foot_box_distance_mm(c.ankle_xz, c.heel_xz, c.toe_xz, box)
            vx = np.diff(c.pelvis_xz[:, 0]) / np.diff(coarse.ts)
            dev = (np.mean((np.rad2deg(c.thigh_rad - c.tilt_rad) - ref_hip) ** 2)
                   + np.mean((np.rad2deg(c.knee_rad) - ref_knee) ** 2))
            cost = dev + float(np.sum(x[4:] ** 2)) * sc.pelvis_cost_deg2 \
                + (x[3] * _SCALES[3] / sc.tilt_scale_share) ** 2 * sc.pelvis_cost_deg2 \
                + sc.clearance_cost_deg2 * (max(target - min(toe_c, 1e3), 0.0) / 10.0) ** 2
            cons = np.array([(min(toe_c, 1e3) - sc.toe_clearance_min_mm) / 10.0,
                             (min(foot_c, 1e3) - sc.sole_clearance_min_mm) / 10.0,
                             (dist - sc.outside_margin_mm) / 10.0,
                             (float(vx.min()) - sc.pelvis_min_speed_mps * 1000.0) / 100.0])
            cache[key] = (cost, cons)
        return cache[key]

    lo = np.array([-0.1 / _SCALES[0], -sc.thigh_offset_max_deg / _SCALES[1], -sc.knee_offset_max_deg / _SCALES[2],
                   -1.0 / _SCALES[3], -sc.pelvis_shift_max_mm / _SCALES[4], -sc.pelvis_shift_max_mm / _SCALES[5]])
    hi = np.array([0.1 / _SCALES[0], sc.thigh_offset_max_deg / _SCALES[1], sc.knee_offset_max_deg / _SCALES[2],
                   1.5 / _SCALES[3], sc.pelvis_shift_max_mm / _SCALES[4], sc.pelvis_shift_max_mm / _SCALES[5]])
    best = None
    n_eval = 0
    x_start = np.zeros(6)
    if np.all(ev(x_start)[1] >= 0) and ev(x_start)[0] == 0.0:
        best = x_start
    else:
        # deterministic warm starts: the drawn curves, then the pelvis behind / ahead, the thigh raised
        starts = [np.zeros(6), np.array([0, 1, 1, 0, -1, 0.0]), np.array([0, 1, 1, 0, 1, 0.0]),
                  np.array([0, 2, 2, 1, 0, 0.0])]
        for x0 in starts:
            res = minimize(lambda x: ev(x)[0], x0, method="SLSQP", bounds=list(zip(lo, hi, strict=True)),
                           constraints=[{"type": "ineq", "fun": lambda x: ev(x)[1]}],
                           options={"maxiter": sc.max_iterations, "ftol": 1e-4, "eps": 1e-3})
            n_eval += res.nfev
            if np.all(ev(res.x)[1] >= -1e-3) and (best is None or ev(res.x)[0] < ev(best)[0]):
                best = res.x
                if ev(best)[0] < sc.good_enough_cost_deg2:
                    break
    if best is None:
        raise ClearanceError(
            f"synth: the {sw.kind} foot cannot clear the obstacle (height {box[2]:.0f} mm, "
            f"{box[0]:.0f}-{box[1]:.0f} mm along the walk): no curves within the solve's bounds keep toe, "
            f"heel and malleolus outside it with the toe {sc.toe_clearance_min_mm:.0f} mm above it")
    if ev(best)[0] > sc.max_cost_deg2:
        raise ClearanceError(
            f"synth: the {sw.kind} foot cannot clear the obstacle (height {box[2]:.0f} mm, "
            f"{box[0]:.0f}-{box[1]:.0f} mm along the walk) near the drawn curves: the least change that clears "
            f"costs {ev(best)[0]:.0f} deg^2 (at most {sc.max_cost_deg2:.0f})")
    p = _parts(best)
    shift = float(np.clip(sw.timing_shift + p.timing_shift_change, -0.2, 0.2))
    full = ctx.curves(shift, p.thigh_offset_deg, p.knee_offset_deg, p.tilt_scale,
                            (p.pelvis_shift_mm, p.pelvis_skew_mm))
    toe_c, _ = clearance_mm(full.heel_xz, full.toe_xz, box)
    dist = foot_box_distance_mm(full.ankle_xz, full.heel_xz, full.toe_xz, box)
    if toe_c < sc.toe_clearance_min_mm - sc.full_grid_tolerance_mm or dist < 0.0:
        raise ClearanceError(
            f"synth: the {sw.kind} foot cannot clear the obstacle (height {box[2]:.0f} mm, "
            f"{box[0]:.0f}-{box[1]:.0f} mm along the walk): on the full grid the toe clears {toe_c:.0f} mm "
            f"(at least {sc.toe_clearance_min_mm:.0f}) and the foot comes {dist:.0f} mm from the box")
    info = {"solve_evaluations": int(len(cache)), "solve_cost_deg2": float(ev(best)[0]),
            "foot_box_distance_mm": dist, **{f"solve_{k}": v for k, v in p.__dict__.items()}}
    return p, full, info
