"""The three public obstacle-crossing datasets: where they come from, which files, and how to get them.

Each :class:`DatasetSpec` pins an upstream git repository at one commit and lists the files used, with the
sha256 of each (computed from the byte-for-byte mirror in ../shared/datasets). A dataset lives in
``data/external/<name>/`` (:func:`dataset_root`; gitignored) with the upstream layout below that root, so a
loader reads a fetched copy and a fresh clone of the upstream repository alike.

- ``obstacle-phase datasets list``: which datasets are present and whether every file matches its sha256;
- ``obstacle-phase datasets fetch NAME``: clone the pinned commit of the upstream repository (``git``; needs
  network access) and copy the listed files in;
- ``obstacle-phase datasets fetch NAME --from DIR``: copy them from a local mirror (e.g.
  ``../shared/datasets/<name>``).

Every fetch writes into ``data/external/.<name>.partial`` and renames it into place only once all files are
there and verified: a failed fetch leaves nothing half written. None of the upstream repositories states a
licence: the files are used for validation only, cited, and never committed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from obstacle_phase.errors import DataError

NO_LICENCE = "no licence stated"


@dataclass(frozen=True)
class DatasetFile:
    """One file: its path below the dataset root, its sha256, size in bytes, and its path upstream (the same
    unless the mirror renamed it)."""

    path: str
    sha256: str
    size_bytes: int
    upstream_path: str | None = None

    @property
    def source_path(self) -> str:
        return self.upstream_path or self.path


@dataclass(frozen=True)
class DatasetSpec:
    name: str
    title: str
    #: git URL of the upstream repository
    upstream_url: str
    #: the pinned commit (40 hex digits)
    commit: str
    citation: str
    description: str
    files: tuple[DatasetFile, ...] = field(default_factory=tuple)
    licence: str = NO_LICENCE

    @property
    def size_bytes(self) -> int:
        return sum(f.size_bytes for f in self.files)


_AW = "Data/Awinda IMUs/Test 4/MT_2026-06-18_12h51_01210270-000-000_"
_KIEL = "motion_systemvalidation/sub-pp003/motion/sub-pp003_task-obstacleHigh_tracksys-"

DATASETS: dict[str, DatasetSpec] = {
    spec.name: spec
    for spec in (
        DatasetSpec(
            name="xu2025-cross-obstacle",
            title="CROSS_OBSTACLE_DATASET (Xu et al.): hip/knee/ankle angles over obstacles of 0-300 mm",
            upstream_url="https://github.com/Hanyang-Xu/CROSS_OBSTACLE_DATASET.git",
            commit="81849cf5933952953544c9ea48591ac191d81bc2",
            citation=("Huang et al. 2025, obstacle crossing of able-bodied adults at five heights, arXiv "
                      "2504.19149; data: github.com/Hanyang-Xu/CROSS_OBSTACLE_DATASET"),
            description=("subjects AB01-AB08 of 10, one workbook per subject and limb (Datasets/ABxx/{Left,Right}"
                         ".xlsx), 101-point gait cycles per trial, obstacle heights 0/75/150/225/300 mm"),
            files=(
                DatasetFile("Datasets/AB01/Left.xlsx", "5131cdfc42638a0a331f64825eaceadc257ded1fbcf1a2554f5473f6fc387e70", 363247),
                DatasetFile("Datasets/AB01/Right.xlsx", "cbc0c0cd88bc1febeee8c999955e6f18b7778c9205bc78c665d4c9d866222f14", 324111),
                DatasetFile("Datasets/AB02/Left.xlsx", "fd8655d32f2bd4dcd26e5226bcd8a8d9ba80b3ad1b2179da0f610cb560a0f0c6", 403461),
                DatasetFile("Datasets/AB02/Right.xlsx", "94546486e05bea370efc9cbca836b4539bde2f116f38bfd5fcd9a32ba0563957", 391604),
                DatasetFile("Datasets/AB03/Left.xlsx", "4b5362a7425a8767b1f9d48acdad8b65b7c022f520e967ea424a5a47acb4678f", 417546),
                DatasetFile("Datasets/AB03/Right.xlsx", "6251d306740ab352d055ec798387c2594319bb0905822ebaa771bef94f54040f", 374165),
                DatasetFile("Datasets/AB04/Left.xlsx", "a2d8a248ad25a19b80a596e9935a402c951c41222294eb48f3965771fa86d364", 353180),
                DatasetFile("Datasets/AB04/Right.xlsx", "033d9e96b66c839b48ecfaca537daef0f5bf5840d8bed81f2ebcfa99c91c1831", 366454),
                DatasetFile("Datasets/AB05/Left.xlsx", "06b910dd933df8bd6ef0c33ed9e56866925ee71d911146d12b5396fdcedac7a3", 382891),
                DatasetFile("Datasets/AB05/Right.xlsx", "a5baab4777309cc485c92e012c1fe06311d3d4890d49cb3b5bda24bfd577f301", 383759),
                DatasetFile("Datasets/AB06/Left.xlsx", "511d6c7e3fcafe9d5d78ebb244d3652e4b324f953cb08e6b10497f468c80cd53", 399791),
                DatasetFile("Datasets/AB06/Right.xlsx", "a29f4e35aabe244b399576cc34049e76c080ea6e47ca14d9a18281f8a4c33eac", 394182),
                DatasetFile("Datasets/AB07/Left.xlsx", "fdbeccb4851d7eea5e6a491018f165db39886070fc5c53382b6a0c4063c8218c", 375699),
                DatasetFile("Datasets/AB07/Right.xlsx", "b2e942f43243de43d4d957cbe22e7750c2061592b81b2a1c222a59c187f65d6f", 407118),
                DatasetFile("Datasets/AB08/Left.xlsx", "97017f7497f685724607616a74b1a95b98c60c35631bf18ef87284c09e476e73", 421487),
                DatasetFile("Datasets/AB08/Right.xlsx", "568d093cffa2e883a668360f3743a40677b1cee67290aa17a2e7239b5d9a87b8", 423356),
                DatasetFile("UPSTREAM_README.md", "c9333593d5a607befe3cd7da61d9f910f175150efdcc2dfd63156fc02c360672", 2541,
                            upstream_path="README.md"),
            ),
        ),
        DatasetSpec(
            name="kiel2021-obstacle-bids",
            title="Mobilise-D / Kiel system validation, BIDS-motion: sub-pp003 walking over a high obstacle",
            upstream_url="https://github.com/bids-standard/bids-examples.git",
            commit="7fa33db1d2376630bae670687effd733f8ec1e9d",
            citation=("Warmerdam E, Romijnders R, Geritz J, et al. Proposed mobility assessments with "
                      "simultaneous full-body inertial measurement units and optical motion capture in healthy "
                      "adults and neurological patients for future validation studies: study protocol. Sensors "
                      "2021, 21(17):5833, doi 10.3390/s21175833; BIDS example motion_systemvalidation"),
            description=("Qualisys optical motion capture (53 markers, 199.86 Hz) and 16 Noraxon IMUs (200 Hz), "
                         "task obstacleHigh (obstacle about 205 mm), about 7 s"),
            files=(
                DatasetFile("motion_systemvalidation/dataset_description.json", "7d97f0dec994d89ee939805f1b93555c76a49eb4bb7a466bcf1fcfb4d52fd416", 768),
                DatasetFile("motion_systemvalidation/participants.tsv", "2d33c9bce01131de90f6ae025748c481018a4c1199a962652b75c5ac9662dfae", 45),
                DatasetFile(_KIEL + "imu_channels.tsv", "ab4a320fdcb1b442751d39a56380dbe71567f4c4a28d658941f69584b585da9a", 8045),
                DatasetFile(_KIEL + "imu_motion.json", "921023d7d38dd6af80580a181319ba10930d889e64dadf7e7da7e6f5410588ef", 640),
                DatasetFile(_KIEL + "imu_motion.tsv", "adf3d9123f60c0dd5ac9f9fc753731c6227455224f7f25a93d13af6fec4398b6", 4173939),
                DatasetFile(_KIEL + "omc_channels.tsv", "01af4762c5caecdde0408a390da323f317875a160c48d09b050d4abf2333c478", 6698),
                DatasetFile(_KIEL + "omc_motion.json", "d5a5298febd8bc1b8d54af0faf88c0a3b9f05de10f1399242bc472ffa4809bc7", 657),
                DatasetFile(_KIEL + "omc_motion.tsv", "8743223932b97818a90795167c248c9e204601fce6a1a9c204917af62a361038", 3825917),
                DatasetFile("motion_systemvalidation/sub-pp003/sub-pp003_scans.tsv", "37e26094cd8457a0f080f304c8272925fc14ccdfa4b065582ba7a83c7d8b2450", 514),
            ),
        ),
        DatasetSpec(
            name="awinda-obstacle-laps",
            title="IMU obstacle-crossing analysis (Sharafian): Xsens Awinda laps with obstacle crossings",
            upstream_url="https://github.com/ehsansharafianm/imu-obstacle-crossing-analysis.git",
            commit="8c106b3c7376229fadbdcc71679ba1f4aa62cba0",
            citation=("E. Sharafian M., imu-obstacle-crossing-analysis (Awinda / Dot IMU analysis pipeline), "
                      "github.com/ehsansharafianm/imu-obstacle-crossing-analysis, Test 4"),
            description=("8 Xsens MTw2 (Awinda) IMUs at 40 Hz, MT Manager 2022 text exports of Test 4 (the .mtb "
                         "left out), the Dot logger crossing labels, the OpenSim IMU mapping"),
            files=(
                DatasetFile("Analysis/Setup/myIMUMappings.xml", "d903cd7d65ca286064135d99fcd47e93745c316a56b888913d79991ef6170242", 3389),
                DatasetFile(_AW + "00B4AB22.txt", "419e662b993563c54ef5f39c94151eb88475ab4e7089ccda4c6958788d6397e1", 251822),
                DatasetFile(_AW + "00B4AB23.txt", "eca7a686cef6bc4ede258ec1d02772b0a72d5219a1fde0b92426df6108f7b4eb", 249801),
                DatasetFile(_AW + "00B4AB25.txt", "d027fa09c52e1f5446e767e40d9bcf7dcd97e6ce95b3c686bab8a1a8e97fc3c2", 251813),
                DatasetFile(_AW + "00B4AB26.txt", "5c3020095c80ddad188b6b39fe1369c23d9dff812e4caf9dbafb98fee3168bbb", 246100),
                DatasetFile(_AW + "00B4AB27.txt", "6ac4de4ceffebd76b73d2a70775dc1b024674269bfcafc171a033eb8472faf7c", 250584),
                DatasetFile(_AW + "00B4AB29.txt", "f8e389b77e83f8ad59004e64c46da4bd3baa9b4ceea40d5345faa590417525e0", 251754),
                DatasetFile(_AW + "00B4AB2B.txt", "2a43abb57787df15ce367459bc503e25796ab56c978e2145ce65f4c0ce83fcba", 250138),
                DatasetFile(_AW + "00B4AB2D.txt", "d35f1cf889f5737eedcd8e838dd806bf01c7801937f6a8814ee3b82826551048", 251412),
                DatasetFile("Data/Dot IMUs/Test 4/FeatureLog_IMU1_Subject4_Jun 18, 2026 12_50_38 PM.csv", "0be5a3b69defb593c0a18d5204ee2fa11ed76d7ccc2cf8c44d465a43f17a5352", 1989),
                DatasetFile("Data/Dot IMUs/Test 4/FeatureLog_IMU2_Subject4_Jun 18, 2026 12_50_38 PM.csv", "e5ecf122a0c9bba676127c874b708094e3c3d19332d7b55a9eb45856d6940de9", 1759),
                DatasetFile("Data/Dot IMUs/Test 4/Logger Subject 4 Jun 18, 2026 12_47_23 PM.txt", "e8a0af5f5cf726b56ecaf344356e03f5b0a3b3a83c6c0538566eaae49ed224f7", 40867),
                DatasetFile("UPSTREAM_Analysis_README.md", "62bbf4c5afaf51109d091a73dd8859f67095e89f2e7639a1274ee3507f8cc733", 24116,
                            upstream_path="Analysis/README.md"),
            ),
        ),
    )
}

#: where datasets live, relative to the workflow folder (gitignored)
EXTERNAL_DIR = "data/external"


def _spec(name: str) -> DatasetSpec:
    if name not in DATASETS:
        raise DataError(f"dataset {name!r}: unknown (expected one of {', '.join(DATASETS)})")
    return DATASETS[name]


def external_dir(base: str | os.PathLike | None = None) -> Path:
    """``base`` if given, else ``data/external`` below the working directory (the workflow folder the command
    runs in; never the installed package's folder, which a copy of the workflow or a non-editable install
    does not read)."""
    if base is not None:
        return Path(base)
    return Path.cwd() / EXTERNAL_DIR


def dataset_root(name: str, base: str | os.PathLike | None = None) -> Path:
    """``data/external/<name>`` (below ``base`` instead of ``data/external`` if given); the folder need not
    exist."""
    return external_dir(base) / _spec(name).name


def sha256_file(path: str | os.PathLike) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass
class Verification:
    name: str
    root: Path
    #: files whose sha256 matches
    ok: list[str]
    #: files absent
    missing: list[str]
    #: files present with another sha256
    mismatched: list[str]

    @property
    def present(self) -> bool:
        return self.root.is_dir() and bool(self.ok or self.mismatched)

    @property
    def verified(self) -> bool:
        return not self.missing and not self.mismatched

    @property
    def status(self) -> str:
        n = len(self.ok) + len(self.missing) + len(self.mismatched)
        if not self.present:
            return "absent"
        if self.verified:
            return f"present, verified ({n} files)"
        parts = []
        if self.missing:
            parts.append(f"{len(self.missing)} missing")
        if self.mismatched:
            parts.append(f"{len(self.mismatched)} with another sha256")
        return f"present, NOT verified ({', '.join(parts)} of {n} files)"


def verify(name: str, root: str | os.PathLike | None = None) -> Verification:
    """Check each listed file of dataset ``name`` below ``root`` (default :func:`dataset_root`)."""
    spec = _spec(name)
    root = Path(root) if root is not None else dataset_root(name)
    ok, missing, bad = [], [], []
    for f in spec.files:
        p = root / f.path
        if not p.is_file():
            missing.append(f.path)
        elif p.stat().st_size != f.size_bytes or sha256_file(p) != f.sha256:
            bad.append(f.path)
        else:
            ok.append(f.path)
    return Verification(name=name, root=root, ok=ok, missing=missing, mismatched=bad)


def _install(spec: DatasetSpec, source_of, target: Path, force: bool) -> Path:
    """Copy each file from ``source_of(file) -> Path`` into a partial folder, verify, rename to ``target``."""
    if target.exists():
        if verify(spec.name, target).verified and not force:
            return target
        if not force:
            raise DataError(f"{target}: folder: exists but does not verify against the registry "
                            f"({verify(spec.name, target).status}); pass --force to replace it")
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.parent / f".{spec.name}.partial"
    shutil.rmtree(partial, ignore_errors=True)
    try:
        for f in spec.files:
            src = source_of(f)
            if not src.is_file():
                raise DataError(f"{src}: file: missing (expected {f.path} of dataset {spec.name})")
            dst = partial / f.path
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)
            got = sha256_file(dst)
            if got != f.sha256:
                raise DataError(f"{src}: sha256: expected {f.sha256} ({f.path} of {spec.name} at "
                                f"{spec.commit[:12]}), got {got}")
        if target.exists():
            shutil.rmtree(target)
        partial.rename(target)
    finally:
        shutil.rmtree(partial, ignore_errors=True)
    return target


def fetch_from_mirror(name: str, mirror: str | os.PathLike, base: str | os.PathLike | None = None,
                      force: bool = False) -> Path:
    """Copy dataset ``name`` from a local mirror folder (same layout as :func:`dataset_root`), verifying each
    file's sha256; returns the dataset root. Nothing is left in place when a file is missing or differs."""
    spec = _spec(name)
    mirror = Path(mirror)
    if not mirror.is_dir():
        raise DataError(f"{mirror}: folder: missing (expected a mirror of {name} with {spec.files[0].path} ...)")
    return _install(spec, lambda f: mirror / f.path, dataset_root(name, base), force)


def _git(args: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=False)


def fetch_upstream(name: str, base: str | os.PathLike | None = None, force: bool = False,
                   url: str | None = None) -> Path:
    """Fetch the pinned commit of dataset ``name``'s upstream repository with git (``url`` overrides the
    registry's, e.g. a local mirror repository) and install the listed files, verified; returns the root.

    Only the pinned commit is fetched (shallow, blobs on demand where the server allows it); a server that
    refuses fetching by commit is cloned whole and the commit checked out.
    """
    spec = _spec(name)
    url = url or spec.upstream_url
    target = dataset_root(name, base)
    if target.exists() and verify(name, target).verified and not force:
        return target
    if shutil.which("git") is None:
        raise DataError(f"dataset {name}: git: not found (expected git on PATH to fetch {url}; or use --from DIR)")
    with tempfile.TemporaryDirectory(prefix=f"{name}-") as tmp:
        repo = Path(tmp) / "repo"
        r = _git(["init", "-q", str(repo)])
        if r.returncode != 0:
            raise DataError(f"dataset {name}: git init: failed ({' '.join(r.stderr.split())})")
        r = _git(["-c", "protocol.version=2", "fetch", "-q", "--depth", "1", "--filter=blob:none", url,
                  spec.commit], cwd=repo)
        if r.returncode != 0:
            r = _git(["fetch", "-q", url, "+refs/heads/*:refs/remotes/origin/*"], cwd=repo)
            if r.returncode != 0:
                raise DataError(f"{url}: git fetch: failed ({' '.join(r.stderr.split())[:300]}); expected the "
                                f"repository of {name} (no network? use --from DIR with a local mirror)")
        r = _git(["-c", "advice.detachedHead=false", "checkout", "-q", spec.commit, "--",
                  *[f.source_path for f in spec.files]], cwd=repo)
        if r.returncode != 0:
            raise DataError(f"{url}: commit {spec.commit}: expected it to hold the files of {name} "
                            f"({' '.join(r.stderr.split())[:300]})")
        return _install(spec, lambda f: repo / f.source_path, target, force)
