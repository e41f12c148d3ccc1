"""Segmentation (METHOD section 3) on hand-made angle tables with known extrema, the split, the dataset file.

The agreement with the synthetic generator's own event times is tested at the bottom (needs
``obstacle_phase.synth``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from obstacle_phase.config import SegmentConfig
from obstacle_phase.errors import DataError
from obstacle_phase.model.data import load_dataset
from obstacle_phase.segmentation import (
    SEGMENT_COLUMNS,
    detect_cycle,
    segment_dataset,
    split_trials,
    swing_stream,
)

RATE_HZ = 120.0


def _through(t, keys):
    """Cosine interpolation through (time, value) keypoints: each keypoint is an exact extremum."""
    kt = np.array([k[0] for k in keys])
    kv = np.array([k[1] for k in keys])
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    s = np.clip((t - kt[i]) / (kt[i + 1] - kt[i]), 0, 1)
    return kv[i] + (kv[i + 1] - kv[i]) * (1 - np.cos(np.pi * s)) / 2


def make_trial(shift_s=0.0, stretch=1.0, noise_deg=0.0, seed=0, duration_s=3.0):
    """Angles of one trial: thigh minimum (onset) near 1.2 s, knee minimum (end) near 1.95 s, ankle lift 0.3-0.95 s.

    Keypoints joined by cosine ramps, then smoothed (Gaussian, 40 ms, like muscle-driven motion) on a 1200 Hz
    grid, where the true extrema are read off before sampling at 120 Hz; so the signals are smooth and as
    asymmetric about their extrema as gait is (slow stance extension, fast swing flexion).
    """
    from scipy.ndimage import gaussian_filter1d

    fine_hz = 10 * RATE_HZ
    tf = np.arange(0, duration_s, 1 / fine_hz)
    on, end = 1.2 + shift_s, 1.2 + shift_s + 0.75 * stretch
    sig = 0.04 * fine_hz
    thigh = gaussian_filter1d(_through(tf, [(0, 20), (on, -15), (on + 0.4 * stretch, 55), (end + 0.05, 25),
                                            (end + 0.25, 30), (duration_s, -10)]), sig, mode="nearest")
    knee = gaussian_filter1d(_through(tf, [(0, 5), (0.3, 15), (0.7, 4), (on + 0.25 * stretch, 100), (end, 3),
                                           (end + 0.25, 15), (end + 0.65, 5), (duration_s, 8)]), sig,
                             mode="nearest")
    ankle = _through(tf, [(0, 0), (0.3, 0), (0.6, 250), (0.95, 0), (end + 0.3, 0), (end + 0.5, 80),
                          (end + 0.7, 0), (duration_s, 0)])
    near = lambda c: np.abs(tf - c) < 0.2
    true_on = tf[near(on)][np.argmin(thigh[near(on)])]
    true_end = tf[near(end)][np.argmin(knee[near(end)])]
    t, thigh, knee, ankle = tf[::10], thigh[::10], knee[::10], ankle[::10]
    rng = np.random.default_rng(seed)
    if noise_deg:
        thigh = thigh + rng.normal(0, noise_deg, t.shape)
        knee = knee + rng.normal(0, noise_deg, t.shape)
        ankle = ankle + rng.normal(0, 1.0, t.shape)
    events = {"onset_t_s": true_on, "end_t_s": true_end, "ankle_start_t_s": 0.3, "ankle_end_t_s": 0.95}
    return t, thigh, knee, ankle, events


def test_cycle_events_at_the_known_extrema():
    t, th, kn, ah, ev = make_trial()
    c = detect_cycle(t, th, kn, ah, SegmentConfig())
    frame = 1 / RATE_HZ
    assert c.onset_t_s == pytest.approx(ev["onset_t_s"], abs=0.5 * frame)
    # the end is the first instant the knee is within knee_plateau_tolerance_deg of its minimum: at most
    # two frames before the minimum on this flat-bottomed knee, and as straight as the minimum to 0.1 deg
    assert ev["end_t_s"] - 2 * frame <= c.end_t_s <= ev["end_t_s"] + 0.5 * frame
    assert np.interp(c.end_t_s, t, kn) - kn.min() <= SegmentConfig().knee_plateau_tolerance_deg + 1e-9
    # the ankle window is framed by the flat stances around the highest lift, not the later smaller step
    assert c.ankle_start_t_s == pytest.approx(ev["ankle_start_t_s"], abs=0.05)
    assert c.ankle_end_t_s == pytest.approx(ev["ankle_end_t_s"], abs=0.05)
    assert c.pre_start_t_s == pytest.approx(c.onset_t_s - 0.2 * (c.end_t_s - c.onset_t_s))


@pytest.mark.parametrize("seed", range(5))
def test_cycle_events_within_two_frames_on_noisy_angles(seed):
    # 0.5 deg white noise: about twice what 1 mm marker noise gives on a 420 mm thigh
    t, th, kn, ah, ev = make_trial(noise_deg=0.5, seed=seed, shift_s=0.01 * seed)
    c = detect_cycle(t, th, kn, ah, SegmentConfig())
    assert abs(c.onset_t_s - ev["onset_t_s"]) <= 2 / RATE_HZ
    assert abs(c.end_t_s - ev["end_t_s"]) <= 2 / RATE_HZ


def test_recording_that_stops_mid_swing_fails_naming_the_trial():
    t, th, kn, ah, _ = make_trial(duration_s=3.0)
    keep = t < 1.7  # knee still extending when the recording stops
    with pytest.raises(DataError, match=r"A/trial_007: knee_deg: no knee minimum after the crossing swing"):
        detect_cycle(t[keep], th[keep], kn[keep], ah[keep], SegmentConfig(), trial_id="A/trial_007")


def _write_inputs(tmp_path, n_per_subject=8, subjects=("A", "B")):
    frames, rows = [], []
    for s in subjects:
        for k in range(n_per_subject):
            tid = f"{s}/trial_{k:03d}"
            t, th, kn, ah, _ = make_trial(shift_s=0.02 * k, stretch=1 + 0.03 * k)
            frames.append(pd.DataFrame({"trial_id": tid, "t_s": t, "thigh_deg": th, "knee_deg": kn,
                                        "ankle_height_mm": ah, "ankle_height_marker_mm": ah}))
            rows.append({"trial_id": tid, "subject": s, "trial": f"trial_{k:03d}",
                         "leg_length_mm": 890.0 if s == "A" else 850.0, "obstacle_height_mm": 200.0,
                         "obstacle_length_mm": 200.0, "obstacle_distance_mm": 200.0, "mocap_rate_hz": RATE_HZ,
                         "imu_rate_hz": 100.0, "source": "synthetic", "status": "ok"})
    a, tr = tmp_path / "angles.parquet", tmp_path / "trials.csv"
    pd.concat(frames).to_parquet(a, index=False)
    pd.DataFrame(rows).to_csv(tr, index=False)
    return a, tr


def test_segment_dataset_writes_the_contract(tmp_path):
    a, tr = _write_inputs(tmp_path)
    cfg = SegmentConfig()
    _seg, _ = segment_dataset(a, tr, cfg, seed=3, segments_out=tmp_path / "s.parquet",
                             dataset_out=tmp_path / "d.npz")
    back = pd.read_parquet(tmp_path / "s.parquet")
    assert list(back.columns) == SEGMENT_COLUMNS
    assert (back["split_seed"] == 3).all()
    ds = load_dataset(tmp_path / "d.npz")
    n = len(back)
    assert ds.ankle_height_mm.shape == (n, cfg.ankle_length)
    assert ds.pre_thigh_deg.shape == (n, cfg.pre_length)
    assert ds.thigh_deg.shape == ds.knee_deg.shape == (n, cfg.out_length)
    assert list(ds.split) == list(back["split"]) and ds.split_seed == 3
    # the target starts at the thigh minimum and ends at the knee minimum of the hand-made trial
    assert np.all(ds.thigh_deg[:, 0] <= ds.thigh_deg.min(axis=1) + 0.05)
    assert np.all(ds.knee_deg[:, -1] <= ds.knee_deg[:, ds.knee_deg.shape[1] // 2:].min(axis=1) + 0.05)
    # the pre-angle ends where the target starts
    np.testing.assert_allclose(ds.pre_thigh_deg[:, -1], ds.thigh_deg[:, 0], atol=1e-9)
    np.testing.assert_allclose(ds.swing_duration_s, back["end_t_s"] - back["onset_t_s"])
    test = ds.subset("test")
    assert len(test) == (back["split"] == "test").sum() and set(test.split) == {"test"}


def test_split_is_by_trial_stratified_and_seeded():
    ids = [f"{s}/trial_{k:03d}" for s in "AB" for k in range(24)]
    subs = [i[0] for i in ids]
    a = split_trials(ids, subs, 0.25, seed=0)
    assert a == split_trials(list(reversed(ids)), list(reversed(subs)), 0.25, seed=0)  # order-free
    assert a != split_trials(ids, subs, 0.25, seed=1)
    for s in "AB":
        assert sum(v == "test" for k, v in a.items() if k[0] == s) == 6  # 25 % of each subject
    assert set(a) == set(ids)


def test_too_few_trials_to_split_fails_naming_the_file(tmp_path):
    a, tr = _write_inputs(tmp_path, n_per_subject=1)
    with pytest.raises(DataError, match=r"trials\.csv: 2 usable trials give 2 train / 0 test; expected at least 2"):
        segment_dataset(a, tr, SegmentConfig(), seed=0, segments_out=tmp_path / "s.parquet",
                        dataset_out=tmp_path / "d.npz")
    assert not (tmp_path / "s.parquet").exists() and not (tmp_path / "d.npz").exists()


def test_load_dataset_rejects_missing_keys_and_bad_shapes(tmp_path):
    a, tr = _write_inputs(tmp_path, n_per_subject=4)
    segment_dataset(a, tr, SegmentConfig(), 0, tmp_path / "s.parquet", tmp_path / "d.npz")
    z = dict(np.load(tmp_path / "d.npz"))
    z.pop("knee_deg")
    np.savez(tmp_path / "bad.npz", **z)
    with pytest.raises(DataError, match=r"bad\.npz: keys \['knee_deg'\] missing"):
        load_dataset(tmp_path / "bad.npz")
    z = dict(np.load(tmp_path / "d.npz"))
    z["leg_length_mm"] = z["leg_length_mm"][:-1]
    np.savez(tmp_path / "bad2.npz", **z)
    with pytest.raises(DataError, match=r"bad2\.npz: leg_length_mm has shape"):
        load_dataset(tmp_path / "bad2.npz")


def test_swing_stream_gives_native_samples_from_pre_start_to_end(tmp_path):
    a, tr = _write_inputs(tmp_path, n_per_subject=4)
    seg, _ = segment_dataset(a, tr, SegmentConfig(), 0, tmp_path / "s.parquet", tmp_path / "d.npz")
    angles = pd.read_parquet(a)
    row = seg.iloc[2]
    sw = swing_stream(angles, row)
    assert sw.trial_id == row["trial_id"]
    assert sw.t_s[0] >= row["pre_start_t_s"] and sw.t_s[0] - row["pre_start_t_s"] < 1 / RATE_HZ
    assert sw.t_s[-1] <= row["end_t_s"] and row["end_t_s"] - sw.t_s[-1] < 1 / RATE_HZ
    assert np.allclose(np.diff(sw.t_s), 1 / RATE_HZ)
    assert sw.onset_t_s == row["onset_t_s"] and len(sw.thigh_deg) == len(sw.knee_deg) == len(sw.t_s)


def test_events_agree_with_the_generator_within_two_frames(tmp_path_factory):
    from test_kinematics import synthetic_data

    paths = synthetic_data(tmp_path_factory)
    manifest = pd.read_csv(paths["manifest"])
    seg = pd.read_parquet(paths["segments"]).merge(manifest, on="trial_id", suffixes=("", "_m"))
    assert len(seg) == len(manifest)
    frame_s = 1.0 / seg["mocap_rate_hz"]
    assert ((seg["onset_t_s"] - seg["trail_thigh_min_t_s"]).abs() <= 2 * frame_s).all()
    end_err = (seg["end_t_s"] - seg["trail_knee_min_t_s"]).abs()
    for row in seg[end_err > 2 * frame_s].itertuples():
        # the generator's knee can sit at full extension twice after landing (two minima 0.1 deg apart); its
        # event is the deepest, ours the first. Where they differ, the knee must be as straight at ours: within
        # 0.3 deg, what the knee flexes in one % of the cycle after its landing minimum (the Xu 2025 mean: 0.1-0.3
        # deg per %, below); a minimum on the wrong side of the swing is tens of degrees off
        truth = pd.read_parquet(row.truth_path)
        at = np.interp([row.end_t_s, row.trail_knee_min_t_s], truth["t_s"], truth["knee_deg"])
        assert at[0] - at[1] < 0.3, row.trial_id
    # The generator's knee now follows the real crossing curves, whose minimum at landing is lopsided (the
    # Xu 2025 mean extends 2.3 deg per % of the cycle into heel strike and flexes 0.1-0.3 deg per % after):
    # the detection smoothing moves such a minimum towards its slow side. Bounded at 3 frames (25 ms at the
    # default 120 Hz), a quarter of the detection's smoothing window (segment.detect_smooth_s, 0.1 s): a larger
    # shift is another minimum, not the smoothing's
    assert (end_err <= 3 * frame_s).all(), end_err.max()
    # the ankle window is framed by the lead ankle's lift and landing; the IMU's stance detection sets its
    # edges, and the heel's first slow rise stays under the ZUPT's acceleration limit a few frames: 4 frames
    # (the end: the test below)
    assert ((seg["ankle_start_t_s"] - seg["lead_ankle_lift_t_s"]).abs() <= 4 * frame_s).all()
    # split by trial, stratified: each subject has trials on both sides
    for _, g in seg.groupby("subject"):
        assert set(g["split"]) == {"train", "test"}


def test_ankle_window_ends_at_the_lead_landing(tmp_path_factory):
    # holds again with the clearance solve on by default (synth.solve): with the coupled drawn curves 1 of the 12
    # test trials' window ended 68 ms early (the lead malleolus dipping below its standing height)
    from test_kinematics import synthetic_data

    paths = synthetic_data(tmp_path_factory)
    manifest = pd.read_csv(paths["manifest"])
    seg = pd.read_parquet(paths["segments"]).merge(manifest, on="trial_id", suffixes=("", "_m"))
    frame_s = 1.0 / seg["mocap_rate_hz"]
    # the first IMU sample within 0.3 mm of the stance height ends the window: a lead malleolus dipping below
    # its standing height before the landing ends it early
    assert ((seg["ankle_end_t_s"] - seg["lead_ankle_land_t_s"]).abs() <= 4 * frame_s).all()


def test_default_data_builds_once_and_reuses_its_cache(tmp_path, monkeypatch):
    from obstacle_phase import pipeline
    from obstacle_phase.config import Config

    cfg = Config()
    cfg.synth.trials_per_subject = 3
    ds, seg, angles = pipeline.default_data(cfg, cache_dir=tmp_path)
    assert len(ds) == len(seg) == 6 and set(angles["trial_id"]) == set(seg["trial_id"])
    assert list(ds.trial_id) == list(seg["trial_id"])
    entries = [p for p in tmp_path.iterdir() if not p.name.startswith(".")]
    assert [p.name for p in entries] == [pipeline.data_cache_key(cfg)]

    def no_rebuild(*_a, **_k):
        raise AssertionError("rebuilt although the cache entry exists")

    monkeypatch.setattr(pipeline, "build_data", no_rebuild)
    ds2, _, _ = pipeline.default_data(cfg, cache_dir=tmp_path)
    np.testing.assert_array_equal(ds2.thigh_deg, ds.thigh_deg)
    # a change to a data section (here the seed) is a different entry, built anew
    other = Config(seed=1)
    other.synth.trials_per_subject = 3
    assert pipeline.data_cache_key(other) != pipeline.data_cache_key(cfg)
    with pytest.raises(AssertionError, match="rebuilt"):
        pipeline.default_data(other, cache_dir=tmp_path)
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())  # no temporary folder left behind
