"""Xsens MT Manager 2022 / Awinda exports (``MT_*.txt``, one file per MTw2 sensor) -> segment sagittal angles.

Layout (the ``awinda-obstacle-laps`` set, ../shared/datasets/README.md): ``//`` comment lines (device id,
filter profile, ``// Coordinate system: ENU``; no rate line), then a tab-separated header
``PacketCounter Acc_X Acc_Y Acc_Z Quat_q0 Quat_q1 Quat_q2 Quat_q3`` and one row per packet. No gyroscope.
The sensor's device id is the file name's last ``_``-field (``..._00B4AB2B.txt``); an OpenSim
``myIMUMappings.xml`` (``<ExperimentalSensor name="_00B4AB2B"><name_in_model>femur_r_imu``; the ids'
capitalisation varies) names the segment each sensor sits on.

Time: the packet counter (16 bit, wraps at 65536; all sensors of one Awinda master share it) divided by the
rate. The rate is the header's ``// Update Rate:`` line when there is one; these exports have none, so it is
``rate_hz`` (default :data:`AWINDA_DEFAULT_RATE_HZ` = 40 Hz, the ``DATA_RATE`` the upstream analysis states
for these recordings). A dropped packet (a counter step of 2 to ``max_gap_packets``) is kept as a gap in
``t_s``; a repeated or backwards counter, or a larger jump, is an error.

Quaternions are orientation sensor -> global (ENU, z up), w first (Quat_q0 is w). They are checked to be unit
within 1 % and renormalised, and to move as a body segment can (:func:`obstacle_phase.io._bounds.check_orientations`:
no stuck run, no jump faster than 40 rad/s, the vertical agreeing with the accelerometer's gravity when
still); accelerations are bounded (``MAX_ABS_ACC_MPS2``).

Sagittal angles (:func:`sagittal_angles`) are heading independent: walking laps turn, so no global forward
axis is used. Each segment's flexion axis is found in its own sensor frame as the principal axis of its
angular velocity (derived from consecutive quaternions; flexion-extension dominates in gait), its long axis as
the vertical seen by the sensor during the quietest second of the recording (the subject standing), made
perpendicular to the flexion axis. The segment angle is then the inclination of the vertical, as seen in the
sensor frame, within the plane perpendicular to the flexion axis: 0 when standing, unchanged by any rotation
about the vertical. Signs: each thigh's is chosen so that flexion is the larger excursion (hip flexion in gait
reaches 25-90 deg, extension 10-20 deg); each shank's flexion axis is aligned with its thigh's in the global
frame (the knee is close to a hinge). Knee = thigh - shank (flexion positive).
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from obstacle_phase.io._bounds import (
    MAX_ABS_ACC_MPS2,
    check_abs_bound,
    check_gravity_units,
    check_orientations,
)
from obstacle_phase.io._tables import angular_velocity_radps, find_columns, parse_table, rotations
from obstacle_phase.io.recording import RecordingError

if TYPE_CHECKING:
    import pandas as pd

#: rate of an Awinda export whose header has no ``Update Rate`` line, Hz (upstream analysis ``DATA_RATE = 40``)
AWINDA_DEFAULT_RATE_HZ = 40.0
#: largest counter step kept as dropped packets (larger is an error), packets
AWINDA_MAX_GAP_PACKETS = 10
#: tolerance on the quaternion norm (|norm - 1|)
QUAT_NORM_TOLERANCE = 0.01
_COUNTER_MODULUS = 65536

#: OpenSim model body (``name_in_model`` without ``_imu``) -> segment name used here
MODEL_TO_SEGMENT = {
    "femur_r": "right_thigh", "femur_l": "left_thigh",
    "tibia_r": "right_shank", "tibia_l": "left_shank",
    "calcn_r": "right_foot", "calcn_l": "left_foot",
    "pelvis": "pelvis", "torso": "torso",
    "humerus_r": "right_upper_arm", "humerus_l": "left_upper_arm",
    "ulna_r": "right_forearm", "ulna_l": "left_forearm",
}
_REQUIRED = ("PacketCounter", "Acc_X", "Acc_Y", "Acc_Z", "Quat_q0", "Quat_q1", "Quat_q2", "Quat_q3")
_ID_RE = re.compile(r"_([0-9A-Fa-f]{8})\.txt$")


@dataclass
class AwindaStream:
    """One sensor's export. ``t_s`` (S,) s from its first packet; ``packet_counter`` (S,) int, unwrapped
    (first packet's value as in the file, +65536 per wrap); ``acc_mps2`` (S, 3) sensor frame, m/s^2;
    ``quat_wxyz`` (S, 4) unit, sensor -> ENU."""

    t_s: np.ndarray
    packet_counter: np.ndarray
    acc_mps2: np.ndarray
    quat_wxyz: np.ndarray
    rate_hz: float
    device_id: str
    source: str
    header: dict = field(default_factory=dict)

    @property
    def acc(self) -> np.ndarray:
        return self.acc_mps2

    @property
    def quat(self) -> np.ndarray:
        return self.quat_wxyz


def device_id_from_name(path: str | os.PathLike) -> str | None:
    """The device id (8 hex digits, upper case) at the end of an ``MT_..._<ID>.txt`` name, or None."""
    m = _ID_RE.search(Path(path).name)
    return m.group(1).upper() if m else None


def read_awinda_txt(path: str | os.PathLike, rate_hz: float | None = None,
                    max_gap_packets: int = AWINDA_MAX_GAP_PACKETS) -> AwindaStream:
    """Read one MT Manager 2022 / Awinda export.

    ``rate_hz`` is used when the header has no ``// Update Rate:`` line (default 40 Hz); a header rate wins.
    Raises :class:`RecordingError` (file, line, column, expectation) on a missing column, a non-numeric cell,
    a counter that repeats, goes back or jumps by more than ``max_gap_packets``, or a quaternion whose norm
    is off 1 by more than 1 %.
    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: file: missing (expected an Xsens MT Manager export MT_*.txt)")
    header_rate, columns, values, line_nos = parse_table(path)
    header = _header_fields(path)
    for name in _REQUIRED:
        if find_columns(columns, (name,)) is None:
            raise RecordingError(f"{path}: column {name}: missing (expected the Awinda export columns "
                                 f"{' '.join(_REQUIRED)})")
    idx = {n: find_columns(columns, (n,))[0] for n in _REQUIRED}
    for n in _REQUIRED:
        bad = ~np.isfinite(values[:, idx[n]])
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise RecordingError(f"{path}: line {line_nos[k]}, column {n}: expected a number")
    rate = header_rate if header_rate is not None else (AWINDA_DEFAULT_RATE_HZ if rate_hz is None else rate_hz)
    if not (math.isfinite(rate) and rate > 0):
        raise RecordingError(f"{path}: rate: expected a rate > 0 Hz, got {rate}")

    raw = values[:, idx["PacketCounter"]]
    if np.any(raw != np.round(raw)) or np.any(raw < 0) or np.any(raw >= _COUNTER_MODULUS):
        k = int(np.flatnonzero((raw != np.round(raw)) | (raw < 0) | (raw >= _COUNTER_MODULUS))[0])
        raise RecordingError(f"{path}: line {line_nos[k]}, column PacketCounter: expected an integer in "
                             f"0..65535, got {raw[k]:g}")
    raw = raw.astype(np.int64)
    steps = np.diff(raw) % _COUNTER_MODULUS
    bad = (steps == 0) | (steps > max_gap_packets)
    if bad.any():
        k = int(np.flatnonzero(bad)[0]) + 1
        raise RecordingError(f"{path}: line {line_nos[k]}, column PacketCounter: expected the next packet "
                             f"(a step of 1 to {max_gap_packets}), got {raw[k - 1]} -> {raw[k]}")
    counter = raw[0] + np.concatenate([[0], np.cumsum(steps)])

    quat = values[:, [idx[f"Quat_q{i}"] for i in range(4)]]
    norm = np.linalg.norm(quat, axis=1)
    off = np.abs(norm - 1.0) > QUAT_NORM_TOLERANCE
    if off.any():
        k = int(np.flatnonzero(off)[0])
        raise RecordingError(f"{path}: line {line_nos[k]}, column Quat_q0..Quat_q3: expected a unit quaternion "
                             f"(norm 1 +- {QUAT_NORM_TOLERANCE}), got norm {norm[k]:.4f}")
    quat = quat / norm[:, None]
    acc = values[:, [idx["Acc_X"], idx["Acc_Y"], idx["Acc_Z"]]]
    check_abs_bound(path, acc, MAX_ABS_ACC_MPS2, "an acceleration in m/s^2", line_nos, ["Acc_X", "Acc_Y", "Acc_Z"])
    check_gravity_units(path, acc, ["Acc_X", "Acc_Y", "Acc_Z"])
    t_s = (counter - counter[0]) / rate
    check_orientations(path, quat, t_s, acc, line_nos, rate)
    dev = header.get("DeviceId") or device_id_from_name(path) or path.stem
    return AwindaStream(t_s=t_s, packet_counter=counter, acc_mps2=acc, quat_wxyz=quat,
                        rate_hz=float(rate), device_id=dev.upper(), source=path.name, header=header)


def _header_fields(path: Path) -> dict:
    """``// Key: value`` header lines as a dict (stripped)."""
    out = {}
    with open(path, encoding="utf-8-sig", errors="replace") as fh:
        for line in fh:
            if not line.startswith("//"):
                break
            body = line[2:].strip()
            if ":" in body:
                k, v = body.split(":", 1)
                if v.strip():
                    out[k.strip()] = v.strip()
    return out


def read_imu_mapping(mapping_xml: str | os.PathLike) -> dict[str, str]:
    """``myIMUMappings.xml`` -> device id (upper case, no leading ``_``) -> segment name.

    Bodies of :data:`MODEL_TO_SEGMENT` get its segment names; any other ``name_in_model`` keeps its name
    without the ``_imu`` suffix.
    """
    mapping_xml = Path(mapping_xml)
    try:
        root = ET.parse(mapping_xml).getroot()
    except OSError as exc:
        raise RecordingError(f"{mapping_xml}: file: unreadable ({exc.strerror}); expected an IMU mapping "
                             "XML") from None
    except ET.ParseError as exc:
        raise RecordingError(f"{mapping_xml}: file: not valid XML ({exc})") from None
    out: dict[str, str] = {}
    for el in root.iter():
        if el.tag.lower() != "experimentalsensor":
            continue
        name = (el.get("name") or "").strip().lstrip("_").upper()
        model = None
        for child in el:
            if child.tag.lower() == "name_in_model":
                model = (child.text or "").strip()
        if not name or not model:
            raise RecordingError(f"{mapping_xml}: ExperimentalSensor {el.get('name')!r}: expected a name "
                                 "attribute and a name_in_model element")
        body = re.sub(r"_imu$", "", model, flags=re.IGNORECASE).lower()
        out[name] = MODEL_TO_SEGMENT.get(body, body)
    if not out:
        raise RecordingError(f"{mapping_xml}: ExperimentalSensors: expected at least one ExperimentalSensor")
    return out


def load_awinda_session(folder: str | os.PathLike, mapping_xml: str | os.PathLike,
                        rate_hz: float | None = None) -> dict[str, AwindaStream]:
    """Every ``MT_*_<ID>.txt`` of ``folder`` whose sensor the mapping names -> ``{segment: AwindaStream}``.

    Files of sensors the mapping does not name are skipped; two files for one segment are an error.
    """
    folder = Path(folder)
    mapping = read_imu_mapping(mapping_xml)
    if not folder.is_dir():
        raise RecordingError(f"{folder}: folder: missing (expected a folder of MT_*.txt Awinda exports)")
    out: dict[str, AwindaStream] = {}
    for f in sorted(folder.glob("MT_*.txt")):
        dev = device_id_from_name(f)
        if dev is None or dev not in mapping:
            continue
        seg = mapping[dev]
        if seg in out:
            raise RecordingError(f"{f}: segment {seg}: expected one file per segment, also {out[seg].source}")
        out[seg] = read_awinda_txt(f, rate_hz)
    if not out:
        raise RecordingError(f"{folder}: files: expected MT_*_<ID>.txt exports of the sensors named in "
                             f"{Path(mapping_xml).name} ({', '.join(sorted(mapping))})")
    return out


# ------------------------------------------------------------------------------------------ sagittal angles
def _common_grid(session: dict[str, AwindaStream], segments: list[str]) -> tuple[np.ndarray, float]:
    rates = {session[s].rate_hz for s in segments}
    if len(rates) != 1:
        raise RecordingError(f"recording: rate_hz: expected one rate for {segments}, got {sorted(rates)}")
    start = max(int(session[s].packet_counter[0]) for s in segments)
    stop = min(int(session[s].packet_counter[-1]) for s in segments)
    if stop - start < 2:
        raise RecordingError(f"recording: packet_counter: expected overlapping packets for {segments}, got "
                             f"{start}..{stop}")
    return np.arange(start, stop + 1), rates.pop()


def _on_grid(stream: AwindaStream, grid: np.ndarray) -> np.ndarray:
    """Quaternions on the counter grid (dropped packets: slerp between neighbours)."""
    from scipy.spatial.transform import Slerp

    rot = rotations(stream.quat_wxyz)
    q = Slerp(stream.packet_counter.astype(float), rot)(grid.astype(float)).as_quat()
    return q[:, [3, 0, 1, 2]]


def _flexion_axis(omega: np.ndarray) -> np.ndarray:
    """Principal axis (unit, sensor frame) of the angular velocity (S, 3)."""
    w, v = np.linalg.eigh(omega.T @ omega)
    return v[:, int(np.argmax(w))]


def _segment_angle(quat_wxyz: np.ndarray, axis_s: np.ndarray, up_s: np.ndarray) -> np.ndarray:
    """Inclination (deg) of the vertical seen in the sensor frame, in the plane perpendicular to ``axis_s``,
    from ``up_s`` (the standing vertical); positive for a rotation of the segment about +axis."""
    z_s = rotations(quat_wxyz).inv().apply([0.0, 0.0, 1.0])  # global up seen by the sensor
    fwd_s = np.cross(axis_s, up_s)
    # segment rotated by +a about axis => the global up, seen by the sensor, turns by -a
    return np.degrees(np.arctan2(-(z_s @ fwd_s), z_s @ up_s))


def sagittal_angles(session: dict[str, AwindaStream], static_s: float = 1.0) -> pd.DataFrame:
    """Thigh, shank and knee sagittal angles of both legs on the recording's common packet grid.

    Returns a DataFrame with ``t_s`` (s from the first common packet), ``packet_counter``,
    ``{left,right}_thigh_deg``, ``{left,right}_shank_deg`` (segment from the standing vertical, flexion
    positive) and ``{left,right}_knee_deg`` (thigh - shank, flexion positive). The standing reference is
    the ``static_s`` window with the least angular motion of the four segments (module docstring).
    """
    import pandas as pd

    segs = [f"{side}_{seg}" for side in ("left", "right") for seg in ("thigh", "shank")]
    missing = [s for s in segs if s not in session]
    if missing:
        raise RecordingError(f"recording: segment {missing[0]}: missing (expected sensors on "
                             f"{', '.join(segs)}; have {', '.join(sorted(session))})")
    grid, rate = _common_grid(session, segs)
    t_s = (grid - grid[0]) / rate
    quats = {s: _on_grid(session[s], grid) for s in segs}
    omega = {s: angular_velocity_radps(quats[s], t_s) for s in segs}
    # quietest window: least summed angular speed over the four segments
    n_win = max(2, min(len(grid), round(static_s * rate)))
    speed = sum(np.linalg.norm(omega[s], axis=1) for s in segs)
    csum = np.concatenate([[0.0], np.cumsum(speed)])
    k0 = int(np.argmin(csum[n_win:] - csum[:-n_win]))
    window = slice(k0, k0 + n_win)
    out = {"t_s": t_s, "packet_counter": grid}
    for side in ("left", "right"):
        axes, ups = {}, {}
        for seg in ("thigh", "shank"):
            name = f"{side}_{seg}"
            axis = _flexion_axis(omega[name])
            up = rotations(quats[name][window]).inv().apply([0.0, 0.0, 1.0]).mean(axis=0)
            up = up - (up @ axis) * axis
            if np.linalg.norm(up) < 1e-6:
                raise RecordingError(f"recording: segment {name}: expected a long axis away from the flexion "
                                     "axis during the standing window")
            axes[seg], ups[seg] = axis, up / np.linalg.norm(up)
        thigh = _segment_angle(quats[f"{side}_thigh"], axes["thigh"], ups["thigh"])
        if np.percentile(thigh, 99) < -np.percentile(thigh, 1):
            axes["thigh"] = -axes["thigh"]
            thigh = -thigh
        glob_t = rotations(quats[f"{side}_thigh"]).apply(axes["thigh"])
        glob_s = rotations(quats[f"{side}_shank"]).apply(axes["shank"])
        if np.mean(np.sum(glob_t * glob_s, axis=1)) < 0:
            axes["shank"] = -axes["shank"]
        shank = _segment_angle(quats[f"{side}_shank"], axes["shank"], ups["shank"])
        out[f"{side}_thigh_deg"] = thigh
        out[f"{side}_shank_deg"] = shank
        out[f"{side}_knee_deg"] = thigh - shank
    cols = ["t_s", "packet_counter"] + [f"{s}_{k}_deg" for s in ("left", "right") for k in ("thigh", "shank",
                                                                                            "knee")]
    return pd.DataFrame(out)[cols]
