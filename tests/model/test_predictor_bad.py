"""Issue 12 cases 5 and 11 (model): a damaged model.pt or absurd inputs are refused in one line, never predicted on.

``Predictor.load`` verifies the stored sha256 and refuses NaN/inf weights, missing/unexpected entries and
wrong weight shapes; ``predict`` refuses inputs far outside the training ranges and a wrong-length onset knee.
"""

from __future__ import annotations

import logging
import zipfile

import numpy as np
import pytest
import torch
from model_toy import toy_dataset

from obstacle_phase.errors import DataError
from obstacle_phase.model import genome as G
from obstacle_phase.model.checks import INPUT_RANGE_MARGIN, allowed_range, input_ranges_of
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import from_dataset
from obstacle_phase.model.predictor import Predictor, model_checksum
from obstacle_phase.model.train import train_network

MC = ModelConfig()
DENSE = G.Genome((G.LayerGene("dense", 16, "tanh", 0.0),), 1)


@pytest.fixture(scope="module")
def trials():
    return from_dataset(toy_dataset(24, seed=5), "train")


@pytest.fixture(scope="module")
def predictor(trials):
    res = train_network(DENSE, trials, MC, TrainConfig(max_epochs=3, patience_epochs=2), torch_seed=0, split_seed=0)
    return Predictor(res.net, MC, {"seed": 0},
                     input_ranges=input_ranges_of(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm))


@pytest.fixture
def saved(predictor, tmp_path):
    p = tmp_path / "model.pt"
    predictor.save(p)
    return p


def _refused(path, expected):
    with pytest.raises(DataError) as exc:
        Predictor.load(path)
    msg = str(exc.value)
    assert msg.startswith(f"{path}: ") and expected in msg and "\n" not in msg, msg
    return msg


def _rewrite(path, edit, rehash: bool):
    body = torch.load(path, weights_only=True)
    edit(body)
    if rehash:
        body["sha256"] = model_checksum(body)
    torch.save(body, path)


def test_saved_model_round_trips_with_checksum_and_ranges(predictor, saved, trials):
    q = Predictor.load(saved)
    assert q.input_ranges == predictor.input_ranges
    a, b = predictor.predict(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm), \
        q.predict(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_two_saves_of_one_model_are_the_same_bytes_whatever_the_file_name(predictor, tmp_path):
    """torch names a zip archive's folder after the file written; saving through a buffer keeps the name out,
    so a rerun's model.pt (written under a temporary name with a process id) equals the first run's."""
    a, b = tmp_path / "model.tmp123" / "model.pt", tmp_path / "other.tmp456.pt"
    predictor.save(a)
    predictor.save(b)
    assert a.read_bytes() == b.read_bytes()


# ----------------------------------------------------------------------------------- 5: the weights
def test_case5_nan_weights_are_refused_even_with_a_valid_checksum(saved):
    def nan(body):
        name = next(k for k, v in body["state_dict"].items() if v.is_floating_point() and v.numel() > 4)
        body["state_dict"][name].view(-1)[3] = float("nan")

    _rewrite(saved, nan, rehash=True)
    _refused(saved, "holds NaN/inf weights; expected finite weights")


def test_case5_a_changed_weight_fails_the_checksum(saved):
    def nudge(body):
        name = next(k for k, v in body["state_dict"].items() if v.is_floating_point() and v.numel() > 4)
        body["state_dict"][name].view(-1)[2] += 1e-3

    _rewrite(saved, nudge, rehash=False)
    _refused(saved, "entry sha256: does not match the file's contents (a changed byte)")


def test_case5_a_flipped_byte_inside_a_weight_tensor_on_disk_is_refused(saved):
    with zipfile.ZipFile(saved) as zf:
        infos = [i for i in zf.infolist() if "/data/" in i.filename and i.file_size >= 64]
        info = max(infos, key=lambda i: i.file_size)
    raw = bytearray(saved.read_bytes())
    # local file header: 30 bytes + name + extra field, then the (stored, uncompressed) tensor bytes
    name_len = int.from_bytes(raw[info.header_offset + 26: info.header_offset + 28], "little")
    extra_len = int.from_bytes(raw[info.header_offset + 28: info.header_offset + 30], "little")
    at = info.header_offset + 30 + name_len + extra_len + 17
    raw[at] ^= 0x10
    saved.write_bytes(bytes(raw))
    with pytest.raises(DataError) as exc:
        Predictor.load(saved)
    msg = str(exc.value)
    assert msg.startswith(f"{saved}: ") and "\n" not in msg
    # torch does not check the zip CRC of a record it maps; the stored checksum catches it
    assert "sha256: does not match" in msg, msg


# ------------------------------------------------------------------ 11: the file's structure
def test_case11_zero_byte_model_is_one_line(tmp_path):
    p = tmp_path / "model.pt"
    p.write_bytes(b"")
    _refused(p, "not a saved predictor (")


@pytest.mark.parametrize("entry", ["shapes", "state_dict", "genome", "sha256"])
def test_case11_model_missing_an_entry_is_one_line(saved, entry):
    _rewrite(saved, lambda body: body.pop(entry), rehash=False)
    _refused(saved, f"entries: expected ['format', 'genome', 'model_config', 'shapes', 'meta', 'state_dict', "
                    f"'input_ranges', 'sha256'], missing ['{entry}']")


def test_case11_unexpected_entry_is_one_line(saved):
    _rewrite(saved, lambda body: body.update(extra=1), rehash=False)
    _refused(saved, "unexpected ['extra']")


def test_case11_wrong_weight_shapes_are_one_line(saved):
    def shrink(body):
        body["shapes"]["out_length"] = body["shapes"]["out_length"] // 2

    _rewrite(saved, shrink, rehash=True)
    _refused(saved, "entry state_dict: expected the weights of the stored genome's network (RuntimeError: ")


def test_case11_a_folder_is_one_line(tmp_path):
    _refused(tmp_path, "file: is a folder")


def test_older_file_without_checksum_loads_unverified_with_a_warning(predictor, saved, trials, caplog):
    def old(body):
        body.pop("sha256")
        body.pop("input_ranges")

    _rewrite(saved, old, rehash=False)
    with caplog.at_level(logging.WARNING, logger="obstacle_phase.model.predictor"):
        q = Predictor.load(saved)
    assert "no checksum (saved before checksums were stored): loaded unverified" in caplog.text
    assert q.input_ranges is None
    np.testing.assert_array_equal(q.predict(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm)[0],
                                  predictor.predict(trials.ankle_height_mm, trials.pre_thigh_deg,
                                                    trials.leg_length_mm)[0])


# --------------------------------------------------------------------------------- 5: the inputs
@pytest.mark.parametrize("which, value", [("ankle_height_mm", 1e30), ("pre_thigh_deg", -1e30),
                                          ("leg_length_mm", 8900.0), ("leg_length_mm", 89.0)])
def test_case5_inputs_far_outside_the_training_ranges_are_refused(predictor, trials, which, value):
    args = {"ankle_height_mm": trials.ankle_height_mm[0].copy(), "pre_thigh_deg": trials.pre_thigh_deg[0].copy(),
            "leg_length_mm": float(trials.leg_length_mm[0])}
    if which == "leg_length_mm":
        args[which] = value
    else:
        args[which][5] = value
    with pytest.raises(DataError) as exc:
        predictor.predict(**args)
    msg = str(exc.value)
    assert msg.startswith(f"predict: {which} = ") and "is outside the accepted range" in msg and "\n" not in msg
    assert f"widened by {INPUT_RANGE_MARGIN:.0%} of its span" in msg


def test_case5_inputs_just_inside_the_margin_are_accepted(predictor, trials):
    lo, hi = allowed_range(*predictor.input_ranges["ankle_height_mm"])
    a = trials.ankle_height_mm[0].copy()
    a[5] = hi - 1e-3 * (hi - lo)
    th, kn = predictor.predict(a, trials.pre_thigh_deg[0], trials.leg_length_mm[0])
    assert np.all(np.isfinite(th)) and np.all(np.isfinite(kn))


@pytest.mark.parametrize("onset", [np.array([10.0, 12.0]), np.zeros((3, 1))])
def test_case11_wrong_length_onset_knee_is_one_line(predictor, trials, onset):
    with pytest.raises(DataError, match=r"^predict: onset_knee_deg: expected a scalar or shape \(3,\)"):
        predictor.predict(trials.ankle_height_mm[:3], trials.pre_thigh_deg[:3], trials.leg_length_mm[:3],
                          onset_knee_deg=onset)


def test_case5_references_outside_physical_ranges_are_refused_at_construction(predictor, trials):
    from obstacle_phase.phase.baselines import (
        PhasePortraitEstimator,
        PiecewiseLinearEstimator,
        TimeBasedEstimator,
    )
    from obstacle_phase.phase.config import PhaseConfig
    from obstacle_phase.phase.estimator import PhaseEstimator
    from obstacle_phase.phase.tracker import ProgressTracker

    th, kn = predictor.predict(trials.ankle_height_mm[0], trials.pre_thigh_deg[0], trials.leg_length_mm[0])
    huge = th * 1e29  # what 1e30 inputs used to give
    cfg = PhaseConfig()
    for make in (lambda t, k: PhaseEstimator(reference_thigh_deg=t, reference_knee_deg=k, config=cfg),
                 lambda t, k: PiecewiseLinearEstimator(reference_thigh_deg=t, reference_knee_deg=k,
                                                       config=cfg),
                 lambda t, k: PhasePortraitEstimator(reference_thigh_deg=t, reference_knee_deg=k,
                                                     mean_swing_duration_s=0.9, config=cfg),
                 lambda t, k: ProgressTracker(reference_thigh_deg=t, reference_knee_deg=k, config=cfg)):
        with pytest.raises(DataError, match=r"^reference_thigh_deg: expected degrees in \[-90, 150\] \(phase\."
                                            r"reference_thigh_min_deg/max_deg\), got values from "):
            make(huge, kn)
        make(th, kn)  # the predictor's own trajectories are accepted
    for make in (lambda t, k: PhaseEstimator(reference_thigh_deg=t, reference_knee_deg=k, config=cfg),
                 lambda t, k: TimeBasedEstimator(reference_knee_deg=k, mean_swing_duration_s=0.9, config=cfg),
                 lambda t, k: ProgressTracker(reference_thigh_deg=t, reference_knee_deg=k, config=cfg)):
        with pytest.raises(DataError, match=r"^reference_knee_deg: expected degrees in \[-20, 160\]"):
            make(th, kn + 400.0)
