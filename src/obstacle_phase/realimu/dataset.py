"""Lead -> trail pairs -> the network's :class:`~obstacle_phase.model.data.Dataset`, split by test (subject).

Per pair (the trailing leg plays the prosthesis, the leading leg the sound side):

- ``ankle_height_mm``: the sound foot's height (:mod:`obstacle_phase.realimu.foot`) from its lift (the last
  stance sample before the leading thigh peak) to its landing (the first stance sample after it),
  ``awinda.ankle_length`` points;
- ``pre_thigh_deg``: the trailing thigh over the ``pre_window_s`` before the trailing swing's onset,
  ``awinda.pre_length`` points; ``pre_window_s = awinda.pre_fraction`` x the train pairs' median trailing
  swing duration (the train tests fix it, the test tests never do);
- ``thigh_deg`` / ``knee_deg``: the trailing swing, onset (thigh minimum) to end (knee minimum),
  ``awinda.out_length`` points; ``onset_knee_deg``: the trailing knee at onset; ``leg_length_mm``: one
  constant (not measured in these laps); ``subject`` = the test folder, ``split`` its side of the split.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from obstacle_phase.errors import DataError
from obstacle_phase.model.data import Dataset
from obstacle_phase.segmentation import resample


def pre_window_s(pairs: pd.DataFrame, cfg) -> float:
    """The pre-swing window, s, from the train pairs only."""
    train = pairs[pairs["split"] == "train"]
    if train.empty:
        raise DataError("awinda: no crossing pair in the train tests; expected some (awinda.train_tests)")
    return float(cfg.pre_fraction * np.median(train["swing_duration_s"]))


def _foot_window(t: np.ndarray, stance: np.ndarray, peak_t: float, lo_t: float, hi_t: float) -> tuple[float, float]:
    i = int(np.searchsorted(t, peak_t))
    before = np.flatnonzero(stance[:i] & (t[:i] >= lo_t - 1.0))
    after = np.flatnonzero(stance[i:] & (t[i:] <= hi_t + 1.0))
    t0 = float(t[before[-1]]) if before.size else lo_t
    t1 = float(t[i + after[0]]) if after.size else hi_t
    return t0, t1


def build_dataset(sessions: dict[str, pd.DataFrame], pairs: pd.DataFrame, cfg) -> tuple[Dataset, pd.DataFrame]:
    """``(dataset, pairs with the windows' times)`` for every pair of ``pairs`` (:func:`.sessions.pairs_table`
    rows of the tests in ``sessions``)."""
    pre_s = pre_window_s(pairs, cfg)
    arrays = {k: [] for k in ("ankle_height_mm", "pre_thigh_deg", "thigh_deg", "knee_deg")}
    onset_knee, rows = [], []
    for row in pairs.itertuples(index=False):
        a = sessions[row.test]
        t = a["t_s"].to_numpy(float)
        h = a[f"{row.sound}_foot_height_mm"].to_numpy(float)
        st = a[f"{row.sound}_foot_stance"].to_numpy(bool)
        th = a[f"{row.prosthesis}_thigh_deg"].to_numpy(float)
        kn = a[f"{row.prosthesis}_knee_deg"].to_numpy(float)
        f0, f1 = _foot_window(t, st, row.lead_peak_t_s, row.lead_onset_t_s, row.lead_end_t_s)
        arrays["ankle_height_mm"].append(resample(t, h, f0, f1, cfg.ankle_length))
        arrays["pre_thigh_deg"].append(resample(t, th, row.onset_t_s - pre_s, row.onset_t_s, cfg.pre_length))
        arrays["thigh_deg"].append(resample(t, th, row.onset_t_s, row.end_t_s, cfg.out_length))
        arrays["knee_deg"].append(resample(t, kn, row.onset_t_s, row.end_t_s, cfg.out_length))
        onset_knee.append(float(np.interp(row.onset_t_s, t, kn)))
        rows.append({**row._asdict(), "ankle_start_t_s": f0, "ankle_end_t_s": f1, "pre_start_t_s": row.onset_t_s - pre_s,
                     "sound_foot_peak_mm": float(np.max(arrays["ankle_height_mm"][-1]))})
    n = len(pairs)
    ds = Dataset(trial_id=pairs["pair_id"].to_numpy(str), subject=pairs["test"].to_numpy(str),
                 split=pairs["split"].to_numpy(str),
                 ankle_height_mm=np.asarray(arrays["ankle_height_mm"], float).reshape(n, cfg.ankle_length),
                 pre_thigh_deg=np.asarray(arrays["pre_thigh_deg"], float).reshape(n, cfg.pre_length),
                 leg_length_mm=np.full(n, float(cfg.leg_length_mm)),
                 thigh_deg=np.asarray(arrays["thigh_deg"], float).reshape(n, cfg.out_length),
                 knee_deg=np.asarray(arrays["knee_deg"], float).reshape(n, cfg.out_length),
                 swing_duration_s=pairs["swing_duration_s"].to_numpy(float),
                 onset_knee_deg=np.asarray(onset_knee, float))
    ds.check("awinda pairs")
    return ds, pd.DataFrame(rows)
