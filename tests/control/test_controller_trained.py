"""A trained network, exported to ONNX, drives the crossing controller over a synthetic walk.

The other controller tests use the recorded trajectory (an oracle) or an untrained network that predicts the
mean trajectory. Here a small network is trained with the quick experiment's training settings
(``experiment=quick``: ``train.max_epochs``, ``train.patience_epochs``, the learning rate and batch size) on the
default data's training split, saved, exported to ONNX and loaded torch-free (``OnnxPredictor``), then runs
the controller over four test trials walked one after another. Entry, set points and exit are checked against
the walk's recorded events, and the set points against the mean-trajectory network's on the same walk (a
strict xfail: with the quick settings the trained network is not yet the better one there).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from walks import synthetic_walk

from obstacle_phase.control import ControllerConfig, CrossingController

N_TRIALS = 4
RATE_HZ = 150.0


class Recording:
    """The predictor the controller gets, recording each prediction it returned."""

    def __init__(self, inner):
        self.inner, self.predictions = inner, []

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def predict(self, *args, **kwargs):
        out = self.inner.predict(*args, **kwargs)
        self.predictions.append(tuple(np.asarray(x, float).copy() for x in out))
        return out


@pytest.fixture(scope="module")
def trained_onnx(tmp_path_factory):
    torch = pytest.importorskip("torch")
    pytest.importorskip("onnxruntime")
    pytest.importorskip("onnx")
    from omegaconf import OmegaConf

    from obstacle_phase.config import compose_config
    from obstacle_phase.model import genome as G
    from obstacle_phase.model.onnx import export_onnx
    from obstacle_phase.model.predictor import Predictor
    from obstacle_phase.model.train import predict_arrays, train_network
    from obstacle_phase.pipeline import default_data

    cfg = OmegaConf.to_object(compose_config(["experiment=quick"]))
    ds, _, _ = default_data()
    train, test = ds.subset("train"), ds.subset("test")
    genome = G.Genome((G.LayerGene("dense", 32, "tanh", 0.0),), 1)
    res = train_network(genome, train, cfg.model, cfg.train, torch_seed=0, split_seed=int(cfg.seed))
    # the network counts only beside the mean trajectory it must beat: lower knee error on the test trials
    _, knee = predict_arrays(res.net, test)
    rmse = float(np.sqrt(np.mean((knee - test.knee_deg) ** 2)))
    mean_rmse = float(np.sqrt(np.mean((train.knee_deg.mean(axis=0) - test.knee_deg) ** 2)))
    assert rmse < mean_rmse, (rmse, mean_rmse)
    folder = tmp_path_factory.mktemp("trained")
    torch.manual_seed(0)
    Predictor(res.net, cfg.model, {"fixture": "trained on experiment=quick's train settings"}).save(
        folder / "model.pt")
    export_onnx(folder / "model.pt", folder / "model.onnx")
    return folder / "model.onnx"


@pytest.fixture(scope="module")
def walk():
    return synthetic_walk(N_TRIALS, rate_hz=RATE_HZ)


def _drive(model_path, w):
    from obstacle_phase.model.onnx import OnnxPredictor

    pred = Recording(OnnxPredictor.load(model_path))
    ctl = CrossingController(pred, ControllerConfig())
    cmds = [ctl.step(t, v, h, knee_deg=k) for t, v, h, k in zip(w["t_s"], w["thigh_deg"], w["ankle_height_mm"],
                                                                 w["knee_deg"], strict=True)]
    return cmds, pred


def test_the_trained_onnx_network_enters_each_crossing_commands_its_prediction_and_exits(trained_onnx, walk):
    w, truths, _ = walk
    cmds, pred = _drive(trained_onnx, w)
    t = w["t_s"]
    states = np.array([c.state for c in cmds])
    knee = np.array([c.knee_set_point_deg for c in cmds])
    assert not any(s == "fault" for s in states), [c.reason for c in cmds if c.state == "fault"][:1]
    assert np.all(np.isfinite(knee))
    # entry: one per crossing, by the sound ankle, after the swing's onset and within 150 ms of it
    ent = [c for c in cmds if c.entered]
    # before the first crossing no match is reported (the reset's values)
    before = [c for c in cmds if c.t_s < ent[0].t_s]
    assert before and all((c.match_end, c.match_cost_deg, c.match_params) == (-1, 0.0, (0.0, 1.0, 0.0))
                          for c in before)
    assert len(ent) == N_TRIALS == len(pred.predictions)
    for e, tr in zip(ent, truths, strict=True):
        assert e.trigger == "ankle"
        assert tr["onset_t_s"] <= e.t_s <= tr["onset_t_s"] + 0.15, (e.t_s, tr["onset_t_s"])
    crossing = states == "crossing"
    for i, tr in enumerate(truths):
        inside = (t >= tr["onset_t_s"]) & (t <= tr["end_t_s"] + 0.1)
        in_trial = (t >= tr["start_t_s"]) & (t <= tr["stop_t_s"])
        assert not np.any(crossing & in_trial & ~inside)  # never a crossing outside its swing
        # exit near the recorded end of the swing (knee straight again), then the controller walks on
        last = t[crossing & inside].max()
        assert abs(last - tr["end_t_s"]) < 0.1, (last, tr["end_t_s"])
        after = in_trial & (t > last)
        assert np.all(np.isin(states[after], ("stance", "level_swing")))
        # set points: the network's knee at the reported progress (within one sample of the prediction's
        # grid), on every valid step of the crossing; the command follows it through the output stage (clamped
        # to the knee range, at most max_knee_rate_deg_s: it catches up with the target within 0.1 s of entry)
        _, knee_ref = pred.predictions[i]
        steps = [j for j in np.flatnonzero(crossing & inside) if cmds[j].valid and cmds[j].progress > 0]
        assert len(steps) > 0.5 * RATE_HZ * (tr["end_t_s"] - tr["onset_t_s"])
        m = knee_ref.size
        cfg = ControllerConfig()
        for j in steps:
            x = cmds[j].progress * (m - 1)
            near = knee_ref[max(0, math.floor(x) - 1):min(m, math.ceil(x) + 2)]
            target = cmds[j].knee_target_deg
            assert near.min() - 1e-6 <= target <= near.max() + 1e-6, (j, cmds[j].progress, target, near)
            # the command is the (clamped) target, or moved towards it by the whole rate limit of the step
            tgt = min(max(target, cfg.knee_min_deg), cfg.knee_max_deg)
            d = knee[j] - knee[j - 1]
            full = cfg.max_knee_rate_deg_s * (t[j] - t[j - 1])
            assert abs(knee[j] - tgt) < 1e-6 or (abs(abs(d) - full) < 1e-6 and (tgt - knee[j - 1]) * d > 0), (
                j, knee[j - 1], knee[j], tgt)
        # the command never jumps: at most max_knee_rate_deg_s (800 deg/s, above the swing knee's real peak
        # rates of 300-440 deg/s by a factor of 2)
        assert np.max(np.abs(np.diff(knee[steps]))) <= cfg.max_knee_rate_deg_s / RATE_HZ + 1e-9
    assert math.isfinite(float(knee[-1]))


def test_the_trained_network_commands_the_recorded_knee_better_than_the_mean_trajectory(trained_onnx, walk,
                                                                                          mean_model):
    w, _, _ = walk
    errs = {}
    for name, path in (("trained", trained_onnx), ("mean", mean_model)):
        cmds, _ = _drive(path, w)
        crossing = np.array([c.state == "crossing" for c in cmds])
        knee = np.array([c.knee_set_point_deg for c in cmds])
        errs[name] = float(np.sqrt(np.mean((knee[crossing] - w["knee_deg"][crossing]) ** 2)))
    assert errs["trained"] < errs["mean"], errs
