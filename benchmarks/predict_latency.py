"""Per-call latency of one crossing's prediction: torch against onnxruntime, one thread each (issue 13).

Trains nothing: it takes a saved model (``--model results/model/seed0/model.pt``; default a small model trained
here on the default synthetic data's training trials with the quick config's genome, so the benchmark runs
from a fresh clone), exports it to ONNX in a temporary folder, and times ``predict`` of one crossing (the
controller's call: 1-D windows, scalar leg length, knee adjusted onto the onset knee) over the default test
trials, each backend as a user calls it: ``Predictor.load(...).predict(...)`` (torch: one intra-op and one
inter-op thread, ``inference_mode``; onnxruntime: one thread, the file's batch-of-one session with bound
buffers).

Two regimes, both backends alike:

- ``warm``: a pass over the test trials with one backend, then the same pass with the other (the order
  swapped every pass), so machine load hits both alike and neither runs on the caches the other left;
- ``interleaved``: backends alternated call by call (the first version of this benchmark), so each call runs
  on the caches the other backend's call left: torch's larger working set evicts most of onnxruntime's, so
  this regime slows onnxruntime more than torch (measured: an onnxruntime call after writing 1 MiB of
  unrelated memory takes about twice as long as warm, after 32 MiB ten times; the figure depends on what ran
  before, not on the backend). ``benchmarks/controller_latency.py --torch-model`` measures both inside the
  controller, between estimator steps, as deployed.

Then the breakdown of one onnxruntime call (input checks written into the bound buffers, ``run_with_iobinding``,
output and knee adjustment) and of one torch call (the same checks and adjustment,
:class:`obstacle_phase.model.single.OneCrossing`, then the module's forward on tensors sharing the buffers),
warm, and for comparison the general path's checks and adjustment (what a batch goes through, and what a single
call went through before the one-crossing path).

Thread CPU time is the call's own work (one thread each); the wall clock adds every preemption on a loaded
machine. The last line is exactly ``predict_latency torch_p50_us=<a> onnx_p50_us=<b> speedup_p50=<a/b>
torch_p99_us=<c> onnx_p99_us=<d> cpu_speedup_p50=<e> interleaved_cpu_speedup_p50=<f>`` (the first five: warm
wall clock; ``e``: warm thread CPU; ``f``: interleaved thread CPU). Quote the ratios, measured side by side, not the
absolute figures.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np


def _default_model(folder: Path) -> Path:
    from obstacle_phase.model import genome as G
    from obstacle_phase.model.config import ModelConfig, TrainConfig
    from obstacle_phase.model.data import from_dataset
    from obstacle_phase.model.predictor import Predictor
    from obstacle_phase.model.train import train_network
    from obstacle_phase.pipeline import default_data

    ds, _, _ = default_data()
    mc = ModelConfig()
    genome = G.Genome((G.LayerGene("gru", 32, "tanh", 0.1), G.LayerGene("dense", 32, "relu", 0.0)), 2)
    res = train_network(genome, from_dataset(ds, "train"), mc, TrainConfig(max_epochs=60, patience_epochs=20),
                        torch_seed=0, split_seed=0)
    path = folder / "model.pt"
    Predictor(res.net, mc, {"benchmark": "predict_latency"}).save(path)
    return path


def _p50_us(fn, n: int = 400) -> float:
    for _ in range(20):
        fn()
    ts = []
    for _ in range(n):
        c0 = time.thread_time_ns()
        fn()
        ts.append((time.thread_time_ns() - c0) / 1e3)
    return float(np.median(ts))


def _breakdown(pt, ox, calls) -> dict:
    """Thread CPU p50 of each part of one call (the first test trial), warm."""
    import torch

    from obstacle_phase.model.data import finish_prediction, prepare_inputs

    c = calls[0]
    a, p, leg, _ = prepare_inputs(ox.ankle_length, ox.pre_length, *c[:3], ranges=ox.input_ranges)
    sess, binding, one = ox._one
    _, tensors = pt._one or pt._bind_one()
    blend = ox.model_cfg["knee_blend_fraction"]
    one.fill(*c[:3])
    sess.run_with_iobinding(binding)
    y = one.out.copy()

    def fwd():
        with torch.inference_mode():
            pt.net(*tensors).numpy()

    return {
        "checks into the bound buffers (OneCrossing.fill, both)": _p50_us(lambda: one.fill(*c[:3])),
        "knee adjustment, float64 out (OneCrossing.finish, both)": _p50_us(lambda: one.finish(y, c[3])),
        "onnxruntime run_with_iobinding (batch of 1)": _p50_us(lambda: sess.run_with_iobinding(binding)),
        "torch forward (inference_mode)": _p50_us(fwd),
        "onnx predict, whole call": _p50_us(lambda: ox.predict(*c[:3], onset_knee_deg=c[3])),
        "torch predict, whole call": _p50_us(lambda: pt.predict(*c[:3], onset_knee_deg=c[3])),
        "(general path: prepare_inputs, batches)": _p50_us(
            lambda: prepare_inputs(ox.ankle_length, ox.pre_length, *c[:3], ranges=ox.input_ranges)),
        "(general path: finish_prediction, batches)": _p50_us(lambda: finish_prediction(y, c[3], True, blend, True)),
        "(onnxruntime session.run, dynamic batch graph)": _p50_us(
            lambda: ox.session.run(None, dict(zip(("ankle_height_mm", "pre_thigh_deg", "leg_length_mm"),
                                                  (a, p, leg), strict=True)))),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default=None, help="a saved model.pt (default: train a small one)")
    ap.add_argument("--repeats", type=int, default=30, help="passes over the test trials")
    args = ap.parse_args(argv)

    import onnxruntime
    import torch

    from obstacle_phase.model.data import from_dataset
    from obstacle_phase.model.onnx import OnnxPredictor, export_onnx
    from obstacle_phase.model.predictor import Predictor
    from obstacle_phase.pipeline import default_data

    ort_version = onnxruntime.__version__
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        model = Path(args.model) if args.model else _default_model(tmp)
        onnx_path = export_onnx(model, tmp / "model.onnx")
        pt = Predictor.load(model)
        ox = OnnxPredictor.load(onnx_path, threads=1)
        ds, _, _ = default_data()
        te = from_dataset(ds, "test")
        calls = [(te.ankle_height_mm[i], te.pre_thigh_deg[i], float(te.leg_length_mm[i]), float(te.onset_knee_deg[i]))
                 for i in range(len(te))]
        for c in calls[:3]:  # warm-up
            pt.predict(*c[:3], onset_knee_deg=c[3])
            ox.predict(*c[:3], onset_knee_deg=c[3])
        preds = {"torch": pt, "onnx": ox}
        wall = {"warm": {"torch": [], "onnx": []}, "interleaved": {"torch": [], "onnx": []}}
        cpu = {"warm": {"torch": [], "onnx": []}, "interleaved": {"torch": [], "onnx": []}}
        worst = 0.0

        def timed(regime, name, c):
            c0 = time.thread_time_ns()
            t0 = time.perf_counter_ns()
            out = preds[name].predict(*c[:3], onset_knee_deg=c[3])
            wall[regime][name].append((time.perf_counter_ns() - t0) / 1e3)
            cpu[regime][name].append((time.thread_time_ns() - c0) / 1e3)
            return out

        for r in range(args.repeats):
            order = ("torch", "onnx") if r % 2 == 0 else ("onnx", "torch")
            outs = {}
            for name in order:
                outs[name] = [timed("warm", name, c) for c in calls]
            for (th_t, kn_t), (th_o, kn_o) in zip(outs["torch"], outs["onnx"], strict=True):
                worst = max(worst, float(np.max(np.abs(th_o - th_t))), float(np.max(np.abs(kn_o - kn_t))))
            for c in calls:
                for name in order:
                    timed("interleaved", name, c)
        parts = _breakdown(pt, ox, calls)
        genome = pt.genome.describe()
    q = {g: {k: np.percentile(v, [50, 90, 99]) for k, v in d.items()} for g, d in wall.items()}
    qc = {g: {k: np.percentile(v, [50, 99]) for k, v in d.items()} for g, d in cpu.items()}
    print(f"model {model} ({genome}); {len(calls)} test trials x {args.repeats} passes, one crossing per call, "
          f"one thread each; torch {torch.__version__}, onnxruntime {ort_version}")
    for g in ("warm", "interleaved"):
        for k in ("torch", "onnx"):
            print(f"{g:<11} {k:<6} wall p50 {q[g][k][0]:8.1f} us  p90 {q[g][k][1]:8.1f} us  p99 {q[g][k][2]:8.1f} us | "
                  f"thread CPU p50 {qc[g][k][0]:8.1f} us  p99 {qc[g][k][1]:8.1f} us")
        print(f"{g:<11} speedup: wall p50 {q[g]['torch'][0] / q[g]['onnx'][0]:.2f}x, thread CPU p50 "
              f"{qc[g]['torch'][0] / qc[g]['onnx'][0]:.2f}x")
    print("breakdown, warm thread CPU p50 per call (us):")
    for name, v in parts.items():
        print(f"  {name:<56} {v:8.1f}")
    print(f"load average {os.getloadavg()[0]:.1f}")
    print(f"largest |onnx - torch| over the calls: {worst:.2e} deg")
    w = q["warm"]
    print(f"predict_latency torch_p50_us={w['torch'][0]:.1f} onnx_p50_us={w['onnx'][0]:.1f} "
          f"speedup_p50={w['torch'][0] / w['onnx'][0]:.2f} torch_p99_us={w['torch'][2]:.1f} "
          f"onnx_p99_us={w['onnx'][2]:.1f} cpu_speedup_p50={qc['warm']['torch'][0] / qc['warm']['onnx'][0]:.2f} "
          f"interleaved_cpu_speedup_p50={qc['interleaved']['torch'][0] / qc['interleaved']['onnx'][0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
