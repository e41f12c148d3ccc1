"""The project speaks of its current version alone: no history markers in the code, the config, the workflow,
the README or the design docs.

A history marker is a commit hash, an issue number, a word about how the work was organised ("helper", "the
fifth session", "this session"), a time of day ("this morning", "yesterday") or an absolute path of the
machine a text was written on (``/work/...``, ``/tmp/...``, ``/home/...``). A recording session (an Awinda
"session", onnxruntime's ``InferenceSession``) is no marker: "session" counts with a word that places it in
the history of the work (an ordinal, "previous", "this", "next", "earlier", "later"). History and measurement logs belong in
CHANGELOG.md and docs/notes/, which are not checked. Data are not history: sha256 pins (64 hex digits) and the
dataset registry's pinned upstream commits (``commit="..."``) are allowed. In Python files only prose is
checked (comments and strings, docstrings included), so an identifier such as onnxruntime's
``InferenceSession`` or a variable named ``session`` is no marker.
"""

from __future__ import annotations

import io
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: where the current version speaks: every text file under these (docs/notes/ and CHANGELOG.md are history)
CHECKED = ["src", "conf", "workflow", "Snakefile", "README.md", "docs"]
#: not the project's text: the measurement notes, caches and the build's egg-info (a copy of the README)
SKIPPED_DIRS = {"notes", "__pycache__", ".snakemake"}
TEXT_SUFFIXES = {".py", ".smk", ".yaml", ".yml", ".md", ".rst", ".txt", ".toml", ".cfg", ".json", ".sh", ""}

MARKERS = {
    # 7-40 hex digits with a digit and a letter among them, standing alone: an abbreviated or full commit
    "commit hash": re.compile(r"(?<![0-9A-Za-z_#./-])(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}"
                              r"(?![0-9A-Za-z_])"),
    "issue number": re.compile(r"\bissues? #?\d+", re.IGNORECASE),
    "who did the work": re.compile(r"\bhelpers?\b|\b(first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|"
                                   r"tenth|\d+(st|nd|rd|th)|previous|this|next|earlier|later)\s+sessions?\b",
                                   re.IGNORECASE),
    "time of day": re.compile(r"\b(this (morning|afternoon|evening)|yesterday|tonight|earlier today)\b",
                              re.IGNORECASE),
    "machine path": re.compile(r"(?<![\w.~])(/(work|tmp|home|Users|root|mnt|scratch|private)/|[A-Z]:\\Users\\)"),
    "tool name": re.compile(r"farm-studio|duplicates --change"),
}

#: the hex alphabet (a digest check's characters) is no hash
HEX_DIGITS = "0123456789abcdef"
#: a line holding one of these is data, not history (the dataset registry's pinned upstream commits)
ALLOWED_LINE = re.compile(r'\bcommit="[0-9a-f]{40}"')


def _prose(text: str, suffix: str) -> list[tuple[int, str]]:
    """(line number, text) of what is checked: for Python, its comments and strings; otherwise every line."""
    lines = text.splitlines()
    if suffix != ".py":
        return list(enumerate(lines, 1))
    out = []
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type in (tokenize.COMMENT, tokenize.STRING) or tok.type == getattr(tokenize, "FSTRING_MIDDLE", -1):
            s = tok.string
            if tok.type == tokenize.STRING and "f" in s[:s.find(s[-1])].lower():
                s = re.sub(r"\{[^{}\n]*\}", "{}", s)  # an f-string's replacement fields are code
            for k, line in enumerate(s.splitlines()):
                out.append((tok.start[0] + k, line))
    return out


def markers(text: str, suffix: str = ".md") -> list[tuple[int, str, str]]:
    """Every history marker of ``text`` as (line number, kind, matched text)."""
    found = []
    lines = text.splitlines()
    for n, line in _prose(text, suffix):
        if ALLOWED_LINE.search(lines[n - 1]):
            continue
        for kind, pattern in MARKERS.items():
            found += [(n, kind, m.group(0)) for m in pattern.finditer(line)
                      if not (kind == "commit hash" and m.group(0) in HEX_DIGITS)]
    return found


def _files() -> list[Path]:
    files = []
    for name in CHECKED:
        p = ROOT / name
        if p.is_file():
            files.append(p)
        elif p.is_dir():
            files += [f for f in sorted(p.rglob("*")) if f.is_file() and f.suffix in TEXT_SUFFIXES
                      and not any(part in SKIPPED_DIRS or part.endswith(".egg-info")
                                  for part in f.relative_to(ROOT).parts)]
    return files


@pytest.mark.parametrize("text, kind", [
    ("measured at 1938d22, load 7.6", "commit hash"),
    ("landed as `0e97a30` (table sample)", "commit hash"),
    ("the estimator of commit c716c04fa1b2", "commit hash"),
    ("the tracker (issue 11) gets", "issue number"),
    ("see issue #8", "issue number"),
    ("docs/realism.md, 'Lead swing placement (fifth session)'", "who did the work"),
    ("# helper dsio's Kiel figure", "who did the work"),
    ("Helpers shared by every stage", "who did the work"),
    ("measured this session (helper kiel)", "who did the work"),
    ("the previous session's run", "who did the work"),
    ("this morning's run (a337207)", "time of day"),
    ("fetched with --from /work/shared/datasets/xu", "machine path"),
    ("a clone in /tmp/abc", "machine path"),
    ("/home/me/obstacle_phase/data", "machine path"),
    ("run farm-studio look first", "tool name"),
])
def test_each_kind_of_marker_is_found(text, kind):
    assert kind in {k for _, k, _ in markers(text)}


@pytest.mark.parametrize("text", [
    "sha256 adf3d9123f60c0dd5ac9f9fc753731c6227455224f7f25a93d13af6fec4398b6 of the file",
    '            commit="81849cf5933952953544c9ea48591ac191d81bc2",',
    "max_epochs: 2000000, time_macs_per_ms: 11000000.0, 1e-12, 0.0005, colour #1f77b4ff",
    "an onnxruntime InferenceSession on one thread; data/external/<name>/ and results/tables/",
    "relative paths: ../shared/datasets/NAME, ~/tmp/x, src/obstacle_phase/tmp/x",
    "the tissue 3 mm thick",
    "every Test N folder is a session; one session had no stance; the Awinda session's sensors",
    "a second onnxruntime InferenceSession; the strapdown integrator; any(c not in \"0123456789abcdef\")",
])
def test_data_and_ordinary_words_are_no_markers(text):
    assert markers(text) == []


def test_python_identifiers_are_not_prose():
    code = ('session = load(folder)\nif "pelvis" not in session:\n    raise ValueError(f"{folder}: no pelvis")\n'
            'name = f"awinda {session.name}: {sorted(session)}"\n')
    assert markers(code, ".py") == []
    assert sorted(k for _, k, _ in markers('x = 1  # measured by helper x at 1938d22\n', ".py")) == [
        "commit hash", "who did the work"]
    assert [k for _, k, _ in markers('"""Docstring of the fifth session."""\n', ".py")] == ["who did the work"]


def test_the_checked_files_hold_no_history_markers():
    files = _files()
    assert any(f.suffix == ".py" for f in files) and (ROOT / "README.md") in files
    bad = [f"{f.relative_to(ROOT)}:{n}: {kind}: {hit!r}"
           for f in files for n, kind, hit in markers(f.read_text(encoding="utf-8", errors="replace"), f.suffix)]
    assert not bad, ("history markers (move history to CHANGELOG.md or docs/notes/):\n" + "\n".join(bad))


def test_every_doc_named_in_the_checked_files_exists():
    """A path ``docs/....md`` (or ``.json``) named in code, config, workflow or README is a file of the repo."""
    pattern = re.compile(r"(?<![\w/])docs/[\w./-]*\w\.(?:md|json)")
    missing = sorted({f"{f.relative_to(ROOT)}: {m}" for f in _files()
                      for m in pattern.findall(f.read_text(encoding="utf-8", errors="replace"))
                      if not (ROOT / m).is_file()})
    assert not missing, "documents named but not in the repository:\n" + "\n".join(missing)
