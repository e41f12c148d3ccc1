"""Every Estimate of the phase estimator on the default test trials, for a before/after bit-identity check.

Streams the default test trials (``obstacle_phase.pipeline.default_data()``, 150 Hz) through
:class:`obstacle_phase.phase.PhaseEstimator` under several configurations that between them run every kernel
and every code path of the search (heuristic and grid search; segment, abs and squared local costs; path, sum
and no normalisation; clean and 1 deg noise streams; a small swing buffer, thinned when full), and writes one line per update with every
:class:`~obstacle_phase.phase.Estimate` field (floats as ``float.hex``, so equal lines mean equal bits).

Run it once on each tree (a fresh ``NUMBA_CACHE_DIR`` each, so that numba compiles the tree's own code) and
compare the files::

    NUMBA_CACHE_DIR=$(mktemp -d) PYTHONPATH=<old tree>/src python benchmarks/phase_estimates_digest.py old.txt
    NUMBA_CACHE_DIR=$(mktemp -d) PYTHONPATH=<new tree>/src python benchmarks/phase_estimates_digest.py new.txt
    cmp old.txt new.txt

The last line printed is ``phase_estimates updates=<k> sha256=<digest>``. ``--method tracker`` does the same for
:class:`obstacle_phase.phase.tracker.ProgressTracker` (the configurations that concern it: not the DTW settings).

The default trials follow the generator, so their digest changes whenever the generator does. ``--trials FILE``
streams the trials stored in FILE instead (``--write-trials FILE`` stores the first ``--n-trials`` default test
trials there); ``tests/phase/test_estimates_digest.py`` pins the digest of both methods on the stored trials
``tests/fixtures/phase_digest_trials.npz``, so that a kernel change that alters an estimate fails the tests.
"""

from __future__ import annotations

import argparse
import hashlib
import sys

import numpy as np

#: one trial's inputs: trial id, reference thigh and knee (deg), stream times (s) and thigh samples (deg)
_KEYS = ("ref_thigh_deg", "ref_knee_deg", "t_s", "thigh_deg")


def _field(v) -> str:
    if isinstance(v, float):
        return v.hex()
    if isinstance(v, tuple):
        return "(" + ",".join(_field(x) for x in v) + ")"
    return repr(v)


def configurations():
    """(name, PhaseConfig keyword arguments, noise sigma deg, number of trials (None: all), tracker too)."""
    return [
        ("default", {}, 0.0, None, True),
        ("default-noise1", {}, 1.0, None, True),
        ("abs-cost", {"local_cost": "abs"}, 0.0, None, False),
        ("squared-sum", {"local_cost": "squared", "normalisation": "sum"}, 0.0, None, False),
        ("segment-none", {"normalisation": "none"}, 1.0, 6, False),
        ("grid", {"search": "grid", "sy_grid_step": 0.05, "sx_grid_step_samples": 4.0}, 0.0, 2, False),
        # a swing buffer of 64 samples: thinned several times per swing (the default's 2048 never fills here)
        ("small-buffer", {"max_swing_samples": 64}, 1.0, 4, True),
    ]


def default_trials(n_trials: int | None = None) -> list[tuple]:
    """The default test trials as (trial id, reference thigh, reference knee, 150 Hz times, thigh samples)."""
    from obstacle_phase.pipeline import default_data
    from obstacle_phase.segmentation import swing_stream

    ds, seg, ang = default_data()
    index = {tid: i for i, tid in enumerate(ds.trial_id)}
    trials = []
    for _, row in seg[seg["split"] == "test"].iterrows():
        sw = swing_stream(ang, row)
        t = np.arange(sw.t_s[0], sw.t_s[-1] + 1e-9, 1.0 / 150.0)
        i = index[row["trial_id"]]
        trials.append((str(row["trial_id"]), ds.thigh_deg[i].astype(float), ds.knee_deg[i].astype(float), t,
                       np.interp(t, sw.t_s, sw.thigh_deg)))
    return trials[:n_trials]


def write_trials(path, trials) -> None:
    """Store ``trials`` (as :func:`default_trials` gives them) in one ``.npz`` file, float64 bit for bit."""
    arrays = {"trial_id": np.array([tr[0] for tr in trials])}
    for j, tr in enumerate(trials):
        for key, a in zip(_KEYS, tr[1:]):
            arrays[f"{j}/{key}"] = np.asarray(a, dtype=np.float64)
    np.savez_compressed(path, **arrays)


def read_trials(path) -> list[tuple]:
    """The trials :func:`write_trials` stored in ``path``."""
    with np.load(path, allow_pickle=False) as z:
        ids = [str(x) for x in z["trial_id"]]
        return [(tid, *(z[f"{j}/{key}"] for key in _KEYS)) for j, tid in enumerate(ids)]


def estimates_digest(trials, method: str = "paper", out=None) -> tuple[int, str]:
    """Stream ``trials`` through ``method`` (``paper`` or ``tracker``) under every one of
    :func:`configurations` that concerns it; returns (updates, sha256 of the lines). ``out``: an open text
    file that gets every line."""
    from obstacle_phase.phase import PhaseConfig, PhaseEstimator
    from obstacle_phase.phase.tracker import ProgressTracker

    make = PhaseEstimator if method == "paper" else ProgressTracker
    h = hashlib.sha256()
    k = 0
    for name, kw, sigma, n_trials, tracker_too in configurations():
        if method == "tracker" and not tracker_too:
            continue  # DTW settings: they do not concern the tracker
        cfg = PhaseConfig(**kw)
        rng = np.random.default_rng(20261216)
        for tid, rt, rk, t, y in trials[:n_trials]:
            yy = y + rng.normal(0.0, sigma, y.size) if sigma > 0 else y
            est = make(reference_thigh_deg=rt, reference_knee_deg=rk, config=cfg)
            for a, b in zip(t, yy):
                e = est.update(float(a), float(b))
                line = f"{name} {tid} {float(a).hex()} " + " ".join(
                    f"{fld}={_field(getattr(e, fld))}" for fld in e._fields) + "\n"
                if out is not None:
                    out.write(line)
                h.update(line.encode())
                k += 1
        print(f"{name}: done", flush=True)
    return k, h.hexdigest()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out", help="text file: one line per update with every Estimate field")
    ap.add_argument("--method", choices=("paper", "tracker"), default="paper")
    ap.add_argument("--trials", help="stream the trials stored in this .npz file instead of the default ones")
    ap.add_argument("--write-trials", help="store the first --n-trials default test trials in this .npz file")
    ap.add_argument("--n-trials", type=int, default=None, help="default test trials to stream or store")
    args = ap.parse_args(argv)

    trials = read_trials(args.trials) if args.trials else default_trials(args.n_trials)
    if args.write_trials:
        write_trials(args.write_trials, trials)
    with open(args.out, "w") as f:
        k, digest = estimates_digest(trials, args.method, out=f)
    print(f"phase_estimates updates={k} sha256={digest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
