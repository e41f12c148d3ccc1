"""Fitness of one candidate genome (METHOD section 5), evaluated in a worker process or in-process.

Fitness (lower is better) = ``w_progress * Error1 + w_angle * Error2 + w_time * cost``:

- Error1, ``progress_rmse_pct``: each validation trial's true thigh (its pre-angle window then the target
  segment, reconstructed at ``ga.stream_rate_hz`` from ``pre_thigh_deg``, ``thigh_deg`` and
  ``swing_duration_s``) is streamed through the phase estimator whose reference is the candidate's *predicted*
  thigh and knee for that trial; the RMSE of progress against the elapsed share of the swing, over every update
  inside the swing of every validation trial, in % of the cycle.
- Error2, ``angle_rmse_deg``: RMSE of the predicted thigh and (locally adjusted) knee trajectories over the
  validation trials, degrees.
- cost, ``inference_cost_ms``: a deterministic model of one forward pass (a base and a per-layer cost,
  multiply-accumulates at ``ga.time_macs_per_ms`` and ``ga.time_recurrent_step_ms`` per sequential recurrent
  step; the defaults are fitted to measured single-thread forward times). A wall-clock time
  would make the search's result depend on machine load and break "same seed, same genome"; the measured
  inference time is still recorded (``measured_inference_ms``, logged, not part of the fitness). The estimator's
  own cost is the same for every candidate (same reference length), so it does not change the ranking.

Every candidate trains on the same split of the search trials (validation drawn from the root seed), with its own
initialisation seed ``stage_int_seed(seed, "ga", generation, index)``, so a candidate's result does not depend on
which process evaluates it or how many run at once.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from obstacle_phase.model.adjust import adjust_knee
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import Dataset
from obstacle_phase.model.genome import decode
from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.rng import stage_int_seed
from obstacle_phase.search.config import GAConfig

#: the fitness terms kept for every candidate, in the order of the history's columns
TERMS = ("progress_rmse_pct", "angle_rmse_deg", "inference_cost_ms")


@dataclass
class SearchContext:
    """Everything a worker needs to evaluate candidates (sent once per worker)."""

    trials: Dataset
    ga: GAConfig
    model: ModelConfig
    train: TrainConfig
    phase: PhaseConfig
    seed: int
    #: pre-angle window length as a share of the target segment (``segment.pre_fraction``)
    pre_fraction: float = 0.2


def stream_of_trial(pre_thigh_deg: np.ndarray, thigh_deg: np.ndarray, swing_duration_s: float,
                    pre_fraction: float, rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, thigh_deg) of one trial at ``rate_hz``: the pre-angle window (t < 0) then the swing (0 .. T).

    The pre window spans ``pre_fraction * T`` and ends at the thigh minimum (t = 0), METHOD section 3; the
    target segment's ``L`` points span 0 .. T. Linear interpolation between the fixed-length samples.
    """
    T = float(swing_duration_s)
    t_pre = np.linspace(-pre_fraction * T, 0.0, len(pre_thigh_deg))
    t_sw = np.linspace(0.0, T, len(thigh_deg))
    t_knots = np.concatenate([t_pre[:-1], t_sw])
    y_knots = np.concatenate([np.asarray(pre_thigh_deg, float)[:-1], np.asarray(thigh_deg, float)])
    n = math.floor((t_knots[-1] - t_knots[0]) * rate_hz + 1e-9) + 1
    t = t_knots[0] + np.arange(n) / rate_hz
    return t, np.interp(t, t_knots, y_knots)


def _progress_array(result, n: int) -> np.ndarray:
    """Progress per streamed sample from what ``phase.run_stream`` returns (an array-like or estimates)."""
    prog = result.get("progress") if isinstance(result, dict) else getattr(result, "progress", None)
    if prog is None:
        prog = [getattr(e, "progress", e) for e in result]
    out = np.asarray(prog, dtype=float).reshape(-1)
    if out.shape[0] != n:
        raise ValueError(f"phase.run_stream returned {out.shape[0]} progress values for {n} samples")
    return out


def progress_errors(trials: Dataset, thigh_ref_deg: np.ndarray, knee_ref_deg: np.ndarray, phase_cfg,
                    pre_fraction: float, rate_hz: float, estimator_cls=None, run_stream=None) -> np.ndarray:
    """Progress error (estimate - truth, fraction of the cycle) of every in-swing update of every trial."""
    if estimator_cls is None or run_stream is None:
        from obstacle_phase.phase import PhaseEstimator
        from obstacle_phase.phase import run_stream as _run_stream

        estimator_cls, run_stream = estimator_cls or PhaseEstimator, run_stream or _run_stream
    errs = []
    for i in range(len(trials)):
        t, y = stream_of_trial(trials.pre_thigh_deg[i], trials.thigh_deg[i], trials.swing_duration_s[i],
                               pre_fraction, rate_hz)
        est = estimator_cls(reference_thigh_deg=thigh_ref_deg[i], reference_knee_deg=knee_ref_deg[i],
                            config=phase_cfg)
        prog = _progress_array(run_stream(est, t, y), len(t))
        sw = t >= 0.0
        truth = np.clip(t[sw] / float(trials.swing_duration_s[i]), 0.0, 1.0)
        errs.append(prog[sw] - truth)
    return np.concatenate(errs) if errs else np.zeros(0)


def inference_cost_ms(genome, ctx: SearchContext) -> float:
    from obstacle_phase.model.network import inference_macs
    from obstacle_phase.model.train import shapes_of

    macs, steps = inference_macs(genome, ctx.model, shapes_of(ctx.trials))
    ga = ctx.ga
    return (ga.time_base_ms + genome.n_layers * ga.time_layer_ms + macs / ga.time_macs_per_ms
            + steps * ga.time_recurrent_step_ms)


def evaluate_candidate(vec, generation: int, index: int, ctx: SearchContext, estimator_cls=None,
                       run_stream=None) -> dict:
    """Train and score one candidate; returns the fitness terms, the fitness and training facts."""
    import torch

    from obstacle_phase.model.train import predict_arrays, train_network

    prev_threads = torch.get_num_threads()
    torch.set_num_threads(1)  # workers run side by side: one core each, and identical results at any count
    try:
        genome = decode(vec, ctx.model)
        seed = stage_int_seed(ctx.seed, "ga", int(generation), int(index))
        res = train_network(genome, ctx.trials, ctx.model, ctx.train, torch_seed=seed, split_seed=ctx.seed,
                            split_keys=("ga",))
        val = ctx.trials.take(res.val_idx)
        t0 = time.perf_counter()
        thigh, knee = predict_arrays(res.net, val)
        measured_ms = (time.perf_counter() - t0) * 1000.0 / max(1, len(val))
        if ctx.model.knee_adjust:
            knee = adjust_knee(knee, val.onset_knee_deg, ctx.model.knee_blend_fraction)
        sq = np.concatenate([(thigh - val.thigh_deg).ravel() ** 2, (knee - val.knee_deg).ravel() ** 2])
        angle_rmse = float(np.sqrt(np.mean(sq)))
        if np.all(np.isfinite(thigh)) and np.all(np.isfinite(knee)):
            err = progress_errors(val, thigh, knee, ctx.phase, ctx.pre_fraction, ctx.ga.stream_rate_hz,
                                  estimator_cls, run_stream)
            progress_rmse = float(np.sqrt(np.mean(err ** 2)) * 100.0)
        else:
            progress_rmse = float("inf")
        cost = float(inference_cost_ms(genome, ctx))
        n_params = int(sum(p.numel() for p in res.net.parameters()))
    finally:
        torch.set_num_threads(prev_threads)
    fitness = ctx.ga.w_progress * progress_rmse + ctx.ga.w_angle * angle_rmse + ctx.ga.w_time * cost
    if not math.isfinite(fitness):
        fitness = float("inf")
    return {"seed": seed, "progress_rmse_pct": progress_rmse, "angle_rmse_deg": angle_rmse,
            "inference_cost_ms": cost, "fitness": float(fitness), "n_params": n_params,
            "epochs_run": int(res.epochs_run), "best_epoch": int(res.best_epoch),
            "val_loss": float(res.best_val_loss), "measured_inference_ms": float(measured_ms)}


# --- worker-process plumbing (spawned processes: fork after torch started its thread pools can hang) ----------

_CTX: SearchContext | None = None
_EST = None


def init_worker(ctx: SearchContext, estimator_cls=None, run_stream=None) -> None:
    import torch

    global _CTX, _EST
    torch.set_num_threads(1)
    _CTX = ctx
    _EST = (estimator_cls, run_stream)


def worker_evaluate(task: tuple) -> dict:
    vec, generation, index = task
    assert _CTX is not None, "init_worker was not run"
    return evaluate_candidate(vec, generation, index, _CTX, *_EST)
