"""Import settings for real recordings (``obstacle-phase import``): the lab marker map and the AHRS filter.

The defaults cover the common naming schemes (Motion Analysis Cortex / Helen Hayes ``R.ASIS``, ``R.Knee``,
``R.Ankle``; Vicon Plug-in Gait ``RASI``, ``RKNE``, ``RANK``; anatomical ``RLEPI``, ``RLMAL``). A lab with other
names passes a YAML file (``--import-config``), e.g.::

    marker_aliases:
      L_EPICONDYLE: [LFLE, L.Knee.Lateral]
    ahrs_gain: 0.05

An entry of ``marker_aliases`` replaces that canonical marker's default list; the others keep theirs.
This is not a stage of the workflow, so it is not part of :class:`obstacle_phase.config.Config`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from obstacle_phase.config_base import check, from_dict, param, validate
from obstacle_phase.errors import ConfigError, RecordingError
from obstacle_phase.io.recording import MARKERS


def _default_aliases() -> dict[str, list[str]]:
    # Order is priority: when a file has several names for one marker (R.Knee and R.Knee.Lat), the first
    # listed wins, so the explicitly lateral labels come before the generic joint-centre-ish ones.
    out: dict[str, list[str]] = {}
    for s in ("R", "L"):
        out[f"{s}_ILIAC"] = [f"{s}_ILIAC", f"{s}.Iliac", f"{s}.Iliac.Crest", f"{s}.IliacCrest", f"{s}IC",
                             f"{s}.ASIS", f"{s}ASI", f"{s}ASIS", f"{s}IAS"]
        out[f"{s}_EPICONDYLE"] = [f"{s}_EPICONDYLE", f"{s}.Knee.Lat", f"{s}.Epicondyle", f"{s}.Epicondyle.Lat",
                                  f"{s}LEPI", f"{s}LFE", f"{s}LFC", f"{s}.LFE", f"{s}.Knee", f"{s}KNE",
                                  f"{s}KNEE"]
        out[f"{s}_MALLEOLUS"] = [f"{s}_MALLEOLUS", f"{s}.Ankle.Lat", f"{s}.Malleolus", f"{s}.Malleolus.Lat",
                                 f"{s}LMAL", f"{s}LM", f"{s}.LM", f"{s}.Ankle", f"{s}ANK", f"{s}ANKLE"]
    return {m: out[m] for m in MARKERS}


def _default_knee_clusters() -> dict[str, dict[str, list[str]]]:
    # thigh / shank marker clusters per side (Kiel / Mobilise-D: lTh1-4, lSk1-4), used for a virtual knee point
    # when a BIDS file has no epicondyle marker (io/bids.py)
    return {s: {"thigh": [f"{s}Th{i}" for i in range(1, 5)] + [f"{s}Thigh{i}" for i in range(1, 5)],
                "shank": [f"{s}Sk{i}" for i in range(1, 5)] + [f"{s}Shank{i}" for i in range(1, 5)]}
            for s in ("R", "L")}


#: the limits every name of the import config keeps to (marker names, tracked points)
_NAME = {"min_len": 1, "max_len": 200}


@dataclass
class ImportConfig:
    marker_aliases: dict[str, list[str]] = param(factory=_default_aliases, doc="canonical marker name -> the lab "
                                                 "names it may carry, highest priority first. Matching ignores "
                                                 "case, '.', '_', '-' and spaces, and a c3d 'Subject:' prefix")
    knee_clusters: dict[str, dict[str, list[str]]] = param(factory=_default_knee_clusters, doc="side (R/L) -> "
                                                           "{thigh: [...], shank: [...]} cluster marker names "
                                                           "(matched like marker_aliases)")
    imu_tracked_points: list[str] = param(factory=lambda: ["rightAnkle", "rAnkle", "right_ankle", "rightFoot",
                                                           "rFoot"],
                                          doc="the sound-ankle sensor's tracked point in a BIDS IMU file, first "
                                          "found wins", min_items=1, max_items=1000, **_NAME)
    ahrs_gain: float = param(0.033, doc="Madgwick filter gain (ahrs.filters.Madgwick; 0.033 is Madgwick 2010's "
                             "value for IMU-only use)", gt=0.0, lt=1.0)
    ahrs_init_s: float = param(0.2, doc="seconds of samples at the start of an IMU export averaged to "
                               "initialise the tilt from gravity (trials start with the subject standing still)",
                               ge=0.0, le=3600.0)
    gravity_mps2: float = param(9.81, doc="gravity removed from the global-frame acceleration (m/s^2, on z of "
                                "ENU)", gt=9.0, lt=10.5)
    imu_rate_hz: float | None = param(None, doc="rate of an Xsens export whose header states none and has no "
                                      "SampleTimeFine, Hz (None: such a file is an error). MT Manager 2022 Awinda "
                                      "exports have no rate line; the awinda-obstacle-laps set is 40 Hz", gt=0.0,
                                      le=10000.0)
    trc_time_tolerance_frames: float = param(0.5, doc="tolerance between the .trc Time column and "
                                             "Frame#/DataRate, in frames (the column is rounded)", gt=0.0, le=1.0)

    def __post_init__(self) -> None:
        s = "import"
        validate(self, s)
        check(isinstance(self.marker_aliases, dict), s, "marker_aliases", "a mapping", self.marker_aliases)
        unknown = sorted(set(self.marker_aliases) - set(MARKERS))
        check(not unknown, s, "marker_aliases", f"keys among {list(MARKERS)}", unknown)
        missing = [m for m in MARKERS if m not in self.marker_aliases]
        check(not missing, s, "marker_aliases", f"an entry for every canonical marker {list(MARKERS)}", missing)
        for m, names in self.marker_aliases.items():
            check(isinstance(names, list) and len(names) > 0 and all(isinstance(n, str) and n for n in names),
                  s, f"marker_aliases.{m}", "a non-empty list of names", names)
        check(isinstance(self.knee_clusters, dict) and set(self.knee_clusters) == {"R", "L"}
              and all(isinstance(v, dict) and set(v) == {"thigh", "shank"}
                      and all(isinstance(n, list) and all(isinstance(x, str) for x in n) for n in v.values())
                      for v in self.knee_clusters.values()),
              s, "knee_clusters", "R and L, each with thigh and shank lists of names", self.knee_clusters)


def load_import_config(path: str | os.PathLike | None = None) -> ImportConfig:
    """The defaults, overridden by the YAML file ``path`` if given.

    Raises :class:`RecordingError` naming the file for unreadable YAML or a bad value.
    """
    if path is None:
        return ImportConfig()
    import yaml

    path = Path(path)
    try:
        values = yaml.safe_load(path.read_text()) or {}
    except OSError as exc:
        raise RecordingError(f"{path}: file: unreadable ({exc.strerror}); expected an import config YAML") from None
    except yaml.YAMLError as exc:
        raise RecordingError(f"{path}: file: not valid YAML ({' '.join(str(exc).split())})") from None
    if not isinstance(values, dict):
        raise RecordingError(f"{path}: file: expected a mapping of ImportConfig fields, got {type(values).__name__}")
    if "marker_aliases" in values:
        if not isinstance(values["marker_aliases"], dict):
            raise RecordingError(f"{path}: import.marker_aliases: expected a mapping canonical name -> list of "
                                 f"names, got {values['marker_aliases']!r}")
        aliases = _default_aliases()
        for k, v in values["marker_aliases"].items():
            aliases[k] = [v] if isinstance(v, str) else v
        values = {**values, "marker_aliases": aliases}
    values = _numbers(values, path)
    try:
        return from_dict(ImportConfig, values)
    except (ConfigError, TypeError) as exc:
        raise RecordingError(f"{path}: {' '.join(str(exc).split())}") from None


def _numbers(values: dict, path: Path) -> dict:
    """The number fields of ``values`` as floats, or :class:`RecordingError` naming the field.

    PyYAML reads ``5e-2`` (no dot in the mantissa) as a string: a text that parses as a number counts as one.
    """
    import dataclasses
    import math

    out = dict(values)
    for f in dataclasses.fields(ImportConfig):
        if f.name not in out or str(f.type) not in ("float", "float | None"):
            continue
        v = out[f.name]
        if v is None and str(f.type) == "float | None":
            continue
        if isinstance(v, str):
            try:
                v = float(v)
            except ValueError:
                pass
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
            raise RecordingError(f"{path}: import.{f.name}: expected a finite number, got {v!r}")
        out[f.name] = float(v)
    return out
