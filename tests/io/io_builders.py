"""Builders shared by the io tests (imported by name: tests/ has no packages)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from obstacle_phase.io.recording import MARKERS, ImuSamples, MarkerFrames, Recording, TrialMeta

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def make_recording(duration_s: float = 6.0, mocap_hz: float = 120.0, imu_hz: float = 100.0,
                   offset_s: float = 0.37, seed: int = 0) -> Recording:
    """A recording with arbitrary (random) values on both clocks and a few occluded coordinates."""
    rng = np.random.default_rng(seed)
    f = int(duration_s * mocap_hz)
    s = int(duration_s * imu_hz)
    t_m = np.arange(f) / mocap_hz
    t_i = offset_s + np.arange(s) / imu_hz
    xyz = rng.normal(500.0, 200.0, size=(f, len(MARKERS), 3))
    xyz[10:14, 2, :] = np.nan  # an occlusion gap of a whole marker
    xyz[20, 0, 1] = np.nan  # a single coordinate
    q = rng.normal(size=(s, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    meta = TrialMeta(subject="A", trial="t01", leg_length_mm=890.0, obstacle_height_mm=210.5,
                     obstacle_length_mm=200.0, obstacle_distance_mm=150.0, lead_limb="right",
                     mocap_rate_hz=mocap_hz, imu_rate_hz=imu_hz, imu_clock_offset_s=offset_s,
                     vertical_axis="y", source="unit-test", extra={"note": "x", "n": [1, 2]})
    imu = ImuSamples(t_s=t_i, free_acc_mps2=rng.normal(size=(s, 3)), quat_wxyz=q,
                     gyro_radps=rng.normal(size=(s, 3)))
    return Recording(meta=meta, markers=MarkerFrames(t_s=t_m, names=list(MARKERS), xyz_mm=xyz), imu=imu)


def fixture_maker():
    """The module that wrote tests/fixtures (its motion model ``walk`` builds more fixtures at test time)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_io_fixtures", FIXTURES / "make_io_fixtures.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def write_walk_c3d(path: Path, frames: int, rate_hz: float) -> Path:
    """A .c3d of the fixtures' walk (six markers RASI..LANK, mm, z up), ``frames`` frames at ``rate_hz``."""
    import ezc3d

    walk = fixture_maker().walk
    t = np.arange(frames) / rate_hz
    pts = ["R_ILIAC", "L_ILIAC", "R_EPICONDYLE", "L_EPICONDYLE", "R_MALLEOLUS", "L_MALLEOLUS"]
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate_hz]
    c["parameters"]["POINT"]["LABELS"]["value"] = ("RASI", "LASI", "RKNE", "LKNE", "RANK", "LANK")
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    xyz = np.stack([walk(p, t) for p in pts], axis=1)
    c["data"]["points"] = np.concatenate([np.transpose(xyz, (2, 1, 0)), np.ones((1, 6, frames))])
    c.write(str(path))
    return path
