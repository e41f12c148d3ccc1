"""What reads a dataset reads only what the registry pins: check_external, keep_verified, is_pinned, and the
workflow refusing a dataset that does not verify when it is parsed (issue 20 item 6)."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from obstacle_phase.cli import main
from obstacle_phase.datasets import registry as reg
from obstacle_phase.errors import DataError
from obstacle_phase.paths import EXTERNAL_ENV

REPO = Path(__file__).resolve().parents[1]
SHARED = next((p for p in (REPO.parent / "shared" / "datasets", Path("/work/shared/datasets")) if p.is_dir()), None)
FILES = {"Datasets/AB01/Left.xlsx": b"left workbook bytes", "Datasets/AB01/Right.xlsx": b"right workbook",
         "README.md": b"x\n" * 100}


@pytest.fixture
def toy(monkeypatch, tmp_path):
    """A registered dataset 'toy' fetched into tmp_path/external; returns (external folder, warnings list)."""
    monkeypatch.delenv(EXTERNAL_ENV, raising=False)
    mirror = tmp_path / "mirror"
    for rel, data in FILES.items():
        (mirror / rel).parent.mkdir(parents=True, exist_ok=True)
        (mirror / rel).write_bytes(data)
    spec = reg.DatasetSpec(name="toy", title="toy", upstream_url="https://example.invalid/x.git", commit="0" * 40,
                           citation="nobody", description="three files",
                           files=tuple(reg.DatasetFile(rel, hashlib.sha256(d).hexdigest(), len(d))
                                       for rel, d in FILES.items()))
    monkeypatch.setattr(reg, "DATASETS", {"toy": spec})
    monkeypatch.setattr(reg, "_WARNED", set())
    base = tmp_path / "external"
    reg.fetch_from_mirror("toy", mirror, base)
    return base


def _books(base):
    return sorted(str(p) for p in (base / "toy").glob("Datasets/AB*/*.xlsx"))


def test_a_verified_copy_gives_its_pinned_files_and_no_warning(toy):
    said = []
    assert list(reg.check_external(toy, said.append)) == ["toy"] and said == []
    assert reg.keep_verified(_books(toy), toy, said.append) == _books(toy) and len(_books(toy)) == 2


def test_an_extra_subject_folder_is_listed_and_left_out(toy, capsys):
    extra = toy / "toy" / "Datasets" / "AB09"
    extra.mkdir()
    (extra / "Left.xlsx").write_bytes(b"someone else's subject")
    said = []
    kept = reg.keep_verified(_books(toy), toy, said.append)
    assert len(_books(toy)) == 3 and kept == [b for b in _books(toy) if "AB09" not in b]
    assert said == [(f"{toy / 'toy'}: 1 file(s) the registry does not pin, left out (unverified): "
                     "Datasets/AB09/Left.xlsx")]
    v = reg.verify("toy", toy / "toy")
    assert v.verified and v.unexpected == ["Datasets/AB09/Left.xlsx"]
    assert main(["datasets", "list", "--dir", str(toy)]) == 0  # `datasets list` says so too
    assert "1 file(s) the registry does not pin, left out: Datasets/AB09/Left.xlsx" in capsys.readouterr().out
    reg.keep_verified(_books(toy), toy, said.append)
    assert len(said) == 1  # one warning per parse, not one per call


def test_a_dataset_that_does_not_verify_is_refused_in_one_line(toy, monkeypatch):
    (toy / "toy" / "Datasets" / "AB01" / "Left.xlsx").write_bytes(b"left workbook bytez")
    with pytest.raises(DataError) as exc:
        reg.keep_verified(_books(toy), toy)
    msg = str(exc.value)
    assert "\n" not in msg and msg.startswith(f"{toy / 'toy' / 'Datasets' / 'AB01' / 'Left.xlsx'}: sha256 differs")
    assert "NOT verified (1 with another sha256 of 3 files)" in msg and "datasets fetch toy --force" in msg
    (toy / "toy" / "README.md").unlink()
    (toy / "toy" / "Datasets" / "AB01" / "Left.xlsx").write_bytes(FILES["Datasets/AB01/Left.xlsx"])
    with pytest.raises(DataError, match=r"README.md: missing \(a file the registry pins\)"):
        reg.check_external(toy)
    # fixtures laid out like a dataset: used when asked for, with one warning line
    monkeypatch.setenv(EXTERNAL_ENV, "unverified")
    said = []
    assert reg.keep_verified(_books(toy), toy, said.append) == _books(toy)
    assert len(said) == 1 and "dataset NOT verified" in said[0] and "README.md: missing" in said[0]


def test_a_folder_that_is_no_dataset_is_left_out_with_a_warning(toy):
    (toy / "mine").mkdir()
    (toy / ".toy.partial").mkdir()  # a fetch in progress: not ours to judge
    said = []
    assert list(reg.check_external(toy, said.append)) == ["toy"]
    assert said == [f"{toy / 'mine'}: not a registered dataset (expected one of toy); left out"]
    assert reg.keep_verified([str(toy / "mine" / "a.xlsx")], toy, said.append) == []


def test_is_pinned_answers_for_files_and_folders(toy):
    root = toy / "toy"
    assert reg.is_pinned(root / "Datasets" / "AB01" / "Left.xlsx", toy)
    assert reg.is_pinned(root / "Datasets" / "AB01", toy)
    (root / "Datasets" / "AB02").mkdir()
    (root / "Datasets" / "AB02" / "Left.xlsx").write_bytes(b"new subject")
    assert not reg.is_pinned(root / "Datasets" / "AB02", toy)  # a new subject
    assert not reg.is_pinned(root / "Datasets" / "AB02" / "Left.xlsx", toy)
    assert not reg.is_pinned(root / "Datasets", toy)  # holds an unpinned file
    (root / "Datasets" / "AB03").mkdir()
    assert not reg.is_pinned(root / "Datasets" / "AB03", toy)  # empty
    assert not reg.is_pinned(toy / "elsewhere", toy)


def test_the_registry_pins_every_awinda_test_of_the_mirror():
    spec = reg.DATASETS["awinda-obstacle-laps"]
    tests = {Path(f.path).parts[2] for f in spec.files if f.path.startswith("Data/Awinda IMUs/")}
    assert tests == {"Test 4", "Test 6", "Test 7", "Test 8", "Test 9", "Test 10"}
    for t in tests:  # eight sensors each
        assert sum(f.path.startswith(f"Data/Awinda IMUs/{t}/MT_") for f in spec.files) == 8


def test_fetch_force_onto_a_file_or_a_symlink_is_one_line_and_touches_nothing(toy, tmp_path, capsys):
    mirror = tmp_path / "mirror"
    target = toy / "toy"
    shutil.rmtree(target)
    target.write_text("a file in the way\n")
    assert main(["datasets", "fetch", "toy", "--force", "--from", str(mirror), "--dir", str(toy)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a file; expected the dataset folder" in err
    assert target.read_text() == "a file in the way\n"
    target.unlink()
    elsewhere = tmp_path / "kept"
    elsewhere.mkdir()
    (elsewhere / "precious.txt").write_text("mine")
    target.symlink_to(elsewhere, target_is_directory=True)
    assert main(["datasets", "fetch", "toy", "--force", "--from", str(mirror), "--dir", str(toy)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is a symbolic link" in err and "remove the link first" in err
    assert (elsewhere / "precious.txt").read_text() == "mine" and target.is_symlink()


# ------------------------------------------------------------------------------------------------- workflow
def _copy_with_xu(root: Path) -> Path:
    shutil.copy(REPO / "Snakefile", root / "Snakefile")
    for d in ("workflow", "conf", "src"):
        shutil.copytree(REPO / d, root / d, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info",
                                                                             ".snakemake", "results"))
    reg.fetch_from_mirror("xu2025-cross-obstacle", SHARED / "xu2025-cross-obstacle", root / "data" / "external")
    return root


def _dry_run(root: Path, *targets: str):
    env = {k: v for k, v in os.environ.items() if k != EXTERNAL_ENV}
    env["PYTHONPATH"] = str(root / "src")
    cmd = [sys.executable, "-m", "snakemake", "-n", *targets, "--directory", str(root), "-s", str(root / "Snakefile"),
           "--config", 'overrides=["real.n_chunks=1"]']
    return subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=600, check=False)


@pytest.mark.skipif(SHARED is None, reason="no ../shared/datasets mirror")
def test_the_workflow_plans_only_pinned_files_and_refuses_a_tampered_dataset(tmp_path):
    root = _copy_with_xu(tmp_path)
    xu = root / "data" / "external" / "xu2025-cross-obstacle"
    shutil.copytree(xu / "Datasets" / "AB01", xu / "Datasets" / "AB09")  # an extra subject folder
    proc = _dry_run(root, "real_phase", "realism")
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text[-3000:]
    assert "Datasets/AB08/Right.xlsx" in text  # the pinned workbooks are the jobs' inputs
    warned = [ln for ln in text.splitlines() if "AB09" in ln]
    assert len(warned) == 1 and warned[0].startswith("warning: ") and "left out (unverified)" in warned[0]
    with open(xu / "Datasets" / "AB03" / "Right.xlsx", "ab") as fh:
        fh.write(b"\0")
    proc = _dry_run(root, "all")
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    err = [ln for ln in proc.stderr.splitlines() if ln.startswith("error:")]
    assert len(err) == 1 and "Datasets/AB03/Right.xlsx: sha256 differs from the registry's pin" in err[0]
