"""Atomic file writes: a reader sees the old file or the new one, never half of one."""

from __future__ import annotations

import contextlib
import errno
import glob
import os
import re
import signal
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import BinaryIO

from floored.errors import InputError

_LIVE: set[str] = set()
"""Temporary files being written now, removed by the SIGTERM handler."""

_STARTED = time.time()
"""When this process began writing files (this module's import): a stale temporary is
older (see :func:`remove_stale_temporaries`)."""


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """Yield a binary file that replaces ``path`` only when the block ends without error.

    The data goes to a temporary file ``.NAME.PID.XXXXXXXX.tmp`` in the same folder, is
    fsynced, then renamed over ``path`` (atomic on POSIX); the folder is fsynced so the
    rename survives a crash. On any error (and on SIGTERM, see
    :func:`sigterm_cleanup`) the temporary file is removed and ``path`` is left
    as it was; temporaries that a killed process left for the same target are removed
    first. A ``path`` that is a folder is refused before anything is written.
    """
    target = Path(path)
    fd, tmp_name = new_temporary(target)
    try:
        with os.fdopen(fd, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp_name)
        raise
    finally:
        _LIVE.discard(tmp_name)
    fsync_folder(_folder(target))


def new_temporary(target: Path) -> tuple[int, str]:
    """Create the temporary file for ``target`` (open descriptor, name), with the
    target's permissions, after refusing a folder and removing stale temporaries."""
    if target.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a folder", str(target))
    remove_stale_temporaries(target)
    # SIGTERM is held back between creating the file and recording it in _LIVE, so that
    # the handler of sigterm_cleanup always knows every temporary there is.
    with sigterm_held():
        try:
            fd, tmp_name = tempfile.mkstemp(
                prefix=_prefix(target), suffix=".tmp", dir=_folder(target)
            )
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror or exc}", file=str(target)) from None
        _LIVE.add(tmp_name)
    try:
        os.chmod(tmp_name, _mode_for(target))
    except BaseException:
        os.close(fd)
        discard_temporary(tmp_name)
        raise
    return fd, tmp_name


_HELD = [0]
"""How deep the main thread is in :func:`sigterm_held` blocks."""
_PENDING: list[int] = []
"""A SIGTERM that :func:`sigterm_cleanup`'s handler held back, handled when the
outermost held block ends."""


@contextlib.contextmanager
def sigterm_held() -> Iterator[None]:
    """Hold SIGTERM back inside the block; a SIGTERM sent meanwhile is handled when it
    ends.

    Both ways: the signal is blocked for this thread (for SIGTERM's default action),
    and :func:`sigterm_cleanup`'s handler, which Python always runs in the main thread,
    only records a SIGTERM that arrives inside the block. Blocking alone did not hold
    it: a process-wide signal goes to any thread that does not block it (the numerical
    libraries' worker threads), and Python then runs its handler in the main thread
    anyway; a SIGTERM while an occupancy export cleaned up left the old files' links
    kept aside for its roll-back (5 of 66 SIGTERM kills)."""
    try:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
    except (AttributeError, OSError, ValueError):  # no pthread_sigmask here
        previous = None
    # Only the main thread's blocks count: the handler runs there, and a SIGTERM held
    # for another thread's block (a threaded batch's writer) would be handled by raising
    # SystemExit in that thread, which does not end the process.
    main = threading.current_thread() is threading.main_thread()
    _HELD[0] += main
    try:
        yield
    finally:
        _HELD[0] -= main
        if previous is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        if main and not _HELD[0] and _PENDING:
            signum = _PENDING.pop()
            _PENDING.clear()
            _terminate(signum)


def _terminate(signum: int) -> None:
    """What SIGTERM does inside :func:`sigterm_cleanup`: remove the temporaries being
    written and exit with status 128 + the signal number (SystemExit, so that every
    block unwinds as on any error)."""
    for name in list(_LIVE):
        with contextlib.suppress(OSError):
            os.unlink(name)
    raise SystemExit(128 + signum)


def stage_file(target: Path, data: bytes) -> str:
    """Write ``data`` to a synced temporary beside ``target`` and return its name; the
    caller renames it into place (or calls :func:`discard_temporary`)."""
    fd, tmp_name = new_temporary(target)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
    except BaseException:
        discard_temporary(tmp_name)
        raise
    return tmp_name


def discard_temporary(tmp_name: str) -> None:
    """Remove a temporary that will not be renamed into place."""
    with contextlib.suppress(OSError):
        os.unlink(tmp_name)
    _LIVE.discard(tmp_name)


def _folder(target: Path) -> Path:
    return target.parent if str(target.parent) else Path(".")


def fsync_folder(folder: Path) -> None:
    """Make renames in ``folder`` durable (best effort: not every file system can)."""
    with contextlib.suppress(OSError):
        dir_fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)


def _prefix(target: Path) -> str:
    return f".{target.name}.{os.getpid()}."


_TEMP_RE = re.compile(r"\.(?P<name>.+)\.(?P<pid>\d+)\.[A-Za-z0-9_]+\.tmp\Z")


def remove_stale_temporaries(target: Path) -> list[Path]:
    """Remove the temporaries of ``target`` left by a process that no longer runs (one
    killed with kill -9 mid-write); return them. A live writer's are never touched.

    A temporary is stale when all of these hold, so that a concurrent writer is never
    broken: its name is floored's own pattern for this very target
    (``.NAME.PID.XXXXXXXX.tmp``, nothing else in the folder is looked at); its PID is
    not a running process (nor this one); and it was last modified before this process
    started writing (:data:`_STARTED`). The last guards a live writer whose PID this
    machine cannot see (a folder shared over the network with another host, a PID
    namespace): its temporary is fresh while it writes. A killed writer's temporary is
    older than any process started after the kill, so "the next start" cleans it: the
    next floored command that writes the same target. A PID reused since the kill by
    an unrelated process keeps the temporary until that process ends (safe, rare).
    """
    folder = _folder(target)
    removed: list[Path] = []
    try:
        candidates = list(folder.glob(f".{glob.escape(target.name)}.*.tmp"))
    except OSError:
        return removed
    for tmp in candidates:
        match = _TEMP_RE.match(tmp.name)
        if not match or match["name"] != target.name:
            continue
        pid = int(match["pid"])
        if pid == os.getpid() or _alive(pid):
            continue
        with contextlib.suppress(OSError):
            if tmp.stat().st_mtime >= _STARTED:
                continue
            tmp.unlink()
            removed.append(tmp)
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. another user's process: alive
        return True
    return True


@contextlib.contextmanager
def sigterm_cleanup() -> Iterator[None]:
    """Inside the block, SIGTERM removes the temporary files being written and exits
    with status 143 (128 + 15); the previous handler is restored after it.

    The handler raises SystemExit, so every ``atomic_output`` block unwinds as on any
    error; the live temporaries are also removed first, should the signal arrive between
    creating one and entering its block. Only the main thread can install it; elsewhere
    the block runs without it.
    """

    def handler(signum: int, frame: object) -> None:
        if _HELD[0]:
            _PENDING.append(signum)
            return
        _terminate(signum)

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _mode_for(target: Path) -> int:
    """The permissions the new file gets: the old file's, or the usual ones under umask
    (mkstemp alone would leave a private 0600 file)."""
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_atomic(path: str | os.PathLike[str], write: Callable[[BinaryIO], None]) -> None:
    """Call ``write(handle)`` inside :func:`atomic_output` for ``path``."""
    try:
        with atomic_output(path) as handle:
            write(handle)
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror or exc}", file=str(path)) from None


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Replace ``path`` with ``data`` atomically."""
    write_atomic(path, lambda handle: handle.write(data))
