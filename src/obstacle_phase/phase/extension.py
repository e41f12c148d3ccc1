"""The transitions prepended to RS and CS (paper II-C-1, METHOD section 6).

Case 1, short (sinusoidal transition with exponential decay):
``T_sin(t) = b + A sin(2 pi t) exp(-k t)``, ``t in [0, num_cycles]``, sampled at ``t_i = num_cycles i / l1``
for ``i = 0 .. l1 - 1``, so the sequence's own first value (``b``) would be the sample at ``t = num_cycles``.

Case 2, long (linear transition): ``T_lin(x) = b - slop (x - 1) exp(-c x)`` with
``slop = ((S2 - S1) + (S4 - S3)) / 2`` from the sequence's first four points. ``x = 1`` is the sequence's own
first point, so the extension takes ``x = l1 + 1, l1, ..., 2`` (a damped backward continuation of the first
slope). The paper does not say which way ``x`` runs; this is the reading that makes the transition meet the
sequence at ``b``.

``b`` is the sequence's first value (RS_1 or CS_1). Sequences shorter than four points use the slope
of what they have (zero for one point), so any length is accepted.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

SHORT, LONG = 0, 1
EXTENSION_NAMES = ("short", "long")


class Transitions(NamedTuple):
    """The two transitions' shapes (``PhaseConfig``'s fields of the same meaning)."""

    #: Case 1's amplitude A, degrees (``sin_amplitude_deg``)
    amplitude_deg: float
    #: Case 1's decay k (``sin_decay_k``)
    decay_k: float
    #: Case 1's cycles (``sin_num_cycles``)
    num_cycles: float
    #: Case 2's decay c (``lin_decay_c``)
    decay_c: float


@nb.njit(cache=True, nogil=True)
def write_sin_extension(out, l1, b, amplitude, decay_k, num_cycles):
    """Write Case 1's transition (l1 samples, degrees) into ``out[:l1]``."""
    for i in range(l1):
        t = num_cycles * i / l1
        out[i] = b + amplitude * math.sin(2.0 * math.pi * t) * math.exp(-decay_k * t)


@nb.njit(cache=True, nogil=True)
def first_slope(seq, length):
    """``((S2 - S1) + (S4 - S3)) / 2`` from the first ``length`` values of ``seq`` (fewer points: what exists)."""
    if length >= 4:
        return ((seq[1] - seq[0]) + (seq[3] - seq[2])) / 2.0
    if length >= 2:
        return seq[1] - seq[0]
    return 0.0


@nb.njit(cache=True, nogil=True)
def write_lin_extension(out, l1, b, slop, decay_c):
    """Write Case 2's transition (l1 samples, degrees) into ``out[:l1]``."""
    for i in range(l1):
        x = l1 + 1.0 - i
        out[i] = b - slop * (x - 1.0) * math.exp(-decay_c * x)


def extended(seq: np.ndarray, case: int, l1: int, amplitude_deg: float, decay_k: float, num_cycles: float,
             decay_c: float) -> np.ndarray:
    """``[T, seq]`` (l1 + len(seq),) for Case ``SHORT`` or ``LONG`` (a convenience for tests and plots)."""
    seq = np.asarray(seq, dtype=np.float64)
    out = np.empty(l1 + seq.size)
    if case == SHORT:
        write_sin_extension(out, l1, float(seq[0]), amplitude_deg, decay_k, num_cycles)
    else:
        write_lin_extension(out, l1, float(seq[0]), first_slope(seq, seq.size), decay_c)
    out[l1:] = seq
    return out
