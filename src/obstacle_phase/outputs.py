"""No output may be an input: the one check every command that writes files makes before it reads anything.

``check_outputs(command, outputs, inputs, folders)`` raises a one-line :class:`~obstacle_phase.errors.ConfigError`
when a file to be written resolves (symbolic links and ``..`` followed, hard links compared by inode) to one of
the command's inputs or to another of its outputs, or is an existing folder, or lies under an existing file; and
when a folder to be written into is an existing file. Standard library only.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from obstacle_phase.errors import ConfigError

Named = Iterable[tuple[str, "str | os.PathLike | None"]]


def _same(a: Path, b: Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)  # hard links, bind mounts
    except OSError:
        return False


def check_outputs(command: str, outputs: Named, inputs: Named = (), folders: Named = ()) -> None:
    """Refuse outputs that would overwrite an input or each other, or that are folders (see module).

    ``outputs``, ``inputs``, ``folders``: ``(label, path)`` pairs, the label as the user knows the path (an
    option such as ``--figure``, or ``RECORDING``); ``None`` paths are skipped.
    """
    outs = [(label, Path(p)) for label, p in outputs if p is not None]
    ins = [(label, Path(p)) for label, p in inputs if p is not None]
    for label, p in folders:
        if p is not None and Path(p).exists() and not Path(p).is_dir():
            raise ConfigError(f"{command} {label} {p}: is a file; expected a folder to write into")
    for label, p in outs:
        if p.is_dir():
            raise ConfigError(f"{command} {label} {p}: is a folder; expected a file path to write")
        for up in p.parents:  # a file where the output's folder must be (the folder could never be made)
            if up.exists():
                if not up.is_dir():
                    raise ConfigError(f"{command} {label} {p}: {up} is a file; expected a folder to write into")
                break
        for in_label, q in ins:
            if _same(p, q):
                raise ConfigError(f"{command} {label} {p}: is the input {in_label} ({q}); expected a path that "
                                  "is not one of the command's inputs")
    for i, (label, p) in enumerate(outs):
        for label2, q in outs[i + 1:]:
            if _same(p, q):
                raise ConfigError(f"{command} {label} and {label2}: both are {p}; expected two different files")
