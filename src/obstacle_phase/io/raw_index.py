"""Index the real recordings under ``data/raw/`` into the manifest the ``angles`` stage reads (rule ``index_raw``).

Layout: ``<raw_dir>/subjects.csv`` and ``<raw_dir>/<subject>/<trial>.mcap``. Every recording is read and
validated in full (:func:`obstacle_phase.io.mcap_format.read_recording`), its ``/trial`` subject and trial must
match its folder and file name, and its subject must be a row of ``subjects.csv`` with the same leg length.
Manifest columns as in docs/ARCHITECTURE.md ("Manifests"); ``truth_path`` is empty (no ground truth for
real data).
"""

from __future__ import annotations

import csv
import logging
import os
from collections.abc import Callable, Iterable
from pathlib import Path

from obstacle_phase.errors import RecordingError
from obstacle_phase.paths import REPO_ROOT

MANIFEST_COLUMNS: tuple[str, ...] = ("trial_id", "subject", "trial", "path", "truth_path", "obstacle_height_mm",
                                     "obstacle_length_mm", "obstacle_distance_mm", "status")

log = logging.getLogger(__name__)

#: tolerance between a recording's leg length and subjects.csv (mm): CSV round-off of a float
_LEG_TOL_MM = 0.5


def _repo_relative(path: Path) -> str:
    p = path.resolve()
    try:
        return p.relative_to(REPO_ROOT).as_posix()
    except ValueError:
        return p.as_posix()  # outside the repository: an absolute path still resolves from the root


def find_recordings(raw_dir: str | os.PathLike) -> list[Path]:
    """``<raw_dir>/<subject>/<trial>.mcap`` files, sorted by subject then trial."""
    return sorted(p for p in Path(raw_dir).glob("*/*.mcap") if p.is_file())


def _check_one(path: Path, table, subjects_csv: Path) -> dict:
    """The manifest row of one valid recording; :class:`RecordingError` naming the file otherwise."""
    from obstacle_phase.io.mcap_format import read_recording

    meta = read_recording(path).meta
    if meta.subject != path.parent.name or meta.trial != path.stem:
        raise RecordingError(f"{path}: channel /trial: field subject/trial: expected "
                             f"{path.parent.name}/{path.stem} (the file's folder/name), got {meta.trial_id}")
    if meta.subject not in table:
        raise RecordingError(f"{path}: channel /trial: field subject: {meta.subject!r} unknown in "
                             f"{subjects_csv} (expected one of {', '.join(table.subjects)})")
    leg = table.get(meta.subject).leg_length_mm
    if abs(leg - meta.leg_length_mm) > _LEG_TOL_MM:
        raise RecordingError(f"{path}: channel /trial: field leg_length_mm: expected {leg:g} mm as in "
                             f"{subjects_csv}, got {meta.leg_length_mm:g}")
    return {"trial_id": meta.trial_id, "subject": meta.subject, "trial": meta.trial,
            "path": _repo_relative(path), "truth_path": "",
            "obstacle_height_mm": meta.obstacle_height_mm, "obstacle_length_mm": meta.obstacle_length_mm,
            "obstacle_distance_mm": meta.obstacle_distance_mm, "status": "ok"}


def write_raw_manifest(raw_dir: Path, manifest_out: Path, subjects_out: Path,
                       progress: Callable[[Iterable], Iterable] | None = None,
                       skip_bad_trials: bool = False) -> list[dict]:
    """Validate every recording under ``raw_dir`` and write the manifest and a copy of subjects.csv.

    Parameters
    ----------
    raw_dir : folder with ``subjects.csv`` and ``<subject>/<trial>.mcap``.
    manifest_out, subjects_out : CSV files written (atomically, and only when every recording was handled).
    progress : optional wrapper of the iteration over recordings (e.g. ``run.progress``).
    skip_bad_trials : ``data.skip_bad_trials``: a recording that fails (corrupt file, wrong metadata) is listed
        with ``status = skipped: <reason>`` (its obstacle sizes empty) instead of stopping the run; the
        ``angles`` stage then lists it as skipped with that reason. At least one recording must be good.

    Returns
    -------
    The manifest rows (``status`` ``ok`` or ``skipped: <reason>``). Raises :class:`RecordingError` (one line
    naming the file and field) otherwise.
    """
    from obstacle_phase.io.subjects import read_subjects, write_subjects

    raw_dir, manifest_out, subjects_out = Path(raw_dir), Path(manifest_out), Path(subjects_out)
    subjects_csv = raw_dir / "subjects.csv"
    table = read_subjects(subjects_csv)
    files = find_recordings(raw_dir)
    if not files:
        raise RecordingError(f"{raw_dir}: recordings: none found (expected {raw_dir}/<subject>/<trial>.mcap, "
                             "e.g. written by `obstacle-phase import`)")
    rows = []
    for path in (progress(files) if progress else files):
        try:
            rows.append(_check_one(path, table, subjects_csv))
        except RecordingError as exc:
            if not skip_bad_trials:
                raise
            reason = " ".join(str(exc).split())
            log.warning("skipping %s: %s", path, reason)
            rows.append({"trial_id": f"{path.parent.name}/{path.stem}", "subject": path.parent.name,
                         "trial": path.stem, "path": _repo_relative(path), "truth_path": "",
                         "obstacle_height_mm": "", "obstacle_length_mm": "", "obstacle_distance_mm": "",
                         "status": f"skipped: {reason}"})
    if not any(r["status"] == "ok" for r in rows):
        raise RecordingError(f"{raw_dir}: recordings: none usable ({len(rows)} skipped, e.g. "
                             f"{rows[0]['status'][len('skipped: '):]}); expected at least one good recording")
    manifest_out.parent.mkdir(parents=True, exist_ok=True)
    tmp = manifest_out.with_name(f".{manifest_out.name}.tmp")
    try:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, fieldnames=MANIFEST_COLUMNS)
            w.writeheader()
            w.writerows(rows)
        write_subjects(subjects_out, table)
        os.replace(tmp, manifest_out)
    finally:
        tmp.unlink(missing_ok=True)
    return rows
