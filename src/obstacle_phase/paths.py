"""Where every stage reads and writes, relative to the repository root: the one source of output paths.

The Snakemake rules (``workflow/rules/*.smk``) and the standalone runs of ``workflow/scripts/*.py`` both take
their paths from here, so a rule and its script cannot disagree.
"""

from __future__ import annotations

import os
import string
from pathlib import Path

# the dataset registry (standard library only) verifies what external_files lists; its EXTERNAL_ENV is named
# here too (``paths.EXTERNAL_ENV``) for the rules and scripts that read their paths from this module
from obstacle_phase.datasets.registry import EXTERNAL_ENV, keep_verified

#: the repository root of this source tree (the folder holding ``Snakefile``, ``conf/`` and ``src/``)
REPO_ROOT = Path(__file__).resolve().parents[2]

RESULTS = "results"

# data (recordings)
SYNTH_DIR = f"{RESULTS}/raw"
SYNTH_MANIFEST = f"{SYNTH_DIR}/manifest.csv"
SYNTH_SUBJECTS = f"{SYNTH_DIR}/subjects.csv"
SYNTH_SIDE_VIEW = f"{SYNTH_DIR}/side_view.npz"
RAW_INDEX_MANIFEST = f"{RESULTS}/raw_index/manifest.csv"
#: the copy of ``<data.raw_dir>/subjects.csv`` that ``index_raw`` writes beside its manifest
RAW_INDEX_SUBJECTS = f"{RESULTS}/raw_index/subjects.csv"
ANGLES = f"{RESULTS}/angles/angles.parquet"
TRIALS = f"{RESULTS}/angles/trials.csv"
SEGMENTS = f"{RESULTS}/segments/segments.parquet"
DATASET = f"{RESULTS}/segments/dataset.npz"

TABLES = f"{RESULTS}/tables"
FIGURES = f"{RESULTS}/figures"
LOGS = f"{RESULTS}/logs"
BENCHMARKS = f"{RESULTS}/benchmarks"

TABLE1_CSV = f"{TABLES}/table1_subjects.csv"
TABLE1_MD = f"{TABLES}/table1_subjects.md"
FIG3_PNG = f"{FIGURES}/fig3_thigh_knee.png"
FIG3_PDF = f"{FIGURES}/fig3_thigh_knee.pdf"


def manifest_for(source: str) -> str:
    """The manifest of recordings the ``angles`` stage reads: written by ``synthesize`` or ``index_raw``."""
    return SYNTH_MANIFEST if source == "synthetic" else RAW_INDEX_MANIFEST


def subjects_for(source: str) -> str:
    """The ``subjects.csv`` beside :func:`manifest_for`'s manifest (Table I reads it)."""
    return SYNTH_SUBJECTS if source == "synthetic" else RAW_INDEX_SUBJECTS


def raw_subjects(raw_dir: str) -> str:
    """The subjects table of the real recordings under ``raw_dir`` (``index_raw`` validates and copies it)."""
    return f"{raw_dir}/subjects.csv"


# experiments (rate simulation, noise sweep, Fig. 6, headline table, report)
RATE_TABLE = f"{TABLES}/rate_accuracy.csv"
RATE_TRIALS = f"{RESULTS}/rate/rate_trials.csv"
#: measured update latency per rate and method: wall-clock, machine dependent (kept out of tables/)
RATE_LATENCY = f"{RESULTS}/rate/rate_latency.csv"
RATE_FIG = f"{FIGURES}/rate_accuracy.png"
#: one noise-sweep chunk (wildcard ``chunk``: 0 .. noise.n_chunks - 1)
NOISE_CHUNK = f"{RESULTS}/noise/chunk_{{chunk}}.csv"
NOISE_TABLE = f"{TABLES}/noise_sweep.csv"
NOISE_SUMMARY = f"{TABLES}/noise_summary.csv"
NOISE_INSET = f"{RESULTS}/noise/fig6_inset.npz"
FIG6_PNG = f"{FIGURES}/fig6_noise.png"
FIG6_PDF = f"{FIGURES}/fig6_noise.pdf"
NOISE_BASELINES_FIG = f"{FIGURES}/noise_baselines.png"


def numbered(pattern: str, n: int) -> list[str]:
    """The files of a numbered output in order: ``pattern``'s one wildcard set to 0 .. n - 1.

    ``numbered(NOISE_CHUNK, noise.n_chunks)`` are the noise sweep's chunks, ``numbered(MODEL_PT, train.n_seeds)``
    the trained models, ``numbered(MODEL_ONNX, ...)`` their ONNX exports, ``numbered(REAL_CHUNK, real.n_chunks)``
    the real-crossing chunks.
    """
    names = {f for _, f, _, _ in string.Formatter().parse(pattern) if f}
    if len(names) != 1:
        raise ValueError(f"pattern {pattern!r}: expected exactly one wildcard, got {sorted(names)}")
    (name,) = names
    return [pattern.format(**{name: i}) for i in range(int(n))]


HEADLINE_CSV = f"{TABLES}/headline.csv"
HEADLINE_MD = f"{TABLES}/headline.md"
REPORT_HTML = f"{RESULTS}/report.html"


# model (GA search, training, prediction, evaluation)
GA_DIR = f"{RESULTS}/ga"
GA_HISTORY = f"{GA_DIR}/history.csv"
GA_BEST = f"{GA_DIR}/best_genome.yaml"
#: per-generation checkpoint of the search (not a rule output: it must survive a killed job to be resumed)
GA_CHECKPOINT_DIR = f"{GA_DIR}/checkpoint"
#: one trained model per seed (wildcard ``model_seed``: 0 .. train.n_seeds - 1)
MODEL_PT = f"{RESULTS}/model/seed{{model_seed}}/model.pt"
#: the same model for onnxruntime (no torch needed to predict), exported beside it
MODEL_ONNX = f"{RESULTS}/model/seed{{model_seed}}/model.onnx"
PREDICTIONS = f"{RESULTS}/predict/predictions.npz"
ANGLE_TABLE = f"{TABLES}/angle_accuracy.csv"
ANGLE_TABLE_MD = f"{TABLES}/angle_accuracy.md"
FIG5_PNG = f"{FIGURES}/fig5_prediction.png"
FIG5_PDF = f"{FIGURES}/fig5_prediction.pdf"
GA_HISTORY_PNG = f"{FIGURES}/ga_history.png"
GA_HISTORY_PDF = f"{FIGURES}/ga_history.pdf"


# realism of the generator against the Xu 2025 crossings
XU_ROOT = "data/external/xu2025-cross-obstacle"
REALISM_CSV = f"{TABLES}/realism.csv"
REALISM_FIG = f"{FIGURES}/realism.png"
CROSSING_SIDE_VIEW_FIG = f"{FIGURES}/crossing_side_view.png"


# real crossings: the public datasets under data/external/<name>/
EXTERNAL = "data/external"
AWINDA_ROOT = f"{EXTERNAL}/awinda-obstacle-laps"
#: one job's share of the real-crossing conditions (wildcard ``chunk``: 0 .. real.n_chunks - 1)
REAL_CHUNK = f"{RESULTS}/real/chunk_{{chunk}}.csv"
REAL_TRIALS = f"{RESULTS}/real/real_phase_trials.csv"
REAL_TABLE = f"{TABLES}/real_phase.csv"
REAL_FIG = f"{FIGURES}/real_phase.png"
REAL_IMU_TRIALS = f"{RESULTS}/real/real_imu_trials.csv"
REAL_IMU_TABLE = f"{TABLES}/real_imu_phase.csv"


def external_files(root: str, pattern: str) -> list[str]:
    """The files matching ``pattern`` under the external dataset folder ``root`` that the dataset registry pins
    and verifies (:func:`obstacle_phase.datasets.registry.keep_verified`: any other file is left out, a dataset
    that does not verify is a DataError), sorted; none on a fresh clone or when the environment variable
    :data:`EXTERNAL_ENV` is ``off``."""
    if os.environ.get(EXTERNAL_ENV, "").lower() == "off":
        return []
    return keep_verified(sorted(str(p) for p in Path(root).glob(pattern)), EXTERNAL)


#: the Awinda recording streamed (the mirror's one test) and its sensor-to-segment mapping
AWINDA_SESSION = f"{AWINDA_ROOT}/Data/Awinda IMUs/Test 4"
AWINDA_MAPPING = f"{AWINDA_ROOT}/Analysis/Setup/myIMUMappings.xml"


def awinda_files() -> list[str]:
    """The Awinda recording's ``MT_*.txt`` exports and mapping when both are present, else none."""
    txt = external_files(AWINDA_SESSION, "MT_*.txt")
    xml = external_files(AWINDA_ROOT, "Analysis/Setup/myIMUMappings.xml")
    return txt + xml if txt and xml else []


def xu_workbooks(root: str = XU_ROOT) -> list[str]:
    """The Xu 2025 workbooks present under ``root`` (``Datasets/ABxx/*.xlsx``)."""
    return external_files(root, "Datasets/AB*/*.xlsx")


# the Kiel BIDS-motion recording through import -> angles -> segment (rules in
# workflow/rules/kiel.smk, present only when the dataset is in data/external)
#: the OMC recording's three files below KIEL_ROOT
KIEL_OMC_GLOB = "motion_systemvalidation/sub-pp003/motion/sub-pp003_task-obstacleHigh_tracksys-omc_*"
KIEL_ROOT = f"{EXTERNAL}/kiel2021-obstacle-bids"
KIEL_DIR = f"{RESULTS}/kiel"
KIEL_MANIFEST = f"{KIEL_DIR}/manifest.csv"
#: beside the manifest as <subject>/<trial>.mcap, which the manifest names relative to its folder
KIEL_RECORDING = f"{KIEL_DIR}/pp003/obstacleHigh.mcap"
KIEL_ANGLES = f"{KIEL_DIR}/angles.parquet"
KIEL_TRIALS = f"{KIEL_DIR}/trials.csv"
KIEL_SEGMENTS = f"{KIEL_DIR}/segments.parquet"
KIEL_FIG = f"{FIGURES}/real_kiel_swing.png"


def real_headline_inputs() -> dict[str, str]:
    """The real-crossing tables the headline reads, those whose datasets are present (none on a fresh clone)."""
    out = {}
    if xu_workbooks():
        out["real_table"] = REAL_TABLE
    if awinda_files():
        out["real_imu_table"] = REAL_IMU_TABLE
    return out


# the real-IMU system on the Awinda laps (workflow/rules/awinda.smk; docs/awinda.md)
AWINDA_DIR = f"{RESULTS}/awinda"
#: one side of the subject split (wildcard ``side``: train / test): every named test's angles, pairs, strides
AWINDA_SESSIONS = f"{AWINDA_DIR}/data/{{side}}/sessions.parquet"
AWINDA_PAIRS = f"{AWINDA_DIR}/data/{{side}}/pairs.csv"
AWINDA_LEVEL = f"{AWINDA_DIR}/data/{{side}}/level.csv"
AWINDA_GA_HISTORY = f"{AWINDA_DIR}/ga/history.csv"
AWINDA_GA_BEST = f"{AWINDA_DIR}/ga/best_genome.yaml"
AWINDA_MODEL = f"{AWINDA_DIR}/model/seed{{model_seed}}/model.pt"
AWINDA_TABLES = f"{AWINDA_DIR}/tables"
AWINDA_FIGURES = f"{AWINDA_DIR}/figures"
AWINDA_OUTPUTS = {
    "headline": f"{AWINDA_TABLES}/headline.csv", "headline_md": f"{AWINDA_TABLES}/headline.md",
    "angle_accuracy": f"{AWINDA_TABLES}/angle_accuracy.csv", "rate_accuracy": f"{AWINDA_TABLES}/rate_accuracy.csv",
    "noise_sweep": f"{AWINDA_TABLES}/noise_sweep.csv", "noise_summary": f"{AWINDA_TABLES}/noise_summary.csv",
    "trigger": f"{AWINDA_TABLES}/trigger_counts.csv", "pairs": f"{AWINDA_TABLES}/pairs.csv",
    "fig5": f"{AWINDA_FIGURES}/fig5_prediction.png", "fig6": f"{AWINDA_FIGURES}/fig6_noise.png",
    "rate_fig": f"{AWINDA_FIGURES}/rate_accuracy.png",
}
