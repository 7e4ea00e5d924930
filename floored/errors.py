"""The one error type that bad input raises, so callers can report it in one line."""

from __future__ import annotations

import traceback
from pathlib import Path


class InputError(Exception):
    """Bad input: what is wrong, in which file, and where in it.

    The command line prints ``str(error)`` on one line and exits with status 2;
    nothing else in floored raises for bad user data.
    """

    def __init__(self, message: str, file: str | None = None, where: str | None = None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.where = where

    def in_file(self, file: str) -> InputError:
        """Return this error with ``file`` attached (keeps an already set file)."""
        if self.file is None:
            self.file = str(file)
        return self

    def __str__(self) -> str:
        parts = [p for p in (self.file, self.where) if p]
        parts.append(self.message)
        return ": ".join(parts)


class OutputError(Exception):
    """floored was about to write a file that it could not read back (a bug, not bad
    input): the command line reports it as an internal error (exit 1) and the old file
    is kept, because the check runs before the atomic rename."""

    def __init__(self, message: str, file: str | None = None):
        message = " ".join(message.split())  # a reader's message may hold line breaks
        super().__init__(message)
        self.message = message
        self.file = file

    def __str__(self) -> str:
        where = f"{self.file}: " if self.file else ""
        return f"{where}{self.message}"


def one_line_error(exc: BaseException) -> str:
    """An unexpected exception as one line with where it was raised, for reports."""
    tb = traceback.extract_tb(exc.__traceback__)
    where = f" ({Path(tb[-1].filename).name}:{tb[-1].lineno})" if tb else ""
    return f"{type(exc).__name__}: {exc}{where}".replace("\n", " ")
