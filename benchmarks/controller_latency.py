"""Controller step latency at 150 Hz, crossing state included; the crossing entry reported apart (issue 13).

Streams a continuous synthetic walk (the default data's test trials one after another on one 150 Hz clock:
stand, a level step, the sound leg crossing, the prosthetic leg crossing, a closing step, stand; see
``tests/control/walks.py``) through :class:`obstacle_phase.control.CrossingController` with an ONNX model
(``--model model.onnx``; default: a small model trained here on the default training trials and exported, so
it runs from a fresh clone) and times every ``step`` (wall clock and thread CPU time).

Goal: step p99 <= 1 % of the 150 Hz period (66.7 us), crossing steps included. The step that enters a
crossing (predictor call, estimator build, replay of the samples since the onset) is excluded from the step
percentiles and reported on its own, with the predictor call's share, and amortised over the steps of a stride.

The last line is exactly ``controller_latency step_p50_us=<a> step_p99_us=<b> crossing_p99_us=<c>
entry_p50_us=<d> entry_amortised_us=<e> budget_us=66.7``. Wall-clock on a shared machine: quote it with the load.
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

    def predict(self, *a, **k):
        t0 = time.perf_counter_ns()
        out = self.inner.predict(*a, **k)
        self.us.append((time.perf_counter_ns() - t0) / 1e3)
        self.outputs.append(out)
        return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default=None, help="an exported model.onnx (default: train and export a small one)")
    ap.add_argument("--trials", type=int, default=12, help="test trials in the walk")
    ap.add_argument("--repeats", type=int, default=3, help="passes over the walk (a fresh controller each)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(HERE.parent / "tests" / "control"))
    from walks import synthetic_walk

    from obstacle_phase.control import ControllerConfig, CrossingController
    from obstacle_phase.model.onnx import OnnxPredictor

    with tempfile.TemporaryDirectory() as tmp:
        if args.model:
            onnx_path = Path(args.model)
        else:
            sys.path.insert(0, str(HERE))
            from predict_latency import _default_model

            from obstacle_phase.model.onnx import export_onnx

            onnx_path = export_onnx(_default_model(Path(tmp)), Path(tmp) / "model.onnx")
        pred = _TimedPredictor(OnnxPredictor.load(onnx_path, threads=1))
        walk, truths, _ = synthetic_walk(args.trials)
        step_us, step_cpu_us, states, entry_us = [], [], [], []
        n_entries = 0
        for _ in range(args.repeats):
            ctl = CrossingController(pred, ControllerConfig())
            for t, v, h in zip(walk["t_s"].tolist(), walk["thigh_deg"].tolist(), walk["ankle_height_mm"].tolist(),
                               strict=True):
                c0 = time.thread_time_ns()
                w0 = time.perf_counter_ns()
                cmd = ctl.step(t, v, h)
                w1 = time.perf_counter_ns()
                c1 = time.thread_time_ns()
                if cmd.entered:
                    entry_us.append((w1 - w0) / 1e3)
                    n_entries += 1
                    continue
                step_us.append((w1 - w0) / 1e3)
                step_cpu_us.append((c1 - c0) / 1e3)
                states.append(cmd.state)
        # the same crossings through the bare estimator on the same predictions: what the estimator alone costs
        from obstacle_phase.phase import PhaseEstimator

        est_cpu = []
        t_all, v_all = walk["t_s"], walk["thigh_deg"]
        for k, tr in enumerate(truths):
            th_ref, kn_ref = pred.outputs[k]
            est = PhaseEstimator(reference_thigh_deg=th_ref, reference_knee_deg=kn_ref)
            m = (t_all >= tr["onset_t_s"] - 0.15) & (t_all <= tr["end_t_s"])
            for t, v in zip(t_all[m].tolist(), v_all[m].tolist(), strict=True):
                c0 = time.thread_time_ns()
                e = est.update(t, v)
                c1 = time.thread_time_ns()
                if e.evaluations:
                    est_cpu.append((c1 - c0) / 1e3)
    step_us = np.asarray(step_us)
    cpu = np.asarray(step_cpu_us)
    states = np.asarray(states)
    cross = step_us[states == "crossing"]
    cross_cpu = cpu[states == "crossing"]
    steps_per_stride = len(walk["t_s"]) / max(1, len(truths))  # a crossing per trial
    e50 = float(np.median(entry_us)) if entry_us else float("nan")
    amort = float(np.mean(entry_us)) / steps_per_stride if entry_us else float("nan")
    budget = 0.01 * 1e6 / 150.0
    print(f"walk: {len(truths)} trials, {len(walk['t_s'])} steps at 150 Hz, {n_entries} crossings entered over "
          f"{args.repeats} passes; load average {os.getloadavg()[0]:.1f}")
    for name, x, xc in (("all steps", step_us, cpu), ("crossing", cross, cross_cpu),
                        ("stance/level", step_us[states != "crossing"], cpu[states != "crossing"])):
        p = np.percentile(x, [50, 99])
        pc = np.percentile(xc, [50, 99])
        print(f"{name:<13} wall p50 {p[0]:7.1f} us p99 {p[1]:7.1f} us | CPU p50 {pc[0]:7.1f} us p99 {pc[1]:7.1f} us "
              f"({len(x)} steps)")
    print(f"entry step: p50 {e50:.0f} us, max {max(entry_us):.0f} us (predictor call p50 "
          f"{np.median(pred.us):.0f} us); amortised over {steps_per_stride:.0f} steps per crossing: {amort:.1f} us")
    pe = np.percentile(est_cpu, [50, 99])
    print(f"the estimator alone on the same crossings (PhaseEstimator, in-swing updates): CPU p50 {pe[0]:.1f} us "
          f"p99 {pe[1]:.1f} us")
    print(f"budget: 1 % of the 150 Hz period = {budget:.1f} us")
    print(f"controller_latency step_p50_us={np.percentile(step_us, 50):.1f} step_p99_us={np.percentile(step_us, 99):.1f} "
          f"crossing_p99_us={np.percentile(cross, 99):.1f} entry_p50_us={e50:.0f} entry_amortised_us={amort:.1f} "
          f"budget_us={budget:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
