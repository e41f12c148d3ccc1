"""Packaging extras (issue 9 item 4): ``pip install obstacle_phase`` is the real-time library (numpy, numba,
scipy); ``[workflow]``, ``[model]``, ``[onnx]`` add the rest and ``[dev]`` is everything (README quick start)."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def _names(reqs: list[str]) -> set[str]:
    import re

    return {re.split(r"[<>=\[ ;]", r, maxsplit=1)[0].lower() for r in reqs}


def test_core_is_the_real_time_library_and_dev_has_everything():
    extras = PROJECT["optional-dependencies"]
    assert _names(PROJECT["dependencies"]) == {"numpy", "numba", "scipy"}
    assert "torch==2.13.0" in extras["model"]
    assert "obstacle_phase[workflow,model,onnx]" in extras["dev"]
    assert {"snakemake", "hydra-core", "pandas", "mcap", "matplotlib"} <= _names(extras["workflow"])


def test_the_estimator_runs_with_only_the_core_dependencies():
    """Every non-core distribution is blocked from import; the estimator still builds and updates."""
    blocked = sorted(_names([r for k, v in PROJECT["optional-dependencies"].items() for r in v])
                     - {"obstacle_phase"}) + ["hydra", "yaml"]
    code = f"""
import importlib.abc, sys
BLOCK = {[b.replace("-", "_").replace("hydra_core", "hydra").replace("pyyaml", "yaml") for b in blocked]!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.split(".")[0] in BLOCK:
            raise ImportError("blocked: " + name)
sys.meta_path.insert(0, Block())
import numpy as np
from obstacle_phase.phase import PhaseConfig, PhaseEstimator
ref = 40 * np.sin(np.linspace(0, np.pi, 100))
est = PhaseEstimator(reference_thigh_deg=ref, reference_knee_deg=ref, config=PhaseConfig())
print(type(est.update(0.0, 1.0)).__name__)
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False,
                          env=dict(os.environ, PYTHONPATH=str(REPO / "src")))
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.strip() == "Estimate"
