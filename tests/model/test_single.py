"""One crossing per call on preallocated buffers (obstacle_phase.model.single), in both backends.

The fast path must give exactly what the general path gives (bit for bit: same float32 inputs to the same
network, the same float64 knee arithmetic), refuse exactly what it refuses with the same one-line errors, and
never hand out a buffer that the next call overwrites.
"""

from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from model_toy import toy_dataset

from obstacle_phase.errors import DataError
from obstacle_phase.model import genome as G
from obstacle_phase.model.checks import allowed_range, input_ranges_of
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import finish_prediction, from_dataset
from obstacle_phase.model.predictor import Predictor
from obstacle_phase.model.single import OneCrossing
from obstacle_phase.model.train import train_network

MC = ModelConfig()
GRU = G.Genome((G.LayerGene("gru", 16, "tanh", 0.0), G.LayerGene("dense", 16, "relu", 0.0)), 2)


@pytest.fixture(scope="module")
def trials():
    return from_dataset(toy_dataset(24, seed=3), None)


@pytest.fixture(scope="module")
def predictors(trials, tmp_path_factory):
    """(torch, onnx) predictors of one small trained model with stored input ranges (onnx None without
    onnxruntime/onnx)."""
    res = train_network(GRU, trials, MC, TrainConfig(max_epochs=3, patience_epochs=2), torch_seed=0, split_seed=0)
    pt = Predictor(res.net, MC, {"seed": 0},
                   input_ranges=input_ranges_of(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm))
    try:
        import onnx  # noqa: F401
        import onnxruntime  # noqa: F401
    except ImportError:
        return pt, None
    from obstacle_phase.model.onnx import OnnxPredictor, export_onnx

    folder = tmp_path_factory.mktemp("single")
    pt.save(folder / "model.pt")
    return pt, OnnxPredictor.load(export_onnx(folder / "model.pt", folder / "model.onnx"))


def _backends(predictors):
    return [p for p in predictors if p is not None]


def _fast(p) -> OneCrossing:
    """The backend's OneCrossing (the torch predictor builds its own on first use)."""
    if isinstance(p, Predictor):
        return (p._one or p._bind_one())[0]
    return p._one[2]


def _call(trials, i):
    return (trials.ankle_height_mm[i].copy(), trials.pre_thigh_deg[i].copy(), float(trials.leg_length_mm[i]),
            float(trials.onset_knee_deg[i]))


def test_the_controllers_call_takes_the_fast_form(predictors, trials):
    """1-D float64 windows, a float leg, a float onset knee: what the controller passes."""
    for p in _backends(predictors):
        ob = _fast(p)
        a, pre, leg, knee = _call(trials, 0)
        assert ob.accepts(a, pre, leg, knee) and ob.accepts(a, pre, leg, None)
        assert not ob.accepts(a.tolist(), pre, leg, knee)  # a list: the general path
        assert not ob.accepts(a[None], pre, leg, knee)  # a batch of one: the general path
        assert not ob.accepts(a, pre, leg, np.array([knee]))
        assert not ob.accepts(a, pre, leg, float("nan"))  # the general path raises its error for it


def _general(p, a, pre, leg, onset):
    """The same crossing down the general path: prepare_inputs, the network on a batch of one (the ONNX
    backend: its batch-of-one session through ``run`` with a feed dict; its dynamic-batch session rounds a few
    float32 sums differently, ~1e-9 deg), finish_prediction."""
    if isinstance(p, Predictor):
        return p.predict(a[None], pre[None], np.array([leg]),
                         onset_knee_deg=None if onset is None else np.array([onset]))
    from obstacle_phase.model.data import prepare_inputs
    from obstacle_phase.model.onnx import INPUT_NAMES

    x = prepare_inputs(p.ankle_length, p.pre_length, a, pre, leg, ranges=p.input_ranges)
    y = p._one[0].run(None, dict(zip(INPUT_NAMES, x[:3], strict=True)))[0]
    return finish_prediction(y, onset, p.model_cfg["knee_adjust"], p.model_cfg["knee_blend_fraction"], False)


def test_fast_path_equals_the_general_path_bit_for_bit(predictors, trials):
    for p in _backends(predictors):
        for i in range(len(trials)):
            a, pre, leg, knee = _call(trials, i)
            for onset in (knee, None):
                th, kn = p.predict(a, pre, leg, onset_knee_deg=onset)
                th_g, kn_g = _general(p, a, pre, leg, onset)
                np.testing.assert_array_equal(th, th_g[0])
                np.testing.assert_array_equal(kn, kn_g[0])
                assert th.dtype == kn.dtype == np.float64 and th.shape == (trials.thigh_deg.shape[1],)


def test_results_are_not_overwritten_by_the_next_call(predictors, trials):
    for p in _backends(predictors):
        th0, kn0 = p.predict(*_call(trials, 0)[:3], onset_knee_deg=5.0)
        kept = th0.copy(), kn0.copy()
        p.predict(*_call(trials, 1)[:3], onset_knee_deg=20.0)
        np.testing.assert_array_equal(th0, kept[0])
        np.testing.assert_array_equal(kn0, kept[1])


@pytest.mark.parametrize("which, value, expected", [
    ("ankle_height_mm", np.nan, r"^predict: ankle_height_mm holds a non-finite value \(NaN/inf\) at index \(0, 7\)"),
    ("pre_thigh_deg", np.inf, r"^predict: pre_thigh_deg holds a non-finite value \(NaN/inf\) at index \(0, 7\)"),
    ("ankle_height_mm", 1e30, r"^predict: ankle_height_mm = 1e\+30 at index \(0, 7\) is outside the accepted range"),
    ("pre_thigh_deg", -1e30, r"^predict: pre_thigh_deg = -1e\+30 at index \(0, 7\) is outside the accepted range"),
    ("leg_length_mm", 8900.0, r"^predict: leg_length_mm = 8900 at index \(0,\) is outside the accepted range"),
    ("leg_length_mm", np.nan, r"^predict: leg_length_mm holds a non-finite value"),
    ("onset_knee_deg", np.nan, r"^predict: onset_knee_deg holds a non-finite value"),
])
def test_refusals_are_the_general_paths_one_line_errors(predictors, trials, which, value, expected):
    for p in _backends(predictors):
        a, pre, leg, knee = _call(trials, 2)
        if which == "ankle_height_mm":
            a[7] = value
        elif which == "pre_thigh_deg":
            pre[7] = value
        elif which == "leg_length_mm":
            leg = value
        else:
            knee = value
        with pytest.raises(DataError, match=expected) as exc:
            p.predict(a, pre, leg, onset_knee_deg=knee)
        assert "\n" not in str(exc.value)
        # the refused call left nothing behind: the next good call is the same as a fresh one
        good = _call(trials, 2)
        th, _ = p.predict(*good[:3], onset_knee_deg=good[3])
        th_g, _ = _general(p, *good)
        np.testing.assert_array_equal(th, th_g[0])


def test_range_bounds_are_the_general_paths(predictors, trials):
    """Just inside the accepted ankle range passes the fast checks; just outside is refused (general error)."""
    p = predictors[0]
    lo, hi = allowed_range(*p.input_ranges["ankle_height_mm"])
    a, pre, leg, knee = _call(trials, 0)
    for edge, beyond in ((hi, np.nextafter(hi, np.inf)), (lo, np.nextafter(lo, -np.inf))):
        a[3] = edge
        assert _fast(p).fill(a, pre, leg)
        a[3] = beyond
        assert not _fast(p).fill(a, pre, leg)
    with pytest.raises(DataError, match="is outside the accepted range"):
        p.predict(a, pre, leg, onset_knee_deg=knee)


def test_finish_matches_finish_prediction_without_ranges():
    """A model saved without input ranges: finite values only; the knee blend is finish_prediction's."""
    rng = np.random.default_rng(0)
    ob = OneCrossing(10, 4, 30, None, True, 0.2)
    assert ob.fill(rng.normal(0, 1e6, 10), rng.normal(0, 1e6, 4), -3.0)  # any finite value
    assert not ob.fill(np.full(10, np.inf), np.zeros(4), 1.0)
    out = rng.normal(0, 30, (1, 2, 30)).astype(np.float32)
    for onset, adjust in ((12.5, True), (None, True), (12.5, False)):
        ob.knee_adjust = adjust
        th, kn = ob.finish(out, onset)
        th_g, kn_g = finish_prediction(out, onset, adjust, 0.2, True)
        np.testing.assert_array_equal(th, th_g)
        np.testing.assert_array_equal(kn, kn_g)
