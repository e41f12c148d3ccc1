"""Train -> predict -> evaluate -> figures on a toy dataset, and the angle metrics of METHOD section 7."""

import numpy as np
import pandas as pd
import pytest
from model_toy import toy_dataset

from obstacle_phase.config import PaperConfig, PlotConfig
from obstacle_phase.model import genome as G
from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.predictor import Predictor
from obstacle_phase.model.stages import (
    angle_accuracy,
    predict_test,
    read_predictions,
    train_final,
    trajectory_metrics,
    trials_of,
    write_predictions,
)

MC = ModelConfig()
GENOME = G.Genome((G.LayerGene("conv", 16, "gelu", 0.0), G.LayerGene("dense", 16, "tanh", 0.0)), 2)


def test_metrics_of_a_perfect_and_an_offset_prediction():
    true = np.stack([np.sin(np.linspace(0, np.pi, 50)) * 40.0, np.linspace(0, 20, 50)])
    m = trajectory_metrics(true, true)
    assert m["rmse_deg"] == 0 and m["nrmse_pct"] == 0 and m["r"] == pytest.approx(1.0)
    m = trajectory_metrics(true + 2.0, true)  # an offset: RMSE 2 deg, r still 1
    assert m["rmse_deg"] == pytest.approx(2.0)
    assert m["nrmse_pct"] == pytest.approx(np.mean([200.0 / 40.0, 200.0 / 20.0]), rel=1e-3)
    assert m["r"] == pytest.approx(1.0) and m["r2"] == pytest.approx(1.0)
    m = trajectory_metrics(-true, true)
    assert m["r"] == pytest.approx(-1.0) and m["r2"] == pytest.approx(1.0)


@pytest.fixture(scope="module")
def predictions(tmp_path_factory):
    ds = toy_dataset(24, seed=4)
    train = trials_of(ds, "train", "toy")
    test = trials_of(ds, "test", "toy")
    tc = TrainConfig(max_epochs=150, patience_epochs=20, learning_rate=3e-3)
    folder = tmp_path_factory.mktemp("models")
    preds = []
    for s in (0, 1):
        p = train_final(train, GENOME, MC, tc, seed=0, model_seed=s)
        p.save(folder / f"seed{s}.pt")
        preds.append(Predictor.load(folder / f"seed{s}.pt"))
    arrays = predict_test(test, preds, [0, 1])
    write_predictions(folder / "predictions.npz", arrays)
    return read_predictions(folder / "predictions.npz"), test, preds


def test_predictions_hold_every_seed_and_the_test_trials_only(predictions):
    pred, test, preds = predictions
    assert pred["thigh_pred_deg"].shape == (2, len(test), test.thigh_deg.shape[1])
    assert pred["trial_id"].tolist() == test.trial_id.tolist()
    assert not set(test.trial_id) & set(preds[0].meta["train_trials"] + preds[0].meta["val_trials"])
    assert preds[0].meta["val_trials"] != preds[1].meta["val_trials"]  # each seed draws its own split
    assert not np.array_equal(pred["thigh_pred_deg"][0], pred["thigh_pred_deg"][1])
    assert np.allclose(pred["knee_pred_deg"][:, :, 0], test.onset_knee_deg)  # locally adjusted at onset


def test_angle_table_reports_mean_and_spread_beside_the_paper(predictions):
    pred, _, _ = predictions
    table, per_seed = angle_accuracy(pred, PaperConfig())
    assert table.joint.tolist() == ["knee", "thigh"]
    knee = table.set_index("joint").loc["knee"]
    assert knee.paper_nrmse_pct == 6.78 and knee.paper_r == 0.985 and knee.n_seeds == 2
    ps = per_seed[per_seed.joint == "knee"].nrmse_pct
    assert knee.nrmse_pct_mean == pytest.approx(ps.mean()) and knee.nrmse_pct_sd == pytest.approx(ps.std(ddof=1))
    assert 0 < knee.nrmse_pct_mean < 25 and knee.r_mean > 0.9  # toy trajectories are learnable


def test_angle_table_puts_the_training_mean_trajectory_beside_the_network(predictions):
    from obstacle_phase.errors import DataError
    from obstacle_phase.model.stages import trajectory_metrics

    pred, _, _ = predictions
    mean = {"thigh": pred["thigh_true_deg"].mean(axis=0), "knee": pred["knee_true_deg"].mean(axis=0)}
    table, _ = angle_accuracy(pred, PaperConfig(), mean)
    knee = table.set_index("joint").loc["knee"]
    m = trajectory_metrics(np.broadcast_to(mean["knee"], pred["knee_true_deg"].shape), pred["knee_true_deg"])
    assert knee.mean_nrmse_pct == pytest.approx(m["nrmse_pct"]) and knee.mean_r == pytest.approx(m["r"])
    assert knee.true_peak_sd_deg == pytest.approx(np.std(pred["knee_true_deg"].max(axis=1), ddof=1))
    assert knee.pred_peak_sd_deg == pytest.approx(np.mean([np.std(p.max(axis=1), ddof=1)
                                                           for p in pred["knee_pred_deg"]]))
    with pytest.raises(DataError, match="training-mean thigh trajectory"):
        angle_accuracy(pred, PaperConfig(), {"thigh": mean["thigh"][:-1], "knee": mean["knee"]})


def test_fig5_and_ga_history_are_drawn(predictions, tmp_path):
    from obstacle_phase.figures.fig5 import plot_fig5
    from obstacle_phase.figures.ga_history import plot_ga_history

    pred, _, _ = predictions
    cap = plot_fig5(pred, PlotConfig(), png=tmp_path / "f5.png", pdf=tmp_path / "f5.pdf")
    assert "Fig. 5" in cap and (tmp_path / "f5.png").stat().st_size > 10_000 and (tmp_path / "f5.pdf").exists()
    hist = pd.DataFrame({"generation": [0, 0, 1, 1], "fitness": [3.0, 5.0, 2.0, 4.0],
                         "progress_rmse_pct": [1.0, 2, 1, 2], "angle_rmse_deg": [1.5, 2, 0.8, 1],
                         "inference_cost_ms": [0.5, 1, 0.2, 1]})
    cap = plot_ga_history(hist, PlotConfig(), png=tmp_path / "g.png")
    assert "GA history" in cap and (tmp_path / "g.png").stat().st_size > 10_000
