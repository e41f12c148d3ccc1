"""The prediction network without torch: export to ONNX, predict through onnxruntime.

``export_onnx("results/model/seed0/model.pt", "model.onnx")`` (needs torch and ``onnx``, the ``[onnx]``
extra) writes one self-contained file: the graph takes the raw inputs in physical units (the training-set
normalisation and the output de-normalisation are constants inside it, as in the torch module) and its
``metadata_props`` carry everything else the predictor needs:

- ``obstacle_phase.format``: :data:`FORMAT`;
- ``obstacle_phase.shapes``: JSON ``{"ankle_length", "pre_length", "out_length"}`` (samples);
- ``obstacle_phase.model_config``: JSON of :class:`~obstacle_phase.model.config.ModelConfig` (the knee
  adjustment reads ``knee_adjust`` and ``knee_blend_fraction``);
- ``obstacle_phase.genome``, ``obstacle_phase.meta``: JSON of the genome and the saved model's metadata;
- ``obstacle_phase.source_sha256``: the digest of the ``model.pt`` it was exported from;
- ``obstacle_phase.parity_max_abs_deg``: the largest difference to the torch model measured at export;
- ``obstacle_phase.input_ranges``: JSON of the training input ranges ``predict`` checks against (``null``
  for a model saved without them);
- ``obstacle_phase.sha256``: the checksum of everything else in the file, graph, weights and the other
  metadata entries (:func:`~obstacle_phase.model.onnx_file.content_digest`).

Loading checks the file as :meth:`Predictor.load <obstacle_phase.model.predictor.Predictor.load>` checks a
model.pt (:func:`check_onnx_file`): the checksum must match (a flipped byte, a foreign graph under copied
metadata, an edited metadata value are refused), every floating-point tensor the graph stores must be finite,
every metadata entry must be present and valid (the shapes positive and equal to the graph's own input and
output shapes, the model config and genome within their search space, the input ranges finite), the graph's
inputs and output named as :data:`INPUT_NAMES` and :data:`OUTPUT_NAME`. Each refusal is one
:class:`~obstacle_phase.errors.DataError` line naming the file. A file exported before the checksum was stored
is refused with the command that exports it again. The file is read once: the bytes checked are the bytes
onnxruntime runs.

The export checks itself: the exported graph is run by onnxruntime on a batch of inputs beside torch, and
a difference above ``tolerance_deg`` (1e-4 deg) is an error and no file is left behind (the file is written
to a temporary name first and renamed).

:class:`OnnxPredictor` imports NumPy and onnxruntime only (never torch): ``OnnxPredictor.load("model.onnx")``
or :func:`load_predictor` (the one loader: ONNX or torch by the suffix) give the same ``predict(ankle_height_mm,
pre_thigh_deg, leg_length_mm, onset_knee_deg=None) -> (thigh_deg, knee_deg)`` as the torch predictor, with the
same input checks (:func:`obstacle_phase.model.data.prepare_inputs`). One crossing per call (the controller's
call) runs on a second onnxruntime ``InferenceSession`` of the same file with the batch axis fixed to 1 and
its inputs and output bound to the preallocated buffers of :class:`~obstacle_phase.model.single.OneCrossing`
(``run_with_iobinding``; the checks write the inputs straight into them, as for the torch predictor); batches
run on the dynamic-batch ``InferenceSession``. Where the time of a call goes, and the speedup over torch: docs/notes/control_measurements.md.

Exporter: torch 2.13's TorchScript-based exporter (``torch.onnx.export(..., dynamo=False)``, opset 17) exports
every genome layer type (dense, conv, GRU, LSTM, self-attention and the attention output stage) offline; the
dynamo exporter needs ``onnxscript``, which the project does not otherwise need.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from obstacle_phase.errors import DataError
from obstacle_phase.model.checks import check_input_ranges
from obstacle_phase.model.data import finish_prediction, prepare_inputs
from obstacle_phase.model.onnx_file import OnnxFile
from obstacle_phase.model.single import OneCrossing

FORMAT = "obstacle_phase.onnx/1"
OPSET = 17
INPUT_NAMES = ("ankle_height_mm", "pre_thigh_deg", "leg_length_mm")
OUTPUT_NAME = "trajectories_deg"
_KEY = "obstacle_phase."
#: the metadata entries (after the ``obstacle_phase.`` prefix) an exported file carries, each required
METADATA_KEYS = ("format", "shapes", "model_config", "genome", "meta", "source_sha256", "parity_max_abs_deg",
                 "input_ranges", "sha256")
#: the largest input or output window a file may declare, samples (the workflow's are 20-100)
MAX_WINDOW_SAMPLES = 100_000
#: the largest export parity difference a file may declare, deg (export refuses above its tolerance, 1e-4 deg)
MAX_PARITY_DEG = 1e-2


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _parity_inputs(shapes, n: int = 8) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A batch spanning plausible inputs (fixed, no randomness): lifts of 150-450 mm, thigh -25..+5 deg."""
    x = np.linspace(0.0, 1.0, shapes.ankle_length)
    lift = np.linspace(150.0, 450.0, n)[:, None]
    ankle = lift * np.sin(np.pi * x)[None, :] ** 2
    v = np.linspace(-1.0, 0.0, shapes.pre_length)
    pre = np.linspace(-25.0, 5.0, n)[:, None] + 8.0 * v[None, :] ** 2
    leg = np.linspace(780.0, 960.0, n)
    return ankle.astype(np.float32), pre.astype(np.float32), leg.astype(np.float32)


def export_onnx(model_path: Path | str, out_path: Path | str, tolerance_deg: float = 1e-4) -> Path:
    """Write ``out_path`` (.onnx) from the saved torch predictor ``model_path``; returns ``out_path``.

    Raises
    ------
    DataError
        ``model_path`` is not a saved predictor, or the exported graph differs from torch by more than
        ``tolerance_deg`` on the parity batch (nothing is written then).
    """
    # torch only here, in the export: the rest of the module (the onnxruntime predictor) runs without it
    import torch

    from obstacle_phase.config_base import to_dict
    from obstacle_phase.model.predictor import Predictor

    model_path, out_path = Path(model_path), Path(out_path)
    if model_path.suffix.lower() == ".onnx":
        raise DataError(f"{model_path}: is already an ONNX model; expected the model.pt it is exported from")
    if out_path.suffix.lower() != ".onnx":
        raise DataError(f"{out_path}: expected an output file ending in .onnx")
    if out_path.is_dir():
        raise DataError(f"{out_path}: is a folder; expected an output file ending in .onnx")
    if out_path.exists() and model_path.exists() and out_path.resolve() == model_path.resolve():
        raise DataError(f"{out_path}: is the input model itself; expected a new file")
    pred = Predictor.load(model_path)
    net = pred.net.eval()
    a, p, leg = _parity_inputs(pred.shapes)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{out_path.stem}-", suffix=".onnx", dir=out_path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    umask = os.umask(0)  # mkstemp creates 0600; the model is a file like any other: the umask decides
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        import warnings

        dyn = {name: {0: "n"} for name in (*INPUT_NAMES, OUTPUT_NAME)}
        with warnings.catch_warnings():  # the TorchScript exporter's deprecation notice and RNN batch notes
            warnings.simplefilter("ignore")
            torch.onnx.export(net, (torch.from_numpy(a[:1]), torch.from_numpy(p[:1]), torch.from_numpy(leg[:1])),
                              str(tmp), input_names=list(INPUT_NAMES), output_names=[OUTPUT_NAME],
                              dynamic_axes=dyn, opset_version=OPSET, dynamo=False)
        with torch.no_grad():
            y_torch = net(torch.from_numpy(a), torch.from_numpy(p), torch.from_numpy(leg)).numpy()
        y_onnx = _session(tmp).run(None, dict(zip(INPUT_NAMES, (a, p, leg), strict=True)))[0]
        worst = float(np.max(np.abs(y_onnx.astype(float) - y_torch.astype(float))))
        if not worst <= tolerance_deg:
            raise DataError(f"{model_path}: the exported ONNX graph differs from torch by {worst:.3g} deg; "
                            f"expected at most {tolerance_deg:g} deg")
        import onnx

        model = onnx.load(str(tmp))
        props = {"format": FORMAT, "shapes": json.dumps(pred.shapes.to_dict()),
                 "model_config": json.dumps(to_dict(pred.model_cfg)), "genome": json.dumps(pred.genome.to_dict()),
                 "meta": json.dumps(pred.meta, default=str), "source_sha256": _sha256(model_path),
                 "input_ranges": json.dumps(None if pred.input_ranges is None else
                                            {k: list(v) for k, v in pred.input_ranges.items()}),
                 "parity_max_abs_deg": f"{worst:.3g}"}
        for k, v in props.items():
            entry = model.metadata_props.add()
            entry.key, entry.value = _KEY + k, v
        model.doc_string = (f"obstacle_phase trajectory predictor ({pred.genome.describe()}) exported from "
                            f"{model_path.name}; inputs in mm/deg, output (N, 2, L) thigh and knee in deg")
        digest = OnnxFile(model.SerializeToString(), str(tmp), _KEY + "sha256").digest
        entry = model.metadata_props.add()
        entry.key, entry.value = _KEY + "sha256", digest
        onnx.save(model, str(tmp))
        check_onnx_file(tmp.read_bytes(), str(out_path))  # what load() will check, on the bytes written
        os.replace(tmp, out_path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return out_path


def _session(path: Path | bytes, threads: int = 1, batch_one: bool = False):
    """An onnxruntime ``InferenceSession`` on ``threads`` intra-op threads (one inter-op thread, sequential
    execution, every graph optimisation). ``batch_one``: the batch axis ``n`` fixed to 1, so the shape arithmetic of the dynamic
    axis (about a third of the exported graph's nodes) folds into constants at load time."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = int(threads)
    opts.inter_op_num_threads = 1
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    opts.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    opts.log_severity_level = 3
    if batch_one:
        opts.add_free_dimension_override_by_name("n", 1)
    source = path if isinstance(path, bytes) else str(path)
    return ort.InferenceSession(source, sess_options=opts, providers=["CPUExecutionProvider"])


class OnnxPredictor:
    """:class:`~obstacle_phase.model.predictor.Predictor`'s ``predict`` through onnxruntime (no torch).

    ``shapes`` (``ankle_length``, ``pre_length``, ``out_length``), ``model_cfg`` (a dict of the model config)
    and ``meta`` are read from the file's metadata.
    """

    def __init__(self, session, shapes: dict, model_cfg: dict, meta: dict, path: Path,
                 input_ranges: dict | None = None, data: bytes | None = None):
        self.session = session
        self._data = data  # the checked bytes both InferenceSessions run (None: read from path)
        #: the training input ranges ``predict`` checks against (None: a file exported without them)
        self.input_ranges = check_input_ranges(input_ranges, str(path))
        self.shapes_dict = dict(shapes)
        self.ankle_length = int(shapes["ankle_length"])
        self.pre_length = int(shapes["pre_length"])
        self.out_length = int(shapes["out_length"])
        #: the lengths under the torch predictor's names (``shapes.ankle_length`` ...)
        self.shapes = SimpleNamespace(ankle_length=self.ankle_length, pre_length=self.pre_length,
                                      out_length=self.out_length)
        self.model_cfg = dict(model_cfg)
        self.meta = dict(meta)
        self.path = path
        # the batch-of-one InferenceSession and its bound buffers (the controller's call): load() binds it
        self._one = None

    def _bind_one(self, threads: int) -> None:
        """The ``InferenceSession`` for one crossing per call: batch axis fixed to 1, inputs and output bound once
        to the preallocated buffers of a :class:`~obstacle_phase.model.single.OneCrossing` (``run_with_iobinding``: no
        feed dict, no output allocation per call; the checks write the inputs straight into the bound
        buffers)."""
        sess = _session(self.path if self._data is None else self._data, threads, batch_one=True)
        one = OneCrossing(self.ankle_length, self.pre_length, self.out_length, self.input_ranges,
                          self.model_cfg["knee_adjust"], self.model_cfg["knee_blend_fraction"])
        binding = sess.io_binding()
        for name, buf in zip(INPUT_NAMES, (one.ankle, one.pre, one.leg), strict=True):
            binding.bind_input(name, "cpu", 0, np.float32, list(buf.shape), buf.ctypes.data)
        binding.bind_output(OUTPUT_NAME, "cpu", 0, np.float32, list(one.out.shape), one.out.ctypes.data)
        self._one = (sess, binding, one)

    @classmethod
    def load(cls, path: Path | str, threads: int = 1) -> OnnxPredictor:
        """The predictor in ``path`` (written by :func:`export_onnx`), run on ``threads`` threads, after every
        check of :func:`check_onnx_file` (one-line :class:`DataError` naming the file)."""
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"{path}: not found")
        if path.is_dir():
            raise DataError(f"{path}: is a folder; expected a .onnx file written by export_onnx")
        data = path.read_bytes()
        md = check_onnx_file(data, str(path))
        try:
            session = _session(data, threads)
        except Exception as exc:  # noqa: BLE001 - any unreadable file is reported as one line
            raise DataError(f"{path}: not an ONNX model ({type(exc).__name__}: "
                            f"{(str(exc).splitlines() or [''])[0][:200]})") from None
        _check_graph_io(session, md["shapes"], str(path))
        pred = cls(session, md["shapes"], md["model_config"], md["meta"], path, md["input_ranges"], data)
        try:
            pred._bind_one(threads)
        except Exception as exc:  # noqa: BLE001 - a graph whose batch axis is not "n" (not written by export_onnx)
            raise DataError(f"{path}: graph cannot run with its batch axis n fixed to 1 ({type(exc).__name__}: "
                            f"{(str(exc).splitlines() or [''])[0][:200]}); expected a file written by export_onnx") \
                from None
        return pred

    def predict(self, ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg=None):
        """As :meth:`obstacle_phase.model.predictor.Predictor.predict`: (thigh_deg, knee_deg), (L,) or (N, L)."""
        if self._one is not None:
            sess, binding, one = self._one
            if one.accepts(ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg):
                with one.lock:  # the bound buffers are shared: one call at a time
                    if one.fill(ankle_height_mm, pre_thigh_deg, leg_length_mm):
                        sess.run_with_iobinding(binding)
                        return one.finish(one.out, onset_knee_deg)
            # not the one-crossing form, or a value the checks refuse: the general path (its one-line errors)
        a, p, leg, single = prepare_inputs(self.ankle_length, self.pre_length, ankle_height_mm, pre_thigh_deg,
                                           leg_length_mm, where="predict", ranges=self.input_ranges)
        y = self.session.run(None, {INPUT_NAMES[0]: a, INPUT_NAMES[1]: p, INPUT_NAMES[2]: leg})[0]
        return finish_prediction(y, onset_knee_deg, self.model_cfg["knee_adjust"],
                                 self.model_cfg["knee_blend_fraction"], single)


def _json_entry(md: dict, key: str, where: str, kind: type):
    try:
        value = json.loads(md[_KEY + key])
    except ValueError as exc:
        raise DataError(f"{where}: metadata {_KEY}{key}: expected JSON ({exc})") from None
    if kind is not type(None) and not isinstance(value, kind):
        raise DataError(f"{where}: metadata {_KEY}{key}: expected a JSON {kind.__name__}, got "
                        f"{type(value).__name__}")
    return value


def check_onnx_file(data: bytes, where: str) -> dict:
    """Every check of an exported file's bytes that needs no InferenceSession; returns the validated metadata
    ``{"shapes", "model_config", "genome", "meta", "input_ranges"}`` (dicts; ``input_ranges`` may be None).

    In this order: the protobuf is whole; :data:`FORMAT`; every entry of :data:`METADATA_KEYS` present and no
    other ``obstacle_phase.`` entry; the checksum ``obstacle_phase.sha256`` equal to the file's
    (:func:`~obstacle_phase.model.onnx_file.content_digest`); every floating-point tensor finite and inside
    the file; the metadata values valid. :class:`DataError` (one line starting with ``where``) otherwise.
    """
    from obstacle_phase.config_base import from_dict, to_dict
    from obstacle_phase.errors import ConfigError
    from obstacle_phase.model.config import ModelConfig
    from obstacle_phase.model.genome import from_dict as genome_from_dict

    f = OnnxFile(data, where, _KEY + "sha256")
    md = f.metadata
    fmt = md.get(_KEY + "format")
    if fmt != FORMAT:
        raise DataError(f"{where}: metadata {_KEY}format expected {FORMAT!r}, got {fmt!r} (export it with "
                        "`obstacle-phase export-onnx MODEL.pt`)")
    if _KEY + "sha256" not in md:
        raise DataError(f"{where}: metadata {_KEY}sha256 missing (exported before checksums were stored); "
                        "expected a checked file: export it again with `obstacle-phase export-onnx MODEL.pt`")
    missing = [k for k in METADATA_KEYS if _KEY + k not in md]
    unexpected = sorted(k for k in md if k.startswith(_KEY) and k[len(_KEY):] not in METADATA_KEYS)
    if missing or unexpected:
        what = f"missing {[_KEY + k for k in missing]}" if missing else f"unexpected {unexpected}"
        raise DataError(f"{where}: metadata: expected the entries {_KEY}{{{', '.join(METADATA_KEYS)}}}, {what}")
    if md[_KEY + "sha256"] != f.digest:
        raise DataError(f"{where}: metadata {_KEY}sha256 does not match the file's contents (a changed byte in the "
                        "graph, a weight or a metadata entry); expected an undamaged file: export it again")
    for name, values in f.tensors():
        if values is not None and values.size and not np.all(np.isfinite(values)):
            raise DataError(f"{where}: tensor {name!r} holds NaN/inf weights; expected finite weights")
    shapes = _json_entry(md, "shapes", where, dict)
    if set(shapes) != {"ankle_length", "pre_length", "out_length"} or not all(
            type(v) is int and 1 <= v <= MAX_WINDOW_SAMPLES for v in shapes.values()):
        raise DataError(f"{where}: metadata {_KEY}shapes: expected {{ankle_length, pre_length, out_length}} as "
                        f"integers in [1, {MAX_WINDOW_SAMPLES}] samples, got {shapes!r}")
    raw_cfg = _json_entry(md, "model_config", where, dict)
    try:
        cfg = from_dict(ModelConfig, raw_cfg)
        genome = genome_from_dict(_json_entry(md, "genome", where, dict), cfg)
    except ConfigError as exc:
        raise DataError(f"{where}: metadata {_KEY}model_config/genome: {' '.join(str(exc).split())}") from None
    meta = _json_entry(md, "meta", where, dict)
    ranges = check_input_ranges(_json_entry(md, "input_ranges", where, type(None)), f"{where}: metadata")
    source = md[_KEY + "source_sha256"]
    if len(source) != 64 or any(c not in "0123456789abcdef" for c in source):
        raise DataError(f"{where}: metadata {_KEY}source_sha256: expected 64 hex digits, got {source[:80]!r}")
    try:
        parity = float(md[_KEY + "parity_max_abs_deg"])
    except ValueError:
        parity = float("nan")
    if not 0.0 <= parity <= MAX_PARITY_DEG:
        raise DataError(f"{where}: metadata {_KEY}parity_max_abs_deg: expected a number in [0, {MAX_PARITY_DEG:g}] "
                        f"deg, got {md[_KEY + 'parity_max_abs_deg'][:80]!r}")
    return {"shapes": shapes, "model_config": to_dict(cfg), "genome": genome.to_dict(), "meta": meta,
            "input_ranges": ranges}


def _check_graph_io(session, shapes: dict, where: str) -> None:
    """The InferenceSession's inputs and output are the exported ones: names, float32, shapes (batch axis ``n``) those
    of the metadata."""
    want_in = [["n", shapes["ankle_length"]], ["n", shapes["pre_length"]], ["n"]]
    got_in = [(i.name, i.type, list(i.shape)) for i in session.get_inputs()]
    if got_in != [(n, "tensor(float)", s) for n, s in zip(INPUT_NAMES, want_in, strict=True)]:
        raise DataError(f"{where}: graph inputs expected {list(INPUT_NAMES)} as float32 of shapes {want_in} (the "
                        f"metadata's), got {[(n, s) for n, _, s in got_in]}")
    want_out = ["n", 2, shapes["out_length"]]
    got_out = [(o.name, o.type, list(o.shape)) for o in session.get_outputs()]
    if got_out != [(OUTPUT_NAME, "tensor(float)", want_out)]:
        raise DataError(f"{where}: graph output expected {OUTPUT_NAME} as float32 of shape {want_out} (the "
                        f"metadata's), got {[(n, s) for n, _, s in got_out]}")


def load_predictor(path: Path | str):
    """The one model loader: ``OnnxPredictor`` for a ``.onnx`` file (torch not imported), else the torch
    ``Predictor`` (:meth:`~obstacle_phase.model.predictor.Predictor.load`, which reads model.pt files only)."""
    path = Path(path)
    if path.suffix.lower() == ".onnx":
        return OnnxPredictor.load(path)
    from obstacle_phase.model.predictor import Predictor  # torch is imported for a torch model only

    return Predictor.load(path)
