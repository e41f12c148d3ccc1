"""One crossing per call (the controller's call) on preallocated buffers, shared by every predictor backend.

The general path (:func:`obstacle_phase.model.data.prepare_inputs`, then the backend, then
:func:`~obstacle_phase.model.data.finish_prediction`) takes a batch of anything array-like and costs some twenty
NumPy calls around the network (about 25 us per call, measured: docs/notes/control_measurements.md), which on a small
network is as long as the network itself. :class:`OneCrossing` does the same for the call the controller makes
(1-D float64 windows of the right lengths, a scalar leg length, a scalar or no onset knee) in two compiled
passes: :meth:`OneCrossing.fill` checks every value (finite, inside the accepted range of
:func:`~obstacle_phase.model.checks.allowed_range`) while writing it as float32 into the bound input buffers,
and :meth:`OneCrossing.finish` turns the (1, 2, L) float32 output into the float64 (thigh, knee) with the knee's
start blended onto the onset knee (:func:`~obstacle_phase.model.adjust.adjust_knee`, the same arithmetic in
the same order, so the results are the general path's bit for bit; tests/model/test_single.py).

Refusals are not reimplemented here: any input the fast pass does not accept (another type or shape, a
non-finite or out-of-range value, a non-finite onset knee) goes down the general path, which raises its
one-line :class:`~obstacle_phase.errors.DataError` naming the argument, the index and what was expected. Both
backends (:class:`~obstacle_phase.model.predictor.Predictor` and
:class:`~obstacle_phase.model.onnx.OnnxPredictor`) use this class, so their single calls include the same work
around the network.
"""

from __future__ import annotations

import math
import threading

import numba as nb
import numpy as np

from obstacle_phase.model.adjust import _blend_weights
from obstacle_phase.model.checks import INPUT_NAMES, allowed_range


@nb.njit(cache=True, nogil=True)
def _fill(ankle, pre, leg, bounds, buf_ankle, buf_pre, buf_leg) -> bool:  # pragma: no cover - compiled
    """Write the inputs as float32 into the buffers; False at the first value that is not finite or outside
    its accepted range ``bounds[k] = (lo, hi)`` (k: ankle, pre, leg)."""
    lo, hi = bounds[0, 0], bounds[0, 1]
    for i in range(ankle.shape[0]):
        x = ankle[i]
        if not (math.isfinite(x) and lo <= x <= hi):
            return False
        buf_ankle[0, i] = x
    lo, hi = bounds[1, 0], bounds[1, 1]
    for i in range(pre.shape[0]):
        x = pre[i]
        if not (math.isfinite(x) and lo <= x <= hi):
            return False
        buf_pre[0, i] = x
    if not (math.isfinite(leg) and bounds[2, 0] <= leg <= bounds[2, 1]):
        return False
    buf_leg[0] = leg
    return True


@nb.njit(cache=True, nogil=True)
def _finish(out, onset, adjust, weights):  # pragma: no cover - compiled
    """(2, L) float64 (thigh, knee) of a (1, 2, L) output; with ``adjust`` the knee's start moved onto
    ``onset`` with ``weights`` as :func:`obstacle_phase.model.adjust.adjust_knee` does (same operations)."""
    n = out.shape[2]
    y = np.empty((2, n))
    for i in range(n):
        y[0, i] = out[0, 0, i]
        y[1, i] = out[0, 1, i]
    if adjust:
        offset = onset - y[1, 0]
        for i in range(n):
            y[1, i] = y[1, i] + offset * weights[i]
    return y


def _is_window(x, length: int) -> bool:
    return (type(x) is np.ndarray and x.dtype == np.float64 and x.ndim == 1 and x.shape[0] == length
            and x.flags.c_contiguous)


_SCALARS = (float, int, np.float64, np.float32, np.int64)


class OneCrossing:
    """Bound float32 buffers ``ankle`` (1, La), ``pre`` (1, Lp), ``leg`` (1,) and ``out`` (1, 2, L) for one
    crossing per call, and the checks that fill them.

    ``ranges``: the model's training input ranges (None: finite values only, like the general path).
    ``lock`` serialises the calls that share the buffers.
    """

    def __init__(self, ankle_length: int, pre_length: int, out_length: int, ranges: dict | None,
                 knee_adjust: bool, knee_blend_fraction: float):
        self.ankle_length, self.pre_length = int(ankle_length), int(pre_length)
        self.ankle = np.zeros((1, self.ankle_length), np.float32)
        self.pre = np.zeros((1, self.pre_length), np.float32)
        self.leg = np.zeros(1, np.float32)
        self.out = np.zeros((1, 2, int(out_length)), np.float32)
        bounds = np.full((3, 2), math.inf)
        bounds[:, 0] = -math.inf
        if ranges is not None:
            for k, name in enumerate(INPUT_NAMES):
                bounds[k] = allowed_range(*ranges[name])
        self.bounds = bounds
        self.knee_adjust = bool(knee_adjust)
        self.weights = np.ascontiguousarray(_blend_weights(int(out_length), float(knee_blend_fraction)))
        self.lock = threading.Lock()
        # compile (or load from the cache) both passes now, not on the first crossing
        _fill(np.zeros(self.ankle_length), np.zeros(self.pre_length), 0.0, bounds, self.ankle.copy(),
              self.pre.copy(), self.leg.copy())
        _finish(self.out, 0.0, True, self.weights)

    def accepts(self, ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg) -> bool:
        """The call has the fast form: 1-D C-contiguous float64 windows of the model's lengths, a scalar leg
        length and a finite scalar (or no) onset knee. Values are checked by :meth:`fill`."""
        return (_is_window(ankle_height_mm, self.ankle_length) and _is_window(pre_thigh_deg, self.pre_length)
                and type(leg_length_mm) in _SCALARS
                and (onset_knee_deg is None or (type(onset_knee_deg) in _SCALARS
                                                and math.isfinite(onset_knee_deg))))

    def fill(self, ankle_height_mm, pre_thigh_deg, leg_length_mm) -> bool:
        """Check the inputs and write them into the buffers (hold :attr:`lock`); False: some value is refused
        (non-finite or out of range), and the general path must raise its error."""
        return _fill(ankle_height_mm, pre_thigh_deg, float(leg_length_mm), self.bounds, self.ankle, self.pre,
                     self.leg)

    def finish(self, out, onset_knee_deg):
        """(thigh_deg (L,), knee_deg (L,)) float64 from the network's (1, 2, L) float32 output ``out``; a new
        array (not a view of ``out``, which the next call overwrites)."""
        adjust = onset_knee_deg is not None and self.knee_adjust
        y = _finish(out, float(onset_knee_deg) if adjust else 0.0, adjust, self.weights)
        return y[0], y[1]
