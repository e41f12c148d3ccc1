"""Fixtures of the io tests."""

import shutil

import pytest
from io_builders import FIXTURES, make_recording

from obstacle_phase.io.recording import Recording


@pytest.fixture
def recording() -> Recording:
    return make_recording()


@pytest.fixture
def raw(tmp_path):
    """An empty raw-recordings folder holding the fixtures' ``subjects.csv`` (what ``import`` writes into)."""
    d = tmp_path / "raw"
    d.mkdir()
    shutil.copy(FIXTURES / "subjects.csv", d / "subjects.csv")
    return d
