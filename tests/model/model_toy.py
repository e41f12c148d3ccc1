"""Small random-but-structured crossing datasets for the model and search tests (no segmentation needed).

The trajectories depend smoothly on the obstacle height that the ankle window shows, so a network can learn
them, and it is a :class:`obstacle_phase.model.data.Dataset` (docs/ARCHITECTURE.md).
"""

from __future__ import annotations

import numpy as np

from obstacle_phase.model.data import Dataset


def toy_dataset(n: int = 24, seed: int = 0, ankle_length: int = 100, pre_length: int = 20, out_length: int = 100,
                test_fraction: float = 0.25):
    rng = np.random.default_rng(seed)
    h = rng.uniform(150.0, 300.0, n)  # obstacle height, mm
    leg = np.where(rng.random(n) < 0.5, 850.0, 890.0)
    x = np.linspace(0.0, 1.0, ankle_length)
    ankle = (h[:, None] + 40.0) * np.sin(np.pi * x)[None, :] ** 2 + rng.normal(0, 2.0, (n, ankle_length))
    u = np.linspace(0.0, 1.0, out_length)
    thigh_min = rng.uniform(-18.0, -10.0, n)
    peak = 30.0 + 0.12 * (h - 150.0) + rng.normal(0, 1.0, n)
    thigh = thigh_min[:, None] + (peak - thigh_min)[:, None] * np.sin(np.pi * np.clip(u / 0.8, 0, 1))[None, :] ** 1.5
    thigh = thigh * (1.0 - 0.15 * u[None, :] ** 2)
    knee_peak = 70.0 + 0.15 * (h - 150.0) + rng.normal(0, 1.5, n)
    onset_knee = rng.uniform(5.0, 15.0, n)
    knee = onset_knee[:, None] + (knee_peak - onset_knee)[:, None] * np.sin(np.pi * u)[None, :] ** 2
    knee = knee - onset_knee[:, None] * u[None, :]  # straight again at landing
    v = np.linspace(-1.0, 0.0, pre_length)
    pre = thigh_min[:, None] + 8.0 * v[None, :] ** 2
    n_test = max(1, round(test_fraction * n))
    split = np.array(["train"] * (n - n_test) + ["test"] * n_test)
    return Dataset(
        trial_id=np.array([f"S/{i:02d}" for i in range(n)]), subject=np.array(["S"] * n), split=split,
        ankle_height_mm=ankle, pre_thigh_deg=pre, leg_length_mm=leg, thigh_deg=thigh, knee_deg=knee,
        swing_duration_s=rng.uniform(0.8, 1.1, n), onset_knee_deg=knee[:, 0].copy(),
    )
