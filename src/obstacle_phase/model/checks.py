"""What every predictor backend checks before it predicts (NumPy only: no torch, so any backend can import it).

:func:`check_predict_inputs` takes the raw arguments of ``predict`` and returns them as float32 batches after
checking their shapes, that they are finite and that they lie within the ranges of the training inputs widened
by :data:`INPUT_RANGE_MARGIN`; :func:`check_onset_knee` does the same for the optional measured onset knee.
Every refusal is one :class:`~obstacle_phase.errors.DataError` line naming the argument, the first offending
row and what was expected. :func:`input_ranges_of` computes the ranges stored with a trained model.
"""

from __future__ import annotations

import math

import numpy as np

from obstacle_phase.errors import DataError

#: inputs named in the ranges, in the order of ``predict``'s arguments
INPUT_NAMES = ("ankle_height_mm", "pre_thigh_deg", "leg_length_mm")

#: accepted inputs: the training range [lo, hi] widened on each side by this fraction of its span, and by at
#: least :data:`INPUT_RANGE_FLOOR_FRACTION` of its largest magnitude (a training set of one leg length has a
#: span of 0). Half the span lets a crossing somewhat outside the training set through (the network
#: extrapolates smoothly a little); an input far beyond it (1e30, a unit error of 10x) is refused.
INPUT_RANGE_MARGIN = 0.5
INPUT_RANGE_FLOOR_FRACTION = 0.2


def input_ranges_of(ankle_height_mm, pre_thigh_deg, leg_length_mm) -> dict[str, list[float]]:
    """``{name: [min, max]}`` of the training inputs (what a saved model stores as ``input_ranges``)."""
    out = {}
    for name, arr in zip(INPUT_NAMES, (ankle_height_mm, pre_thigh_deg, leg_length_mm)):
        a = np.asarray(arr, dtype=float)
        out[name] = [float(np.min(a)), float(np.max(a))]
    return out


def check_input_ranges(ranges, where: str) -> dict[str, tuple[float, float]] | None:
    """Validated ``input_ranges`` (None stays None: a model saved without them); DataError naming ``where``."""
    if ranges is None:
        return None
    if not isinstance(ranges, dict) or set(ranges) != set(INPUT_NAMES):
        raise DataError(f"{where}: field input_ranges: expected {{{', '.join(INPUT_NAMES)}}} -> [min, max], "
                        f"got {ranges!r}")
    out = {}
    for name in INPUT_NAMES:
        v = ranges[name]
        ok = (isinstance(v, (list, tuple)) and len(v) == 2
              and all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
              and v[0] <= v[1])
        if not ok:
            raise DataError(f"{where}: field input_ranges.{name}: expected [min, max] of finite numbers, got {v!r}")
        out[name] = (float(v[0]), float(v[1]))
    return out


def allowed_range(lo: float, hi: float) -> tuple[float, float]:
    """The accepted interval around a training range [lo, hi] (see :data:`INPUT_RANGE_MARGIN`)."""
    pad = max(INPUT_RANGE_MARGIN * (hi - lo), INPUT_RANGE_FLOOR_FRACTION * max(abs(lo), abs(hi)))
    return lo - pad, hi + pad


def check_predict_inputs(ankle_height_mm, pre_thigh_deg, leg_length_mm, ankle_length: int, pre_length: int,
                         ranges: dict[str, tuple[float, float]] | None, where: str = "predict"):
    """``(ankle (N, La), pre (N, Lp), leg (N,), single)`` as float32 after every check, ``single`` when the
    arguments were one crossing (1-D windows, scalar leg)."""
    try:
        a = np.asarray(ankle_height_mm, dtype=np.float64)
        p = np.asarray(pre_thigh_deg, dtype=np.float64)
        leg = np.asarray(leg_length_mm, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{where}: expected arrays of numbers for ankle_height_mm, pre_thigh_deg, leg_length_mm "
                        f"({' '.join(str(exc).split())})") from None
    single = a.ndim == 1
    a, p, leg = np.atleast_2d(a), np.atleast_2d(p), np.atleast_1d(leg)
    if (a.ndim != 2 or p.ndim != 2 or leg.ndim != 1 or a.shape[1] != ankle_length or p.shape[1] != pre_length
            or not (a.shape[0] == p.shape[0] == leg.shape[0])):
        raise DataError(f"{where}: expected ankle_height_mm (N, {ankle_length}), pre_thigh_deg (N, {pre_length}), "
                        f"leg_length_mm (N,); got {a.shape}, {p.shape}, {leg.shape}")
    if _all_accepted((a, p, leg), ranges):  # the common case: two reductions per input, no per-element masks
        return a.astype(np.float32), p.astype(np.float32), leg.astype(np.float32), single
    for name, arr in zip(INPUT_NAMES, (a, p, leg)):
        bad = ~np.isfinite(arr)
        if bad.any():
            idx = tuple(int(i) for i in np.argwhere(bad)[0])
            raise DataError(f"{where}: {name} holds a non-finite value (NaN/inf) at index {idx}; expected finite "
                            "values in every input window")
        if ranges is not None:
            lo, hi = allowed_range(*ranges[name])
            out = (arr < lo) | (arr > hi)
            if out.any():
                idx = tuple(int(i) for i in np.argwhere(out)[0])
                raise DataError(f"{where}: {name} = {float(arr[idx]):.6g} at index {idx} is outside the accepted "
                                f"range [{lo:.6g}, {hi:.6g}] (training range [{ranges[name][0]:.6g}, "
                                f"{ranges[name][1]:.6g}] widened by {INPUT_RANGE_MARGIN:.0%} of its span); expected "
                                "inputs like the training data's")
    return a.astype(np.float32), p.astype(np.float32), leg.astype(np.float32), single


def _all_accepted(arrays, ranges) -> bool:
    """True when every input is finite and (with ``ranges``) inside its accepted range: the fast test before the
    element-wise search for the first offender that :func:`check_predict_inputs` runs only when this is False
    (min/max propagate NaN, and a NaN or infinite bound comparison is False, so nothing bad passes)."""
    for name, arr in zip(INPUT_NAMES, arrays):
        if arr.size == 0:
            continue
        mn, mx = float(arr.min()), float(arr.max())
        if ranges is None:
            if not (math.isfinite(mn) and math.isfinite(mx)):
                return False
        else:
            lo, hi = allowed_range(*ranges[name])
            if not (lo <= mn and mx <= hi):
                return False
    return True


def check_onset_knee(onset_knee_deg, n: int, where: str = "predict") -> np.ndarray:
    """The measured onset knee as (n,) float64: a scalar (broadcast) or one value per crossing, finite."""
    try:
        onset = np.atleast_1d(np.asarray(onset_knee_deg, dtype=float))
    except (TypeError, ValueError):
        raise DataError(f"{where}: onset_knee_deg: expected a number or one number per crossing (deg)") from None
    if onset.ndim != 1 or onset.shape[0] not in (1, n):
        raise DataError(f"{where}: onset_knee_deg: expected a scalar or shape ({n},) (one per crossing), got shape "
                        f"{onset.shape}")
    if not np.all(np.isfinite(onset)):
        raise DataError(f"{where}: onset_knee_deg holds a non-finite value; expected finite degrees")
    return np.broadcast_to(onset, (n,)).copy()
