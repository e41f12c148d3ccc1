"""write_synthetic_dataset: files, manifest contract, trials independent of the trial count."""

import dataclasses

import numpy as np
import pandas as pd

from obstacle_phase.config import SubjectConfig
from obstacle_phase.io.mcap_format import read_recording
from obstacle_phase.io.subjects import SUBJECT_COLUMNS
from obstacle_phase.synth import write_synthetic_dataset
from obstacle_phase.synth.config import SynthConfig
from obstacle_phase.synth.dataset import MANIFEST_COLUMNS

SUBJECTS = [SubjectConfig("A", "Male", 175.0, 72.0, 890.0, 21.0),
            SubjectConfig("B", "Female", 170.0, 65.0, 850.0, 20.0)]


def test_dataset_files_and_manifest_follow_the_contract(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cfg = dataclasses.replace(SynthConfig(), trials_per_subject=2)
    seen = []

    def progress(it, total=None, desc=""):
        seen.append((total, desc))
        return it

    man = write_synthetic_dataset("results/raw", cfg, SUBJECTS, seed=3, progress=progress)
    assert seen == [(4, "synthesize")]
    assert tuple(man.columns) == MANIFEST_COLUMNS
    assert list(man["trial_id"]) == ["A/trial_001", "A/trial_002", "B/trial_001", "B/trial_002"]
    assert man["path"][0] == "results/raw/A/trial_001.mcap"  # relative, as out_dir was given
    on_disk = pd.read_csv("results/raw/manifest.csv")
    assert tuple(on_disk.columns) == MANIFEST_COLUMNS and len(on_disk) == 4
    subjects = pd.read_csv("results/raw/subjects.csv")
    assert tuple(subjects.columns) == SUBJECT_COLUMNS and list(subjects["leg_length_mm"]) == [890.0, 850.0]
    for row in man.itertuples():
        rec = read_recording(row.path)
        truth = pd.read_parquet(row.truth_path)
        assert rec.meta.trial_id == row.trial_id
        assert rec.meta.obstacle_height_mm == row.obstacle_height_mm
        assert np.array_equal(truth["t_s"].to_numpy(), rec.markers.t_s)


def test_a_trial_does_not_depend_on_how_many_trials_are_written_nor_on_the_workers(tmp_path):
    # the small set is drawn by two worker processes, the large one by one: the same bytes
    small = write_synthetic_dataset(tmp_path / "two", dataclasses.replace(SynthConfig(), trials_per_subject=2),
                                    SUBJECTS[:1], seed=5, workers=2)
    large = write_synthetic_dataset(tmp_path / "three", dataclasses.replace(SynthConfig(), trials_per_subject=3),
                                    SUBJECTS[:1], seed=5)
    for i in range(2):
        a, b = read_recording(small["path"][i]), read_recording(large["path"][i])
        assert a.meta == b.meta
        assert np.array_equal(a.markers.xyz_mm, b.markers.xyz_mm, equal_nan=True)
        assert np.array_equal(a.imu.free_acc_mps2, b.imu.free_acc_mps2)
        assert pd.read_parquet(small["truth_path"][i]).equals(pd.read_parquet(large["truth_path"][i]))
    assert not np.array_equal(read_recording(small["path"][0]).markers.t_s.shape,
                              read_recording(small["path"][1]).markers.t_s.shape) or \
        small["obstacle_height_mm"][0] != small["obstacle_height_mm"][1]
