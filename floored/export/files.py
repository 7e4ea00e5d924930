"""Writing an export's files: all of them or none, each one atomically."""

from __future__ import annotations

import contextlib
from pathlib import Path

from floored.errors import InputError
from floored.io.atomic import atomic_output


def write_all(files: dict[Path, bytes]) -> list[Path]:
    """Write every file, or leave none of them behind.

    Each file goes to a temporary beside its target (:func:`floored.io.atomic.atomic_output`);
    only when every temporary is written and synced are they renamed into place, so a
    failure on the last file (disk full, no permission) removes all the temporaries and
    leaves every target as it was. Raises InputError naming the file that failed.
    """
    current: Path | None = None
    try:
        with contextlib.ExitStack() as stack:
            for path, data in files.items():
                current = path
                stack.enter_context(atomic_output(path)).write(data)
            current = None
    except OSError as exc:
        raise InputError(
            f"cannot write: {exc.strerror or exc}", file=str(current or next(iter(files)))
        ) from None
    return list(files)
