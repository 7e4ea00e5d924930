"""Writing an export's files: all of them or none, each one atomically."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from floored.errors import InputError
from floored.io.atomic import (
    atomic_output,
    discard_temporary,
    fsync_folder,
    sigterm_held,
    stage_file,
)


def write_all(files: dict[Path, bytes]) -> list[Path]:
    """Write every file, or leave none of them behind.

    Each file goes to a synced temporary beside its target
    (:func:`floored.io.atomic.stage_file`). Only when every temporary is written are they
    renamed into place, so a failure while writing (disk full, no permission, a target
    that is a folder) removes them all and leaves every target as it was. Before the
    renames each old target is kept aside as a hard link; should a rename fail, the
    targets already replaced get their old content back, or are removed when they are
    new. Raises InputError naming the file that failed.

    Under kill -9 the files are each whole (old or new), and all old until the first
    rename; a kill in the microseconds between the renames can leave some new and some
    old (a rename is atomic per file: ``bench/kill_campaign.py`` counts it as *mixed,
    then new*, and met it once in 10 kills of ``make test``), which the next export of
    the same target replaces (the links kept aside are then removed as stale
    temporaries). Under SIGTERM the renames are all done first (the signal is held
    back during them) and then all rolled back, as on any error.
    """
    if len(files) == 1:
        path, data = next(iter(files.items()))
        try:
            with atomic_output(path) as handle:
                handle.write(data)
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror or exc}", file=str(path)) from None
        return [path]
    current = next(iter(files))
    staged: dict[Path, str] = {}
    kept: dict[Path, str] = {}
    done: list[Path] = []
    try:
        for path, data in files.items():
            current = path
            staged[path] = stage_file(path, data)
        for path in files:
            current = path
            with sigterm_held():  # a SIGTERM here must not lose track of the link
                link = _link_aside(path) if path.exists() else None
                if link is not None:
                    kept[path] = link
        # SIGTERM waits until every file is renamed and recorded, so its roll-back sees
        # them all (one that came between a rename and its record left that file new
        # and the others old: 1 of 30 SIGTERM kills of the occupancy map).
        with sigterm_held():
            for path in files:
                current = path
                os.replace(staged[path], path)
                del staged[path]
                done.append(path)
    except OSError as exc:
        with sigterm_held():
            _roll_back(done, kept)
        raise InputError(f"cannot write: {exc.strerror or exc}", file=str(current)) from None
    except BaseException:
        with sigterm_held():
            _roll_back(done, kept)
        raise
    finally:
        with sigterm_held():  # a SIGTERM in this loop left the old files' links behind
            for tmp in [*staged.values(), *kept.values()]:
                discard_temporary(tmp)
    for folder in {p.parent for p in files}:
        fsync_folder(folder if str(folder) else Path("."))
    return list(files)


def _link_aside(path: Path) -> str | None:
    """A hard link to the old ``path`` under a temporary's name, for a roll-back (None
    where the file system has no hard links: the files are then replaced without one)."""
    name = str(path.with_name(f".{path.name}.{os.getpid()}.{os.urandom(4).hex()}.tmp"))
    try:
        os.link(path, name)
    except OSError:
        return None
    return name


def _roll_back(done: list[Path], kept: dict[Path, str]) -> None:
    """Give the replaced targets their old content back; remove the new ones."""
    for path in reversed(done):
        with contextlib.suppress(OSError):
            if path in kept:
                os.replace(kept.pop(path), path)
            else:
                os.unlink(path)
