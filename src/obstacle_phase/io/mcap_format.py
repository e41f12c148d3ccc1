"""One trial recording <-> one MCAP file (METHOD section 1).

Layout (``schema_version`` :data:`~obstacle_phase.io.recording.SCHEMA_VERSION`): every channel uses the
``json`` message encoding with a ``jsonschema`` schema (JSON Schema draft 2020-12 text), so Foxglove and any
MCAP reader can open and plot the file without this package.

``/mocap/markers`` (schema ``obstacle_phase.MarkerFrame``)
    one message per mocap frame: ``{"frame": i, "t_s": t, "markers": [{"name", "x_mm", "y_mm", "z_mm"}]}``,
    every marker of the recording in the same order in every frame; an occluded coordinate is JSON ``null``
    (JSON has no NaN) and reads back as NaN. Positions in mm, in the mocap's lab frame whose vertical axis is
    ``meta.vertical_axis`` (``x``, ``y`` or ``z``, ``-y`` if that axis points down; OpenSim exports are
    y-up, Cortex often z-up).
``/imu/right_ankle`` (schema ``obstacle_phase.ImuSample``)
    one message per IMU sample: ``{"sample": i, "t_s": t, "free_acc_mps2": {x, y, z},
    "quat_wxyz": {w, x, y, z}, "gyro_radps": {x, y, z}}``. Free acceleration (gravity removed, m/s^2) and the
    sensor->global orientation are in the IMU's global frame, which is **z-up** (Xsens ENU: x east, y north,
    z up) whatever the mocap's vertical axis is; the angular rate is in the sensor frame, rad/s.
``/trial`` (schema ``obstacle_phase.Trial``)
    one message with every :class:`~obstacle_phase.io.recording.TrialMeta` field (subject, trial,
    leg length, obstacle height/length/distance in mm, lead limb, nominal rates, IMU clock offset, vertical
    axis, units, source, schema version, ``extra``), plus the descriptive ``imu_global_frame`` and
    ``time_base`` strings.

Each sensor keeps its own clock: a message's log time and publish time are its sensor's own timestamp in
integer nanoseconds (``round(t_s * 1e9)``, so timestamps must be >= 0); the exact float ``t_s`` is in the
message body and is what :func:`read_recording` returns. ``meta.imu_clock_offset_s = imu_time - mocap_time``.

Files are written atomically (a temporary file in the destination folder, then :func:`os.replace`), so an
interrupted write leaves no partial recording. Every defect found on reading raises
:class:`~obstacle_phase.io.recording.RecordingError` with one line naming the file, the channel or field and
what was expected.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import re
import tempfile
from pathlib import Path

import numpy as np

from obstacle_phase.io.recording import (
    MARKERS,
    SCHEMA_VERSION,
    ImuSamples,
    MarkerFrames,
    Recording,
    RecordingError,
    TrialMeta,
    is_mocap_only,
    no_imu,
)

MARKERS_TOPIC = "/mocap/markers"
IMU_TOPIC = "/imu/right_ankle"
TRIAL_TOPIC = "/trial"
TOPICS = (MARKERS_TOPIC, IMU_TOPIC, TRIAL_TOPIC)

#: descriptive constants written into /trial (documentation for a human opening the file in Foxglove)
IMU_GLOBAL_FRAME = "ENU z-up (x east, y north, z up), Xsens convention; gyro in sensor frame"
TIME_BASE = "log_time = publish_time = the sensor's own timestamp in ns; t_s in the body is exact"
_DOC_KEYS = ("imu_global_frame", "time_base")
#: allowed ``meta.vertical_axis``: the lab axis pointing up, "-y" if the lab's y axis points down
VERTICAL_AXES = ("x", "y", "z", "+x", "+y", "+z", "-x", "-y", "-z")

#: subject ids and trial names become path components (``<raw>/<subject>/<trial>.mcap``): portable names only
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$")
#: nominal rates above this are not a sensor's (mocap and IMUs run at <= 2 kHz); a rate like 1e12 Hz would
#: make every stage that resamples on it allocate terabytes
MAX_RATE_HZ = 10_000.0

_JSON_SCHEMA = "https://json-schema.org/draft/2020-12/schema"
_NUM_OR_NULL = {"type": ["number", "null"]}
_NUM = {"type": "number"}


def _vec(keys: str, schema: dict) -> dict:
    return {"type": "object", "properties": {k: schema for k in keys}, "required": list(keys)}


MARKER_SCHEMA = {
    "$schema": _JSON_SCHEMA,
    "title": "obstacle_phase.MarkerFrame",
    "description": "One mocap frame: every marker's position in mm (null = occluded), the frame's own time.",
    "type": "object",
    "properties": {
        "frame": {"type": "integer", "description": "frame index from 0"},
        "t_s": {"type": "number", "description": "mocap clock, s"},
        "markers": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "x_mm": _NUM_OR_NULL,
                    "y_mm": _NUM_OR_NULL,
                    "z_mm": _NUM_OR_NULL,
                },
                "required": ["name", "x_mm", "y_mm", "z_mm"],
            },
        },
    },
    "required": ["frame", "t_s", "markers"],
}

IMU_SCHEMA = {
    "$schema": _JSON_SCHEMA,
    "title": "obstacle_phase.ImuSample",
    "description": "One IMU sample on the IMU's own clock; global frame ENU z-up.",
    "type": "object",
    "properties": {
        "sample": {"type": "integer", "description": "sample index from 0"},
        "t_s": {"type": "number", "description": "IMU clock, s"},
        "free_acc_mps2": dict(_vec("xyz", _NUM), description="gravity removed, global frame (z up), m/s^2"),
        "quat_wxyz": dict(_vec("wxyz", _NUM), description="orientation sensor->global, unit quaternion"),
        "gyro_radps": dict(_vec("xyz", _NUM), description="angular rate, sensor frame, rad/s"),
    },
    "required": ["sample", "t_s", "free_acc_mps2", "quat_wxyz", "gyro_radps"],
}

_TYPE_NAMES = {"str": "string", "float": "number", "int": "integer", "dict": "object"}


def _trial_schema() -> dict:
    props = {}
    for f in dataclasses.fields(TrialMeta):
        # a field of another type (list, optional ...) added to TrialMeta later is any JSON value
        props[f.name] = {"type": _TYPE_NAMES[str(f.type)]} if str(f.type) in _TYPE_NAMES else {}
    props["imu_global_frame"] = {"type": "string"}
    props["time_base"] = {"type": "string"}
    return {
        "$schema": _JSON_SCHEMA,
        "title": "obstacle_phase.Trial",
        "description": "Trial metadata: subject, obstacle (mm), lead limb, rates (Hz), clock offset (s), units.",
        "type": "object",
        "properties": props,
        "required": [f.name for f in dataclasses.fields(TrialMeta)],
    }


TRIAL_SCHEMA = _trial_schema()


# --------------------------------------------------------------------------------------------- writing
def _ns(t_s: float) -> int:
    return round(t_s * 1e9)


def _num(v: float) -> float | None:
    return None if math.isnan(v) else v


def _check_recording(path: Path, rec: Recording) -> None:
    """Raise RecordingError if ``rec`` cannot be written faithfully (so no invalid file is ever produced)."""
    m, imu = rec.markers, rec.imu

    def fail(where: str, expected: str) -> None:
        raise RecordingError(f"{path}: {where}: {expected}")

    t = np.asarray(m.t_s, dtype=float)
    xyz = np.asarray(m.xyz_mm, dtype=float)
    if t.ndim != 1 or len(t) < 1:
        fail(f"channel {MARKERS_TOPIC}: t_s", f"expected a 1-D array of at least 1 frame, got shape {t.shape}")
    if xyz.shape != (len(t), len(m.names), 3):
        fail(f"channel {MARKERS_TOPIC}: xyz_mm",
             f"expected shape (F, M, 3) = ({len(t)}, {len(m.names)}, 3), got {xyz.shape}")
    if len(set(m.names)) != len(m.names):
        fail(f"channel {MARKERS_TOPIC}: names", f"expected unique marker names, got {list(m.names)}")
    missing = [n for n in MARKERS if n not in m.names]
    if missing:
        fail(f"channel {MARKERS_TOPIC}: names", f"expected every canonical marker {list(MARKERS)}, "
             f"missing {missing}")
    if np.isinf(xyz).any():
        fail(f"channel {MARKERS_TOPIC}: xyz_mm", "expected finite positions or NaN, got inf")
    n = len(imu.t_s)
    min_n = 0 if is_mocap_only(rec.meta) else 1  # a mocap-only recording has an empty IMU channel
    for name, arr, width in (("t_s", imu.t_s, None), ("free_acc_mps2", imu.free_acc_mps2, 3),
                             ("quat_wxyz", imu.quat_wxyz, 4), ("gyro_radps", imu.gyro_radps, 3)):
        a = np.asarray(arr, dtype=float)
        shape = (n,) if width is None else (n, width)
        if a.shape != shape or n < min_n:
            fail(f"channel {IMU_TOPIC}: {name}", f"expected shape {shape} with at least {min_n} sample, "
                 f"got {a.shape}")
        if not np.isfinite(a).all():
            fail(f"channel {IMU_TOPIC}: {name}", "expected finite values (no NaN/inf)")
    for topic, ts in ((MARKERS_TOPIC, t), (IMU_TOPIC, np.asarray(imu.t_s, dtype=float))):
        if not np.isfinite(ts).all() or (len(ts) and ts[0] < 0):
            fail(f"channel {topic}: t_s", "expected finite timestamps >= 0 s (MCAP log times are unsigned)")
        bad = np.flatnonzero(np.diff(ts) <= 0)
        if bad.size:
            i = int(bad[0]) + 1
            fail(f"channel {topic}: t_s", f"expected strictly increasing timestamps, got {ts[i]!r} s after "
                 f"{ts[i - 1]!r} s at index {i}")
    _parse_meta(path, _meta_dict(path, rec.meta))  # the reader's own checks: never write what it rejects


def _json_default(v):
    """NumPy scalars/arrays (e.g. values drawn from a Generator) as plain JSON."""
    if isinstance(v, (np.generic, np.ndarray)):
        return v.tolist()
    raise TypeError(f"{type(v).__name__} is not JSON serialisable")


def _meta_dict(path: Path, meta: TrialMeta) -> dict:
    d = dataclasses.asdict(meta)
    d = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in d.items()}
    for f in dataclasses.fields(TrialMeta):
        _check_meta_value(path, f.name, str(f.type), d[f.name])
    for name, v in d.items():
        try:
            json.dumps(v, allow_nan=False, default=_json_default)
        except (TypeError, ValueError) as exc:
            raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {name}: expected JSON-serialisable "
                                 f"values, {exc}") from None
    d["imu_global_frame"] = IMU_GLOBAL_FRAME
    d["time_base"] = TIME_BASE
    return d


def write_recording(path: str | os.PathLike, rec: Recording) -> Path:
    """Write one trial to ``path`` as MCAP (layout in the module docstring), atomically.

    Parameters
    ----------
    path : path of the ``.mcap`` file; its folder is created if missing.
    rec : the recording; ``rec.markers.xyz_mm`` (F, M, 3) mm with NaN where occluded, ``rec.imu`` arrays
        (S,), (S, 3), (S, 4), (S, 3); both clocks strictly increasing and >= 0 s.

    Returns
    -------
    The written path. Raises :class:`RecordingError` (nothing written) if ``rec`` breaks the format.
    """
    from mcap.writer import Writer

    path = Path(path)
    _check_recording(path, rec)
    meta = _meta_dict(path, rec.meta)
    if path.is_dir():
        raise RecordingError(f"{path}: file: is a folder (expected the path of a .mcap file to write)")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        where = next((p for p in [path.parent, *path.parent.parents] if p.exists()), path.parent)
        what = "is not a folder" if where.exists() and not where.is_dir() else "cannot be written"
        raise RecordingError(f"{path}: folder {where}: {what} ({exc.strerror or type(exc).__name__}); expected "
                             "a writable folder for the recording") from None
    try:
        # mkstemp creates 0600; a recording is data like any other file: the umask decides
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as fh:
            w = Writer(fh)
            w.start(profile="", library="obstacle_phase")
            sid = {name: w.register_schema(name=s["title"], encoding="jsonschema",
                                           data=json.dumps(s).encode())
                   for name, s in (("m", MARKER_SCHEMA), ("i", IMU_SCHEMA), ("t", TRIAL_SCHEMA))}
            ch_t = w.register_channel(TRIAL_TOPIC, "json", sid["t"])
            ch_m = w.register_channel(MARKERS_TOPIC, "json", sid["m"])
            ch_i = w.register_channel(IMU_TOPIC, "json", sid["i"])
            w.add_message(ch_t, log_time=0, publish_time=0, sequence=0,
                          data=json.dumps(meta, allow_nan=False, default=_json_default).encode())
            names = list(rec.markers.names)
            t_m = np.asarray(rec.markers.t_s, dtype=float).tolist()
            xyz = np.asarray(rec.markers.xyz_mm, dtype=float).tolist()
            for i, (t, frame) in enumerate(zip(t_m, xyz)):
                body = {"frame": i, "t_s": t, "markers": [
                    {"name": n, "x_mm": _num(p[0]), "y_mm": _num(p[1]), "z_mm": _num(p[2])}
                    for n, p in zip(names, frame)]}
                ns = _ns(t)
                w.add_message(ch_m, log_time=ns, publish_time=ns, sequence=i, data=json.dumps(body).encode())
            imu = rec.imu
            cols = zip(np.asarray(imu.t_s, dtype=float).tolist(),
                       np.asarray(imu.free_acc_mps2, dtype=float).tolist(),
                       np.asarray(imu.quat_wxyz, dtype=float).tolist(),
                       np.asarray(imu.gyro_radps, dtype=float).tolist())
            for i, (t, a, q, g) in enumerate(cols):
                body = {"sample": i, "t_s": t,
                        "free_acc_mps2": {"x": a[0], "y": a[1], "z": a[2]},
                        "quat_wxyz": {"w": q[0], "x": q[1], "y": q[2], "z": q[3]},
                        "gyro_radps": {"x": g[0], "y": g[1], "z": g[2]}}
                ns = _ns(t)
                w.add_message(ch_i, log_time=ns, publish_time=ns, sequence=i, data=json.dumps(body).encode())
            w.finish()
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise RecordingError(f"{path}: file: cannot be written ({exc.strerror or type(exc).__name__}); expected "
                             "a writable path with room for the recording") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


# --------------------------------------------------------------------------------------------- reading
def _is_num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _check_meta_value(path, name: str, typ: str, v) -> None:
    if typ not in _TYPE_NAMES:
        return  # see _trial_schema: checked only for JSON-serialisability on writing
    ok = {"str": lambda x: isinstance(x, str),
          "float": lambda x: _is_num(x) and math.isfinite(x),
          "int": lambda x: isinstance(x, int) and not isinstance(x, bool),
          "dict": lambda x: isinstance(x, dict)}[typ](v)
    if not ok:
        expected = {"str": "a string", "float": "a finite number", "int": "an integer",
                    "dict": "a JSON object"}[typ]
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {name}: expected {expected}, got {v!r}")


def _parse_meta(path: Path, body) -> TrialMeta:
    if not isinstance(body, dict):
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: expected a JSON object, got {type(body).__name__}")
    version = body.get("schema_version")
    if version != SCHEMA_VERSION:
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field schema_version: expected {SCHEMA_VERSION}, "
                             f"got {version!r}")
    kwargs = {}
    for f in dataclasses.fields(TrialMeta):
        if f.name not in body:
            raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {f.name}: missing (expected "
                                 f"{_TYPE_NAMES.get(str(f.type), 'a value')})")
        _check_meta_value(path, f.name, str(f.type), body[f.name])
        kwargs[f.name] = float(body[f.name]) if str(f.type) == "float" else body[f.name]
    unknown = sorted(set(body) - set(kwargs) - set(_DOC_KEYS))
    if unknown:
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {unknown[0]}: unexpected (expected only "
                             f"TrialMeta fields of schema version {SCHEMA_VERSION})")
    if kwargs["vertical_axis"] not in VERTICAL_AXES:
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field vertical_axis: expected 'x', 'y' or 'z' "
                             f"(optionally signed, '-y' = pointing down), got {kwargs['vertical_axis']!r}")
    if kwargs["lead_limb"] not in ("right", "left"):
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field lead_limb: expected 'right' or 'left', "
                             f"got {kwargs['lead_limb']!r}")
    for name in ("subject", "trial"):
        if not NAME_RE.match(kwargs[name]):
            raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {name}: expected a name of letters, digits, "
                                 f"'_', '-', '.' (not a path), got {kwargs[name]!r}")
    for name in ("mocap_rate_hz", "imu_rate_hz"):
        if not 0 < kwargs[name] <= MAX_RATE_HZ:
            raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {name}: expected a rate in (0, "
                                 f"{MAX_RATE_HZ:g}] Hz, got {kwargs[name]:g}")
    if not kwargs["leg_length_mm"] > 0:
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field leg_length_mm: expected a length > 0 mm, "
                             f"got {kwargs['leg_length_mm']:g}")
    for name in ("obstacle_height_mm", "obstacle_length_mm", "obstacle_distance_mm"):
        if not kwargs[name] >= 0:
            raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field {name}: expected a length >= 0 mm, "
                                 f"got {kwargs[name]:g}")
    if kwargs["marker_units"] != "mm":
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: field marker_units: expected 'mm', "
                             f"got {kwargs['marker_units']!r}")
    return TrialMeta(**kwargs)


class _Fail:
    """Builds the one-line messages of one channel."""

    def __init__(self, path: Path, topic: str):
        self.prefix = f"{path}: channel {topic}"

    def __call__(self, index: int, field: str, expected: str, got) -> RecordingError:
        return RecordingError(f"{self.prefix}: message {index}: field {field}: expected {expected}, got {got!r}")


def _strictly_increasing(path: Path, topic: str, t: np.ndarray) -> None:
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise RecordingError(f"{path}: channel {topic}: field t_s: expected strictly increasing timestamps, "
                             f"got {t[i]!r} s after {t[i - 1]!r} s at message {i}")


def _message_time_s(fail, i: int, body) -> float:
    """Message ``i``'s own timestamp ``t_s``, after checking the message is a JSON object with a number there."""
    if not isinstance(body, dict):
        raise fail(i, "(message)", "a JSON object", type(body).__name__)
    ts = body.get("t_s")
    if not _is_num(ts):
        raise fail(i, "t_s", "a number (s)", ts)
    return ts


def _parse_markers(path: Path, bodies: list) -> MarkerFrames:
    fail = _Fail(path, MARKERS_TOPIC)
    if not bodies:
        raise RecordingError(f"{path}: channel {MARKERS_TOPIC}: no messages (expected at least one mocap frame)")
    names: list[str] | None = None
    t = np.empty(len(bodies))
    rows = []
    for i, b in enumerate(bodies):
        t[i] = _message_time_s(fail, i, b)
        mk = b.get("markers")
        if not isinstance(mk, list):
            raise fail(i, "markers", "a list of {name, x_mm, y_mm, z_mm}", type(mk).__name__)
        try:
            these = [m["name"] for m in mk]
            row = [(m["x_mm"], m["y_mm"], m["z_mm"]) for m in mk]
        except (TypeError, KeyError) as exc:
            raise fail(i, "markers", "objects with name, x_mm, y_mm, z_mm", f"missing {exc}") from None
        if names is None:
            names = these
            if not all(isinstance(n, str) for n in names) or len(set(names)) != len(names):
                raise fail(i, "markers.name", "unique marker names", names)
            missing = [n for n in MARKERS if n not in names]
            if missing:
                raise fail(i, "markers.name", f"every canonical marker {list(MARKERS)}", f"missing {missing}")
        elif these != names:
            raise fail(i, "markers.name", f"the same markers in every frame {names}", these)
        rows.append(row)
    flat = [v for row in rows for p in row for v in p]
    if any(isinstance(v, (bool, str)) for v in flat):
        bad = next(v for v in flat if isinstance(v, (bool, str)))
        raise RecordingError(f"{path}: channel {MARKERS_TOPIC}: field markers.x_mm/y_mm/z_mm: expected numbers "
                             f"or null, got {bad!r}")
    try:
        # None (JSON null = occluded) -> NaN; strings/bools were rejected above
        xyz = np.array(rows, dtype=float)
    except (TypeError, ValueError) as exc:
        raise RecordingError(f"{path}: channel {MARKERS_TOPIC}: field markers.x_mm/y_mm/z_mm: expected numbers "
                             f"or null, {exc}") from None
    _strictly_increasing(path, MARKERS_TOPIC, t)
    return MarkerFrames(t_s=t, names=list(names), xyz_mm=xyz)


def _parse_imu(path: Path, bodies: list, mocap_only: bool = False) -> ImuSamples:
    fail = _Fail(path, IMU_TOPIC)
    if not bodies and mocap_only:
        return no_imu()
    if not bodies:
        raise RecordingError(f"{path}: channel {IMU_TOPIC}: no messages (expected IMU samples)")
    n = len(bodies)
    t = np.empty(n)
    acc = np.empty((n, 3))
    quat = np.empty((n, 4))
    gyro = np.empty((n, 3))
    spec = (("free_acc_mps2", "xyz", acc), ("quat_wxyz", "wxyz", quat), ("gyro_radps", "xyz", gyro))
    for i, b in enumerate(bodies):
        t[i] = _message_time_s(fail, i, b)
        for field, keys, out in spec:
            v = b.get(field)
            if not isinstance(v, dict):
                raise fail(i, field, f"an object with {', '.join(keys)}", v)
            for j, k in enumerate(keys):
                x = v.get(k)
                if not _is_num(x):
                    raise fail(i, f"{field}.{k}", "a number", x)
                out[i, j] = x
    _strictly_increasing(path, IMU_TOPIC, t)
    return ImuSamples(t_s=t, free_acc_mps2=acc, quat_wxyz=quat, gyro_radps=gyro)


class _JsonConstant(Exception):
    pass


def _reject_constant(name: str):
    raise _JsonConstant(name)


def read_recording(path: str | os.PathLike) -> Recording:
    """Read and validate one trial MCAP file written by :func:`write_recording`.

    Checks the three channels are present with their encodings, the ``/trial`` schema version and every
    field's presence and type, every message's fields and shapes, the same marker names in every frame, and
    strictly increasing timestamps per channel. A truncated or corrupt file, or any mcap library error, is
    reported as :class:`RecordingError` naming the file.

    Returns
    -------
    Recording with ``markers.xyz_mm`` (F, M, 3) mm (NaN where occluded), ``markers.t_s`` (F,) mocap clock,
    ``imu`` arrays (S,), (S, 3), (S, 4), (S, 3) on the IMU clock.
    """
    from mcap.reader import make_reader

    path = Path(path)
    if path.is_dir():
        raise RecordingError(f"{path}: file: is a folder (expected an MCAP recording file, e.g. "
                             f"{path}/<subject>/<trial>.mcap)")
    if not path.is_file():
        raise RecordingError(f"{path}: file: missing (expected an MCAP recording)")
    bodies: dict[str, list] = {t: [] for t in TOPICS}
    try:
        with open(path, "rb") as fh:
            reader = make_reader(fh, validate_crcs=True)
            summary = reader.get_summary()
            if summary is None:
                raise RecordingError(f"{path}: file: no summary section (expected a complete MCAP file; "
                                     "truncated?)")
            channels = {c.topic: c for c in summary.channels.values()}
            for topic in TOPICS:
                if topic not in channels:
                    what = {MARKERS_TOPIC: "mocap frames", IMU_TOPIC: "IMU samples",
                            TRIAL_TOPIC: "trial metadata"}[topic]
                    raise RecordingError(f"{path}: channel {topic}: missing (expected {what})")
                ch = channels[topic]
                schema = summary.schemas.get(ch.schema_id)
                if ch.message_encoding != "json" or schema is None or schema.encoding != "jsonschema":
                    raise RecordingError(f"{path}: channel {topic}: encoding: expected json messages with a "
                                         f"jsonschema schema, got {ch.message_encoding!r}")
            for _schema, channel, message in reader.iter_messages(topics=list(TOPICS), log_time_order=False):
                bodies[channel.topic].append(message.data)
    except RecordingError:
        raise
    except Exception as exc:  # noqa: BLE001 - mcap raises McapError, struct.error, zstd errors, EOF... on damaged files
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise RecordingError(f"{path}: file: unreadable MCAP ({type(exc).__name__}: {text}); expected a "
                             "complete, uncorrupted recording") from None
    decoded = {}
    for topic, raw in bodies.items():
        try:
            decoded[topic] = [json.loads(d, parse_constant=_reject_constant) for d in raw]
        except (ValueError, UnicodeDecodeError) as exc:
            raise RecordingError(f"{path}: channel {topic}: message body: expected JSON, {exc}") from None
        except _JsonConstant as exc:
            raise RecordingError(f"{path}: channel {topic}: message body: expected numbers or null, got the "
                                 f"non-JSON literal {exc.args[0]} (the writer never writes NaN/Infinity)") from None
    if len(decoded[TRIAL_TOPIC]) != 1:
        raise RecordingError(f"{path}: channel {TRIAL_TOPIC}: expected exactly 1 message, "
                             f"got {len(decoded[TRIAL_TOPIC])}")
    meta = _parse_meta(path, decoded[TRIAL_TOPIC][0])
    markers = _parse_markers(path, decoded[MARKERS_TOPIC])
    imu = _parse_imu(path, decoded[IMU_TOPIC], is_mocap_only(meta))
    return Recording(meta=meta, markers=markers, imu=imu)


def _channel_log_times(path: str | os.PathLike) -> dict[str, list[int]]:
    """Every channel of an MCAP file -> its messages' log times (ns), in file order; bodies are not decoded."""
    from mcap.reader import make_reader

    out: dict[str, list[int]] = {}
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        for c in (summary.channels.values() if summary is not None else ()):
            out.setdefault(c.topic, [])
        for _schema, channel, message in reader.iter_messages(log_time_order=False):
            out.setdefault(channel.topic, []).append(message.log_time)
    return out


def _channel_stats(t_s) -> dict:
    t = np.asarray(t_s, dtype=float)
    if len(t) == 0:
        return {"messages": 0}
    dur = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    out = {"messages": len(t), "duration_s": dur, "start_s": float(t[0])}
    if dur > 0:
        out["rate_hz"] = (len(t) - 1) / dur
    return out


def summarize_recording(path: str | os.PathLike) -> dict:
    """Channels, message counts, measured rates (Hz) and durations (s) of a recording (for ``info``).

    ``channels`` has every channel of the file, the recording's own three first and then any other (the
    ``/control/*`` channels of a replay), each with ``messages`` and, when it has more than one message,
    ``duration_s``, ``start_s`` and ``rate_hz`` (no rate for a single message or an empty channel, such as a
    mocap-only recording's IMU). The recording's channels are timed by the exact ``t_s`` of their bodies,
    the others by their log times.
    """
    rec = read_recording(path)
    out = {"path": str(path), "trial_id": rec.meta.trial_id, "source": rec.meta.source, "channels": {}}
    out["channels"][MARKERS_TOPIC] = _channel_stats(rec.markers.t_s)
    out["channels"][IMU_TOPIC] = _channel_stats(rec.imu.t_s)
    out["channels"][TRIAL_TOPIC] = {"messages": 1}
    for topic, ns in _channel_log_times(path).items():
        if topic not in out["channels"]:
            out["channels"][topic] = _channel_stats(np.asarray(ns, dtype=np.int64) / 1e9)
    out["markers"] = list(rec.markers.names)
    out["meta"] = dataclasses.asdict(rec.meta)
    out["mocap_only"] = is_mocap_only(rec.meta)
    return out
