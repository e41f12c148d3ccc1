"""The swing foot against the obstacle's side-view box: the toe's and the sole's clearance above its top, the
signed distance of foot points to it, and the error of a crossing that cannot clear it.

Shared by the generator (:mod:`obstacle_phase.synth.generator`, which measures every crossing swing) and the
clearance solve (:mod:`obstacle_phase.synth.swing_solve`, which constrains them); the box is
``(x0, x1, height)``: [x0, x1] along the walk, [0, height] above the floor, mm.
"""

from __future__ import annotations

import numpy as np

from obstacle_phase.errors import DataError


class ClearanceError(DataError):
    """A crossing swing whose solve found no curves that carry the foot over the obstacle."""


def clearance_mm(heel: np.ndarray, toe: np.ndarray, box: tuple[float, float, float]) -> tuple[float, float]:
    """(toe clearance, whole-foot clearance) above the box top while over it, mm (inf if never over)."""
    x0, x1, h = box
    over = (toe[:, 0] >= x0) & (toe[:, 0] <= x1)
    toe_z = list(toe[over, 1])
    # the toe's height exactly above each edge (interpolated between samples), so the clearance is a
    # continuous function of the flexion gain and the bisection converges to the target
    for xe in (x0, x1):
        k = np.flatnonzero((toe[:-1, 0] - xe) * (toe[1:, 0] - xe) <= 0)
        for i in k:
            dx = toe[i + 1, 0] - toe[i, 0]
            w = 0.0 if dx == 0 else (xe - toe[i, 0]) / dx
            toe_z.append(toe[i, 1] + w * (toe[i + 1, 1] - toe[i, 1]))
    toe_c = float(np.min(toe_z) - h) if toe_z else np.inf
    # the sole is the heel-toe line: its lowest point over [x0, x1] is an end inside or an edge crossing
    cands = [toe_c]
    over_h = (heel[:, 0] >= x0) & (heel[:, 0] <= x1)
    if over_h.any():
        cands.append(float(np.min(heel[over_h, 1]) - h))
    for xe in (x0, x1):
        span = (heel[:, 0] <= xe) & (toe[:, 0] >= xe)
        if span.any():
            w = (xe - heel[span, 0]) / np.maximum(toe[span, 0] - heel[span, 0], 1e-9)
            cands.append(float(np.min(heel[span, 1] + w * (toe[span, 1] - heel[span, 1])) - h))
    return toe_c, min(cands)


def _box_distance_mm(p: np.ndarray, box: tuple[float, float, float]) -> np.ndarray:
    """Signed distance of side-view points (N, 2) to the obstacle box [x0, x1] x [0, h], mm (< 0 inside)."""
    x0, x1, h = box
    dx = np.maximum(x0 - p[:, 0], p[:, 0] - x1)
    dz = p[:, 1] - h
    outside = np.hypot(np.maximum(dx, 0.0), np.maximum(dz, 0.0))
    inside = np.minimum(np.maximum(dx, dz), 0.0)
    return np.where((dx > 0) | (dz > 0), outside, inside)


def foot_box_distance_mm(ankle: np.ndarray, heel: np.ndarray, toe: np.ndarray,
                         box: tuple[float, float, float]) -> float:
    """Least signed distance of toe, heel and malleolus to the obstacle box over a swing, mm (< 0: inside)."""
    return float(min(_box_distance_mm(q, box).min() for q in (ankle, heel, toe)))
