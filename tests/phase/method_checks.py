"""Checks every progress method of the phase tests goes through (the paper's estimator, the tracker).

- :func:`assert_imports_no_heavy_modules`: importing the method pulls in neither torch nor the workflow's tools;
- :func:`assert_a_bad_sample_is_held`: a bad sample is reported (``valid=False`` with a reason) and the last
  good estimate is returned unchanged, and the next good sample is accepted;
- :func:`thigh_streams`: the hypothesis strategy of real, noisy and nonsense thigh streams with bad samples.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import profiles as P
from hypothesis import strategies as st

#: what the real-time library must not import (the workflow's and the network's tools)
HEAVY_MODULES = ("torch", "snakemake", "hydra", "omegaconf")

#: values a corrupt sample may hold, as a thigh angle (deg) or as a time (s)
SPECIAL = st.sampled_from([float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 1e6, 181.0])


def assert_imports_no_heavy_modules(*modules: str) -> None:
    """Import ``modules`` in a fresh interpreter and fail naming any of :data:`HEAVY_MODULES` it loaded."""
    code = (f"import sys, {', '.join(modules)}; "
            f"bad = [m for m in {HEAVY_MODULES!r} if m in sys.modules]; "
            "print(','.join(bad)); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert r.returncode == 0, f"imported: {r.stdout.strip()} {r.stderr[-300:]}"


def assert_a_bad_sample_is_held(est, prof: P.SwingProfile, bad, at: int = 80) -> None:
    """Stream ``prof`` up to sample ``at``, then ``bad`` at that sample's time, then the good sample."""
    t, y, _ = P.stream(prof)
    est.reset()
    for a, b in zip(t[:at], y[:at]):
        good = est.update(a, b)
    e = est.update(t[at], bad)
    assert e.valid is False and e.reason
    assert e._replace(valid=True, reason="") == good
    # the stream goes on as if the bad sample had never come
    assert est.update(t[at], y[at]).valid


@st.composite
def thigh_streams(draw, max_samples: int = 90, rates_hz=(25.0, 100.0, 150.0),
                  faults=("value", "time", "repeat", "back")):
    """``(t_s, thigh_deg)`` lists: a clean or noisy swing, uniform noise or a constant, at one of ``rates_hz``.

    Up to 8 samples are then damaged, each by one of ``faults``: a special thigh value, a special time, the
    previous sample's time repeated, or a time before the previous one.
    """
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["swing", "noisy swing", "noise", "constant"]))
    n = draw(st.integers(1, max_samples))
    t = np.cumsum(np.full(n, 1.0 / draw(st.sampled_from(list(rates_hz))))) + draw(st.floats(-5, 5))
    if kind in ("swing", "noisy swing"):
        prof = P.SwingProfile(duration_s=draw(st.floats(0.3, 1.5)), peak_deg=draw(st.floats(10, 80)))
        y = prof.thigh_at((t - t[0]) / prof.duration_s - 0.2)
        if kind == "noisy swing":
            y = y + rng.normal(0, draw(st.floats(0.05, 3.0)), n)
    elif kind == "noise":
        y = rng.uniform(-90, 120, n)
    else:
        y = np.full(n, draw(st.floats(-90, 120)))
    y, t = list(y), list(t)
    for _ in range(draw(st.integers(0, 8))):
        i = draw(st.integers(0, n - 1))
        what = draw(st.sampled_from(list(faults)))
        if what == "value":
            y[i] = draw(SPECIAL)
        elif what == "time":
            t[i] = draw(SPECIAL)
        elif what == "repeat" and i > 0:
            t[i] = t[i - 1]
        elif what == "back" and i > 0:
            t[i] = t[i - 1] - draw(st.floats(0, 10))
    return t, y
