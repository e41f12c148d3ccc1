"""Trials made with the generator for the synth tests (a module of its own, not ``conftest``: the name
``conftest`` is shared by every test folder, so ``from conftest import`` picked another folder's file when
several were collected in one run)."""

from obstacle_phase.config import DataConfig
from obstacle_phase.rng import stage_rng
from obstacle_phase.synth import generate_trial
from obstacle_phase.synth.dataset import trial_name


def make_trials(cfg, seed=0, subjects=None):
    subjects = subjects or DataConfig().subjects
    return [generate_trial(s, trial_name(i), cfg, stage_rng(seed, "synth", s.id, i))
            for s in subjects for i in range(cfg.trials_per_subject)]
