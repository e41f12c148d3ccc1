"""Shared fixtures of the workflow tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
#: what a copy of the workflow leaves out: bytecode, build metadata, a run's state and outputs
IGNORE = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake", "results")


def _copy(root: Path, src: Path = REPO) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(src / "Snakefile", root / "Snakefile")
    for d in ("workflow", "conf", "src"):
        shutil.copytree(src / d, root / d, ignore=IGNORE)
    return root


@pytest.fixture(scope="session")
def copy_repo():
    """``copy_repo(root, src=REPO) -> root``: the workflow's code (Snakefile, workflow/, conf/, src/) copied
    into ``root`` (created if missing) from the repository or from an earlier copy ``src``; no data, no
    results, no Snakemake state."""
    return _copy
