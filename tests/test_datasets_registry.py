"""Dataset registry (datasets/registry.py) and ``obstacle-phase datasets list|fetch``."""

from __future__ import annotations

import hashlib
import re
import subprocess
from pathlib import Path

import pytest

from obstacle_phase.cli import main
from obstacle_phase.datasets import registry as reg
from obstacle_phase.errors import DataError

REPO = Path(__file__).resolve().parents[1]
#: the mirror beside the clone, else the fetched copies (``obstacle-phase datasets fetch``, as .ci/run does:
#: the same layout, each file verified when it was copied)
SHARED = next((p for p in (REPO.parent / "shared" / "datasets", REPO / "data" / "external") if p.is_dir()), None)


def test_registry_lists_the_three_sets_pinned_with_hashes(monkeypatch, tmp_path):
    assert list(reg.DATASETS) == ["xu2025-cross-obstacle", "kiel2021-obstacle-bids", "awinda-obstacle-laps"]
    for name, spec in reg.DATASETS.items():
        assert re.fullmatch(r"[0-9a-f]{40}", spec.commit) and spec.upstream_url.startswith("https://github.com/")
        assert spec.licence == "no licence stated" and spec.citation
        assert spec.files and all(re.fullmatch(r"[0-9a-f]{64}", f.sha256) and f.size_bytes > 0
                                  for f in spec.files)
        assert len({f.path for f in spec.files}) == len(spec.files)
    monkeypatch.chdir(tmp_path)  # the working directory's data/external, wherever the package is installed
    for name in reg.DATASETS:
        assert reg.dataset_root(name) == tmp_path / "data" / "external" / name
    assert "data/external/" in (REPO / ".gitignore").read_text().split()
    with pytest.raises(DataError, match="dataset 'nope': unknown"):
        reg.dataset_root("nope")


def _fake_dataset(monkeypatch, tmp_path, commit="0" * 40, url="https://example.invalid/x.git"):
    """A registered dataset 'toy' of two files written here; returns (spec, mirror folder)."""
    mirror = tmp_path / "mirror"
    files = {"Datasets/AB01/Left.xlsx": b"left workbook bytes", "sub dir/a b.txt": b"x\n" * 100}
    for rel, data in files.items():
        (mirror / rel).parent.mkdir(parents=True, exist_ok=True)
        (mirror / rel).write_bytes(data)
    spec = reg.DatasetSpec(name="toy", title="toy", upstream_url=url, commit=commit, citation="nobody",
                           description="two files",
                           files=tuple(reg.DatasetFile(rel, hashlib.sha256(d).hexdigest(), len(d))
                                       for rel, d in files.items()))
    monkeypatch.setitem(reg.DATASETS, "toy", spec)
    return spec, mirror


def test_fetch_from_a_mirror_copies_and_verifies(monkeypatch, tmp_path):
    _, mirror = _fake_dataset(monkeypatch, tmp_path)
    base = tmp_path / "external"
    root = reg.fetch_from_mirror("toy", mirror, base)
    assert root == base / "toy" and reg.verify("toy", root).verified
    assert (root / "sub dir" / "a b.txt").read_bytes() == b"x\n" * 100
    # a tampered copy is reported, and refused as a target without --force
    (root / "sub dir" / "a b.txt").write_bytes(b"changed")
    assert reg.verify("toy", root).status == "present, NOT verified (1 with another sha256 of 2 files)"
    with pytest.raises(DataError, match="exists but does not verify"):
        reg.fetch_from_mirror("toy", mirror, base)
    assert reg.fetch_from_mirror("toy", mirror, base, force=True) == root and reg.verify("toy", root).verified


def test_fetch_from_a_bad_mirror_leaves_nothing(monkeypatch, tmp_path):
    _, mirror = _fake_dataset(monkeypatch, tmp_path)
    (mirror / "sub dir" / "a b.txt").write_bytes(b"not the registered bytes")
    base = tmp_path / "external"
    with pytest.raises(DataError) as exc:
        reg.fetch_from_mirror("toy", mirror, base)
    msg = str(exc.value)
    assert msg.startswith(f"{mirror / 'sub dir' / 'a b.txt'}: sha256: expected ") and "\n" not in msg
    assert not (base / "toy").exists() and list(base.iterdir()) == []  # no partial folder left
    (mirror / "sub dir" / "a b.txt").unlink()
    with pytest.raises(DataError, match=r"a b\.txt: file: missing \(expected sub dir/a b\.txt of dataset toy\)"):
        reg.fetch_from_mirror("toy", mirror, base)
    assert list(base.iterdir()) == []


def _git(*args, cwd):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=cwd, check=True,
                   capture_output=True)


@pytest.mark.parametrize("refuse_by_commit", [False, True])
def test_fetch_upstream_clones_the_pinned_commit(monkeypatch, tmp_path, refuse_by_commit):
    """A local bare repository stands in for GitHub; the pinned commit is not the branch head (a later commit
    changes a file), so only a checkout of that commit verifies. A server may refuse a fetch by commit (old
    protocol without uploadpack.allowAnySHA1InWant; simulated here): the whole-repository fallback must
    then work."""
    if refuse_by_commit:
        real_git = reg._git
        calls = []

        def git(args, cwd=None):
            calls.append(args)
            if "fetch" in args and "--depth" in args:
                return subprocess.CompletedProcess(args, 128, "", "error: Server does not allow request")
            return real_git(args, cwd)

        monkeypatch.setattr(reg, "_git", git)
    _, mirror = _fake_dataset(monkeypatch, tmp_path)
    work = tmp_path / "work"
    _git("init", "-q", str(work), cwd=tmp_path)
    for p in mirror.rglob("*"):
        if p.is_file():
            dst = work / p.relative_to(mirror)
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_bytes(p.read_bytes())
    _git("add", "-A", cwd=work)
    _git("commit", "-qm", "data", cwd=work)
    pinned = subprocess.run(["git", "rev-parse", "HEAD"], cwd=work, capture_output=True, text=True,
                            check=True).stdout.strip()
    (work / "sub dir" / "a b.txt").write_bytes(b"later edit")
    _git("commit", "-qam", "later", cwd=work)
    bare = tmp_path / "upstream.git"
    _git("clone", "-q", "--bare", str(work), str(bare), cwd=tmp_path)
    _git("config", "uploadpack.allowFilter", "true", cwd=bare)
    _fake_dataset(monkeypatch, tmp_path / "again", commit=pinned, url=bare.as_uri())
    base = tmp_path / "external"
    root = reg.fetch_upstream("toy", base)
    assert root == base / "toy" and reg.verify("toy", root).verified
    assert (root / "sub dir" / "a b.txt").read_bytes() == b"x\n" * 100  # the pinned commit's bytes
    if refuse_by_commit:
        assert any("+refs/heads/*:refs/remotes/origin/*" in c for c in calls)


def test_fetch_upstream_without_network_is_one_line(monkeypatch, tmp_path):
    _fake_dataset(monkeypatch, tmp_path, url=(tmp_path / "no-such-repo.git").as_uri())
    with pytest.raises(DataError) as exc:
        reg.fetch_upstream("toy", tmp_path / "external")
    assert "git fetch: failed" in str(exc.value) and "--from DIR" in str(exc.value)
    assert "\n" not in str(exc.value) and not (tmp_path / "external" / "toy").exists()


def test_cli_list_and_fetch(monkeypatch, tmp_path, capsys):
    _, mirror = _fake_dataset(monkeypatch, tmp_path)
    base = tmp_path / "external"
    assert main(["datasets", "list", "--root", str(base)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^toy\s+absent\s", out, flags=re.MULTILINE) and "no licence stated" in out
    assert main(["datasets", "fetch", "toy", "--from", str(mirror), "--root", str(base)]) == 0
    assert capsys.readouterr().out.strip() == f"{base / 'toy'}: present, verified (2 files)"
    assert main(["datasets", "list", "--root", str(base)]) == 0
    assert re.search(r"^toy\s+present, verified \(2 files\)", capsys.readouterr().out, flags=re.MULTILINE)
    assert main(["datasets", "fetch", "--root", str(base)]) == 1
    assert "datasets fetch: NAME: missing" in capsys.readouterr().err


def test_fetch_fills_the_working_directorys_workflow_not_the_installed_package(monkeypatch, tmp_path, capsys):
    """Run from a copy of the workflow (or with --root COPY), a fetch lands in the copy's data/external."""
    _, mirror = _fake_dataset(monkeypatch, tmp_path)
    installed = REPO / "data" / "external" / "toy"
    assert not installed.exists()
    copy = tmp_path / "copy"
    copy.mkdir()
    monkeypatch.chdir(copy)
    assert main(["datasets", "fetch", "toy", "--from", str(mirror)]) == 0
    assert capsys.readouterr().out.strip() == f"{copy / 'data' / 'external' / 'toy'}: present, verified (2 files)"
    other = tmp_path / "other copy"
    other.mkdir()
    assert main(["--root", str(other), "datasets", "fetch", "toy", "--from", str(mirror)]) == 0
    assert reg.verify("toy", other / "data" / "external" / "toy").verified and Path.cwd() == copy
    assert main(["--root", str(other), "datasets", "list"]) == 0
    assert re.search(r"^toy\s+present, verified", capsys.readouterr().out, flags=re.MULTILINE)
    assert not installed.exists()
    assert main(["--root", str(tmp_path / "nowhere"), "datasets", "list"]) == 1
    assert "--root" in capsys.readouterr().err


@pytest.mark.skipif(SHARED is None, reason="no ../shared/datasets mirror")
@pytest.mark.parametrize("name", list(reg.DATASETS))
def test_the_shared_mirror_verifies_against_the_registry(name):
    if not (SHARED / name).is_dir():
        pytest.skip(f"{name} not in {SHARED}")
    v = reg.verify(name, SHARED / name)
    assert v.verified, v.status
