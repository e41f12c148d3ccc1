"""A trained network as a small object for the control loop: load once, predict per crossing (METHOD section 4).

``Predictor.load(path).predict(ankle_height_mm, pre_thigh_deg, leg_length_mm)`` -> ``(thigh_deg, knee_deg)``.
Imports torch, NumPy and the network definition only (never the training code). The saved file carries the
genome, the model config, the input/output lengths, the training-set normalisation, the weights, the ranges of
the training inputs (``predict`` refuses inputs far outside them, :mod:`obstacle_phase.model.checks`) and a
sha256 checksum of all of it (:func:`model_checksum`, verified on loading); it is read with
``torch.load(weights_only=True)`` (no pickled code).
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import warnings
from pathlib import Path

import numpy as np
import torch

from obstacle_phase.config_base import from_dict, to_dict
from obstacle_phase.errors import ConfigError, DataError
from obstacle_phase.model.checks import check_input_ranges
from obstacle_phase.model.config import ModelConfig
from obstacle_phase.model.data import finish_prediction, prepare_inputs
from obstacle_phase.model.genome import Genome
from obstacle_phase.model.genome import from_dict as genome_from_dict
from obstacle_phase.model.network import Normalisation, PredictionNet, Shapes
from obstacle_phase.model.single import OneCrossing

FORMAT = "obstacle_phase.model/1"
#: entries of a saved model; files saved before checksums and input ranges were stored lack the last two
_KEYS_OLD = ("format", "genome", "model_config", "shapes", "meta", "state_dict")
_KEYS = _KEYS_OLD + ("input_ranges", "sha256")

log = logging.getLogger(__name__)


def model_checksum(body: dict) -> str:
    """sha256 (hex) over every entry of a saved model but the checksum: the non-tensor entries as canonical
    JSON, then each state-dict tensor's name, dtype, shape and bytes in name order. A flipped byte anywhere in
    what :meth:`Predictor.load` uses changes it."""
    h = hashlib.sha256()
    head = {k: body[k] for k in _KEYS if k not in ("state_dict", "sha256")}
    h.update(json.dumps(head, sort_keys=True, default=str).encode())
    for name in sorted(body["state_dict"]):
        t = body["state_dict"][name].detach().cpu().contiguous()
        h.update(f"{name}|{t.dtype}|{tuple(t.shape)}|".encode())
        h.update(t.numpy().tobytes())
    return h.hexdigest()


def _first_line(exc: BaseException) -> str:
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    return f"{type(exc).__name__}: {lines[0]}" if lines else type(exc).__name__


class Predictor:
    """Thigh and knee trajectories (degrees, ``out_length`` points over the swing) from the crossing's inputs.

    ``input_ranges`` (``{name: [min, max]}`` of the training inputs, :func:`~obstacle_phase.model.checks.input_ranges_of`)
    bound what :meth:`predict` accepts (:func:`~obstacle_phase.model.checks.check_predict_inputs`); a predictor
    without them (built by hand, or a file saved before they were stored) checks shapes and finiteness only.
    """

    def __init__(self, net: PredictionNet, model_cfg: ModelConfig, meta: dict | None = None,
                 input_ranges: dict | None = None):
        self.net = net.eval()
        self.model_cfg = model_cfg
        self.meta = dict(meta or {})
        self.input_ranges = check_input_ranges(input_ranges, "predictor")
        self._one = None  # one crossing per call: OneCrossing buffers and tensors sharing their memory, built lazily

    @property
    def genome(self) -> Genome:
        return self.net.genome

    @property
    def shapes(self) -> Shapes:
        return self.net.shapes

    def _body(self) -> dict:
        ranges = None if self.input_ranges is None else {k: list(v) for k, v in self.input_ranges.items()}
        body = {"format": FORMAT, "genome": self.genome.to_dict(), "model_config": to_dict(self.model_cfg),
                "shapes": self.shapes.to_dict(), "meta": self.meta, "state_dict": self.net.state_dict(),
                "input_ranges": ranges}
        body["sha256"] = model_checksum(body)
        return body

    def save(self, path: Path | str) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        # through a buffer: torch names the archive's folder after the file it writes to (a temporary path
        # in the workflow, with a process id), which made two saves of the same model differ in bytes
        buf = io.BytesIO()
        torch.save(self._body(), buf)
        path.write_bytes(buf.getvalue())

    @classmethod
    def load(cls, path: Path | str) -> Predictor:
        """Read a saved torch predictor (``model.pt``); an ONNX file is loaded by
        :func:`obstacle_phase.model.onnx.load_predictor`, the one loader that picks torch or onnxruntime.

        :class:`DataError` (one line naming the file and the entry) for anything that is not exactly what
        :meth:`save` wrote: unreadable or empty file, a missing or unexpected entry, a checksum that does not
        match (a changed byte), wrong weight shapes, NaN/inf weights. Files saved before checksums were stored
        (no ``sha256`` and no ``input_ranges`` entry) are loaded, with a logged warning that they are
        unverified; their inputs are checked for shape and finiteness only.
        """
        path = Path(path)
        if path.suffix.lower() == ".onnx":
            raise DataError(f"{path}: an ONNX model; expected a torch model.pt here (load either kind with "
                            "obstacle_phase.model.onnx.load_predictor)")
        if path.is_dir():
            raise DataError(f"{path}: file: is a folder (expected a model.pt saved by Predictor.save)")
        try:
            with warnings.catch_warnings():  # a damaged pickle makes torch warn before it fails: one line only
                warnings.simplefilter("ignore")
                body = torch.load(path, map_location="cpu", weights_only=True)
        except FileNotFoundError:
            raise
        except Exception as exc:  # noqa: BLE001 - any unreadable file is reported as one line
            raise DataError(f"{path}: not a saved predictor ({_first_line(exc)})") from None
        if not isinstance(body, dict) or body.get("format") != FORMAT:
            got = body.get("format") if isinstance(body, dict) else type(body).__name__
            raise DataError(f"{path}: entry format: expected {FORMAT!r}, got {got!r}")
        keys = set(body)
        if keys == set(_KEYS_OLD):
            log.warning("%s: no checksum (saved before checksums were stored): loaded unverified; save it again "
                        "or retrain to protect it", path)
            body = {**body, "input_ranges": None}
        else:
            missing = [k for k in _KEYS if k not in keys]
            unexpected = sorted(str(k) for k in keys - set(_KEYS))
            if missing or unexpected:
                what = f"missing {missing}" if missing else f"unexpected {unexpected}"
                raise DataError(f"{path}: entries: expected {list(_KEYS)}, {what}")
            try:
                ok = isinstance(body["state_dict"], dict) and body["sha256"] == model_checksum(body)
            except Exception as exc:  # noqa: BLE001 - a damaged entry cannot even be hashed
                raise DataError(f"{path}: entry sha256: cannot be verified ({_first_line(exc)}); expected an "
                                "undamaged model file") from None
            if not ok:
                raise DataError(f"{path}: entry sha256: does not match the file's contents (a changed byte); "
                                "expected an undamaged model file: save or train it again")
        try:
            cfg = from_dict(ModelConfig, body["model_config"])
            genome = genome_from_dict(body["genome"], cfg)
            shapes = Shapes(**body["shapes"])
        except ConfigError as exc:
            raise DataError(f"{path}: {' '.join(str(exc).split())}") from None
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise DataError(f"{path}: entries genome/model_config/shapes: expected what Predictor.save writes "
                            f"({_first_line(exc)})") from None
        state = body["state_dict"]
        if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor) for v in state.values()):
            raise DataError(f"{path}: entry state_dict: expected a mapping of weight tensors")
        for name, t in state.items():
            if t.is_floating_point() and not bool(torch.isfinite(t).all()):
                raise DataError(f"{path}: entry state_dict, tensor {name}: holds NaN/inf weights; expected finite "
                                "weights")
        placeholder = Normalisation(0.0, 1.0, 0.0, 1.0, 0.0, 1.0, np.zeros(shapes.out_length), 1.0,
                                    np.zeros(shapes.out_length), 1.0)  # buffers are overwritten by the state
        try:
            net = PredictionNet(genome, cfg, shapes, placeholder)
            net.load_state_dict(state)
        except (RuntimeError, ValueError, TypeError) as exc:
            raise DataError(f"{path}: entry state_dict: expected the weights of the stored genome's network "
                            f"({_first_line(exc)})") from None
        meta = body.get("meta")
        if meta is not None and not isinstance(meta, dict):
            raise DataError(f"{path}: entry meta: expected a mapping, got {type(meta).__name__}")
        return cls(net, cfg, meta, check_input_ranges(body["input_ranges"], str(path)))

    def predict(self, ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg=None):
        """Predict one crossing (1-D windows, scalar leg) or a batch ((N, La), (N, Lp), (N,)).

        Parameters
        ----------
        ankle_height_mm : (La,) or (N, La) sound ankle height window, mm
        pre_thigh_deg : (Lp,) or (N, Lp) trailing thigh angle before swing onset, deg
        leg_length_mm : scalar or (N,) leg length, mm
        onset_knee_deg : optional scalar or (N,) knee angle measured at swing onset, deg; when given (and
            ``model.knee_adjust``), the knee's start is blended onto it (METHOD section 4)

        Returns
        -------
        (thigh_deg, knee_deg) : each (L,) or (N, L), deg
        """
        one = self._one or self._bind_one()
        ob, (ta, tp, tl) = one
        if ob.accepts(ankle_height_mm, pre_thigh_deg, leg_length_mm, onset_knee_deg):
            with ob.lock:  # the buffers behind the input tensors are shared: one call at a time
                if ob.fill(ankle_height_mm, pre_thigh_deg, leg_length_mm):
                    with torch.inference_mode():
                        y = self.net(ta, tp, tl).numpy()
                    return ob.finish(y, onset_knee_deg)
            # not the one-crossing form, or a value the checks refuse: the general path (its one-line errors)
        sh = self.shapes
        a, p, leg, single = prepare_inputs(sh.ankle_length, sh.pre_length, ankle_height_mm, pre_thigh_deg,
                                           leg_length_mm, where="predict", ranges=self.input_ranges)
        with torch.inference_mode():  # no autograd bookkeeping at all (faster than no_grad)
            y = self.net(torch.from_numpy(a), torch.from_numpy(p), torch.from_numpy(leg)).numpy()
        return finish_prediction(y, onset_knee_deg, self.model_cfg.knee_adjust,
                                 self.model_cfg.knee_blend_fraction, single)

    def _bind_one(self):
        """The one-crossing fast path shared with the ONNX backend (:class:`~obstacle_phase.model.single.OneCrossing`):
        the checks write the inputs into float32 buffers that the input tensors share (``torch.from_numpy``)."""
        sh = self.shapes
        ob = OneCrossing(sh.ankle_length, sh.pre_length, sh.out_length, self.input_ranges,
                         self.model_cfg.knee_adjust, self.model_cfg.knee_blend_fraction)
        self._one = (ob, (torch.from_numpy(ob.ankle), torch.from_numpy(ob.pre), torch.from_numpy(ob.leg)))
        return self._one
