"""The data stages as one library call, cached: synthesize -> angles -> segment (for benchmarks and tests).

:func:`default_data` runs the same library functions as the workflow's ``synthesize``, ``angles`` and
``segment`` rules into a cache folder named by a hash of the config sections they read (``synth``, ``data``,
``angles``, ``segment``) and the root seed, and reuses the folder when it is already there. Later stages'
benchmarks and tests call it to get the default trials (``Dataset.subset("test")``) without a workflow run.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import shutil
import tempfile
from pathlib import Path

import pandas as pd

from obstacle_phase.config_base import to_dict

log = logging.getLogger(__name__)

#: the config sections the data stages read; a change to any of them (or the seed) is a new cache entry
DATA_SECTIONS = ("synth", "data", "angles", "segment")

#: bump when the data stages' output changes for the same config, so old caches are not reused
CACHE_VERSION = 1

#: the code the data stages run; its bytes are part of the cache key, so editing the generator, the angles
#: or the segmentation never serves data made by the old code
_DATA_CODE = ("synth", "kinematics.py", "segmentation.py", "io/mcap_format.py", "io/recording.py")


def _data_code_digest() -> str:
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for name in _DATA_CODE:
        p = root / name
        for f in sorted(p.rglob("*.py")) if p.is_dir() else [p]:
            h.update(f.relative_to(root).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def default_cache_dir() -> Path:
    """``$OBSTACLE_PHASE_CACHE`` or ``~/.cache/obstacle_phase``."""
    env = os.environ.get("OBSTACLE_PHASE_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "obstacle_phase"


def data_cache_key(cfg) -> str:
    """Hex digest of the data stages' config sections, the seed, their code and :data:`CACHE_VERSION`."""
    body = {s: to_dict(getattr(cfg, s)) for s in DATA_SECTIONS}
    body["seed"] = int(cfg.seed)
    body["cache_version"] = CACHE_VERSION
    body["code"] = _data_code_digest()
    text = json.dumps(body, sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def data_paths(folder: Path) -> dict[str, Path]:
    """Where :func:`build_data` writes inside ``folder``: manifest, angles, trials, segments, dataset."""
    return {"manifest": folder / "raw" / "manifest.csv", "angles": folder / "angles" / "angles.parquet",
            "trials": folder / "angles" / "trials.csv", "segments": folder / "segments" / "segments.parquet",
            "dataset": folder / "segments" / "dataset.npz"}


def build_data(cfg, folder: Path, progress=None) -> dict[str, Path]:
    """Run synthesize -> angles -> segment with ``cfg`` (a :class:`~obstacle_phase.config.Config`) into
    ``folder``; returns the output paths."""
    from obstacle_phase.kinematics import compute_angles_dataset
    from obstacle_phase.segmentation import segment_dataset
    from obstacle_phase.synth import write_synthetic_dataset

    out = data_paths(Path(folder))
    write_synthetic_dataset(out["manifest"].parent, cfg.synth, cfg.data.subjects, seed=int(cfg.seed),
                            progress=progress)
    compute_angles_dataset(out["manifest"], cfg.angles, skip_bad_trials=cfg.data.skip_bad_trials,
                           angles_out=out["angles"], trials_out=out["trials"], progress=progress)
    segment_dataset(out["angles"], out["trials"], cfg.segment, seed=int(cfg.seed),
                    segments_out=out["segments"], dataset_out=out["dataset"])
    return out


def default_data(cfg=None, cache_dir: Path | None = None):
    """The segmented synthetic data of ``cfg`` (default: the schema's defaults), built once and cached.

    Parameters
    ----------
    cfg : :class:`obstacle_phase.config.Config` or None (``Config()``: 2 subjects x 24 trials, seed 0).
    cache_dir : where cache entries live (default :func:`default_cache_dir`); each entry is a folder named by
        :func:`data_cache_key`, written to a temporary folder first and renamed, so a run stopped half-way never
        leaves an entry that looks complete.

    Returns
    -------
    (dataset, segments_df, angles_df) : :class:`obstacle_phase.model.data.Dataset`, the
    ``segments.parquet`` table and the ``angles.parquet`` table.
    """
    from obstacle_phase.config import Config
    from obstacle_phase.model.data import load_dataset

    cfg = cfg if cfg is not None else Config()
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    folder = root / data_cache_key(cfg)
    out = data_paths(folder)
    if not all(out[k].exists() for k in ("angles", "segments", "dataset")):
        root.mkdir(parents=True, exist_ok=True)
        if folder.exists():  # an entry left incomplete by hand: rebuild it
            shutil.rmtree(folder)
        tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}-", dir=root))
        try:
            log.info("default_data: building %s", folder)
            build_data(cfg, tmp)
            (tmp / "config.json").write_text(json.dumps({s: to_dict(getattr(cfg, s)) for s in DATA_SECTIONS}
                                                        | {"seed": int(cfg.seed)}, indent=1, default=str))
            try:
                os.replace(tmp, folder)
            except OSError:  # another process finished the same entry first: keep theirs
                if not out["dataset"].exists():
                    raise
        finally:
            if tmp.exists():
                shutil.rmtree(tmp, ignore_errors=True)
    else:
        log.info("default_data: reusing %s", folder)
    return load_dataset(out["dataset"]), pd.read_parquet(out["segments"]), pd.read_parquet(out["angles"])
