"""Every Estimate of both phase methods, bit for bit, on three stored default test trials.

``benchmarks/phase_estimates_digest.py`` streams the trials of ``tests/fixtures/phase_digest_trials.npz`` (the
first three default test trials' references and 150 Hz thigh streams, stored so that a change of the generator
does not change them) through :class:`~obstacle_phase.phase.PhaseEstimator` under configurations that run every
kernel and code path of the search, and through :class:`~obstacle_phase.phase.tracker.ProgressTracker`; the
sha256 of every Estimate field (floats as ``float.hex``) is pinned here. A refactoring that claims "same
behaviour" keeps both; a change that means to alter an estimate updates them and says so in its commit.
"""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TRIALS = ROOT / "tests" / "fixtures" / "phase_digest_trials.npz"

#: (updates, sha256) per method on the stored trials
PINNED = {
    "paper": (2562, "6decd7a83f9bc08937c7a0352a18045088b4e2133f64e93158eb437e055c7137"),
    "tracker": (1152, "11b5d7561b97e713a7362cdb21be44a7e2d20ad8983487d97ee4b69772617b63"),
}


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("phase_estimates_digest",
                                                  ROOT / "benchmarks" / "phase_estimates_digest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("method", sorted(PINNED))
def test_estimates_digest_is_the_pinned_one(bench, method):
    trials = bench.read_trials(TRIALS)
    assert [tr[0] for tr in trials] == ["A/trial_003", "A/trial_004", "A/trial_009"]
    assert bench.estimates_digest(trials, method) == PINNED[method]
