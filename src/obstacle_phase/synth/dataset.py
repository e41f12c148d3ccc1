"""Write a whole synthetic dataset: one MCAP + ground-truth parquet per trial, subjects.csv, manifest.csv.

Layout and manifest columns: docs/ARCHITECTURE.md, "Manifests". Each trial draws from its own generator
``stage_rng(seed, "synth", subject_id, trial_index)`` (a refused draw of the clearance solve: its own redraw
keys, :func:`clearing_trial`), so a trial does not depend on the others or on how many trials are written.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from obstacle_phase.synth.config import SynthConfig
from obstacle_phase.synth.draws import clearing_draw, map_draws, trial_name
from obstacle_phase.synth.generator import EVENT_KEYS, generate_trial

__all__ = ["MANIFEST_COLUMNS", "clearing_trial", "trial_name", "write_synthetic_dataset"]

MANIFEST_COLUMNS = ("trial_id", "subject", "trial", "path", "truth_path", "obstacle_height_mm",
                    "obstacle_length_mm", "obstacle_distance_mm", *EVENT_KEYS)


def clearing_trial(subject, name: str, index: int, cfg: SynthConfig, seed: int):
    """The trial ``name`` of ``subject``: drawn from ``stage_rng(seed, "synth", subject, index)``; with the
    clearance solve on, a draw whose crossing cannot clear is refused (one warning line naming it and its
    obstacle, never written) and the trial is drawn again from ``stage_rng(seed, "synth", subject, index,
    "redraw", k)``, k = 1 .. ``solve.max_redraws``; the last refusal is raised when every draw is refused
    (:func:`obstacle_phase.synth.draws.clearing_draw`)."""
    return clearing_draw(lambda rng: generate_trial(subject, name, cfg, rng), cfg, seed, "synth", str(subject.id),
                         index)


def _write_trial(job) -> tuple[dict, list[dict]]:
    """Draw one trial and write its MCAP and ground truth; its manifest row and its crossing swings' foot paths
    (:func:`obstacle_phase.synth.side_view.trial_paths`) (a worker's job)."""
    from obstacle_phase.io.mcap_format import write_recording
    from obstacle_phase.synth.side_view import trial_paths

    subject, index, cfg, seed, out_dir = job
    name = trial_name(index)
    trial = clearing_trial(subject, name, index, cfg, seed)
    mcap_path = out_dir / str(subject.id) / f"{name}.mcap"
    truth_path = out_dir / str(subject.id) / f"{name}.truth.parquet"
    write_recording(mcap_path, trial.recording)
    trial.truth.to_parquet(truth_path, index=False)
    meta = trial.recording.meta
    row = {"trial_id": meta.trial_id, "subject": meta.subject, "trial": name,
           "path": mcap_path.as_posix(), "truth_path": truth_path.as_posix(),
           "obstacle_height_mm": meta.obstacle_height_mm,
           "obstacle_length_mm": meta.obstacle_length_mm,
           "obstacle_distance_mm": meta.obstacle_distance_mm, **trial.events}
    return row, trial_paths(trial.kinematics, meta.trial_id)


def write_synthetic_dataset(out_dir: Path, cfg: SynthConfig, subjects: list, seed: int,
                            progress: Callable | None = None, manifest_out: Path | None = None,
                            subjects_out: Path | None = None, workers: int = 1,
                            side_view_out: Path | None = None) -> pd.DataFrame:
    """Generate ``cfg.trials_per_subject`` trials per subject and write them under ``out_dir``.

    Writes ``out_dir/<subject>/<trial>.mcap`` (``io.mcap_format.write_recording``), ``<trial>.truth.parquet``
    (``t_s, thigh_deg, knee_deg, ankle_height_mm, lead_thigh_deg, lead_knee_deg``), ``out_dir/subjects.csv``
    and ``out_dir/manifest.csv``; paths in the manifest are ``out_dir``-prefixed as given (relative to the
    repository root when ``out_dir`` is). ``manifest_out`` / ``subjects_out`` write those two elsewhere (the
    workflow's temporary output paths). ``side_view_out``: the crossing swings' foot paths in the obstacle's
    frame (:func:`obstacle_phase.synth.side_view.save_paths`), for the side-view figure. ``workers`` > 1 draws the trials in that many processes (the same
    bytes: every trial draws from its own seed keys). Returns the manifest.
    """
    from obstacle_phase.io.subjects import write_subjects

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(s, i, cfg, seed, out_dir) for s in subjects for i in range(cfg.trials_per_subject)]
    bar = (lambda it, total: progress(it, total=total, desc="synthesize")) if progress is not None else None
    done = map_draws(_write_trial, jobs, workers, bar)
    rows = [row for row, _ in done]
    if side_view_out is not None:
        from obstacle_phase.synth.side_view import save_paths

        save_paths([p for _, paths in done for p in paths], Path(side_view_out))
    write_subjects(Path(subjects_out or out_dir / "subjects.csv"), subjects)
    manifest = pd.DataFrame(rows, columns=list(MANIFEST_COLUMNS))
    manifest.to_csv(Path(manifest_out or out_dir / "manifest.csv"), index=False)
    return manifest
