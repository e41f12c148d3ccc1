"""Local knee adjustment after prediction (METHOD section 4). NumPy only, for the control loop.

The predicted knee trajectory's start is blended onto the knee angle measured at swing onset: the offset
``onset_knee_deg - knee_pred[0]`` is added with a weight that is 1 at onset and decays smoothly (raised cosine)
to 0 at ``blend_fraction`` of the swing, so the rest of the prediction is untouched and the command has no step
at onset.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def blend_weights(length: int, blend_fraction: float) -> np.ndarray:
    """Weight of the onset offset at each of ``length`` points over the swing: 1 at 0, 0 from ``blend_fraction``."""
    return _blend_weights(int(length), float(blend_fraction)).copy()


@lru_cache(maxsize=16)
def _blend_weights(length: int, blend_fraction: float) -> np.ndarray:
    x = np.linspace(0.0, 1.0, length)
    w = 0.5 * (1.0 + np.cos(np.pi * np.clip(x / blend_fraction, 0.0, 1.0)))
    w.setflags(write=False)  # shared by every call (computed once per length and fraction)
    return w


def adjust_knee(knee_pred_deg: np.ndarray, onset_knee_deg, blend_fraction: float) -> np.ndarray:
    """Knee prediction(s) (..., L) deg with their start moved onto ``onset_knee_deg`` (...,) deg."""
    knee = np.asarray(knee_pred_deg, dtype=float)
    onset = np.asarray(onset_knee_deg, dtype=float)
    offset = onset - knee[..., 0]
    return knee + offset[..., None] * _blend_weights(knee.shape[-1], float(blend_fraction))
