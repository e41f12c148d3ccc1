"""Write a whole synthetic dataset: one MCAP + ground-truth parquet per trial, subjects.csv, manifest.csv.

Layout and manifest columns: docs/ARCHITECTURE.md, "Manifests". Each trial draws from its own generator
``stage_rng(seed, "synth", subject_id, trial_index)`` (a refused draw of the clearance solve: its own redraw
keys, :func:`clearing_trial`), so a trial does not depend on the others or on how many trials are written.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from obstacle_phase.rng import stage_rng
from obstacle_phase.synth.config import SynthConfig
from obstacle_phase.synth.generator import EVENT_KEYS, generate_trial

log = logging.getLogger(__name__)

MANIFEST_COLUMNS = ("trial_id", "subject", "trial", "path", "truth_path", "obstacle_height_mm",
                    "obstacle_length_mm", "obstacle_distance_mm", *EVENT_KEYS)


def trial_name(index: int) -> str:
    """``trial_001`` for index 0."""
    return f"trial_{index + 1:03d}"


def clearing_trial(subject, name: str, index: int, cfg: SynthConfig, seed: int):
    """The trial ``name`` of ``subject``: drawn from ``stage_rng(seed, "synth", subject, index)``; with the
    clearance solve on, a draw whose crossing cannot clear is refused (one warning line naming it and its
    obstacle, never written) and the trial is drawn again from ``stage_rng(seed, "synth", subject, index,
    "redraw", k)``, k = 1 .. ``solve.max_redraws``; the last refusal is raised when every draw is refused."""
    from obstacle_phase.synth.swing_solve import ClearanceError

    for attempt in range(cfg.solve.max_redraws + 1 if cfg.solve.enabled else 1):
        keys = (str(subject.id), index) if attempt == 0 else (str(subject.id), index, "redraw", attempt)
        try:
            return generate_trial(subject, name, cfg, stage_rng(seed, "synth", *keys))
        except ClearanceError as err:
            if attempt == cfg.solve.max_redraws:
                raise
            log.warning("%s (refused: drawn again)", err)
    raise AssertionError("unreachable")


def write_synthetic_dataset(out_dir: Path, cfg: SynthConfig, subjects: list, seed: int,
                            progress: Callable | None = None, manifest_out: Path | None = None,
                            subjects_out: Path | None = None) -> pd.DataFrame:
    """Generate ``cfg.trials_per_subject`` trials per subject and write them under ``out_dir``.

    Writes ``out_dir/<subject>/<trial>.mcap`` (``io.mcap_format.write_recording``), ``<trial>.truth.parquet``
    (``t_s, thigh_deg, knee_deg, ankle_height_mm, lead_thigh_deg, lead_knee_deg``), ``out_dir/subjects.csv``
    and ``out_dir/manifest.csv``; paths in the manifest are ``out_dir``-prefixed as given (relative to the
    repository root when ``out_dir`` is). ``manifest_out`` / ``subjects_out`` write those two elsewhere (the
    workflow's temporary output paths). Returns the manifest.
    """
    from obstacle_phase.io.mcap_format import write_recording
    from obstacle_phase.io.subjects import write_subjects

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(s, i) for s in subjects for i in range(cfg.trials_per_subject)]
    it = progress(jobs, total=len(jobs), desc="synthesize") if progress is not None else jobs
    rows = []
    for subject, index in it:
        name = trial_name(index)
        trial = clearing_trial(subject, name, index, cfg, seed)
        mcap_path = out_dir / str(subject.id) / f"{name}.mcap"
        truth_path = out_dir / str(subject.id) / f"{name}.truth.parquet"
        write_recording(mcap_path, trial.recording)
        trial.truth.to_parquet(truth_path, index=False)
        meta = trial.recording.meta
        rows.append({"trial_id": meta.trial_id, "subject": meta.subject, "trial": name,
                     "path": mcap_path.as_posix(), "truth_path": truth_path.as_posix(),
                     "obstacle_height_mm": meta.obstacle_height_mm,
                     "obstacle_length_mm": meta.obstacle_length_mm,
                     "obstacle_distance_mm": meta.obstacle_distance_mm, **trial.events})
    write_subjects(Path(subjects_out or out_dir / "subjects.csv"), subjects)
    manifest = pd.DataFrame(rows, columns=list(MANIFEST_COLUMNS))
    manifest.to_csv(Path(manifest_out or out_dir / "manifest.csv"), index=False)
    return manifest
