"""Trials made with the generator for the synth tests (a module of its own, not ``conftest``: the name
``conftest`` is shared by every test folder, so ``from conftest import`` picked another folder's file when
several were collected in one run)."""

from obstacle_phase.config import DataConfig
from obstacle_phase.synth.dataset import clearing_trial, trial_name


def make_trials(cfg, seed=0, subjects=None):
    """The trials the dataset writes (a draw the clearance solve refuses: drawn again, as there)."""
    subjects = subjects or DataConfig().subjects
    return [clearing_trial(s, trial_name(i), i, cfg, seed) for s in subjects for i in range(cfg.trials_per_subject)]
