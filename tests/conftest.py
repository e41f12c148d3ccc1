"""Settings for the whole test suite."""

from __future__ import annotations

import os

#: the environment variable obstacle_phase.pipeline.default_cache_dir reads
CACHE_ENV = "OBSTACLE_PHASE_CACHE"


def pytest_sessionstart(session):
    """The data cache of ``obstacle_phase.pipeline.default_data`` goes below this run's pytest temporary
    folder, not the user's ``~/.cache/obstacle_phase``: a test run neither reads a cache an earlier version left
    nor leaves one behind. A cache folder set in the environment is kept (a developer's choice to reuse one
    between runs); subprocesses the tests start inherit the setting."""
    if os.environ.get(CACHE_ENV):
        return
    factory = getattr(session.config, "_tmp_path_factory", None)
    if factory is None:  # pragma: no cover - pytest without its tmp_path plugin
        return
    os.environ[CACHE_ENV] = str(factory.getbasetemp() / "obstacle_phase_cache")
