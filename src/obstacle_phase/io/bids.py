"""BIDS-motion recordings (``*_motion.tsv`` + ``*_channels.tsv`` + ``*_motion.json``) -> markers or IMU samples.

Layout (BIDS 1.9 motion; the Kiel validation set, ../shared/datasets/README.md): ``*_channels.tsv`` lists one
row per data column (``name``, ``type`` POS/ACC/ANGVEL/MAGN/ORNT..., ``units``, ``tracked_point``,
``component`` x/y/z/quat_w...), in the order of the columns of ``*_motion.tsv`` (tab separated, ``n/a`` or
empty for missing; the standard has no header row, some exporters, Kiel's among them, write the channel
names as one: both are accepted, and a header must name the channels in the listed order);
``*_motion.json`` gives ``SamplingFrequency`` (Hz). Any tracked point names: the marker map
(``ImportConfig.marker_aliases``, ``--import-config``) picks the pelvis, knee and ankle landmarks.

Units are read from ``channels.tsv`` and checked against the data, because exporters get them wrong:

- positions (POS): the speed of the tracked points (median over points of each point's 95th percentile
  frame-to-frame speed) must be a walking speed, 0.3-8 m/s, in the declared unit; else the unit among m, cm,
  mm that makes it one is used, with one warning per file (the Kiel OMC file says ``m`` and holds mm). A
  recording whose points barely move is checked by its spatial extent instead (0.3-30 m). No unit that fits:
  an error.
- accelerations (ACC): the median over sensors of each sensor's median norm is about 1 g at walking pace
  (gravity dominates): 0.5-2 g, i.e. 4.9-19.6 in ``m/s^2`` or 0.5-2 in g, ranges a factor 9.8 apart (the Kiel
  IMU file says ``m/s^2`` and holds g, median 1.03: converted with one warning);
- angular rates (ANGVEL): ``rad/s`` or ``deg/s`` as declared, checked by the sensor's 99th-percentile rate
  while it moves (its acceleration norm varies by more than :data:`MOVING_ACC_STD_G`): a limb segment in a
  walk turns faster than :data:`MIN_WALKING_GYRO_P99_RADPS` and slower than :data:`MAX_GYRO_RADPS`; a
  declared unit outside that range when the other unit fits is converted with one warning (rad/s labelled
  deg/s reads 57x too slow), and no unit that fits is an error.

Every number is bounded before any linear algebra (a 1e200 marker coordinate would make the cluster SVD of the
virtual knee run for ever): ``inf`` is refused anywhere, positions beyond
:data:`~obstacle_phase.io.markers.MAX_ABS_POSITION` (in the file's unit, then in mm), accelerations beyond
:data:`MAX_ABS_ACC_MPS2` and angular rates beyond :data:`MAX_GYRO_RADPS` are refused, naming the line and
column. ``SamplingFrequency`` is checked against the file's own evidence of its rate: the per-channel
``sampling_frequency`` column of ``channels.tsv``, ``SamplingFrequencyEffective`` and the number of rows over
``RecordingDuration``, each present one within :data:`RATE_AGREEMENT_FRACTION`.

The repeated-ACC export bug (Kiel: every ANGVEL and MAGN column equals the ACC column of its sensor) is
detected per sensor; those channels are refused: such a sensor cannot be an IMU input (no angular rate).

Knee landmark: when the marker map finds no lateral epicondyle (Kiel has none), the knee point of each leg is
a *virtual* one: the functional knee centre of the thigh and shank marker clusters (SCoRE: the point that
moves least relative to both clusters, least squares over the recording; Ehrig, Taylor, Duda & Heller 2006,
"A survey of formal methods for determining the centre of rotation of ball joints", J Biomech 39:2798),
taken at its least-squares position along the knee's (nearly singular) flexion axis nearest the two clusters.
The recording says so (``meta.extra['knee_point_<side>']``). The thigh and knee angles of the ``angles``
stage are then iliac -> virtual knee and virtual knee -> malleolus (METHOD section 2), as with a marker.
"""

from __future__ import annotations

import json
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from obstacle_phase.errors import RecordingError
from obstacle_phase.io._bounds import CUT_CHECK_ROWS, MAX_ABS_ACC_MPS2, MAX_GYRO_RADPS, check_last_row_not_cut
from obstacle_phase.io.config import ImportConfig

#: walking speed of tracked points (95th percentile, median over points) a position unit must give, m/s
POS_SPEED_RANGE_MPS = (0.3, 8.0)
#: spatial extent (median frame diagonal over points) of a near-static recording, m
POS_EXTENT_RANGE_M = (0.3, 30.0)
#: below this 95th-percentile speed (m/s in the declared unit's best reading) the extent check is used
_STATIC_SPEED_MPS = 0.05
_POS_UNITS_M = {"m": 1.0, "cm": 0.01, "mm": 0.001}
_G_MPS2 = 9.80665
_ACC_NORM_G_RANGE = (0.5, 2.0)
#: a limb sensor's 99th-percentile angular rate while walking is above this (shank and thigh peak at 3-6
#: rad/s); rad/s data labelled deg/s read 57x lower, about 0.05-0.1, rad/s
MIN_WALKING_GYRO_P99_RADPS = 0.5
#: the sensor counts as moving (the walking-rate check applies) when its acceleration norm's standard
#: deviation exceeds this, g (a sensor lying still: about 0.005 g)
MOVING_ACC_STD_G = 0.05
#: the rates a file states (SamplingFrequency, per-channel sampling_frequency, rows / RecordingDuration) must
#: agree within this fraction
RATE_AGREEMENT_FRACTION = 0.01
_MISSING = {"", "n/a", "nan", "NaN", "NA"}


class BidsUnitWarning(UserWarning):
    """A unit in ``channels.tsv`` contradicted by the data and converted."""


@dataclass
class BidsMotion:
    """One ``*_motion.tsv`` with its channel table: ``values`` (N, C) in the file's units (NaN missing),
    ``names``/``types``/``units``/``points``/``components`` per column, ``rate_hz`` from the JSON sidecar."""

    path: Path
    names: list[str]
    types: list[str]
    units: list[str]
    points: list[str]
    components: list[str]
    values: np.ndarray
    rate_hz: float
    sidecar: dict
    notes: list[str] = field(default_factory=list)

    @property
    def t_s(self) -> np.ndarray:
        return np.arange(len(self.values)) / self.rate_hz

    def tracked_points(self, kind: str) -> list[str]:
        """Tracked points (in file order) having x, y, z channels of type ``kind``."""
        out = []
        for p in dict.fromkeys(self.points):
            if all(self._col(p, kind, c) is not None for c in "xyz"):
                out.append(p)
        return out

    def _col(self, point: str, kind: str, comp: str) -> int | None:
        for i, (p, k, c) in enumerate(zip(self.points, self.types, self.components, strict=True)):
            if p == point and k == kind and c.lower() == comp:
                return i
        return None

    def xyz(self, point: str, kind: str) -> np.ndarray:
        """(N, 3) x, y, z of one tracked point and channel type, in the file's unit."""
        return self.values[:, [self._col(point, kind, c) for c in "xyz"]]

    def xyz_columns(self, point: str, kind: str) -> list[str]:
        return [self.names[self._col(point, kind, c)] for c in "xyz"]


def sidecar_paths(motion_tsv: str | os.PathLike) -> tuple[Path, Path]:
    """``(*_channels.tsv, *_motion.json)`` beside a ``*_motion.tsv``."""
    p = Path(motion_tsv)
    if not p.name.endswith("_motion.tsv"):
        raise RecordingError(f"{p}: file name: expected a BIDS motion file ending in _motion.tsv")
    stem = p.name[: -len("_motion.tsv")]
    return p.with_name(f"{stem}_channels.tsv"), p.with_name(f"{stem}_motion.json")


def _read_tsv_rows(path: Path) -> list[list[str]]:
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise RecordingError(f"{path}: file: unreadable ({exc.strerror}); expected a BIDS .tsv") from None
    except UnicodeDecodeError as exc:
        raise RecordingError(f"{path}: byte {exc.start}: not UTF-8 text; expected a BIDS .tsv") from None
    rows = [ln.rstrip("\r").split("\t") for ln in text.split("\n") if ln.strip()]
    if rows and not text.endswith(("\n", "\r")):
        # a file cut inside its last row: an empty cell would pass as n/a and a cut number as a value
        raise RecordingError(f"{path}: line {text.count(chr(10)) + 1}: expected the last row to end with a line "
                             "break (the file looks cut mid-row)")
    if len(rows) > 2:  # cut mid-number, then given a line break: the last row's number formats
        last_line = len(text.rstrip("\r\n").split("\n"))
        check_last_row_not_cut(path, rows[-CUT_CHECK_ROWS - 1:-1], rows[-1], last_line,
                               None if _numeric_row(rows[0]) else rows[0])
    return rows


def read_channels(path: Path) -> dict[str, list[str]]:
    """``channels.tsv`` -> column name -> values (``name``, ``type``, ``units`` required)."""
    rows = _read_tsv_rows(path)
    if not rows:
        raise RecordingError(f"{path}: file: empty (expected a header row name, type, units, ...)")
    head = [h.strip() for h in rows[0]]
    for need in ("name", "type", "units"):
        if need not in head:
            raise RecordingError(f"{path}: column {need}: missing (expected the BIDS channels.tsv columns name, "
                                 "type, units, tracked_point, component)")
    cols: dict[str, list[str]] = {h: [] for h in head}
    for k, row in enumerate(rows[1:], 2):
        if len(row) != len(head):
            raise RecordingError(f"{path}: line {k}: expected {len(head)} cells (header), got {len(row)}")
        for h, v in zip(head, row, strict=True):
            cols[h].append(v.strip())
    if not cols["name"]:
        raise RecordingError(f"{path}: rows: expected at least one channel")
    if "tracked_point" not in cols:
        cols["tracked_point"] = [re.sub(r"_[A-Z]+_[a-z0-9_]+$", "", nm) for nm in cols["name"]]
    if "component" not in cols:
        cols["component"] = [nm.rsplit("_", 1)[-1] if "_" in nm else "n/a" for nm in cols["name"]]
    dup = [nm for nm in dict.fromkeys(cols["name"]) if cols["name"].count(nm) > 1]
    if dup:
        raise RecordingError(f"{path}: column name: expected unique channel names, {dup[0]!r} repeats")
    return cols


def read_bids_motion(motion_tsv: str | os.PathLike) -> BidsMotion:
    """Read a ``*_motion.tsv`` with its ``*_channels.tsv`` and ``*_motion.json`` (units as declared).

    Raises :class:`RecordingError` (one line: file, field, expectation) for a missing sidecar, a channel list
    that does not match the data columns, a non-numeric cell, or a missing/invalid ``SamplingFrequency``.
    """
    path = Path(motion_tsv)
    if not path.is_file():
        raise RecordingError(f"{path}: file: missing (expected a BIDS *_motion.tsv)")
    ch_path, js_path = sidecar_paths(path)
    if not ch_path.is_file():
        raise RecordingError(f"{ch_path}: file: missing (expected the channels.tsv of {path.name})")
    if not js_path.is_file():
        raise RecordingError(f"{js_path}: file: missing (expected the motion.json sidecar of {path.name})")
    try:
        sidecar = json.loads(js_path.read_text(encoding="utf-8-sig"))
    except (OSError, ValueError) as exc:
        raise RecordingError(f"{js_path}: file: expected a JSON object ({' '.join(str(exc).split())})") from None
    rate = sidecar.get("SamplingFrequency") if isinstance(sidecar, dict) else None
    if not (isinstance(rate, (int, float)) and not isinstance(rate, bool) and math.isfinite(rate) and rate > 0):
        raise RecordingError(f"{js_path}: field SamplingFrequency: expected a rate > 0 Hz, got {rate!r}")
    ch = read_channels(ch_path)
    names = ch["name"]
    rows = _read_tsv_rows(path)
    if not rows:
        raise RecordingError(f"{path}: data: no rows (expected samples of the {len(names)} channels of "
                             f"{ch_path.name})")
    first = [c.strip() for c in rows[0]]
    start = 0
    if not _numeric_row(first):
        if first != names:
            diff = next((i for i, (a, b) in enumerate(zip(first, names)) if a != b), min(len(first), len(names)))
            got = first[diff] if diff < len(first) else "(none)"
            want = names[diff] if diff < len(names) else "(none)"
            raise RecordingError(f"{path}: line 1 (header), column {diff + 1}: expected the channel names of "
                                 f"{ch_path.name} in order ({len(names)} channels), got {got!r} where "
                                 f"{want!r} is listed")
        start = 1
    values = np.empty((len(rows) - start, len(names)))
    for k, row in enumerate(rows[start:]):
        if len(row) != len(names):
            raise RecordingError(f"{path}: line {k + start + 1}: expected {len(names)} columns (the channels of "
                                 f"{ch_path.name}), got {len(row)}")
        for j, cell in enumerate(row):
            c = cell.strip()
            if c in _MISSING:
                values[k, j] = np.nan
                continue
            try:
                values[k, j] = float(c)
            except ValueError:
                raise RecordingError(f"{path}: line {k + start + 1}, column {names[j]}: expected a number or "
                                     f"n/a, got {c!r}") from None
    if len(values) < 2:
        raise RecordingError(f"{path}: data: expected at least 2 samples, got {len(values)}")
    inf = np.isinf(values)
    if inf.any():
        r, c = np.argwhere(inf)[0]
        raise RecordingError(f"{path}: line {r + start + 1}, column {names[c]}: expected a finite number or n/a, "
                             f"got {values[r, c]!r}")
    _check_rate(float(rate), sidecar, ch, len(values), path, js_path, ch_path)
    return BidsMotion(path=path, names=names, types=[t.upper() for t in ch["type"]], units=ch["units"],
                      points=ch["tracked_point"], components=[c.lower() for c in ch["component"]], values=values,
                      rate_hz=float(rate), sidecar=sidecar)


def _check_rate(rate: float, sidecar: dict, ch: dict, n_rows: int, path: Path, js_path: Path,
                ch_path: Path) -> None:
    """``SamplingFrequency`` against the file's own evidence of its rate (module docstring)."""
    tol = RATE_AGREEMENT_FRACTION
    for name, cell in zip(ch["name"], ch.get("sampling_frequency", [])):
        if cell in _MISSING:
            continue
        try:
            f = float(cell)
        except ValueError:
            raise RecordingError(f"{ch_path}: column sampling_frequency ({name}): expected a rate in Hz or n/a, "
                                 f"got {cell!r}") from None
        if not abs(f - rate) <= tol * rate:
            raise RecordingError(f"{ch_path}: column sampling_frequency ({name}): {f:g} Hz; expected the "
                                 f"SamplingFrequency {rate:g} Hz of {js_path.name} within {tol:.0%}")
    eff = sidecar.get("SamplingFrequencyEffective")
    if isinstance(eff, (int, float)) and not isinstance(eff, bool) and not abs(eff - rate) <= tol * rate:
        raise RecordingError(f"{js_path}: field SamplingFrequency: {rate:g} Hz; expected SamplingFrequencyEffective "
                             f"{eff:g} Hz within {tol:.0%}")
    dur = sidecar.get("RecordingDuration")
    if isinstance(dur, (int, float)) and not isinstance(dur, bool) and math.isfinite(dur) and dur > 0:
        got = n_rows / rate
        if not abs(got - dur) <= tol * dur + 1.0 / rate:
            raise RecordingError(f"{js_path}: field SamplingFrequency: {rate:g} Hz makes the {n_rows} rows of "
                                 f"{path.name} last {got:.4g} s; expected RecordingDuration {dur:g} s within "
                                 f"{tol:.0%} (the rate looks {dur / got:.3g}x off)")


def _check_bound(arr: np.ndarray, limit: float, path: Path, columns: list[str], what: str) -> None:
    """:class:`RecordingError` naming the first sample and column of ``arr`` (N, 3) beyond +-``limit``."""
    far = np.abs(np.nan_to_num(arr, nan=0.0)) > limit
    if far.any():
        r, c = np.argwhere(far)[0]
        raise RecordingError(f"{path}: sample {r + 1}, column {columns[c]}: {float(arr[r, c]):.6g}; expected {what} "
                             f"within +-{limit:g}")


def _numeric_row(cells: list[str]) -> bool:
    for c in cells:
        if c in _MISSING:
            continue
        try:
            float(c)
        except ValueError:
            return False
    return True


def _warn_once(motion: BidsMotion, message: str, path: Path) -> None:
    """Warn (the message names ``path``); the recording's note names only the file."""
    motion.notes.append(message.replace(str(path), path.name))
    warnings.warn(message, BidsUnitWarning, stacklevel=3)


# ----------------------------------------------------------------------------------------------- units
def _one_unit(motion: BidsMotion, kind: str) -> str:
    units = {u for u, t in zip(motion.units, motion.types, strict=True) if t == kind}
    if len(units) != 1:
        raise RecordingError(f"{sidecar_paths(motion.path)[0]}: column units: expected one unit for the {kind} "
                             f"channels, got {sorted(units)}")
    return units.pop()


def position_factor_mm(motion: BidsMotion) -> float:
    """Factor from the POS values to mm, the declared unit checked against the data (module docstring)."""
    ch_path = sidecar_paths(motion.path)[0]
    declared = _one_unit(motion, "POS").strip().lower()
    if declared not in _POS_UNITS_M:
        raise RecordingError(f"{ch_path}: column units (POS): expected m, cm or mm, got {declared!r}")
    pts = motion.tracked_points("POS")
    speeds, extents = [], []
    for p in pts:
        xyz = motion.xyz(p, "POS")
        step = np.linalg.norm(np.diff(xyz, axis=0), axis=1) * motion.rate_hz
        step = step[np.isfinite(step)]
        if len(step) >= 10:
            speeds.append(np.percentile(step, 95))
        ok = np.isfinite(xyz).all(axis=1)
        if ok.any():
            extents.append(xyz[ok])
    if not speeds:
        raise RecordingError(f"{motion.path}: POS channels: expected tracked points visible in >= 10 "
                             "consecutive frames to check the unit")
    speed = float(np.median(speeds))  # in declared-unit per s
    frame = np.concatenate(extents)
    extent = float(np.linalg.norm(np.nanmax(frame, axis=0) - np.nanmin(frame, axis=0)))

    def fits(unit: str) -> bool:
        s = speed * _POS_UNITS_M[unit]
        if s < _STATIC_SPEED_MPS:
            return POS_EXTENT_RANGE_M[0] <= extent * _POS_UNITS_M[unit] <= POS_EXTENT_RANGE_M[1]
        return POS_SPEED_RANGE_MPS[0] <= s <= POS_SPEED_RANGE_MPS[1]

    if fits(declared):
        return _POS_UNITS_M[declared] * 1000.0
    ok = [u for u in _POS_UNITS_M if fits(u)]
    if len(ok) != 1:
        raise RecordingError(f"{ch_path}: column units (POS): declared {declared!r} gives a marker speed of "
                             f"{speed * _POS_UNITS_M[declared]:.3g} m/s; expected "
                             f"{POS_SPEED_RANGE_MPS[0]}-{POS_SPEED_RANGE_MPS[1]} m/s in one of m, cm, mm, "
                             f"got {len(ok)} candidates")
    unit = ok[0]
    _warn_once(motion, f"{ch_path}: units (POS): the file says {declared!r} but the data are in {unit!r} "
                       f"(marker speed {speed * _POS_UNITS_M[unit]:.2f} m/s read as {unit}); converted", ch_path)
    return _POS_UNITS_M[unit] * 1000.0


def acceleration_factor_mps2(motion: BidsMotion) -> float:
    """Factor from the ACC values to m/s^2 (declared m/s^2 or g, checked by the sensors' median norm)."""
    ch_path = sidecar_paths(motion.path)[0]
    declared = _one_unit(motion, "ACC").strip()
    key = declared.lower().replace("²", "^2").replace(" ", "")
    if key in ("m/s^2", "m/s2", "ms-2", "m*s^-2"):
        dec_factor = 1.0
    elif key in ("g", "g0"):
        dec_factor = _G_MPS2
    else:
        raise RecordingError(f"{ch_path}: column units (ACC): expected m/s^2 or g, got {declared!r}")
    norms = [float(np.nanmedian(np.linalg.norm(motion.xyz(p, "ACC"), axis=1))) for p in motion.tracked_points("ACC")]
    norm_g = float(np.median(norms)) * dec_factor / _G_MPS2
    lo, hi = _ACC_NORM_G_RANGE
    if lo <= norm_g <= hi:
        return dec_factor
    for name, f in (("m/s^2", 1.0), ("g", _G_MPS2)):
        if f != dec_factor and lo <= float(np.median(norms)) * f / _G_MPS2 <= hi:
            _warn_once(motion, f"{ch_path}: units (ACC): the file says {declared!r} but the data are in "
                               f"{name} (median norm {np.median(norms):.3f}, gravity alone is 1 g); converted",
                       ch_path)
            return f
    raise RecordingError(f"{ch_path}: column units (ACC): declared {declared!r} gives a median acceleration "
                         f"norm of {norm_g:.3g} g; expected about 1 g ({lo:g}-{hi:g}) in m/s^2 or g")


_GYRO_UNITS_RADPS = {"rad/s": 1.0, "rads-1": 1.0, "deg/s": math.pi / 180.0, "degree/s": math.pi / 180.0,
                     "degrees/s": math.pi / 180.0, "°/s": math.pi / 180.0}


def gyro_factor_radps(motion: BidsMotion, point: str, acc_mps2: np.ndarray) -> float:
    """Factor from the ANGVEL values of ``point`` to rad/s: the declared unit checked by the sensor's
    99th-percentile rate (module docstring); ``acc_mps2`` (N, 3) says whether it moves."""
    ch_path = sidecar_paths(motion.path)[0]
    declared = _one_unit(motion, "ANGVEL").strip().lower().replace(" ", "")
    if declared not in _GYRO_UNITS_RADPS:
        raise RecordingError(f"{ch_path}: column units (ANGVEL): expected rad/s or deg/s, got {declared!r}")
    p99 = float(np.percentile(np.linalg.norm(motion.xyz(point, "ANGVEL"), axis=1), 99))  # declared unit
    moving = float(np.std(np.linalg.norm(acc_mps2, axis=1))) / _G_MPS2 > MOVING_ACC_STD_G
    lo = MIN_WALKING_GYRO_P99_RADPS if moving else 0.0

    def fits(factor: float) -> bool:
        return lo <= p99 * factor <= MAX_GYRO_RADPS

    f = _GYRO_UNITS_RADPS[declared]
    if fits(f):
        return f
    for name in ("rad/s", "deg/s"):
        g = _GYRO_UNITS_RADPS[name]
        if g != f and fits(g):
            _warn_once(motion, f"{ch_path}: units (ANGVEL): the file says {declared!r} but sensor {point}'s rates "
                               f"are in {name} (99th percentile {p99 * g:.2f} rad/s read as {name}, "
                               f"{p99 * f:.3g} rad/s as declared); converted", ch_path)
            return g
    raise RecordingError(f"{ch_path}: column units (ANGVEL): declared {declared!r} gives sensor {point} a "
                         f"99th-percentile rate of {p99 * f:.3g} rad/s; expected {lo:g}-{MAX_GYRO_RADPS:g} rad/s "
                         f"for a {'moving ' if moving else ''}body segment in rad/s or deg/s")


def repeated_acc_points(motion: BidsMotion) -> dict[str, list[str]]:
    """Sensors whose ANGVEL and/or MAGN channels repeat their ACC channels (an export bug): point -> types."""
    out: dict[str, list[str]] = {}
    acc_pts = motion.tracked_points("ACC")
    for kind in ("ANGVEL", "MAGN"):
        for p in motion.tracked_points(kind):
            if p in acc_pts and np.array_equal(motion.xyz(p, kind), motion.xyz(p, "ACC"), equal_nan=True):
                out.setdefault(p, []).append(kind)
    return out


# --------------------------------------------------------------------------------------------- markers
def _match(labels: list[str], aliases: list[str]) -> int | None:
    from obstacle_phase.io.markers import normalize_label

    norm = [normalize_label(x) for x in labels]
    for a in aliases:
        k = normalize_label(a)
        if k in norm:
            return norm.index(k)
    return None


def _kabsch(ref: np.ndarray, cur: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation R and translation p with cur ~ R @ ref + p (both (K, 3), K >= 3)."""
    rc, cc = ref.mean(axis=0), cur.mean(axis=0)
    h = (ref - rc).T @ (cur - cc)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, cc - r @ rc


def cluster_poses(xyz_mm: np.ndarray, min_markers: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rigid pose of a marker cluster (F, K, 3) per frame relative to its mean shape (centred).

    Returns ``R`` (F, 3, 3), ``p`` (F, 3) with marker ~ R @ local + p, and ``ok`` (F,) frames with at least
    ``min_markers`` markers visible (NaN pose elsewhere)."""
    f, k, _ = xyz_mm.shape
    vis = np.isfinite(xyz_mm).all(axis=2)
    full = vis.all(axis=1)
    if full.sum() < 3:
        raise ValueError("cluster fully visible in fewer than 3 frames")
    # mean shape: align the fully visible frames to the first, average, centre
    base = xyz_mm[np.flatnonzero(full)[0]]
    acc = np.zeros((k, 3))
    for i in np.flatnonzero(full):
        r, p = _kabsch(xyz_mm[i], base)
        acc += xyz_mm[i] @ r.T + p
    shape = acc / full.sum()
    shape -= shape.mean(axis=0)
    rs = np.full((f, 3, 3), np.nan)
    ps = np.full((f, 3), np.nan)
    ok = vis.sum(axis=1) >= min_markers
    for i in np.flatnonzero(ok):
        m = vis[i]
        rs[i], ps[i] = _kabsch(shape[m], xyz_mm[i, m])
    return rs, ps, ok


def functional_knee_centre(thigh_mm: np.ndarray, shank_mm: np.ndarray,
                           rcond: float = 0.05) -> tuple[np.ndarray, float]:
    """Virtual knee point (F, 3) mm from the thigh and shank clusters (each (F, K, 3)), and its RMS residual
    (mm): SCoRE (Ehrig et al. 2006), the singular flexion-axis direction resolved by the minimum-norm
    (truncated SVD, ``rcond`` of the largest singular value) solution, i.e. nearest both cluster centres."""
    rt, pt, okt = cluster_poses(thigh_mm)
    rs, ps, oks = cluster_poses(shank_mm)
    ok = okt & oks
    if ok.sum() < 10:
        raise ValueError("thigh and shank clusters both visible in fewer than 10 frames")
    a = np.concatenate([rt[ok], -rs[ok]], axis=2).reshape(-1, 6)
    b = (ps[ok] - pt[ok]).reshape(-1)
    c, *_ = np.linalg.lstsq(a, b, rcond=rcond)
    kt = np.einsum("fij,j->fi", rt, c[:3]) + pt
    ks = np.einsum("fij,j->fi", rs, c[3:]) + ps
    resid = float(np.sqrt(np.nanmean(np.sum((kt - ks)[ok] ** 2, axis=1))))
    return 0.5 * (kt + ks), resid


def _present(points: list[str], names: list[str]) -> list[str]:
    """The tracked points matching ``names`` (each name at most once, file spelling)."""
    out = []
    for a in names:
        k = _match(points, [a])
        if k is not None and points[k] not in out:
            out.append(points[k])
    return out


def fill_from_cluster(marker_mm: np.ndarray, cluster_mm: np.ndarray) -> int:
    """Fill, in place, the frames where ``marker_mm`` (F, 3) is occluded from the pose of a rigid cluster
    (F, K, 3) on the same segment: the marker's mean position in the cluster frame over the frames where both
    are seen. Returns the number of frames filled (0 when the cluster cannot give a pose)."""
    missing = ~np.isfinite(marker_mm).all(axis=1)
    if not missing.any():
        return 0
    try:
        r, p, ok = cluster_poses(cluster_mm)
    except ValueError:
        return 0
    both = ok & ~missing
    if both.sum() < 10:
        return 0
    local = np.einsum("fji,fj->fi", r[both], marker_mm[both] - p[both]).mean(axis=0)
    fill = missing & ok
    marker_mm[fill] = np.einsum("fij,j->fi", r[fill], local) + p[fill]
    return int(fill.sum())


@dataclass
class BidsMocap:
    """Canonical markers of a BIDS OMC file and how each landmark was obtained (for ``meta.extra``)."""

    mocap: object  # obstacle_phase.io.markers.MocapData
    landmarks: dict[str, str]
    notes: list[str]
    obstacle_markers_height_mm: float | None


def read_bids_mocap(motion_tsv: str | os.PathLike, config: ImportConfig | None = None) -> BidsMocap:
    """A BIDS OMC ``*_motion.tsv`` as the canonical markers (mm), the units checked (module docstring)."""
    from obstacle_phase.io.markers import detect_vertical_axis, normalize_label
    from obstacle_phase.io.recording import MARKERS, MarkerFrames

    config = config or ImportConfig()
    motion = read_bids_motion(motion_tsv)
    pts = motion.tracked_points("POS")
    if not pts:
        raise RecordingError(f"{sidecar_paths(motion.path)[0]}: column type: expected POS channels (x, y, z "
                             "per tracked point) in a mocap file")
    from obstacle_phase.io.markers import MAX_ABS_POSITION

    for p in pts:  # before the unit check and the cluster SVDs: a damaged number never reaches them
        _check_bound(motion.xyz(p, "POS"), MAX_ABS_POSITION, motion.path, motion.xyz_columns(p, "POS"),
                     "a position (file unit)")
    factor = position_factor_mm(motion)
    xyz = {p: motion.xyz(p, "POS") * factor for p in pts}
    for p in pts:
        _check_bound(xyz[p], MAX_ABS_POSITION, motion.path, motion.xyz_columns(p, "POS"), "a position in mm")
    n = len(motion.values)
    out = np.full((n, len(MARKERS), 3), np.nan)
    landmarks: dict[str, str] = {}
    for j, m in enumerate(MARKERS):
        src = m
        i = _match(pts, config.marker_aliases[src])
        side = src[0]
        if i is not None:
            out[:, j] = xyz[pts[i]]
            landmarks[m] = f"marker {pts[i]}"
            if m.endswith("MALLEOLUS"):
                sk = _present(pts, config.knee_clusters[side]["shank"])
                if len(sk) >= 3:
                    n_fill = fill_from_cluster(out[:, j], np.stack([xyz[p] for p in sk], axis=1))
                    if n_fill:
                        landmarks[m] += (f" ({n_fill} occluded frames filled rigidly from shank cluster "
                                         f"{'/'.join(sk)})")
            continue
        if m.endswith("EPICONDYLE"):
            th = _present(pts, config.knee_clusters[side]["thigh"])
            sk = _present(pts, config.knee_clusters[side]["shank"])
            if len(th) >= 3 and len(sk) >= 3:
                try:
                    knee, resid = functional_knee_centre(np.stack([xyz[p] for p in th], axis=1),
                                                         np.stack([xyz[p] for p in sk], axis=1))
                except ValueError as exc:
                    raise RecordingError(f"{motion.path}: markers {'/'.join(th + sk)}: {exc} (expected "
                                         "visible thigh and shank clusters for the virtual knee)") from None
                out[:, j] = knee
                landmarks[m] = (f"virtual: functional knee centre (SCoRE) of thigh cluster {'/'.join(th)} and "
                                f"shank cluster {'/'.join(sk)}, residual {resid:.1f} mm")
                continue
        raise RecordingError(f"{motion.path}: marker {m}: missing (expected one of {config.marker_aliases[src]} "
                             f"among the tracked points {pts}"
                             + ("; or >= 3 thigh and >= 3 shank cluster markers of knee_clusters"
                                if m.endswith("EPICONDYLE") else "") + "; add the lab's name to marker_aliases)")
    axis = detect_vertical_axis(out, motion.path)
    from obstacle_phase.io.markers import MocapData

    mocap = MocapData(markers=MarkerFrames(t_s=motion.t_s, names=list(MARKERS), xyz_mm=out),
                      rate_hz=motion.rate_hz, vertical_axis=axis, source=motion.path.name)
    obst = [p for p in pts if normalize_label(p).startswith("OBST")]
    height = None
    if obst:  # informative only: obstacle markers' height above the lab origin (the floor in most labs)
        vi = "xyz".index(axis.lstrip("-"))
        sign = -1.0 if axis.startswith("-") else 1.0
        height = float(np.nanmedian([np.nanmedian(sign * xyz[p][:, vi]) for p in obst]))
    return BidsMocap(mocap=mocap, landmarks=landmarks, notes=motion.notes, obstacle_markers_height_mm=height)


# ------------------------------------------------------------------------------------------------- IMU
def read_bids_imu(motion_tsv: str | os.PathLike, config: ImportConfig | None = None,
                  tracked_point: str | None = None):
    """One sensor of a BIDS IMU ``*_motion.tsv`` as :class:`~obstacle_phase.io.xsens.XsensData`.

    The sensor is ``tracked_point`` or the first of ``config.imu_tracked_points`` found. Its ACC must be
    real and ANGVEL present and real (not the repeated-ACC export bug); orientation is estimated with the
    Madgwick IMU filter as for Xsens exports without orientation (``io/xsens.py``), free acceleration derived.
    """
    from obstacle_phase.io.recording import ImuSamples
    from obstacle_phase.io.xsens import XsensData, estimate_orientation, free_acceleration

    config = config or ImportConfig()
    motion = read_bids_motion(motion_tsv)
    ch_path = sidecar_paths(motion.path)[0]
    acc_pts = motion.tracked_points("ACC")
    if not acc_pts:
        raise RecordingError(f"{ch_path}: column type: expected ACC channels (x, y, z per sensor) in an IMU file")
    wanted = [tracked_point] if tracked_point else list(config.imu_tracked_points)
    i = _match(acc_pts, wanted)
    if i is None:
        raise RecordingError(f"{ch_path}: tracked_point: expected one of {wanted} among the sensors {acc_pts} "
                             "(set imu_tracked_points in the import config)")
    point = acc_pts[i]
    bug = repeated_acc_points(motion)
    if point in bug and "ANGVEL" in bug[point]:
        cols = ", ".join(motion.xyz_columns(point, "ANGVEL"))
        kinds = "/".join(sorted({k for v in bug.values() for k in v}))
        raise RecordingError(f"{motion.path}: channels {cols}: refused, they repeat {point}'s ACC channels "
                             f"(the repeated-ACC export bug: {kinds} equal ACC in {len(bug)} of "
                             f"{len(acc_pts)} sensors); expected real angular rates for the IMU input")
    if point not in motion.tracked_points("ANGVEL"):
        raise RecordingError(f"{ch_path}: channels {point}_ANGVEL_x/y/z: missing (expected angular rates of "
                             f"the IMU sensor {point})")
    for name, arr, cols in (("ACC", motion.xyz(point, "ACC"), motion.xyz_columns(point, "ACC")),
                            ("ANGVEL", motion.xyz(point, "ANGVEL"), motion.xyz_columns(point, "ANGVEL"))):
        bad = ~np.isfinite(arr)
        if bad.any():
            r, c = np.argwhere(bad)[0]
            raise RecordingError(f"{motion.path}: sample {r + 1}, column {cols[c]}: expected a number ({name})")
    acc = motion.xyz(point, "ACC") * acceleration_factor_mps2(motion)
    _check_bound(acc, MAX_ABS_ACC_MPS2, motion.path, motion.xyz_columns(point, "ACC"), "an acceleration in m/s^2")
    gyr = motion.xyz(point, "ANGVEL") * gyro_factor_radps(motion, point, acc)
    _check_bound(gyr, MAX_GYRO_RADPS, motion.path, motion.xyz_columns(point, "ANGVEL"),
                 "an angular rate in rad/s")
    t = motion.t_s
    quat = estimate_orientation(t, acc, gyr, config)
    free = free_acceleration(quat, acc, config.gravity_mps2)
    data = XsensData(imu=ImuSamples(t_s=t, free_acc_mps2=free, quat_wxyz=quat, gyro_radps=gyr),
                     rate_hz=motion.rate_hz, orientation_source="ahrs:madgwick", free_acc_source="derived",
                     source=f"{motion.path.name}#{point}", notes=list(motion.notes))
    return data
