"""Controller step latency at 150 Hz, crossing state included; the crossing entry reported apart (issue 13).

Streams a continuous synthetic walk (the default data's test trials one after another on one 150 Hz clock:
stand, a level step, the sound leg crossing, the prosthetic leg crossing, a closing step, stand; see
``tests/control/walks.py``) through :class:`obstacle_phase.control.CrossingController` with an ONNX model
(``--model model.onnx``; default: a small model trained here on the default training trials and exported, so
it runs from a fresh clone) and times every ``step`` (wall clock and thread CPU time), and inside it the progress
estimator's ``update`` (the crossing estimator in the crossing state, the level-walking phase portrait
otherwise), so the controller's own share of each step is the difference, step by step.

Goal: step p99 <= 1 % of the 150 Hz period (66.7 us), crossing steps included. The step that enters a
crossing (predictor call, estimator build, replay of the samples since the onset) is excluded from the step
percentiles and reported on its own, with the predictor call's share (onnxruntime, and torch over the same
walk when the model.pt is known), and amortised over the steps of a stride.

``--method tracker`` runs the crossing on ``phase.method=tracker`` instead of the paper's estimator.

The last line is exactly ``controller_latency method=<paper|tracker> step_p50_us=<a> step_p99_us=<b> estimator_p99_us=<c>
overhead_p99_us=<d> crossing_p99_us=<e> entry_p50_us=<f> entry_amortised_us=<g> budget_us=66.7`` (thread CPU
time). On a shared machine: quote it with the load.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


class _TimedPredictor:
    def __init__(self, inner):
        self.inner = inner
        self.shapes = inner.shapes
        self.us = []
        self.outputs = []

    def predict(self, *a, **k):  # thread CPU time: the call's own work, without preemption
        t0 = time.thread_time_ns()
        out = self.inner.predict(*a, **k)
        self.us.append((time.thread_time_ns() - t0) / 1e3)
        self.outputs.append(out)
        return out


class _TimedEstimator:
    """A progress estimator whose ``update`` adds its thread CPU time to ``slot[0]`` (ns); else transparent."""

    def __init__(self, inner, slot):
        self._inner = inner
        self._slot = slot

    def update(self, t_s, thigh_deg):
        c0 = time.thread_time_ns()
        e = self._inner.update(t_s, thigh_deg)
        self._slot[0] += time.thread_time_ns() - c0
        return e

    def __getattr__(self, name):
        return getattr(self._inner, name)


def _run(ctl_mod, pred, walk, repeats, slot, config):
    """Every step's (wall us, CPU us, estimator CPU us, state) and the entry steps' wall us."""
    make = ctl_mod._make_crossing_estimator
    ctl_mod._make_crossing_estimator = lambda *a, **k: _TimedEstimator(make(*a, **k), slot)
    try:
        rows, entry_us = [], []
        for _ in range(repeats):
            ctl = ctl_mod.CrossingController(pred, config)
            ctl._level = _TimedEstimator(ctl._level, slot)
            for t, v, h in zip(walk["t_s"].tolist(), walk["thigh_deg"].tolist(), walk["ankle_height_mm"].tolist(),
                               strict=True):
                slot[0] = 0
                c0 = time.thread_time_ns()
                w0 = time.perf_counter_ns()
                cmd = ctl.step(t, v, h)
                w1 = time.perf_counter_ns()
                c1 = time.thread_time_ns()
                if cmd.entered:
                    entry_us.append((w1 - w0) / 1e3)
                    continue
                rows.append(((w1 - w0) / 1e3, (c1 - c0) / 1e3, slot[0] / 1e3, cmd.state))
    finally:
        ctl_mod._make_crossing_estimator = make
    return rows, entry_us


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default=None, help="an exported model.onnx (default: train and export a small one)")
    ap.add_argument("--torch-model", default=None, help="the model.pt it was exported from, to time the torch "
                    "predictor's call inside the controller too (default: the one trained here, if any)")
    ap.add_argument("--trials", type=int, default=12, help="test trials in the walk")
    ap.add_argument("--repeats", type=int, default=3, help="passes over the walk (a fresh controller each)")
    ap.add_argument("--method", default="paper", choices=("paper", "tracker"),
                    help="the crossing's progress estimator (phase.method): paper's DTW estimator or the tracker")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(HERE.parent / "tests" / "control"))
    from walks import synthetic_walk

    import obstacle_phase.control.controller as ctl_mod
    from obstacle_phase.model.onnx import OnnxPredictor
    from obstacle_phase.phase.config import PhaseConfig

    config = ctl_mod.ControllerConfig(phase=PhaseConfig(method=args.method))

    slot = [0]
    with tempfile.TemporaryDirectory() as tmp:
        torch_model = args.torch_model
        if args.model:
            onnx_path = Path(args.model)
        else:
            sys.path.insert(0, str(HERE))
            from predict_latency import _default_model

            from obstacle_phase.model.onnx import export_onnx

            torch_model = _default_model(Path(tmp))
            onnx_path = export_onnx(torch_model, Path(tmp) / "model.onnx")
        pred = _TimedPredictor(OnnxPredictor.load(onnx_path, threads=1))
        walk, truths, _ = synthetic_walk(args.trials)
        rows, entry_us = _run(ctl_mod, pred, walk, args.repeats, slot, config)
        torch_us = []
        if torch_model:  # the same walk once with the torch predictor: its call as the controller makes it
            import torch

            from obstacle_phase.model.predictor import Predictor

            torch.set_num_threads(1)
            torch.set_num_interop_threads(1)
            tp = _TimedPredictor(Predictor.load(torch_model))
            _run(ctl_mod, tp, walk, 1, slot, config)
            torch_us = tp.us
    wall = np.array([r[0] for r in rows])
    cpu = np.array([r[1] for r in rows])
    est = np.array([r[2] for r in rows])
    states = np.array([r[3] for r in rows])
    steps_per_stride = len(walk["t_s"]) / max(1, len(truths))  # a crossing per trial
    e50 = float(np.median(entry_us)) if entry_us else float("nan")
    amort = float(np.mean(entry_us)) / steps_per_stride if entry_us else float("nan")
    budget = 0.01 * 1e6 / 150.0
    print(f"walk: {len(truths)} trials, {len(walk['t_s'])} steps at 150 Hz, {len(entry_us)} crossings entered over "
          f"{args.repeats} passes; crossing estimator phase.method={args.method}; load average {os.getloadavg()[0]:.1f}")
    print("per step, thread CPU us (wall clock adds preemption): the whole step, the progress estimator's update "
          "inside it (the same steps), and the controller's own share (step - estimator, per step)")
    print(f"{'steps':<13} {'n':>6} | {'step p50':>8} {'p99':>7} | {'estimator p50':>13} {'p99':>7} | "
          f"{'overhead p50':>12} {'p99':>7} | {'wall p99':>8}")
    groups = (("all", np.ones(len(rows), bool)), ("crossing", states == "crossing"),
              ("level_swing", states == "level_swing"), ("stance", states == "stance"))
    for name, m in groups:
        if not m.any():
            continue
        sp = np.percentile(cpu[m], [50, 99])
        ep = np.percentile(est[m], [50, 99])
        op = np.percentile(cpu[m] - est[m], [50, 99])
        print(f"{name:<13} {int(m.sum()):>6} | {sp[0]:8.1f} {sp[1]:7.1f} | {ep[0]:13.1f} {ep[1]:7.1f} | "
              f"{op[0]:12.1f} {op[1]:7.1f} | {np.percentile(wall[m], 99):8.1f}")
    ps = f"predictor call, thread CPU p50 {np.median(pred.us):.0f} us (onnxruntime)"
    if torch_us:
        ps += f", {np.median(torch_us):.0f} us (torch, same walk: {np.median(torch_us) / np.median(pred.us):.1f}x)"
    print(f"entry step (wall): p50 {e50:.0f} us, max {max(entry_us):.0f} us ({ps}); amortised over "
          f"{steps_per_stride:.0f} steps per crossing: {amort:.1f} us")
    print(f"budget: 1 % of the 150 Hz period = {budget:.1f} us")
    cross = states == "crossing"
    print(f"controller_latency method={args.method} step_p50_us={np.percentile(cpu, 50):.1f} step_p99_us={np.percentile(cpu, 99):.1f} "
          f"estimator_p99_us={np.percentile(est, 99):.1f} overhead_p99_us={np.percentile(cpu - est, 99):.1f} "
          f"crossing_p99_us={np.percentile(cpu[cross], 99):.1f} entry_p50_us={e50:.0f} "
          f"entry_amortised_us={amort:.1f} budget_us={budget:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
