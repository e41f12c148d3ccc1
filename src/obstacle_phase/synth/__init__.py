"""Synthetic obstacle-crossing recordings, the project's default data.

``generate_trial(subject, trial, cfg, rng) -> SynthTrial`` and ``write_synthetic_dataset(out_dir, cfg,
subjects, seed, progress=None) -> manifest``. Imported lazily so that ``obstacle_phase.config`` (which imports
``synth.config``) stays light.
"""

from __future__ import annotations

__all__ = ["SynthTrial", "generate_trial", "simulate", "write_synthetic_dataset"]


def __getattr__(name: str):
    if name in ("SynthTrial", "generate_trial", "simulate"):
        from obstacle_phase.synth import generator

        return getattr(generator, name)
    if name == "write_synthetic_dataset":
        from obstacle_phase.synth.dataset import write_synthetic_dataset

        return write_synthetic_dataset
    raise AttributeError(name)
