"""An ONNX model is checked on loading as a model.pt is: checksum, finite weights, valid metadata (issue 20 item 5).

Each test tampers with a freshly exported file the way the red team did (NaN weights, a flipped weight byte, a
foreign graph under the genuine metadata, edited metadata) and asserts the one-line refusal. "Recomputed"
cases also rewrite the checksum after the tampering (someone who knows the scheme, or a broken exporter), so
the check behind the checksum is the one tested.
"""

import json

import numpy as np
import pytest

onnx = pytest.importorskip("onnx")
pytest.importorskip("onnxruntime")
torch = pytest.importorskip("torch")

from onnx import helper, numpy_helper

from obstacle_phase.errors import DataError
from obstacle_phase.model import genome as G
from obstacle_phase.model.config import ModelConfig
from obstacle_phase.model.network import Normalisation, Shapes, build_network
from obstacle_phase.model.onnx import OnnxPredictor, export_onnx
from obstacle_phase.model.onnx_file import OnnxFile
from obstacle_phase.model.predictor import Predictor

KEY = "obstacle_phase."
SHAPES = Shapes(ankle_length=60, pre_length=12, out_length=40)
RANGES = {"ankle_height_mm": [0.0, 400.0], "pre_thigh_deg": [-20.0, 5.0], "leg_length_mm": [800.0, 950.0]}


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """A small dense+GRU network (untrained, fixed seed) saved with input ranges and exported."""
    folder = tmp_path_factory.mktemp("onnx_trust")
    norm = Normalisation(100.0, 50.0, -10.0, 5.0, 870.0, 20.0, np.linspace(-10, 30, 40), 12.0,
                         np.linspace(5, 60, 40), 20.0)
    g = G.Genome((G.LayerGene("dense", 8, "tanh", 0.0), G.LayerGene("gru", 8, "relu", 0.0)), 2)
    torch.manual_seed(3)
    net = build_network(g, ModelConfig(), SHAPES, norm)
    Predictor(net, ModelConfig(), {"model_seed": 0}, RANGES).save(folder / "model.pt")
    export_onnx(folder / "model.pt", folder / "model.onnx")
    return folder


def _inputs():
    rng = np.random.default_rng(0)
    return rng.uniform(0, 400, (3, 60)), rng.uniform(-20, 5, (3, 12)), rng.uniform(800, 950, 3)


def _rewrite(model, path, recompute: bool):
    """Save ``model`` to ``path``; with ``recompute`` its checksum entry set to match the tampered contents."""
    if recompute:
        entry = next(e for e in model.metadata_props if e.key == KEY + "sha256")
        entry.value = OnnxFile(model.SerializeToString(), "t", KEY + "sha256").digest
    onnx.save(model, str(path))
    return path


def _refused(path, match):
    with pytest.raises(DataError, match=match) as exc:
        OnnxPredictor.load(path)
    msg = str(exc.value)
    assert "\n" not in msg and msg.startswith(str(path))
    return msg


def _set_meta(model, key, value):
    entry = next(e for e in model.metadata_props if e.key == KEY + key)
    entry.value = value


def test_the_exported_file_loads_and_its_checksum_is_stored(exported):
    ox = OnnxPredictor.load(exported / "model.onnx")
    props = ox.session.get_modelmeta().custom_metadata_map
    data = (exported / "model.onnx").read_bytes()
    assert props[KEY + "sha256"] == OnnxFile(data, "m", KEY + "sha256").digest
    assert ox.input_ranges == {k: tuple(v) for k, v in RANGES.items()}
    th, kn = ox.predict(*_inputs())
    th_t, kn_t = Predictor.load(exported / "model.pt").predict(*_inputs())
    assert np.max(np.abs(th - th_t)) <= 1e-4 and np.max(np.abs(kn - kn_t)) <= 1e-4


def test_the_walker_finds_every_weight_the_onnx_package_finds(exported):
    """The hand-written protobuf walker against the onnx package: same tensors, same values."""
    model = onnx.load(str(exported / "model.onnx"))
    want = {t.name: numpy_helper.to_array(t).astype(float).ravel() for t in model.graph.initializer
            if t.data_type in (1, 10, 11, 16)}
    for node in model.graph.node:
        for a in node.attribute:
            if a.type == onnx.AttributeProto.TENSOR and a.t.data_type in (1, 10, 11, 16):
                want[a.t.name] = numpy_helper.to_array(a.t).astype(float).ravel()
    got = {name: v.ravel() for name, v in OnnxFile((exported / "model.onnx").read_bytes(), "m",
                                                    KEY + "sha256").tensors() if v is not None}
    assert len(want) > 5 and set(got) == set(want)
    for name, values in want.items():
        np.testing.assert_array_equal(got[name], values)


def _largest_initializer(model):
    return max(model.graph.initializer, key=lambda t: len(t.raw_data))


@pytest.mark.parametrize("recompute", [False, True])
def test_nan_weights_are_refused(exported, tmp_path, recompute):
    model = onnx.load(str(exported / "model.onnx"))
    t = _largest_initializer(model)
    w = numpy_helper.to_array(t).copy()
    w.flat[3] = np.nan
    t.CopyFrom(numpy_helper.from_array(w, t.name))
    path = _rewrite(model, tmp_path / "nan.onnx", recompute)
    _refused(path, f"tensor '{t.name}' holds NaN/inf weights" if recompute else "sha256 does not match")


def test_an_inf_in_a_constant_node_is_refused(exported, tmp_path):
    model = onnx.load(str(exported / "model.onnx"))
    const = helper.make_node("Constant", [], ["unused_c"],
                             value=numpy_helper.from_array(np.array([1.0, np.inf], np.float32), "c_inf"))
    model.graph.node.insert(0, const)
    _refused(_rewrite(model, tmp_path / "inf.onnx", True), "tensor 'c_inf' holds NaN/inf weights")


def test_a_flipped_weight_byte_is_refused(exported, tmp_path):
    data = bytearray((exported / "model.onnx").read_bytes())
    model = onnx.load(str(exported / "model.onnx"))
    raw = _largest_initializer(model).raw_data
    at = bytes(data).index(raw[:64]) + 40  # a byte inside the largest weight tensor
    data[at] ^= 0x10
    path = tmp_path / "flipped.onnx"
    path.write_bytes(bytes(data))
    _refused(path, "sha256 does not match the file's contents")


def _foreign_graph(out_value_deg: float, out_length: int = 40):
    """A graph with the exported inputs that outputs a constant (N, 2, L) trajectory of ``out_value_deg``."""
    ins = [helper.make_tensor_value_info("ankle_height_mm", onnx.TensorProto.FLOAT, ["n", 60]),
           helper.make_tensor_value_info("pre_thigh_deg", onnx.TensorProto.FLOAT, ["n", 12]),
           helper.make_tensor_value_info("leg_length_mm", onnx.TensorProto.FLOAT, ["n"])]
    out = helper.make_tensor_value_info("trajectories_deg", onnx.TensorProto.FLOAT, ["n", 2, out_length])
    c = numpy_helper.from_array(np.full((1, 2 * out_length), out_value_deg, np.float32), "c")
    nodes = [helper.make_node("ReduceSum", ["ankle_height_mm", "axes"], ["s"], keepdims=1),
             helper.make_node("Mul", ["s", "zero"], ["z"]),
             helper.make_node("Add", ["z", "c"], ["flat"]),
             helper.make_node("Reshape", ["flat", "shape"], ["trajectories_deg"])]
    inits = [c, numpy_helper.from_array(np.zeros(1, np.float32), "zero"),
             numpy_helper.from_array(np.array([-1, 2, out_length], np.int64), "shape"),
             numpy_helper.from_array(np.array([1], np.int64), "axes")]
    return helper.make_graph(nodes, "foreign", ins, [out], inits)


@pytest.mark.parametrize("recompute", [False, True])
def test_a_foreign_graph_under_the_genuine_metadata_is_refused(exported, tmp_path, recompute):
    model = onnx.load(str(exported / "model.onnx"))
    model.graph.CopyFrom(_foreign_graph(1000.0, out_length=40 if not recompute else 41))
    path = _rewrite(model, tmp_path / "foreign.onnx", recompute)
    # the checksum catches it; with the checksum rewritten, its output shape differs from the metadata's
    _refused(path, "graph output expected trajectories_deg" if recompute else "sha256 does not match")


@pytest.mark.parametrize("key, value", [
    ("input_ranges", json.dumps({**RANGES, "ankle_height_mm": [-1e30, 1e30]})),
    ("meta", json.dumps({"model_seed": 1})),
    ("shapes", json.dumps({"ankle_length": 60, "pre_length": 12, "out_length": 41})),
])
def test_edited_metadata_is_refused_by_the_checksum(exported, tmp_path, key, value):
    model = onnx.load(str(exported / "model.onnx"))
    _set_meta(model, key, value)
    _refused(_rewrite(model, tmp_path / "edited.onnx", False), "sha256 does not match")


@pytest.mark.parametrize("key, value, match", [
    ("input_ranges", json.dumps({**RANGES, "ankle_height_mm": [400.0, 0.0]}), r"input_ranges.ankle_height_mm"),
    ("input_ranges", '{"ankle_height_mm": [0, 1]}', r"field input_ranges: expected"),
    ("input_ranges", "not json", r"metadata obstacle_phase.input_ranges: expected JSON"),
    ("shapes", json.dumps({"ankle_length": 60, "pre_length": 12, "out_length": 41}),
     r"graph output expected trajectories_deg as float32 of shape \['n', 2, 41\]"),
    ("shapes", json.dumps({"ankle_length": 0, "pre_length": 12, "out_length": 40}), r"shapes: expected"),
    ("shapes", json.dumps({"ankle_length": 60.5, "pre_length": 12, "out_length": 40}), r"shapes: expected"),
    ("shapes", "[60, 12, 40]", r"shapes: expected a JSON dict"),
    ("model_config", None, r"model_config/genome: .*knee_blend_fraction"),
    ("genome", json.dumps({"layers": [{"type": "dense", "width": 7, "activation": "tanh", "dropout": 0.0}],
                           "out_queries": 2}), r"model_config/genome: .*width"),
    ("meta", "[1, 2]", r"meta: expected a JSON dict"),
    ("source_sha256", "abc", r"source_sha256: expected 64 hex digits"),
    ("parity_max_abs_deg", "nan", r"parity_max_abs_deg: expected a number in \[0, 0.01\] deg"),
    ("parity_max_abs_deg", "3.5", r"parity_max_abs_deg: expected a number"),
    ("format", "obstacle_phase.onnx/0", r"metadata obstacle_phase.format expected"),
])
def test_invalid_metadata_is_refused_with_the_entry_named(exported, tmp_path, key, value, match):
    model = onnx.load(str(exported / "model.onnx"))
    if key == "model_config":
        cfg = json.loads(next(e.value for e in model.metadata_props if e.key == KEY + key))
        value = json.dumps({**cfg, "knee_blend_fraction": 5.0})
    _set_meta(model, key, value)
    _refused(_rewrite(model, tmp_path / "bad.onnx", True), match)


def test_missing_extra_and_repeated_metadata_entries_are_refused(exported, tmp_path):
    model = onnx.load(str(exported / "model.onnx"))
    keep = [e for e in model.metadata_props if e.key != KEY + "sha256"]
    del model.metadata_props[:]
    model.metadata_props.extend(keep)
    onnx.save(model, str(tmp_path / "old.onnx"))
    _refused(tmp_path / "old.onnx", r"sha256 missing \(exported before checksums were stored\).*export-onnx")

    model = onnx.load(str(exported / "model.onnx"))
    model.metadata_props.add(key=KEY + "knee_offset_deg", value="30")
    _refused(_rewrite(model, tmp_path / "extra.onnx", True), r"unexpected \['obstacle_phase.knee_offset_deg'\]")

    model = onnx.load(str(exported / "model.onnx"))
    model.metadata_props.remove(next(e for e in model.metadata_props if e.key == KEY + "genome"))
    _refused(_rewrite(model, tmp_path / "missing.onnx", True), r"missing \['obstacle_phase.genome'\]")

    model = onnx.load(str(exported / "model.onnx"))
    model.metadata_props.add(key=KEY + "shapes", value="{}")
    _refused(_rewrite(model, tmp_path / "twice.onnx", False), "metadata entry obstacle_phase.shapes given twice")


def test_weights_stored_outside_the_file_are_refused(exported, tmp_path):
    model = onnx.load(str(exported / "model.onnx"))
    onnx.save(model, str(tmp_path / "ext.onnx"), save_as_external_data=True, all_tensors_to_one_file=True,
              location="ext.data", size_threshold=0)
    model = onnx.load(str(tmp_path / "ext.onnx"), load_external_data=False)
    _refused(_rewrite(model, tmp_path / "ext.onnx", True), "is stored outside the file")


def test_a_cut_file_is_one_line(exported, tmp_path):
    data = (exported / "model.onnx").read_bytes()
    (tmp_path / "cut.onnx").write_bytes(data[: len(data) // 2])
    _refused(tmp_path / "cut.onnx", "not an ONNX model")


def test_a_folder_as_model_is_one_line(tmp_path):
    (tmp_path / "m.onnx").mkdir()
    _refused(tmp_path / "m.onnx", "is a folder")


def test_export_refuses_an_onnx_input_and_a_folder_output(exported, tmp_path):
    with pytest.raises(DataError, match="is already an ONNX model; expected the model.pt"):
        export_onnx(exported / "model.onnx", tmp_path / "again.onnx")
    (tmp_path / "out.onnx").mkdir()
    with pytest.raises(DataError, match="is a folder; expected an output file ending in .onnx"):
        export_onnx(exported / "model.pt", tmp_path / "out.onnx")
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())  # no temporary file left behind


def test_inputs_outside_the_trained_range_are_refused_as_by_the_pt_model(exported):
    """The stored input ranges bound what the ONNX model accepts exactly as they bound the torch model."""
    pt = Predictor.load(exported / "model.pt")
    ox = OnnxPredictor.load(exported / "model.onnx")
    a, p, leg = _inputs()
    for bad in ((a[0] * 10.0, p[0], leg[0]), (a[0], p[0] - 100.0, leg[0]), (a[0], p[0], 9000.0)):
        with pytest.raises(DataError) as e_pt:
            pt.predict(*bad)
        with pytest.raises(DataError) as e_ox:
            ox.predict(*bad)
        assert str(e_ox.value) == str(e_pt.value) and "outside the accepted range" in str(e_ox.value)
