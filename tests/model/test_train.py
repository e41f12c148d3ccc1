"""Training (early stopping, validation split, normalisation), the knee adjustment and the predictor."""

import subprocess
import sys

import numpy as np
import pytest
import torch
from model_toy import toy_dataset

from obstacle_phase.errors import DataError
from obstacle_phase.model import genome as G
from obstacle_phase.model.adjust import adjust_knee, blend_weights
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import from_dataset, validation_split
from obstacle_phase.model.predictor import Predictor
from obstacle_phase.model.train import predict_arrays, train_network

MC = ModelConfig()
DENSE = G.Genome((G.LayerGene("dense", 32, "tanh", 0.0),), 1)


@pytest.fixture(scope="module")
def trials():
    return from_dataset(toy_dataset(32, seed=3), "train")


def _val_loss(net, va):
    a, p, l = (torch.as_tensor(x, dtype=torch.float32) for x in (va.ankle_height_mm, va.pre_thigh_deg,
                                                                    va.leg_length_mm))
    y = net.normalise_targets(torch.as_tensor(va.thigh_deg, dtype=torch.float32),
                              torch.as_tensor(va.knee_deg, dtype=torch.float32))
    with torch.no_grad():
        return float(torch.mean((net.forward_normalised(a, p, l) - y) ** 2))


def test_validation_split_is_seeded_35_percent_and_disjoint():
    tr, va = validation_split(40, 0.35, 7)
    _tr2, va2 = validation_split(40, 0.35, 7)
    _, va3 = validation_split(40, 0.35, 8)
    assert len(va) == 14 and len(tr) == 26 and not set(tr) & set(va) and set(tr) | set(va) == set(range(40))
    assert np.array_equal(va, va2) and not np.array_equal(va, va3)


def test_dataset_too_small_to_split_is_a_data_error():
    with pytest.raises(DataError, match="too few to split"):
        validation_split(1, 0.35, 0)


def test_early_stopping_returns_the_lowest_validation_loss_weights_not_the_last(trials):
    # a high learning rate on a wide network overfits a few trials: validation loss turns up, training goes on
    # for `patience` more epochs, and the weights handed back must be those of the best epoch
    tc = TrainConfig(max_epochs=400, patience_epochs=15, learning_rate=1e-2)
    g = G.Genome((G.LayerGene("dense", 64, "relu", 0.0), G.LayerGene("dense", 64, "relu", 0.0)), 2)
    res = train_network(g, trials, MC, tc, torch_seed=1, split_seed=0)
    hist = np.asarray(res.val_loss_history)
    assert res.epochs_run == len(hist) < tc.max_epochs  # stopped early
    assert res.best_epoch == int(np.argmin(hist)) == res.epochs_run - 1 - tc.patience_epochs
    assert hist[-1] > hist.min() * 1.001  # the last weights are measurably worse
    va = trials.take(res.val_idx)
    assert _val_loss(res.net, va) == pytest.approx(hist.min(), rel=1e-6)


def test_normalisation_uses_the_trials_trained_on_only(trials):
    tc = TrainConfig(max_epochs=2, patience_epochs=1)
    res = train_network(DENSE, trials, MC, tc, torch_seed=0, split_seed=0)
    tr = trials.take(res.train_idx)
    st = res.net.in_stats.numpy()
    assert st[0] == pytest.approx(tr.ankle_height_mm.mean(), rel=1e-5)
    assert np.allclose(res.net.out_mean.numpy()[0], tr.thigh_deg.mean(axis=0), atol=1e-4)
    # corrupting the validation trials' values must not move the statistics
    bad = trials.take(np.arange(len(trials)))
    bad.ankle_height_mm[res.val_idx] += 1000.0
    res2 = train_network(DENSE, bad, MC, tc, torch_seed=0, split_seed=0)
    assert np.array_equal(res2.net.in_stats.numpy(), st)


def test_training_is_reproducible_and_learns_better_than_the_mean_trajectory(trials):
    test = from_dataset(toy_dataset(32, seed=3), "test")
    tc = TrainConfig(max_epochs=300, patience_epochs=30, learning_rate=3e-3)
    a = train_network(DENSE, trials, MC, tc, torch_seed=5, split_seed=0)
    b = train_network(DENSE, trials, MC, tc, torch_seed=5, split_seed=0)
    th_a, _kn_a = predict_arrays(a.net, test)
    th_b, _ = predict_arrays(b.net, test)
    assert np.array_equal(th_a, th_b)
    mean_rmse = np.sqrt(np.mean((trials.thigh_deg.mean(axis=0) - test.thigh_deg) ** 2))
    assert np.sqrt(np.mean((th_a - test.thigh_deg) ** 2)) < 0.6 * mean_rmse


def test_nan_in_an_input_window_is_a_data_error_naming_the_field():
    ds = toy_dataset(16)
    ds.pre_thigh_deg[2, 5] = np.nan
    with pytest.raises(DataError, match="pre_thigh_deg holds a non-finite value"):
        from_dataset(ds, "train")


def test_knee_adjustment_starts_on_the_measured_knee_and_leaves_the_rest():
    knee = np.tile(np.linspace(10.0, 60.0, 100), (2, 1))
    onset = np.array([14.0, 7.0])
    adj = adjust_knee(knee, onset, 0.3)
    assert np.allclose(adj[:, 0], onset)
    assert np.array_equal(adj[:, 31:], knee[:, 31:])  # beyond 30 % of the swing the prediction is untouched
    w = blend_weights(100, 0.3)
    assert np.all(np.diff(w) <= 0) and np.max(np.abs(np.diff(w))) < 0.06  # decays smoothly, no step


def test_predictor_round_trips_and_predicts_one_crossing_or_a_batch(trials, tmp_path):
    res = train_network(DENSE, trials, MC, TrainConfig(max_epochs=20, patience_epochs=5), torch_seed=0,
                        split_seed=0)
    p = Predictor(res.net, MC, {"seed": 0})
    p.save(tmp_path / "model.pt")
    q = Predictor.load(tmp_path / "model.pt")
    th, _kn = q.predict(trials.ankle_height_mm, trials.pre_thigh_deg, trials.leg_length_mm)
    th0, _kn0 = predict_arrays(res.net, trials)
    assert np.allclose(th, th0, atol=1e-5) and th.shape == trials.thigh_deg.shape
    th1, kn1 = q.predict(trials.ankle_height_mm[1], trials.pre_thigh_deg[1], trials.leg_length_mm[1],
                         onset_knee_deg=trials.onset_knee_deg[1])
    assert th1.shape == (trials.thigh_deg.shape[1],) and np.allclose(th1, th[1], atol=1e-5)
    assert kn1[0] == pytest.approx(trials.onset_knee_deg[1])
    bad = trials.ankle_height_mm[1].copy()
    bad[3] = np.nan
    with pytest.raises(DataError, match="ankle_height_mm"):
        q.predict(bad, trials.pre_thigh_deg[1], trials.leg_length_mm[1])


def test_predictor_does_not_import_training_code():
    code = ("import sys, obstacle_phase.model.predictor; "
            "bad = [m for m in ('obstacle_phase.model.train', 'obstacle_phase.search', 'hydra', 'snakemake') "
            "if m in sys.modules]; assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_a_file_that_is_not_a_saved_predictor_is_a_one_line_data_error(tmp_path):
    bad = tmp_path / "model.pt"
    bad.write_bytes(b"not a torch file\n" * 10)
    with pytest.raises(DataError, match="model.pt: not a saved predictor") as exc:
        Predictor.load(bad)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("override, field", [("model.widths=[8,15]", "model.widths"),
                                             ("model.conv_kernel=4", "model.conv_kernel"),
                                             ("train.val_fraction=1.0", "train.val_fraction"),
                                             ("ga.elites=20", "ga.elites")])
def test_bad_model_train_or_ga_config_fails_at_compose_time_naming_the_field(override, field):
    from obstacle_phase.config import ConfigError, compose_config

    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        compose_config([override])
