"""Reading an ONNX file's bytes without the ``onnx`` package: its metadata, its checksum, its weights' values.

The torch-free predictor (:class:`~obstacle_phase.model.onnx.OnnxPredictor`) needs three things onnxruntime
does not give: a checksum over everything in the file but the checksum itself, the stored tensors' values (to
refuse NaN/inf weights) and whether any tensor lives outside the file. An ONNX file is one protobuf
``ModelProto``; this module walks its wire format (varint keys, length-delimited fields) far enough for those
three: the model's top-level fields, the graph's initialisers and nodes, node attributes (constant tensors,
subgraphs) and each tensor's data fields. Field numbers are those of onnx.proto (ONNX 1.x, stable since IR
version 3). Tests check the walker against the ``onnx`` package on exported models
(tests/model/test_onnx_trust.py).

:func:`content_digest` is the sha256 that :func:`~obstacle_phase.model.onnx.export_onnx` stores as the
metadata entry ``obstacle_phase.sha256``: over every top-level field of the model in file order except the
metadata entries (the graph with its weights, opset, producer, doc string), then over the metadata entries
except the checksum's own, as sorted JSON. A changed byte in the graph, a weight or a metadata value changes it.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

from obstacle_phase.errors import DataError

# ModelProto
_MODEL_GRAPH, _MODEL_METADATA = 7, 14
# GraphProto
_GRAPH_NODE, _GRAPH_INITIALIZER, _GRAPH_SPARSE_INITIALIZER = 1, 5, 15
# NodeProto / AttributeProto
_NODE_ATTRIBUTE = 5
_ATTR_T, _ATTR_G, _ATTR_TENSORS, _ATTR_GRAPHS, _ATTR_SPARSE_T, _ATTR_SPARSE_TS = 5, 6, 10, 11, 22, 23
# SparseTensorProto
_SPARSE_VALUES = 1
# TensorProto
_T_DATA_TYPE, _T_FLOAT_DATA, _T_INT32_DATA, _T_NAME, _T_RAW, _T_DOUBLE_DATA = 2, 4, 5, 8, 9, 10
_T_EXTERNAL_DATA, _T_DATA_LOCATION = 13, 14
# TensorProto.DataType of the floating types: FLOAT, FLOAT16, DOUBLE, BFLOAT16
_FLOAT, _FLOAT16, _DOUBLE, _BFLOAT16 = 1, 10, 11, 16
#: nesting of subgraphs a model may have (the exported graphs have none; a loop body has one)
MAX_GRAPH_DEPTH = 8


class _Truncated(Exception):
    pass


def _varint(buf: memoryview, i: int) -> tuple[int, int]:
    value, shift = 0, 0
    while True:
        if i >= len(buf) or shift > 63:
            raise _Truncated
        b = buf[i]
        i += 1
        value |= (b & 0x7F) << shift
        if b < 0x80:
            return value, i
        shift += 7


def fields(buf: memoryview) -> list[tuple[int, int, object, int, int]]:
    """``[(field_number, wire_type, value, start, end)]`` of one protobuf message: ``value`` an int (varint and
    fixed), or a memoryview (length-delimited); ``buf[start:end]`` is the whole field, key included."""
    out, i, n = [], 0, len(buf)
    while i < n:
        start = i
        key, i = _varint(buf, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = _varint(buf, i)
        elif wire == 1:
            if i + 8 > n:
                raise _Truncated
            value, i = int.from_bytes(buf[i:i + 8], "little"), i + 8
        elif wire == 2:
            length, i = _varint(buf, i)
            if i + length > n:
                raise _Truncated
            value, i = buf[i:i + length], i + length
        elif wire == 5:
            if i + 4 > n:
                raise _Truncated
            value, i = int.from_bytes(buf[i:i + 4], "little"), i + 4
        else:  # groups (3, 4) are not used by ONNX; 6, 7 do not exist
            raise _Truncated
        if number == 0:
            raise _Truncated
        out.append((number, wire, value, start, i))
    return out


class OnnxFile:
    """The parts of one ONNX file's bytes that the predictor checks.

    ``metadata``: ``{key: value}`` of the model's ``metadata_props`` (a key given twice is an error);
    ``digest``: :func:`content_digest`'s sha256 (the stored checksum entry left out).
    """

    def __init__(self, data: bytes, where: str, checksum_key: str):
        self.where = where
        buf = memoryview(data)
        try:
            top = fields(buf)
        except _Truncated:
            raise DataError(f"{where}: not an ONNX model (the protobuf message is cut or damaged)") from None
        self.metadata: dict[str, str] = {}
        self.graph: memoryview | None = None
        h = hashlib.sha256()
        for number, wire, value, start, end in top:
            if number == _MODEL_METADATA and wire == 2:
                key, val = self._entry(value)
                if key in self.metadata:
                    raise DataError(f"{where}: metadata entry {key} given twice; expected each entry once")
                self.metadata[key] = val
                continue
            if number == _MODEL_GRAPH and wire == 2:
                self.graph = value
            h.update(buf[start:end])
        rest = {k: v for k, v in self.metadata.items() if k != checksum_key}
        h.update(json.dumps(rest, sort_keys=True).encode())
        self.digest = h.hexdigest()

    def _entry(self, msg: memoryview) -> tuple[str, str]:
        key = value = ""
        try:
            for number, wire, v, _, _ in fields(msg):
                if wire == 2 and number in (1, 2):
                    s = bytes(v).decode("utf-8")
                    key, value = (s, value) if number == 1 else (key, s)
        except (_Truncated, UnicodeDecodeError):
            raise DataError(f"{self.where}: a metadata entry is damaged; expected UTF-8 key/value pairs") from None
        return key, value

    def tensors(self):
        """``(name, values or None)`` of every floating-point tensor the graph stores (initialisers, constant
        node attributes, sparse values, those of subgraphs); values a float64 array (None for a non-float
        tensor). :class:`DataError` for a tensor stored outside the file."""
        if self.graph is None:
            raise DataError(f"{self.where}: the model holds no graph; expected a file written by export_onnx")
        try:
            yield from self._graph_tensors(self.graph, 0)
        except _Truncated:
            raise DataError(f"{self.where}: not an ONNX model (a graph message is cut or damaged)") from None

    def _graph_tensors(self, graph: memoryview, depth: int):
        if depth > MAX_GRAPH_DEPTH:
            raise DataError(f"{self.where}: subgraphs nested deeper than {MAX_GRAPH_DEPTH}; expected a file written "
                            "by export_onnx")
        for number, wire, value, _, _ in fields(graph):
            if wire != 2:
                continue
            if number == _GRAPH_INITIALIZER:
                yield self._tensor(value)
            elif number == _GRAPH_SPARSE_INITIALIZER:
                yield from self._sparse(value)
            elif number == _GRAPH_NODE:
                for n2, w2, attr, _, _ in fields(value):
                    if n2 == _NODE_ATTRIBUTE and w2 == 2:
                        yield from self._attribute_tensors(attr, depth)

    def _attribute_tensors(self, attr: memoryview, depth: int):
        for number, wire, value, _, _ in fields(attr):
            if wire != 2:
                continue
            if number in (_ATTR_T, _ATTR_TENSORS):
                yield self._tensor(value)
            elif number in (_ATTR_SPARSE_T, _ATTR_SPARSE_TS):
                yield from self._sparse(value)
            elif number in (_ATTR_G, _ATTR_GRAPHS):
                yield from self._graph_tensors(value, depth + 1)

    def _sparse(self, msg: memoryview):
        for number, wire, value, _, _ in fields(msg):
            if number == _SPARSE_VALUES and wire == 2:
                yield self._tensor(value)

    def _tensor(self, msg: memoryview) -> tuple[str, np.ndarray | None]:
        name, dtype, raw, external = "", 0, None, False
        floats, doubles, int32s = [], [], []
        for number, wire, value, _, _ in fields(msg):
            if number == _T_NAME and wire == 2:
                name = bytes(value).decode("utf-8", "replace")
            elif number == _T_DATA_TYPE and wire == 0:
                dtype = value
            elif number == _T_RAW and wire == 2:
                raw = bytes(value)
            elif number == _T_FLOAT_DATA:
                floats.append(np.frombuffer(bytes(value), "<f4") if wire == 2
                              else np.array([value], "<u4").view("<f4"))
            elif number == _T_DOUBLE_DATA:
                doubles.append(np.frombuffer(bytes(value), "<f8") if wire == 2
                               else np.array([value], "<u8").view("<f8"))
            elif number == _T_INT32_DATA:
                if wire == 2:
                    vals, sub, j = [], value, 0
                    while j < len(sub):
                        v, j = _varint(sub, j)
                        vals.append(v)
                    int32s.append(np.array(vals, dtype=np.uint64))
                else:
                    int32s.append(np.array([value], dtype=np.uint64))
            elif number == _T_EXTERNAL_DATA or (number == _T_DATA_LOCATION and wire == 0 and value == 1):
                external = True
        if external:
            raise DataError(f"{self.where}: tensor {name!r} is stored outside the file (external data); expected "
                            "every weight inside the .onnx file written by export_onnx")
        if dtype not in (_FLOAT, _FLOAT16, _DOUBLE, _BFLOAT16):
            return name, None
        if raw is not None:
            if dtype == _BFLOAT16:
                vals = (np.frombuffer(raw[:len(raw) // 2 * 2], "<u2").astype(np.uint32) << 16).view(np.float32)
            else:
                code = {_FLOAT: "<f4", _FLOAT16: "<f2", _DOUBLE: "<f8"}[dtype]
                size = np.dtype(code).itemsize
                vals = np.frombuffer(raw[:len(raw) // size * size], code)
        elif dtype == _FLOAT:
            vals = np.concatenate(floats) if floats else np.zeros(0)
        elif dtype == _DOUBLE:
            vals = np.concatenate(doubles) if doubles else np.zeros(0)
        else:  # float16 and bfloat16 without raw data: their bit patterns in int32_data
            bits = (np.concatenate(int32s) if int32s else np.zeros(0, np.uint64)).astype(np.uint16)
            vals = bits.view(np.float16) if dtype == _FLOAT16 else (bits.astype(np.uint32) << 16).view(np.float32)
        return name, np.asarray(vals, dtype=np.float64)


def content_digest(data: bytes, checksum_key: str, where: str = "model") -> str:
    """The sha256 (hex) of an ONNX file's bytes described in the module docstring."""
    return OnnxFile(data, where, checksum_key).digest
