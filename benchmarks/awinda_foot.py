"""The sound foot's ZUPT height on the Awinda laps' train tests: per-stride drift removed, and the peak
heights of crossing (leading) strides against the others. Reads the `awinda` target's train side
(results/awinda/data/train) and the fetched dataset; prints percentiles (docs/awinda.md quotes them).

    python benchmarks/awinda_foot.py [overrides ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. awinda.zupt_window_s=0.2")
    a = ap.parse_args(argv)
    import pandas as pd

    from obstacle_phase import paths as P
    from obstacle_phase.config import load_config_object
    from obstacle_phase.io.awinda import angular_velocity_radps, load_awinda_session
    from obstacle_phase.kinematics import zupt_mask
    from obstacle_phase.realimu.foot import (
        accelerometer_bias_mps2,
        free_acc_enu_mps2,
        stride_closure_mm,
        stride_peaks_mm,
    )
    from obstacle_phase.realimu.sessions import MAPPING_XML, SESSIONS_DIR

    cfg = load_config_object(a.overrides).awinda
    root = Path(P.AWINDA_ROOT)
    sessions = pd.read_parquet(P.AWINDA_SESSIONS.format(side="train"))
    pairs = pd.read_csv(P.AWINDA_PAIRS.format(side="train"), dtype={"test": str})
    lead_pk, other_pk, closure = [], [], []
    for test in cfg.train_tests:
        s = load_awinda_session(root / SESSIONS_DIR / test, root / MAPPING_XML)
        ang = sessions[sessions["test"] == test]
        t = ang["t_s"].to_numpy(float)
        for leg in ("left", "right"):
            f = s[f"{leg}_foot"]
            gyro = angular_velocity_radps(f.quat_wxyz, f.t_s)
            z = (cfg.zupt_gyro_threshold_radps, cfg.zupt_window_s, cfg.zupt_min_stance_s)
            still = zupt_mask(gyro, f.rate_hz, *z)
            free = free_acc_enu_mps2(f.quat_wxyz, f.acc_mps2 - accelerometer_bias_mps2(f.quat_wxyz, f.acc_mps2, still))
            stance = zupt_mask(gyro, f.rate_hz, *z, free_acc_mps2=free, acc_threshold_mps2=cfg.zupt_acc_threshold_mps2)
            closure += list(np.abs(stride_closure_mm(f.t_s, free[:, 2], stance)))
            lead = pairs[(pairs["test"] == test) & (pairs["sound"] == leg)]
            h = ang[f"{leg}_foot_height_mm"].to_numpy(float)
            for i0, i1, peak in stride_peaks_mm(h, ang[f"{leg}_foot_stance"].to_numpy(bool)):
                if t[i1] - t[i0] > 2.0:  # a missed stance (turns, shuffles): not one stride
                    continue
                mid = t[(i0 + i1) // 2]
                hit = ((lead["lead_onset_t_s"] - 0.3 <= mid) & (mid <= lead["lead_end_t_s"] + 0.3)).any()
                (lead_pk if hit else other_pk).append(peak)
    q = [5, 25, 50, 75, 95]
    print(f"train tests {', '.join(cfg.train_tests)}; percentiles {q}")
    print(f"drift removed at landing |mm|: {len(closure)} strides {np.percentile(closure, q).round(0)}")
    print(f"lead (crossing) strides peak mm: {len(lead_pk)} strides {np.percentile(lead_pk, q).round(0)}")
    print(f"other strides peak mm: {len(other_pk)} strides {np.percentile(other_pk, q).round(0)}")


if __name__ == "__main__":
    main()
