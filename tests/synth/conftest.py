"""Shared generated trials for the synth tests (generated once per session: ~3 s for 48 trials)."""

import dataclasses

import pytest
from synth_trials import make_trials

from obstacle_phase.synth.config import SynthConfig


@pytest.fixture(scope="session")
def default_trials():
    """The default dataset's 48 trials (both subjects, 24 each), in memory."""
    return make_trials(SynthConfig())


@pytest.fixture(scope="session")
def clean_cfg():
    """Every sensor error switched off."""
    return dataclasses.replace(SynthConfig(), trials_per_subject=4, marker_noise_mm=0.0,
                               occlusion_gaps_per_marker=0.0, acc_noise_density_ug_per_rthz=0.0,
                               acc_bias_sd_mg=0.0, gyro_noise_density_degps_per_rthz=0.0,
                               gyro_bias_sd_deg_per_h=0.0, gyro_drift_degps_per_rts=0.0)


@pytest.fixture(scope="session")
def clean_trials(clean_cfg):
    return make_trials(clean_cfg)
