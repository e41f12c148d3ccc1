"""The ``obstacle-phase`` command line as a whole: --version, --help, and --root (paths follow the working
directory, or the folder given, never the installed package's folder)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from obstacle_phase import __version__
from obstacle_phase.cli import main

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "obstacle_phase.cli", *args], cwd=cwd, capture_output=True, check=False,
                          text=True, timeout=120)


def test_version(tmp_path):
    proc = _cli("--version", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stdout.strip() == f"obstacle-phase {__version__}"


def test_help_says_where_paths_are_taken_from(tmp_path):
    text = " ".join(_cli("--help", cwd=tmp_path).stdout.split())
    assert "--root DIR" in text and "default: the working directory" in text
    assert "not below the installed package" in text
    datasets = " ".join(_cli("datasets", "--help", cwd=tmp_path).stdout.split())
    assert "--dir DIR" in datasets and "data/external below the workflow folder" in datasets


def test_root_runs_the_command_in_that_folder_and_restores_the_working_directory(tmp_path, capsys, monkeypatch):
    """`import` writes below --root's data/raw (its default --out-dir) and `info` reads a path relative to it;
    the caller's working directory is unchanged and holds nothing."""
    copy, caller = tmp_path / "copy", tmp_path / "caller"
    (copy / "data" / "raw").mkdir(parents=True)
    caller.mkdir()
    shutil.copy(FIXTURES / "subjects.csv", copy / "data" / "raw" / "subjects.csv")
    monkeypatch.chdir(caller)
    assert main(["--root", str(copy), "import", "--mocap", str(FIXTURES / "cortex_tab_zup.trc"),
                 "--imu", str(FIXTURES / "xsens_mtmanager_old.csv"), "--subject", "A", "--trial", "t03",
                 "--obstacle-height-mm", "200", "--obstacle-length-mm", "150", "--obstacle-distance-mm", "120"]) == 0
    assert capsys.readouterr().out.strip() == "data/raw/A/t03.mcap"
    assert (copy / "data" / "raw" / "A" / "t03.mcap").is_file()
    assert Path.cwd() == caller and list(caller.iterdir()) == []
    assert main(["--root", str(copy), "info", "data/raw/A/t03.mcap"]) == 0
    assert "/mocap/markers" in capsys.readouterr().out


def test_rulegraph_outside_a_workflow_folder_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["rulegraph", "--check"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--root" in err and err.count("\n") == 1
    assert Path.cwd() == tmp_path


@pytest.mark.parametrize("argv", [["--root", "missing", "info", "x.mcap"]])
def test_a_missing_root_is_one_line(tmp_path, capsys, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 1
    assert "--root missing: not a folder" in capsys.readouterr().err
    assert os.getcwd() == str(tmp_path)
