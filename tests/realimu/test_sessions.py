"""Lead -> trail pair detection and the subject split on constructed sessions (no real data)."""

import logging
from pathlib import Path

import pytest

from obstacle_phase.errors import ConfigError
from obstacle_phase.realimu.config import AwindaConfig
from obstacle_phase.realimu.sessions import detect_pairs, pairs_table, present_tests, resolve_split


def _load_motion():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("realimu_motion", Path(__file__).with_name("motion.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


M = _load_motion()


def _session(n_blocks=4, seed=0):
    swings, dur = M.schedule(n_blocks, seed)
    t, sig = M.walk(swings, dur)
    return swings, t, M.angles_frame(t, sig)


def test_pairs_found_from_the_angles_with_either_leg_as_prosthesis():
    swings, t, angles = _session()
    cfg = AwindaConfig()
    pairs, level = detect_pairs(angles, cfg)
    leads = [s for s in swings if s[5] == "lead"]
    trails = [s for s in swings if s[5] == "trail"]
    assert len(pairs) == len(leads) == 4
    for (a, b), lead, trail in zip(pairs, leads, trails, strict=True):
        assert a.leg == lead[0] and b.leg == trail[0] and a.leg != b.leg
        assert abs(t[a.peak] - lead[1]) <= 1 / 40 + 1e-9 and abs(t[b.peak] - trail[1]) <= 1 / 40 + 1e-9
        # trailing swing bounds: onset at the thigh minimum before, end at the knee minimum after the peak
        assert trail[1] - 0.45 < t[b.onset] < trail[1] - 0.25
        assert trail[1] + 0.05 < t[b.end] < trail[1] + 0.35
        assert t[b.start] < t[b.onset]
    assert {b.leg for _, b in pairs} == {"left", "right"}
    # the high step whose follower stays level is no pair, and neither it nor any crossing is a level stride
    n_level = sum(s[5] == "level" for s in swings)
    peaks = {round(t[s.peak], 2) for s in level}
    assert all(round(s[1], 2) not in peaks for s in swings if s[5] != "level")
    assert len(level) >= n_level - 2  # the first stride of each leg has no preceding stance to stream from


def test_a_lead_followed_by_a_level_swing_is_no_pair():
    swings, dur = M.schedule(2, 1)
    swings = [(leg, tp, a, 68.0, f, "level") if kind == "trail" else (leg, tp, a, k, f, kind)
              for leg, tp, a, k, f, kind in swings]
    t, sig = M.walk(swings, dur)
    pairs, _ = detect_pairs(M.angles_frame(t, sig), AwindaConfig())
    assert pairs == []


def test_pairs_table_columns_and_durations():
    _, _, angles = _session(2)
    angles.insert(0, "test", "Test 9")
    p, lv = pairs_table(angles, AwindaConfig(), "test")
    assert len(p) == 2 and set(p["split"]) == {"test"}
    assert (p["swing_duration_s"] > 0.3).all() and (p["delay_s"].between(0.85, 0.95)).all()
    assert (p["prosthesis"] != p["sound"]).all()
    assert len(lv) > 10 and (lv["thigh_peak_deg"] < 45).all()


def _folders(tmp_path, names, pinned=()):
    """Test folders below a dataset root; those in ``pinned`` hold one file the registry pins (by its path:
    the contents are the registry's verification, not the split's)."""
    from obstacle_phase.datasets.registry import DATASETS

    root = tmp_path / "awinda-obstacle-laps"
    pins = {Path(f.path).parts[2]: f.path for f in DATASETS["awinda-obstacle-laps"].files
            if f.path.startswith("Data/Awinda IMUs/")}
    for n in names:
        d = root / "Data" / "Awinda IMUs" / n
        d.mkdir(parents=True)
        rel = pins[n] if n in pinned else f"Data/Awinda IMUs/{n}/MT_x_00B4AB2B.txt"
        (root / rel).write_text("")
    (root / "Data" / "Awinda IMUs" / "Test 99").mkdir()  # no exports: not a session
    return root


def test_split_refuses_an_absent_test(tmp_path):
    root = _folders(tmp_path, ["Test 4", "Test 9"])
    assert present_tests(root) == ["Test 4", "Test 9"]
    cfg = AwindaConfig(train_tests=["Test 4"], test_tests=["Test 10"])
    with pytest.raises(ConfigError, match=r"awinda.test_tests: folder 'Test 10' absent .*present: Test 4, Test 9"):
        resolve_split(root, cfg)


def test_split_warns_once_per_unpinned_named_folder_and_ignores_unnamed(tmp_path, caplog):
    root = _folders(tmp_path, ["Test 4", "Test 6", "Test 9", "Test 12"], pinned=("Test 4", "Test 9"))
    cfg = AwindaConfig(train_tests=["Test 4", "Test 6"], test_tests=["Test 9"])
    with caplog.at_level(logging.WARNING):
        sp = resolve_split(root, cfg)
    assert sp.train == ("Test 4", "Test 6") and sp.test == ("Test 9",)
    assert sp.unverified == ("Test 6",)  # its file is not one the registry pins
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 and "Test 6: unverified" in lines[0]
    assert "Test 12" not in sp.tests and not any("Test 12" in m for m in lines)


def test_config_refuses_a_test_in_both_splits():
    with pytest.raises(ConfigError, match="awinda.test_tests"):
        AwindaConfig(train_tests=["Test 4"], test_tests=["Test 4"])
