"""Shared fixtures of the controller tests: a synthetic recording and a small exported model."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def synthetic_recording(tmp_path_factory):
    """One synthetic trial (stand, level step, crossing, closing step, stand) written as MCAP."""
    from obstacle_phase.config import SubjectConfig
    from obstacle_phase.io.mcap_format import write_recording
    from obstacle_phase.synth.config import SynthConfig
    from obstacle_phase.synth.draws import clearing_draw
    from obstacle_phase.synth.generator import generate_trial

    cfg = SynthConfig()
    # drawn as every caller of the generator draws (a crossing the clearance solve refuses is drawn again)
    trial = clearing_draw(lambda rng: generate_trial(SubjectConfig(id="T"), "trial_001", cfg, rng), cfg, 0,
                          "test_control", "rec")
    path = tmp_path_factory.mktemp("rec") / "T" / "trial_001.mcap"
    write_recording(path, trial.recording)
    return path, trial


@pytest.fixture(scope="session")
def mean_model(tmp_path_factory):
    """A model that predicts the default data's mean training trajectory (an untrained network whose output
    stage starts at the mean), saved as model.pt and exported to model.onnx: a real predictor file, fast."""
    pytest.importorskip("torch")
    pytest.importorskip("onnxruntime")
    pytest.importorskip("onnx")
    from mean_model import write_mean_model

    return write_mean_model(tmp_path_factory.mktemp("model"))
