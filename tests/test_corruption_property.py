"""Issue 12, property: a damaged file is refused cleanly or read as what is intact, never silently different.

Every fixture format goes through its reader after a random truncation or a random single-byte replacement
(hypothesis, ``derandomize=True`` so CI draws the same cases every run, ``max_examples`` bounded so the suite
stays fast). The outcome must be one of:

- a refusal: a project error (``RecordingError``/``DataError``/``ConfigError``), one line, naming the file;
  anything else (IndexError, a library's own exception, a RuntimeWarning) fails the test;
- a result identical to the undamaged file's for the part that was intact:

  - truncation: every per-frame array equals the original's first rows (text formats without a frame count:
    Xsens, Awinda, BIDS; cut exactly at a line break) and every other value is unchanged;
  - a byte replaced inside data row r of a text format (or frame r of a .c3d's point block): everything but
    row r equals the original (an Xsens export without orientation may also change the AHRS estimate, which
    integrates every sample). A digit replaced by another digit is a different number no reader can tell
    from a true one: what the property rules out is damage that spreads beyond its cell;
  - a byte replaced in a header (rate, units, labels) may change what that header governs (times, scale,
    which column a marker is), not the shapes;
  - ``.mcap`` (CRC-checked chunks) and ``model.pt`` (sha256 of every entry): nothing may differ at all.
"""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

TESTS = Path(__file__).resolve().parent

from obstacle_phase.errors import ConfigError, DataError, RecordingError

FIXTURES = TESTS / "fixtures"
PROJECT_ERRORS = (RecordingError, DataError, ConfigError)
MAX_EXAMPLES = 40
SETTINGS = settings(max_examples=MAX_EXAMPLES, derandomize=True, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


# ------------------------------------------------------------------------------------------- the formats
class Format:
    """One fixture format: how to make the file, read it, and map a byte position to a data row."""

    #: per-frame arrays may be a prefix of the original's after a truncation (no frame count in the file)
    prefix_ok = False
    #: keys that may differ anywhere when one data row is damaged (estimates integrating every sample)
    global_keys: tuple[str, ...] = ()
    #: binary formats with a checksum: any accepted result must equal the original entirely
    checked = False

    def make(self, folder: Path) -> Path:
        raise NotImplementedError

    def read(self, path: Path) -> dict:
        raise NotImplementedError

    def data_row(self, data: bytes, pos: int) -> int | None:
        """Index of the data row (frame) byte ``pos`` lies in, None in a header."""
        return None


def _text_rows(data: bytes, pos: int, first_data_line: int, skip_blank: bool = True) -> int | None:
    line = data[:pos].count(b"\n")
    if line < first_data_line:
        return None
    lines = data.split(b"\n")
    return sum(1 for ln in lines[first_data_line:line] if ln.strip() or not skip_blank)


class Trc(Format):
    def __init__(self, name):
        self.name = name

    def make(self, folder):
        return Path(shutil.copy(FIXTURES / self.name, folder / self.name))

    def read(self, path):
        from obstacle_phase.io.trc import read_trc

        d = read_trc(path)
        return {"t_s": d.markers.t_s, "xyz_mm": d.markers.xyz_mm, "scalars": (d.rate_hz, d.vertical_axis)}

    def data_row(self, data, pos):
        first = 5 + (data.split(b"\n")[5].strip() == b"")
        return _text_rows(data, pos, first)


class Xsens(Format):
    prefix_ok = True

    def __init__(self, name, ahrs=False):
        self.name = name
        self.global_keys = ("quat_wxyz", "free_acc_mps2") if ahrs else ()

    def make(self, folder):
        return Path(shutil.copy(FIXTURES / self.name, folder / self.name))

    def read(self, path):
        from obstacle_phase.io.xsens import read_xsens

        d = read_xsens(path)
        return {"t_s": d.imu.t_s, "free_acc_mps2": d.imu.free_acc_mps2, "quat_wxyz": d.imu.quat_wxyz,
                "gyro_radps": d.imu.gyro_radps, "scalars": (d.rate_hz, d.orientation_source, d.free_acc_source)}

    def data_row(self, data, pos):
        lines = data.split(b"\n")
        head = next(i for i, ln in enumerate(lines) if ln.strip() and not ln.startswith(b"//"))
        return _text_rows(data, pos, head + 1)


class Awinda(Format):
    prefix_ok = True

    def make(self, folder):
        import dataset_writers as W

        n = 24
        counter = (65530 + np.arange(n)) % 65536
        rng = np.random.default_rng(4)
        acc = rng.normal([0.0, 0.0, 9.81], 0.05, (n, 3))
        q = rng.normal([1.0, 0.05, 0.02, 0.1], 0.01, (n, 4))
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        return W.write_awinda_txt(folder / "MT_01_00B4AB2B.txt", counter, acc, q)

    def read(self, path):
        from obstacle_phase.io.awinda import read_awinda_txt

        d = read_awinda_txt(path)
        return {"t_s": d.t_s, "packet_counter": d.packet_counter, "acc_mps2": d.acc_mps2, "quat_wxyz": d.quat_wxyz,
                "scalars": (d.rate_hz, d.device_id)}

    def data_row(self, data, pos):
        lines = data.split(b"\n")
        head = next(i for i, ln in enumerate(lines) if ln.strip() and not ln.startswith(b"//"))
        return _text_rows(data, pos, head + 1)


class Bids(Format):
    prefix_ok = True

    def make(self, folder):
        import dataset_writers as W

        rng = np.random.default_rng(5)
        channels = [(f"rightAnkle_POS_{c}", "POS", "mm", "rightAnkle", c) for c in "xyz"]
        values = rng.normal(100.0, 30.0, (20, 3))
        values[4, 1] = np.nan
        return W.write_bids_motion(folder, "sub-01_task-walk_tracksys-omc", channels, values, 100.0)

    def read(self, path):
        from obstacle_phase.io.bids import read_bids_motion

        d = read_bids_motion(path)
        return {"values": d.values, "scalars": (d.rate_hz, tuple(d.names))}

    def data_row(self, data, pos):
        return _text_rows(data, pos, 1)


class C3d(Format):
    def make(self, folder):
        from io_builders import write_walk_c3d

        self.frames, self.points = 12, 6
        return write_walk_c3d(folder / "t.c3d", self.frames, 100.0)

    def read(self, path):
        from obstacle_phase.io.c3d import read_c3d

        d = read_c3d(path)
        return {"t_s": d.markers.t_s, "xyz_mm": d.markers.xyz_mm, "scalars": (d.rate_hz, d.vertical_axis)}

    def data_row(self, data, pos):
        start = (int.from_bytes(data[16:18], "little") - 1) * 512  # header word 9: first block of the data
        frame_bytes = 16 * self.points  # float x, y, z, residual per point; no analog channels
        if start <= pos < start + self.frames * frame_bytes:
            return (pos - start) // frame_bytes
        return None


class Mcap(Format):
    checked = True

    def make(self, folder):
        from io_builders import make_recording

        from obstacle_phase.io.mcap_format import write_recording

        return write_recording(folder / "A" / "t01.mcap", make_recording(duration_s=0.2))

    def read(self, path):
        from obstacle_phase.io.mcap_format import read_recording

        r = read_recording(path)
        return {"markers": r.markers.xyz_mm, "t_m": r.markers.t_s, "t_i": r.imu.t_s, "acc": r.imu.free_acc_mps2,
                "quat": r.imu.quat_wxyz, "gyro": r.imu.gyro_radps, "scalars": (repr(r.meta), tuple(r.markers.names))}


class ModelPt(Format):
    checked = True

    def make(self, folder):
        import torch  # noqa: F401 - fail early here, not inside a hypothesis example
        from model_toy import toy_dataset

        from obstacle_phase.model import genome as G
        from obstacle_phase.model.checks import input_ranges_of
        from obstacle_phase.model.config import ModelConfig, TrainConfig
        from obstacle_phase.model.data import from_dataset
        from obstacle_phase.model.predictor import Predictor
        from obstacle_phase.model.train import train_network

        trials = from_dataset(toy_dataset(12, seed=2), "train")
        res = train_network(G.Genome((G.LayerGene("dense", 8, "tanh", 0.0),), 1), trials, ModelConfig(),
                            TrainConfig(max_epochs=2, patience_epochs=1), torch_seed=0, split_seed=0)
        ranges = input_ranges_of(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm)
        self.inputs = (trials.ankle_height_mm[:2], trials.pre_thigh_deg[:2], trials.leg_length_mm[:2])
        path = folder / "model.pt"
        Predictor(res.net, ModelConfig(), {"seed": 0}, input_ranges=ranges).save(path)
        return path

    def read(self, path):
        from obstacle_phase.model.predictor import Predictor

        th, kn = Predictor.load(path).predict(*self.inputs)
        return {"thigh": th, "knee": kn}


FORMATS = {
    "trc_cortex": Trc("cortex_tab_zup.trc"),
    "trc_opensim": Trc("opensim_comma_m_yup.trc"),
    "xsens_new": Xsens("xsens_mtmanager_new.txt"),
    "xsens_old": Xsens("xsens_mtmanager_old.csv", ahrs=True),
    "xsens_samplefine": Xsens("xsens_wxyz_samplefine.txt"),
    "awinda": Awinda(),
    "bids_motion": Bids(),
    "c3d": C3d(),
    "mcap": Mcap(),
    "model_pt": ModelPt(),
}


@pytest.fixture(scope="module")
def originals(tmp_path_factory):
    """Per format: (file bytes, path name inside a folder, its undamaged reading)."""
    out = {}
    for name, fmt in FORMATS.items():
        folder = tmp_path_factory.mktemp(name)
        path = fmt.make(folder)
        out[name] = (folder, path, path.read_bytes(), fmt.read(path))
    return out


# ---------------------------------------------------------------------------------------------- oracle
def _equal(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    return a == b


def _outcome(fmt: Format, path: Path):
    """The reading of ``path``, or the refusal's message; anything else propagates (a test failure)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            return fmt.read(path), None
        except PROJECT_ERRORS as exc:
            msg = str(exc)
            assert "\n" not in msg, f"refusal over several lines: {msg!r}"
            assert str(path.name) in msg or str(path.parent) in msg, f"refusal does not name the file: {msg!r}"
            return None, msg


def _check(fmt: Format, orig: dict, got: dict, row: int | None, truncated: bool, header: bool) -> None:
    assert set(got) == set(orig)
    for k, a in orig.items():
        b = got[k]
        if k == "scalars":
            assert header or _equal(a, b), f"{k}: {a} -> {b}"
            continue
        if fmt.checked or not isinstance(a, np.ndarray):
            assert _equal(a, b), f"{k} changed"
            continue
        if truncated:
            n = len(b)
            # only padding cut (a .c3d's last block) reads the same; a file without a frame count may lose rows
            assert _equal(a, b) or (fmt.prefix_ok and 0 < n <= len(a) and _equal(a[:n], b)), \
                f"{k}: not the original or a prefix of it"
            continue
        if header:
            assert np.asarray(b).shape == a.shape, f"{k}: shape {a.shape} -> {np.asarray(b).shape}"
            continue
        if k in fmt.global_keys:
            assert b.shape == a.shape
            continue
        assert b.shape == a.shape, f"{k}: shape {a.shape} -> {b.shape}"
        keep = np.ones(len(a), bool)
        if row is not None and row < len(a):
            keep[row] = False
        assert _equal(a[keep], b[keep]), f"{k}: values outside the damaged row {row} changed"


@pytest.mark.parametrize("name", list(FORMATS))
def test_truncation_is_refused_or_the_intact_prefix(originals, name):
    _folder, path, data, orig = originals[name]
    fmt = FORMATS[name]

    @SETTINGS
    @given(cut=st.integers(0, len(data) - 1))
    def run(cut):
        try:
            path.write_bytes(data[:cut])
            got, _msg = _outcome(fmt, path)
            if got is not None:
                _check(fmt, orig, got, None, truncated=True, header=False)
        finally:
            path.write_bytes(data)

    run()


@pytest.mark.parametrize("name", list(FORMATS))
def test_single_byte_corruption_is_refused_or_confined_to_its_row(originals, name):
    _folder, path, data, orig = originals[name]
    fmt = FORMATS[name]

    @SETTINGS
    @given(pos=st.integers(0, len(data) - 1), byte=st.integers(0, 255))
    def run(pos, byte):
        if data[pos] == byte:
            return
        damaged = bytearray(data)
        damaged[pos] = byte
        try:
            path.write_bytes(bytes(damaged))
            got, _msg = _outcome(fmt, path)
            if got is not None:
                row = fmt.data_row(data, pos)
                _check(fmt, orig, got, row, truncated=False, header=row is None)
        finally:
            path.write_bytes(data)

    run()


def test_every_fixture_reads_undamaged(originals):
    # the oracle compares against these: each must be a real reading, with frames
    for name, (_folder, _path, data, orig) in originals.items():
        assert len(data) > 100 and all(np.size(v) > 0 for k, v in orig.items() if k != "scalars"), name
        assert all(np.all(np.isfinite(v)) for k, v in orig.items() if k in ("t_s", "thigh", "t_m")), name
