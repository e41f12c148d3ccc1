"""Training of one genome's network (METHOD section 4).

Adam on the MSE of the normalised thigh and knee trajectories (both joints weigh the same), full batch by
default (a few dozen trials: one step per epoch is the fastest on a CPU); a seeded 35 % of the training trials
is held out for validation; training stops after ``patience_epochs`` epochs without a validation improvement and
returns the weights of the lowest validation loss, not the last ones. Normalisation statistics come from the
trials trained on only.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import torch

from obstacle_phase.model.config import ModelConfig, TrainConfig
from obstacle_phase.model.data import Dataset, validation_split
from obstacle_phase.model.genome import Genome
from obstacle_phase.model.network import Normalisation, PredictionNet, Shapes, build_network


@dataclass
class TrainResult:
    net: PredictionNet
    best_epoch: int
    best_val_loss: float
    epochs_run: int
    train_idx: np.ndarray
    val_idx: np.ndarray
    val_loss_history: list[float] = field(default_factory=list)


def _tensors(a: Dataset) -> tuple[torch.Tensor, ...]:
    f = torch.float32
    return (torch.as_tensor(a.ankle_height_mm, dtype=f), torch.as_tensor(a.pre_thigh_deg, dtype=f),
            torch.as_tensor(a.leg_length_mm, dtype=f), torch.as_tensor(a.thigh_deg, dtype=f),
            torch.as_tensor(a.knee_deg, dtype=f))


def shapes_of(a: Dataset) -> Shapes:
    return Shapes(int(a.ankle_height_mm.shape[1]), int(a.pre_thigh_deg.shape[1]), int(a.thigh_deg.shape[1]))


def train_network(genome: Genome, trials: Dataset, model_cfg: ModelConfig, train_cfg: TrainConfig,
                  torch_seed: int, split_seed: int, split_keys: tuple = ()) -> TrainResult:
    """Train ``genome`` on ``trials`` (the training split); validation drawn with ``(split_seed, *split_keys)``.

    ``torch_seed`` seeds weight initialisation, dropout and mini-batch order. Returns the lowest-validation-loss
    weights (in eval mode).
    """
    tr_idx, va_idx = validation_split(len(trials), train_cfg.val_fraction, split_seed, *split_keys)
    tr, va = trials.take(tr_idx), trials.take(va_idx)
    norm = Normalisation.from_training(tr.ankle_height_mm, tr.pre_thigh_deg, tr.leg_length_mm, tr.thigh_deg,
                                       tr.knee_deg)
    torch.manual_seed(torch_seed)
    gen = torch.Generator().manual_seed(torch_seed)
    net = build_network(genome, model_cfg, shapes_of(trials), norm)
    a_tr, p_tr, l_tr, th_tr, kn_tr = _tensors(tr)
    a_va, p_va, l_va, th_va, kn_va = _tensors(va)
    with torch.no_grad():
        y_tr = net.normalise_targets(th_tr, kn_tr)
        y_va = net.normalise_targets(th_va, kn_va)
    opt = torch.optim.Adam(net.parameters(), lr=train_cfg.learning_rate)
    n = len(tr)
    bs = n if train_cfg.batch_size <= 0 else min(train_cfg.batch_size, n)
    best_loss, best_epoch, since = float("inf"), -1, 0
    best_state = copy.deepcopy(net.state_dict())
    history: list[float] = []
    epoch = 0
    for epoch in range(train_cfg.max_epochs):
        net.train()
        order = torch.randperm(n, generator=gen) if bs < n else None
        for start in range(0, n, bs):
            idx = order[start:start + bs] if order is not None else slice(None)
            opt.zero_grad(set_to_none=True)
            loss = torch.mean((net.forward_normalised(a_tr[idx], p_tr[idx], l_tr[idx]) - y_tr[idx]) ** 2)
            loss.backward()
            opt.step()
        net.eval()
        with torch.no_grad():
            vl = float(torch.mean((net.forward_normalised(a_va, p_va, l_va) - y_va) ** 2))
        history.append(vl)
        if vl < best_loss:
            best_loss, best_epoch, since = vl, epoch, 0
            best_state = {k: v.detach().clone() for k, v in net.state_dict().items()}
        else:
            since += 1
            if since >= train_cfg.patience_epochs:
                break
    net.load_state_dict(best_state)
    net.eval()
    return TrainResult(net, best_epoch, best_loss, epoch + 1, tr_idx, va_idx, history)


def predict_arrays(net: PredictionNet, trials: Dataset) -> tuple[np.ndarray, np.ndarray]:
    """(thigh_deg (N, L), knee_deg (N, L)) raw network predictions for ``trials`` (no knee adjustment)."""
    a, p, l, _, _ = _tensors(trials)
    net.eval()
    with torch.no_grad():
        y = net(a, p, l).numpy().astype(float)
    return y[:, 0], y[:, 1]
