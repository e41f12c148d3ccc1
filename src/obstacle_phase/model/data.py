"""The network's dataset: one container for the arrays the model trains, searches and predicts on.

:class:`Dataset` is what the ``segment`` rule writes (``results/segments/dataset.npz``, docs/ARCHITECTURE.md,
"Segments") and every model and search stage reads: the whole dataset, one split of it
(:meth:`Dataset.subset`) or some of its rows (:meth:`Dataset.take`). :func:`load_dataset` reads the file,
:func:`from_dataset` takes one split of a dataset (or of anything with its attributes: the unit tests build
small ones), both through the same checks (:meth:`Dataset.check`). NumPy only: the ONNX predictor imports this
module without pandas or torch.
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass, fields, replace
from pathlib import Path

import numpy as np

from obstacle_phase.errors import DataError
from obstacle_phase.rng import stage_rng

#: per trial (N,): labels, then numbers
PER_TRIAL = ("trial_id", "subject", "split", "leg_length_mm", "swing_duration_s", "onset_knee_deg")
#: per trial and sample (N, length)
MATRICES = ("ankle_height_mm", "pre_thigh_deg", "thigh_deg", "knee_deg")
#: the numeric arrays the network reads and is scored on
FIELDS = ("ankle_height_mm", "pre_thigh_deg", "leg_length_mm", "thigh_deg", "knee_deg", "swing_duration_s",
          "onset_knee_deg")
_LABELS = ("trial_id", "subject", "split")


@dataclass
class Dataset:
    """The network's arrays, one row per trial (N).

    ``ankle_height_mm (N, ankle_length)`` mm, ``pre_thigh_deg (N, pre_length)`` deg, ``thigh_deg``/``knee_deg``
    ``(N, out_length)`` deg over the target segment, and per trial ``trial_id``, ``subject``, ``split``
    (``"train"``/``"test"``), ``leg_length_mm``, ``swing_duration_s``, ``onset_knee_deg`` (N,).
    ``split_seed`` is the seed the split was drawn with.
    """

    trial_id: np.ndarray
    subject: np.ndarray
    split: np.ndarray
    ankle_height_mm: np.ndarray
    pre_thigh_deg: np.ndarray
    leg_length_mm: np.ndarray
    thigh_deg: np.ndarray
    knee_deg: np.ndarray
    swing_duration_s: np.ndarray
    onset_knee_deg: np.ndarray
    split_seed: int = 0

    def __len__(self) -> int:
        return len(self.trial_id)

    def take(self, idx) -> Dataset:
        """The rows ``idx`` (indices or a boolean mask), in that order."""
        idx = np.asarray(idx)
        return replace(self, **{k: getattr(self, k)[idx] for k in (*PER_TRIAL, *MATRICES)})

    def subset(self, split: str) -> Dataset:
        """The rows of one split (``"train"`` or ``"test"``)."""
        if split not in ("train", "test"):
            raise ValueError(f"split: expected 'train' or 'test', got {split!r}")
        return self.take(self.split == split)

    def check(self, where: str) -> None:
        """:class:`DataError` (one line, starting with ``where``) unless the arrays are a usable dataset.

        Every per-trial array is (N,) and every matrix (N, length), the knee as long as the thigh; the split
        labels are train/test; every number is finite (the first non-finite input is named with its index);
        every swing lasts > 0 s.
        """
        n = len(self.trial_id)
        for k in PER_TRIAL:
            if getattr(self, k).shape != (n,):
                raise DataError(f"{where}: {k} has shape {getattr(self, k).shape}; expected ({n},)")
        for k in MATRICES:
            a = getattr(self, k)
            if a.ndim != 2 or a.shape[0] != n:
                raise DataError(f"{where}: {k} has shape {a.shape}; expected ({n}, length)")
        if self.knee_deg.shape != self.thigh_deg.shape:
            raise DataError(f"{where}: knee_deg shape {self.knee_deg.shape}; expected that of thigh_deg "
                            f"{self.thigh_deg.shape}")
        bad = sorted(set(self.split.tolist()) - {"train", "test"})
        if bad:
            raise DataError(f"{where}: split has labels {bad}; expected only 'train'/'test'")
        check_inputs(self.ankle_height_mm, self.pre_thigh_deg, self.leg_length_mm, where=where)
        for k in ("thigh_deg", "knee_deg", "swing_duration_s", "onset_knee_deg"):
            if not np.all(np.isfinite(getattr(self, k))):
                raise DataError(f"{where}: {k} holds a non-finite value (NaN/inf); expected finite targets")
        if np.any(self.swing_duration_s <= 0):
            raise DataError(f"{where}: swing_duration_s holds a value <= 0; expected every swing to last > 0 s")

    def to_npz(self, path: Path | str) -> None:
        """Write ``dataset.npz`` (every array by its field name, ``split_seed`` as an int64 scalar)."""
        arrays = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "split_seed"}
        arrays["split_seed"] = np.asarray(self.split_seed, dtype=np.int64)
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "wb") as fh:  # np.savez on a path would append ".npz" to a name without it
            np.savez(fh, **arrays)


def load_dataset(path: Path | str) -> Dataset:
    """Read ``dataset.npz`` and check it (:meth:`Dataset.check`; docs/ARCHITECTURE.md).

    Raises
    ------
    FileNotFoundError
        No file at ``path``.
    DataError
        Not a readable .npz, a key missing, or the arrays fail :meth:`Dataset.check`; the message names the file.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: dataset not found")
    try:
        z = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise DataError(f"{path}: not a readable .npz file ({exc})") from None
    with z:
        missing = [k for k in (*PER_TRIAL, *MATRICES) if k not in z.files]
        if missing:
            raise DataError(f"{path}: keys {missing} missing; expected {[*PER_TRIAL, *MATRICES]}")
        d = {k: z[k] for k in (*PER_TRIAL, *MATRICES)}
        seed = int(z["split_seed"]) if "split_seed" in z.files else 0
    ds = Dataset(**d, split_seed=seed)
    ds.check(str(path))
    return ds


def check_inputs(ankle_height_mm, pre_thigh_deg, leg_length_mm, where: str = "input") -> None:
    """:class:`DataError` naming the first input window that holds NaN/inf (one line, the trial's row)."""
    for name, arr in (("ankle_height_mm", ankle_height_mm), ("pre_thigh_deg", pre_thigh_deg),
                      ("leg_length_mm", leg_length_mm)):
        a = np.asarray(arr, dtype=float)
        if not np.all(np.isfinite(a)):
            bad = np.argwhere(~np.isfinite(a))[0]
            raise DataError(f"{where}: {name} holds a non-finite value (NaN/inf) at index {tuple(int(i) for i in bad)}; "
                            "expected finite values in every input window")


def prepare_inputs(ankle_length: int, pre_length: int, ankle_height_mm, pre_thigh_deg, leg_length_mm,
                   where: str = "predict", ranges: dict | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                             bool]:
    """The inputs of one crossing or a batch as float32 ``(a (N, La), p (N, Lp), leg (N,), single)``, checked.

    Shared by every prediction backend (torch :class:`~obstacle_phase.model.predictor.Predictor`, ONNX
    :class:`~obstacle_phase.model.onnx.OnnxPredictor`), so both accept and refuse the same inputs with the same
    one-line :class:`DataError`: shapes, finite values, and with ``ranges`` (the model's training input
    ranges) values within them widened by a margin (:func:`obstacle_phase.model.checks.check_predict_inputs`).
    """
    from obstacle_phase.model.checks import check_predict_inputs

    a, p, leg, single = check_predict_inputs(ankle_height_mm, pre_thigh_deg, leg_length_mm, ankle_length,
                                             pre_length, ranges, where=where)
    return np.ascontiguousarray(a), np.ascontiguousarray(p), np.ascontiguousarray(leg), single


def finish_prediction(y: np.ndarray, onset_knee_deg, knee_adjust: bool, knee_blend_fraction: float,
                      single: bool):
    """``(thigh_deg, knee_deg)`` from a backend's (N, 2, L) output, the knee's start blended onto
    ``onset_knee_deg`` when given and ``knee_adjust`` (METHOD section 4); shared by every backend."""
    from obstacle_phase.model.adjust import adjust_knee

    y = np.asarray(y, dtype=float)
    thigh, knee = y[:, 0], y[:, 1]
    if onset_knee_deg is not None and knee_adjust:
        from obstacle_phase.model.checks import check_onset_knee

        knee = adjust_knee(knee, check_onset_knee(onset_knee_deg, knee.shape[0]), knee_blend_fraction)
    if single:
        return thigh[0], knee[0]
    return thigh, knee


def from_dataset(ds, split: str | None, where: str = "dataset") -> Dataset:
    """The trials of ``ds`` with ``ds.split == split`` (all when None) as a :class:`Dataset`.

    ``ds`` is a :class:`Dataset` or anything with its attributes (``split_seed`` optional); labels are taken as
    strings and numbers as float64, and the whole of it is checked (:meth:`Dataset.check`) before the split is
    taken.
    """
    missing = [f for f in (*PER_TRIAL, *MATRICES) if not hasattr(ds, f)]
    if missing:
        raise DataError(f"{where}: missing field(s) {missing}")
    out = Dataset(**{k: np.asarray(getattr(ds, k)).astype(str) for k in _LABELS},
                  **{k: np.asarray(getattr(ds, k), dtype=float) for k in FIELDS},
                  split_seed=int(getattr(ds, "split_seed", 0)))
    out.check(where)
    return out if split is None else out.take(out.split == split)


def validation_split(n: int, val_fraction: float, seed: int, *keys) -> tuple[np.ndarray, np.ndarray]:
    """(train_idx, val_idx): ``round(val_fraction n)`` trials (at least one) drawn for validation, seeded.

    The draw comes from ``stage_rng(seed, "train", "val_split", *keys)``, so the same keys give the same split.
    """
    n_val = max(1, round(val_fraction * n))
    if n < 2 or n - n_val < 1:
        raise DataError(f"dataset: {n} training trial(s) is too few to split off a {val_fraction:.0%} "
                        "validation set; expected at least 2 (one to train on, one to validate)")
    perm = stage_rng(seed, "train", "val_split", *keys).permutation(n)
    return np.sort(perm[n_val:]), np.sort(perm[:n_val])
