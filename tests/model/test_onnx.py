"""The torch-free model: export to ONNX, parity with torch, predicting without torch (issue 13 section 3)."""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

pytest.importorskip("onnxruntime")
pytest.importorskip("onnx")
torch = pytest.importorskip("torch")

from model_toy import toy_dataset

from obstacle_phase.errors import DataError
from obstacle_phase.model import genome as G
from obstacle_phase.model.config import LAYER_TYPES, ModelConfig, TrainConfig
from obstacle_phase.model.data import from_dataset
from obstacle_phase.model.network import Normalisation, Shapes, build_network
from obstacle_phase.model.onnx import OnnxPredictor, export_onnx, load_predictor
from obstacle_phase.model.predictor import Predictor
from obstacle_phase.model.train import train_network

#: the brief's parity bound: ONNX and torch predictions agree within this on every test trial, deg. Both
#: run float32, whose rounding of reordered sums is ~1e-6 deg at these magnitudes (eps 1.2e-7 times tens of
#: degrees), so 1e-4 has ample margin
#: while any real difference in the graph (a wrong normalisation, a dropped layer) is degrees.
PARITY_DEG = 1e-4

#: every layer type in one genome (max_layers raised so one network holds all five)
MC5 = ModelConfig(max_layers=5)
ALL_TYPES = G.Genome(tuple(G.LayerGene(t, 16, a, 0.1) for t, a in zip(LAYER_TYPES, ("relu", "tanh", "elu", "gelu",
                                                                                      "sigmoid"), strict=True)), 2)


@pytest.fixture(scope="module")
def data():
    return toy_dataset(24, seed=5)


@pytest.fixture(scope="module")
def trained(data, tmp_path_factory):
    """A small trained model holding every layer type, saved as model.pt and exported to model.onnx."""
    tr = from_dataset(data, "train")
    res = train_network(ALL_TYPES, tr, MC5, TrainConfig(max_epochs=25, patience_epochs=10), torch_seed=1,
                        split_seed=0)
    folder = tmp_path_factory.mktemp("onnx")
    Predictor(res.net, MC5, {"model_seed": 0}).save(folder / "model.pt")
    export_onnx(folder / "model.pt", folder / "model.onnx")
    return folder


def test_onnx_matches_torch_within_1e4_deg_on_every_test_trial(trained, data):
    te = from_dataset(data, "test")
    pt = Predictor.load(trained / "model.pt")
    ox = load_predictor(trained / "model.onnx")  # the one loader picks onnxruntime by the suffix
    assert isinstance(load_predictor(trained / "model.pt"), Predictor)
    with pytest.raises(DataError, match="an ONNX model; expected a torch model.pt here"):
        Predictor.load(trained / "model.onnx")
    assert isinstance(ox, OnnxPredictor)
    th_t, kn_t = pt.predict(te.ankle_height_mm, te.pre_thigh_deg, te.leg_length_mm, onset_knee_deg=te.onset_knee_deg)
    th_o, kn_o = ox.predict(te.ankle_height_mm, te.pre_thigh_deg, te.leg_length_mm, onset_knee_deg=te.onset_knee_deg)
    assert th_o.shape == th_t.shape == te.thigh_deg.shape
    assert np.max(np.abs(th_o - th_t)) <= PARITY_DEG
    assert np.max(np.abs(kn_o - kn_t)) <= PARITY_DEG
    for i in range(len(te)):  # one crossing at a time, as the controller calls it
        th1, kn1 = ox.predict(te.ankle_height_mm[i], te.pre_thigh_deg[i], te.leg_length_mm[i])
        th2, kn2 = pt.predict(te.ankle_height_mm[i], te.pre_thigh_deg[i], te.leg_length_mm[i])
        assert th1.shape == (te.thigh_deg.shape[1],)
        assert np.max(np.abs(th1 - th2)) <= PARITY_DEG and np.max(np.abs(kn1 - kn2)) <= PARITY_DEG
    # the inputs reach the output: trials differ by far more than the bound (a constant graph would "match"
    # a near-constant model)
    assert np.max(np.ptp(th_o, axis=0)) > 1000 * PARITY_DEG


@pytest.mark.parametrize("kind", LAYER_TYPES)
def test_every_layer_type_exports_and_matches(kind, tmp_path):
    mc = ModelConfig()
    shapes = Shapes(ankle_length=60, pre_length=12, out_length=40)
    norm = Normalisation(100.0, 50.0, -10.0, 5.0, 870.0, 20.0, np.linspace(-10, 30, 40), 12.0,
                         np.linspace(5, 60, 40), 20.0)
    g = G.Genome((G.LayerGene(kind, 8, "tanh", 0.0), G.LayerGene(kind, 16, "relu", 0.0)), 4)
    torch.manual_seed(3)
    net = build_network(g, mc, shapes, norm)
    with torch.no_grad():  # the head starts at 0.1 scale: make the output depend on every layer visibly
        net.head.weight.mul_(10.0)
    Predictor(net, mc, {}).save(tmp_path / "m.pt")
    export_onnx(tmp_path / "m.pt", tmp_path / "m.onnx")
    rng = np.random.default_rng(0)
    a = rng.uniform(0, 400, (5, 60))
    p = rng.uniform(-20, 5, (5, 12))
    leg = rng.uniform(800, 950, 5)
    th_t, kn_t = Predictor.load(tmp_path / "m.pt").predict(a, p, leg)
    th_o, kn_o = OnnxPredictor.load(tmp_path / "m.onnx").predict(a, p, leg)
    assert np.max(np.abs(th_o - th_t)) <= PARITY_DEG and np.max(np.abs(kn_o - kn_t)) <= PARITY_DEG
    assert np.std(th_t[:, 20]) > 1e-3  # inputs reach the output (not a constant graph)


def test_single_crossing_calls_do_not_share_their_output_buffer(trained, data):
    """One crossing per call runs on the bound batch-of-one session: each call's result is its own array
    (a later call must not overwrite an earlier result), equal to the same crossing predicted in a batch."""
    te = from_dataset(data, "test")
    ox = OnnxPredictor.load(trained / "model.onnx")
    first = ox.predict(te.ankle_height_mm[0], te.pre_thigh_deg[0], te.leg_length_mm[0], onset_knee_deg=5.0)
    kept = (first[0].copy(), first[1].copy())
    ox.predict(te.ankle_height_mm[1], te.pre_thigh_deg[1], te.leg_length_mm[1], onset_knee_deg=20.0)
    np.testing.assert_array_equal(first[0], kept[0])
    np.testing.assert_array_equal(first[1], kept[1])
    th_b, kn_b = ox.predict(te.ankle_height_mm[:2], te.pre_thigh_deg[:2], te.leg_length_mm[:2],
                            onset_knee_deg=np.array([5.0, 20.0]))
    assert np.max(np.abs(th_b[0] - kept[0])) <= PARITY_DEG and np.max(np.abs(kn_b[0] - kept[1])) <= PARITY_DEG
    assert np.max(np.abs(th_b[1] - kept[0])) > 1000 * PARITY_DEG  # the second crossing differs


def test_metadata_carries_shapes_config_and_source(trained):
    ox = OnnxPredictor.load(trained / "model.onnx")
    assert ox.shapes.ankle_length == 100 and ox.shapes.pre_length == 20 and ox.shapes.out_length == 100
    assert ox.model_cfg["max_layers"] == 5 and ox.meta == {"model_seed": 0}
    props = ox.session.get_modelmeta().custom_metadata_map
    assert json.loads(props["obstacle_phase.genome"])["n_layers"] == 5
    assert float(props["obstacle_phase.parity_max_abs_deg"]) <= PARITY_DEG


def test_onnx_predicts_without_torch(trained, data, tmp_path):
    """In a fresh interpreter where ``import torch`` fails, the ONNX model loads and predicts the same."""
    te = from_dataset(data, "test")
    th_t, kn_t = Predictor.load(trained / "model.pt").predict(te.ankle_height_mm, te.pre_thigh_deg,
                                                               te.leg_length_mm)
    np.savez(tmp_path / "inputs.npz", a=te.ankle_height_mm, p=te.pre_thigh_deg, leg=te.leg_length_mm, th=th_t,
             kn=kn_t)
    code = textwrap.dedent(f"""
        import sys, importlib.abc
        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name == "torch" or name.startswith("torch."):
                    raise ImportError("torch is blocked in this test")
        sys.meta_path.insert(0, Block())
        import numpy as np
        from obstacle_phase.model.onnx import load_predictor
        d = np.load({str(tmp_path / "inputs.npz")!r})
        pred = load_predictor({str(trained / "model.onnx")!r})
        th, kn = pred.predict(d["a"], d["p"], d["leg"])
        assert np.max(np.abs(th - d["th"])) <= {PARITY_DEG} and np.max(np.abs(kn - d["kn"])) <= {PARITY_DEG}
        assert "torch" not in sys.modules
        print("ok")
    """)
    out = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_onnx_refuses_the_same_inputs_as_torch(trained, data):
    te = from_dataset(data, "test")
    ox = OnnxPredictor.load(trained / "model.onnx")
    bad = te.ankle_height_mm[0].copy()
    bad[7] = np.nan
    with pytest.raises(DataError, match="ankle_height_mm"):
        ox.predict(bad, te.pre_thigh_deg[0], te.leg_length_mm[0])
    with pytest.raises(DataError, match=r"expected ankle_height_mm \(N, 100\)"):
        ox.predict(te.ankle_height_mm[0][:50], te.pre_thigh_deg[0], te.leg_length_mm[0])


def test_a_file_that_is_not_an_exported_model_is_a_one_line_data_error(tmp_path, trained):
    bad = tmp_path / "model.onnx"
    bad.write_bytes(b"not onnx\n" * 10)
    with pytest.raises(DataError, match="model.onnx: not an ONNX model") as exc:
        OnnxPredictor.load(bad)
    assert "\n" not in str(exc.value)
    with pytest.raises(DataError, match="expected an output file ending in .onnx"):
        export_onnx(trained / "model.pt", tmp_path / "model.bin")


def test_export_onnx_command_writes_beside_the_model(trained, tmp_path):
    import shutil

    shutil.copy(trained / "model.pt", tmp_path / "model.pt")
    out = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "export-onnx", str(tmp_path / "model.pt")],
                         check=False, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "model.onnx").exists()
    # written through a temporary file (0600 from mkstemp), then given the mode the umask says
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "model.onnx").stat().st_mode & 0o777 == 0o666 & ~umask
    assert out.stdout.strip().endswith("model.onnx")
    missing = subprocess.run([sys.executable, "-m", "obstacle_phase.cli", "export-onnx",
                              str(tmp_path / "nope.pt")], check=False, capture_output=True, text=True)
    assert missing.returncode == 1 and missing.stderr.startswith("error:")
