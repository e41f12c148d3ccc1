"""The generator's draws: a refused crossing drawn again from its own seed keys, and draws spread over workers.

With the clearance solve on (``synth.solve.enabled``) a draw whose crossing swings cannot clear raises
:class:`~obstacle_phase.synth.swing_solve.ClearanceError`; :func:`clearing_draw` logs that one line and draws
again from ``stage_rng(seed, *keys, "redraw", k)``, k = 1 .. ``solve.max_redraws``, so every caller (the
dataset, the realism rows, the side view) draws the same trial for the same keys. :func:`map_draws` runs
independent draws in worker processes: each draw has its own seed keys, so the results are the same bytes
whatever the number of workers.
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor

log = logging.getLogger("obstacle_phase.synth.dataset")


def trial_name(index: int) -> str:
    """``trial_001`` for index 0."""
    return f"trial_{index + 1:03d}"


def clearing_draw(make: Callable, cfg, seed: int, *keys):
    """``make(rng)`` for ``rng = stage_rng(seed, *keys)``; a draw refused by the clearance solve is logged
    (one warning line) and drawn again from ``stage_rng(seed, *keys, "redraw", k)``; the last refusal is
    raised when every draw is refused."""
    from obstacle_phase.rng import stage_rng
    from obstacle_phase.synth.swing_solve import ClearanceError

    attempts = cfg.solve.max_redraws + 1 if cfg.solve.enabled else 1
    for attempt in range(attempts):
        rng = stage_rng(seed, *keys) if attempt == 0 else stage_rng(seed, *keys, "redraw", attempt)
        try:
            return make(rng)
        except ClearanceError as err:
            if attempt == attempts - 1:
                raise
            log.warning("%s (refused: drawn again)", err)
    raise AssertionError("unreachable")


def clearing_sim(subject, cfg, seed: int, *keys) -> dict:
    """The noise-free kinematics (:func:`obstacle_phase.synth.generator.simulate`) of the draw ``keys``, a
    refused draw drawn again as :func:`clearing_draw` says."""
    from obstacle_phase.synth.generator import simulate

    return clearing_draw(lambda rng: simulate(subject, cfg, rng), cfg, seed, *keys)


def map_draws(fn: Callable, jobs: Sequence, workers: int = 1, progress: Callable | None = None) -> list:
    """``[fn(job) for job in jobs]``, in ``workers`` processes when more than one (``fn`` and the jobs must
    pickle: a module-level function and plain arguments); ``progress`` wraps the iteration over results."""
    workers = max(1, min(int(workers), len(jobs)))
    if workers == 1:
        it = (fn(j) for j in jobs)
        return list(progress(it, total=len(jobs)) if progress is not None else it)
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork")) as pool:
        it = pool.map(fn, jobs, chunksize=1)
        return list(progress(it, total=len(jobs)) if progress is not None else it)
