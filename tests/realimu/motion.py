"""A constructed two-leg Awinda session with known swings, crossing pairs and foot heights (no real data).

Load with :func:`load` (tests/ has no packages). :func:`walk` gives both legs' sagittal angles and both feet's
heights at 40 Hz for a list of swings; :func:`write_session` writes them in the upstream layout
(``Data/Awinda IMUs/<test>/MT_..._<ID>.txt`` for the eight sensors and ``Analysis/Setup/myIMUMappings.xml``).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
G = 9.80665

#: device id -> (mapping name, model body, segment)
SENSORS = {
    "00B4AB2B": ("_00B4AB2B", "femur_r_imu", "right_thigh"), "00B4AB2D": ("_00B4AB2d", "femur_l_imu", "left_thigh"),
    "00B4AB27": ("_00B4AB27", "tibia_r_imu", "right_shank"), "00B4AB25": ("_00B4AB25", "tibia_l_imu", "left_shank"),
    "00B4AB29": ("_00B4AB29", "calcn_r_imu", "right_foot"), "00B4AB23": ("_00B4AB23", "calcn_l_imu", "left_foot"),
    "00B4AB22": ("_00B4AB22", "pelvis_imu", "pelvis"), "00B4AB26": ("_00B4AB26", "torso_imu", "torso"),
}


def load():
    spec = importlib.util.spec_from_file_location("realimu_motion", HERE / "motion.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def schedule(n_blocks: int = 4, seed: int = 0, standing_s: float = 3.0):
    """Swings ``(leg, t_peak_s, thigh_peak_deg, knee_peak_deg, foot_peak_mm, kind)``, legs alternating every
    0.55 s; each block: four (or five, every other block: the lead changes legs) level strides, a lead (thigh 85-100 deg, knee 105-115) and 0.9 s later the other
    leg's trailing swing (thigh 50-60, knee 115-135), four level strides, and a high step whose other-leg
    follower stays level (no pair: Test 4's kind)."""
    rng = np.random.default_rng(seed)
    out, t, leg = [], standing_s + 0.6, "right"
    other = {"left": "right", "right": "left"}
    for b in range(n_blocks):
        for _ in range(4 + b % 2):  # an odd count every other block: the lead changes legs
            out.append((leg, t, 30 + rng.uniform(-3, 3), 65 + rng.uniform(-3, 3), 100.0, "level"))
            t, leg = t + 0.55, other[leg]
        out.append((leg, t, rng.uniform(85, 100), rng.uniform(105, 115), 380.0 + rng.uniform(-40, 40), "lead"))
        t, leg = t + 0.9, other[leg]
        out.append((leg, t, rng.uniform(50, 60), rng.uniform(115, 135), 300.0, "trail"))
        t, leg = t + 0.7, other[leg]
        for _ in range(4):
            out.append((leg, t, 30 + rng.uniform(-3, 3), 65 + rng.uniform(-3, 3), 100.0, "level"))
            t, leg = t + 0.55, other[leg]
        out.append((leg, t, 75.0, 90.0, 300.0, "high_unpaired"))
        t, leg = t + 0.85, other[leg]
        out.append((leg, t, 35.0, 68.0, 100.0, "level"))
        t, leg = t + 0.55, other[leg]
    return out, t + 2.5


def walk(swings, duration_s: float, rate_hz: float = 40.0):
    """``t_s`` and ``{"{leg}_thigh_deg", "{leg}_knee_deg", "{leg}_shank_deg", "{leg}_foot_height_m",
    "{leg}_foot_pitch_deg", "{leg}_foot_acc_z_mps2"}`` on the sample grid (analytic second derivative)."""
    t = np.arange(round(duration_s * rate_hz)) / rate_hz
    out = {}
    for leg in ("left", "right"):
        th = np.zeros_like(t)
        kn = np.full_like(t, 5.0)
        h = np.zeros_like(t)
        hdd = np.zeros_like(t)
        pitch = np.zeros_like(t)
        for lg, tp, a, k, foot_mm, _ in swings:
            if lg != leg:
                continue
            th += (a + 0) * np.exp(-0.5 * ((t - tp) / 0.15) ** 2) - 8.0 * np.exp(-0.5 * ((t - tp + 0.35) / 0.1) ** 2)
            kn += (k - 5) * np.exp(-0.5 * ((t - tp + 0.12) / 0.1) ** 2) + 12 * np.exp(-0.5 * ((t - tp - 0.35) / 0.07) ** 2)
            t0, dur = tp - 0.45, 0.8
            u = np.clip((t - t0) / dur, 0.0, 1.0)
            inside = (t > t0) & (t < t0 + dur)
            hm = foot_mm / 1000.0
            sn, cs = np.sin(np.pi * u), np.cos(np.pi * u)
            # H sin^4(pi u): velocity and acceleration both 0 at lift and landing, as a real foot's
            h += np.where(inside, hm * sn ** 4, 0.0)
            hdd += np.where(inside, hm * 4.0 * (np.pi / dur) ** 2 * sn ** 2 * (3 * cs ** 2 - sn ** 2), 0.0)
            pitch += np.where(inside, 35.0 * np.sin(2 * np.pi * u), 0.0)
        out[f"{leg}_thigh_deg"] = th
        out[f"{leg}_knee_deg"] = kn
        out[f"{leg}_shank_deg"] = th - kn
        out[f"{leg}_foot_height_m"] = h
        out[f"{leg}_foot_acc_z_mps2"] = hdd
        out[f"{leg}_foot_pitch_deg"] = pitch
    return t, out


def foot_imu(pitch_deg, acc_z_mps2, mount=None, bias_mps2=(0.0, 0.0, 0.0)):
    """``(quat_wxyz (S, 4), acc_mps2 (S, 3))`` of a foot sensor pitching by ``pitch_deg`` about the left axis,
    accelerating vertically by ``acc_z_mps2`` (ENU), with a sensor-frame accelerometer bias."""
    from scipy.spatial.transform import Rotation

    rot = Rotation.from_euler("y", -np.radians(np.asarray(pitch_deg, float))[:, None])
    if mount is not None:
        rot = rot * mount
    world = np.stack([np.zeros_like(acc_z_mps2), np.zeros_like(acc_z_mps2), acc_z_mps2 + G], axis=1)
    acc = rot.inv().apply(world) + np.asarray(bias_mps2)
    q = rot.as_quat()[:, [3, 0, 1, 2]]
    q[q[:, 0] < 0] *= -1
    return q, acc


def angles_frame(t, sig):
    import pandas as pd

    cols = {"t_s": t, "packet_counter": np.arange(len(t))}
    for leg in ("left", "right"):
        for j in ("thigh", "shank", "knee"):
            cols[f"{leg}_{j}_deg"] = sig[f"{leg}_{j}_deg"]
    return pd.DataFrame(cols)


_HEADER = ("// General information:\n//  MT Manager version: 2022.2.0\n// Device information:\n//  DeviceId: {dev}\n"
           "// Device settings:\n//  Filter Profile: human(46.1)\n// Coordinate system: ENU\n"
           "PacketCounter\tAcc_X\tAcc_Y\tAcc_Z\tQuat_q0\tQuat_q1\tQuat_q2\tQuat_q3\n")


def write_mapping(path: Path) -> Path:
    s = "".join(f'<ExperimentalSensor name="{x}"><name_in_model>{m}</name_in_model></ExperimentalSensor>\n'
                for x, m, _ in SENSORS.values())
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text('<?xml version="1.0" encoding="UTF-8" ?>\n<OpenSimDocument Version="40000"><XsensDataReaderSettings>'
                    f"<ExperimentalSensors>\n{s}</ExperimentalSensors></XsensDataReaderSettings></OpenSimDocument>\n")
    return path


def write_session(root: Path, test: str, n_blocks: int = 3, seed: int = 0, rate_hz: float = 40.0):
    """One test folder in the upstream layout below ``root`` (and the mapping); returns ``(swings, t, sig)``."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    swings, dur = schedule(n_blocks, seed)
    t, sig = walk(swings, dur, rate_hz)
    heading = 0.4 + 0.0 * t
    folder = root / "Data" / "Awinda IMUs" / test
    folder.mkdir(parents=True, exist_ok=True)
    write_mapping(root / "Analysis" / "Setup" / "myIMUMappings.xml")
    counter = (1000 + np.arange(len(t))) % 65536
    for dev, (_, _, seg) in SENSORS.items():
        mount = Rotation.from_rotvec(rng.normal(size=3) * 0.8)
        if seg.endswith("_foot"):
            leg = seg.split("_")[0]
            q, acc = foot_imu(sig[f"{leg}_foot_pitch_deg"], sig[f"{leg}_foot_acc_z_mps2"], mount)
        else:
            ang = sig.get(f"{seg}_deg", np.zeros_like(t)) if seg not in ("pelvis", "torso") else np.zeros_like(t)
            rot = Rotation.from_euler("z", heading[:, None]) * Rotation.from_euler("y", -np.radians(ang)[:, None]) * mount
            q = rot.as_quat()[:, [3, 0, 1, 2]]
            q[q[:, 0] < 0] *= -1
            acc = rot.inv().apply([0.0, 0.0, G])
        acc = acc + rng.normal(0, 0.02, size=acc.shape)
        lines = [_HEADER.format(dev=dev)]
        lines += [f"{int(c):05d}\t" + "\t".join(f"{v:.6f}" for v in (*a, *qq)) + "\n"
                  for c, a, qq in zip(counter, acc, q)]
        (folder / f"MT_2000-01-01_00h00_00000000-000-000_{dev}.txt").write_text("".join(lines))
    return swings, t, sig
