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
  for a model saved without them).

The export checks itself: the exported graph is run by onnxruntime on a batch of inputs beside torch, and
a difference above ``tolerance_deg`` (1e-4 deg) is an error and no file is left behind (the file is written
to a temporary name first and renamed).

:class:`OnnxPredictor` imports NumPy and onnxruntime only (never torch): ``OnnxPredictor.load("model.onnx")``
or ``Predictor.load("model.onnx")`` (which dispatches on the suffix) give the same ``predict(ankle_height_mm,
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
from obstacle_phase.model.single import OneCrossing

FORMAT = "obstacle_phase.onnx/1"
OPSET = 17
INPUT_NAMES = ("ankle_height_mm", "pre_thigh_deg", "leg_length_mm")
OUTPUT_NAME = "trajectories_deg"
_KEY = "obstacle_phase."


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
    import torch

    from obstacle_phase.config_base import to_dict
    from obstacle_phase.model.predictor import Predictor

    model_path, out_path = Path(model_path), Path(out_path)
    if out_path.suffix.lower() != ".onnx":
        raise DataError(f"{out_path}: expected an output file ending in .onnx")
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
        onnx.save(model, str(tmp))
        os.replace(tmp, out_path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return out_path


def _session(path: Path, threads: int = 1, batch_one: bool = False):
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
    return ort.InferenceSession(str(path), sess_options=opts, providers=["CPUExecutionProvider"])


class OnnxPredictor:
    """:class:`~obstacle_phase.model.predictor.Predictor`'s ``predict`` through onnxruntime (no torch).

    ``shapes`` (``ankle_length``, ``pre_length``, ``out_length``), ``model_cfg`` (a dict of the model config)
    and ``meta`` are read from the file's metadata.
    """

    def __init__(self, session, shapes: dict, model_cfg: dict, meta: dict, path: Path,
                 input_ranges: dict | None = None):
        self.session = session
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
        sess = _session(self.path, threads, batch_one=True)
        one = OneCrossing(self.ankle_length, self.pre_length, self.out_length, self.input_ranges,
                          self.model_cfg["knee_adjust"], self.model_cfg["knee_blend_fraction"])
        binding = sess.io_binding()
        for name, buf in zip(INPUT_NAMES, (one.ankle, one.pre, one.leg), strict=True):
            binding.bind_input(name, "cpu", 0, np.float32, list(buf.shape), buf.ctypes.data)
        binding.bind_output(OUTPUT_NAME, "cpu", 0, np.float32, list(one.out.shape), one.out.ctypes.data)
        self._one = (sess, binding, one)

    @classmethod
    def load(cls, path: Path | str, threads: int = 1) -> OnnxPredictor:
        """The predictor in ``path`` (written by :func:`export_onnx`), run on ``threads`` threads."""
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"{path}: not found")
        try:
            session = _session(path, threads)
        except Exception as exc:  # noqa: BLE001 - any unreadable file is reported as one line
            raise DataError(f"{path}: not an ONNX model ({type(exc).__name__}: "
                            f"{(str(exc).splitlines() or [''])[0][:200]})") from None
        props = session.get_modelmeta().custom_metadata_map
        fmt = props.get(_KEY + "format")
        if fmt != FORMAT:
            raise DataError(f"{path}: metadata {_KEY}format expected {FORMAT!r}, got {fmt!r} (export it with "
                            "`obstacle-phase export-onnx MODEL.pt`)")
        try:
            shapes = json.loads(props[_KEY + "shapes"])
            model_cfg = json.loads(props[_KEY + "model_config"])
            meta = json.loads(props.get(_KEY + "meta", "{}"))
            ranges = json.loads(props.get(_KEY + "input_ranges", "null"))
            for k in ("ankle_length", "pre_length", "out_length"):
                if int(shapes[k]) < 1:
                    raise ValueError(k)
            model_cfg["knee_adjust"] = bool(model_cfg["knee_adjust"])
            model_cfg["knee_blend_fraction"] = float(model_cfg["knee_blend_fraction"])
        except (KeyError, ValueError, TypeError) as exc:
            raise DataError(f"{path}: metadata {_KEY}shapes/model_config expected JSON with ankle_length, "
                            f"pre_length, out_length and knee_adjust, knee_blend_fraction; {type(exc).__name__}: "
                            f"{exc}") from None
        names = [i.name for i in session.get_inputs()]
        if names != list(INPUT_NAMES):
            raise DataError(f"{path}: graph inputs expected {list(INPUT_NAMES)}, got {names}")
        pred = cls(session, shapes, model_cfg, meta, path, ranges)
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


def load_predictor(path: Path | str):
    """``OnnxPredictor`` for a ``.onnx`` file (torch not imported), else the torch ``Predictor``."""
    path = Path(path)
    if path.suffix.lower() == ".onnx":
        return OnnxPredictor.load(path)
    from obstacle_phase.model.predictor import Predictor

    return Predictor.load(path)
