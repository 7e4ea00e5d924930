"""Containing plugin code: a time limit, captured output, and a private copy of the document.

Every call into a cue (importing its module, ``run``, its policy, its fixes) goes
through :func:`contained`, which runs it in a daemon worker thread and waits at most
``timeout`` seconds:

- an exception, ``sys.exit`` or ``KeyboardInterrupt`` raised by the plugin becomes an
  error string, never a traceback or an exit of the process;
- a call that does not return in time is abandoned: Python cannot kill a thread, so the
  worker is left to finish (or sleep) on its own, holding only the private copies it was
  given, and the caller goes on without its result. Its feedback is cancelled, so a cue
  that checks it stops soon;
- whatever the plugin writes to ``sys.stdout`` or ``sys.stderr`` goes into the call's
  own buffer (:attr:`Outcome.output`), not onto the terminal.

What a thread cannot contain: ``os._exit``, a segfault in a C extension, or a cue that
spins in pure Python holding the interpreter lock (it is abandoned but slows the rest
of the run), nor output written to file descriptor 1 directly or from threads the
plugin starts itself. For those there is :func:`isolated` below: ``floored optimize``
runs each cue's whole step (its run, then accepting its proposals, each still contained
by a thread with its time limit) in a forked child, about 0.03-0.05 s a cue. The editor
keeps threads: its proposals' fixes are closures a person applies later, which cannot
cross a process boundary; a hung cue there is abandoned on Cancel.

:func:`isolated` contains what a thread cannot: it runs a call in a forked child
process (POSIX), so that ``os._exit``, a segfault or a cue that spins holding the
interpreter lock end or stop only the child. The call's result must be picklable (the
pipeline sends back the cue's report, the new plan and the review record, never the
fixes); its output is captured at the file descriptors, so even a C extension's or a
plugin thread's writes are caught. A call past its time limit is killed, not abandoned.

:func:`snapshot` makes the private copy of a document a cue runs on, and
:func:`differences` says what a cue changed in it.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import gc
import math
import os
import pickle
import select
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Generic, TextIO, TypeVar

import numpy as np
from shapely.geometry.base import BaseGeometry

from floored.errors import one_line_error
from floored.model import Document
from floored.model.elements import tree_copy

T = TypeVar("T")

OUTPUT_KEPT = 64_000
"""Characters of a plugin's output kept per call; the rest is counted, not kept."""


@dataclass
class Outcome(Generic[T]):
    """What one contained call did."""

    value: T | None = None
    error: str = ""
    """Empty when the call returned; else why not, in one line."""
    exception: BaseException | None = None
    timed_out: bool = False
    output: str = ""
    """What the call wrote to standard output and standard error."""

    @property
    def ok(self) -> bool:
        """Whether the call returned a value in time."""
        return not self.error


class _Sink:
    """One call's captured output, bounded."""

    def __init__(self) -> None:
        self._parts: list[str] = []
        self._kept = 0
        self._dropped = 0
        self._lock = threading.Lock()

    def write(self, text: str) -> int:
        text = str(text)
        with self._lock:
            room = OUTPUT_KEPT - self._kept
            if room > 0:
                self._parts.append(text[:room])
                self._kept += min(room, len(text))
            self._dropped += max(0, len(text) - max(room, 0))
        return len(text)

    def text(self) -> str:
        with self._lock:
            out = "".join(self._parts)
            if self._dropped:
                out += f"\n... {self._dropped} more characters not kept"
            return out


_local = threading.local()


class _Router:
    """Stands in for ``sys.stdout``/``sys.stderr``: a contained call's writes go to its
    own sink, everyone else's to the stream that was there before."""

    def __init__(self, fallback: TextIO):
        self.fallback = fallback

    def write(self, text: str) -> int:
        sink = getattr(_local, "sink", None)
        if sink is not None:
            return sink.write(text)
        return self.fallback.write(text)

    def flush(self) -> None:
        if getattr(_local, "sink", None) is None:
            self.fallback.flush()

    def close(self) -> None:
        """A plugin closing "standard output" closes nothing."""
        if getattr(_local, "sink", None) is None:
            self.fallback.close()

    def __getattr__(self, name: str) -> Any:
        return getattr(self.fallback, name)


_route_lock = threading.Lock()
_route_users = 0
_routers: dict[str, _Router] = {}
"""The routers installed, by ``sys`` attribute name."""
_abandoned: list[threading.Thread] = []


@contextmanager
def _routing() -> Iterator[None]:
    """Route standard output and error by thread while any contained call is running
    (and afterwards, while an abandoned worker may still write). A plugin that replaced
    ``sys.stdout`` or ``sys.stderr`` gets its replacement undone."""
    global _route_users
    with _route_lock:
        for name in ("stdout", "stderr"):
            stream = getattr(sys, name)
            if isinstance(stream, _Router):  # ours, or one left by an abandoned worker
                _routers[name] = stream
            else:
                _routers[name] = _Router(stream)
                setattr(sys, name, _routers[name])
        _route_users += 1
    try:
        yield
    finally:
        with _route_lock:
            _route_users -= 1
            _abandoned[:] = [t for t in _abandoned if t.is_alive()]
            release = _route_users == 0 and not _abandoned
            for name, router in list(_routers.items()):
                if release:
                    setattr(sys, name, router.fallback)
                    del _routers[name]
                elif getattr(sys, name) is not router:
                    setattr(sys, name, router)


def describe(exc: BaseException) -> str:
    """A plugin's exception in one line; ``sys.exit`` is named as such."""
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r})"
    if isinstance(exc, KeyboardInterrupt):
        return "raised KeyboardInterrupt"
    return one_line_error(exc)


def contained(
    call: Callable[[], T],
    timeout: float | None,
    what: str = "plugin",
    on_timeout: Callable[[], None] | None = None,
) -> Outcome[T]:
    """Run ``call()`` in a worker thread, waiting at most ``timeout`` seconds (None: no
    limit). Never raises for what the call does; ``on_timeout`` is called when the call
    is abandoned (to cancel its feedback)."""
    result: Outcome[T] = Outcome()
    sink = _Sink()

    def target() -> None:
        _local.sink = sink
        try:
            result.value = call()
        except BaseException as exc:  # noqa: BLE001 - sys.exit and all: plugin code
            result.exception = exc
            result.error = describe(exc)
        finally:
            _local.sink = None

    with _routing():
        worker = threading.Thread(target=target, name=f"floored {what}", daemon=True)
        worker.start()
        try:
            worker.join(timeout)
        finally:  # timed out, or interrupted (Ctrl-C) while waiting
            if worker.is_alive():
                with _route_lock:
                    _abandoned.append(worker)
    if worker.is_alive():
        if on_timeout is not None:
            on_timeout()
        return Outcome(
            error=f"did not finish within {timeout:g} s (--cue-timeout); stopped waiting",
            timed_out=True,
            output=sink.text(),
        )
    result.output = sink.text()
    return result


# ------------------------------------------------------------------ process isolation


def can_isolate() -> bool:
    """Whether :func:`isolated` can fork here (POSIX, not macOS, where forking a process
    that loaded system frameworks is unsafe)."""
    return hasattr(os, "fork") and sys.platform.startswith(("linux", "freebsd", "openbsd"))


def isolated(call: Callable[[], T], timeout: float | None, what: str = "plugin") -> Outcome[T]:
    """Run ``call()`` in a forked child process and return what it returned (pickled
    back through a pipe), waiting at most ``timeout`` seconds (None: no limit). Never
    raises for what the call does: an exception, ``sys.exit``, ``os._exit``, a crash
    (segfault, abort) or a call past its time (the child is killed) is the outcome's
    error. The child shares nothing with the parent afterwards: changes it makes to
    memory stay in it. Its standard output and error (the file descriptors, so C code
    and threads included) are :attr:`Outcome.output`. Call it from one thread at a
    time (forking copies only the calling thread)."""
    for stream in (sys.stdout, sys.stderr):  # nothing buffered is written twice
        with contextlib.suppress(Exception):
            stream.flush()
    read_fd, write_fd = os.pipe()
    with tempfile.TemporaryFile() as output:
        pid = _fork()
        if pid == 0:  # the child: never returns
            os.close(read_fd)
            _child(call, write_fd, output.fileno())
        os.close(write_fd)
        try:
            data, timed_out = _collect(pid, read_fd, timeout)
        except BaseException:  # Ctrl-C while waiting: the child goes too
            _kill(pid)
            raise
        finally:
            os.close(read_fd)
        output.seek(0)
        text = output.read(OUTPUT_KEPT * 4).decode("utf-8", "replace")[:OUTPUT_KEPT]
    if timed_out:
        return Outcome(
            error=f"did not finish within {timeout:g} s (--cue-timeout); its process was killed",
            timed_out=True,
            output=text,
        )
    try:
        kind, value, error = pickle.loads(data) if data else (None, None, "")
    except Exception as exc:  # noqa: BLE001 - a child that died mid-write
        kind, value, error = None, None, f"sent back a result that does not unpickle: {exc}"
    if kind in ("ok", "error"):  # all sent: the child is ending; reap it meanwhile
        _reap_later(pid)
        if kind == "error":
            return Outcome(error=error, output=text)
        return Outcome(value=value, output=text)
    _, status = os.waitpid(pid, 0)  # it died without sending all: how?
    return Outcome(error=error or _death(status, what), output=text)


def _fork() -> int:
    """``os.fork()`` with the parent's objects frozen out of the garbage collector for
    the child (:func:`gc.freeze`, as CPython's docs advise before a fork): the child's
    collections then never walk, and so never write to (and copy), the pages of the
    parent's many long-lived objects. The parent's collector is as it was after. When
    the parent froze objects itself (``floored optimize`` freezes its start-up's), that
    freeze is the child's too, and nothing more is frozen."""
    if gc.get_freeze_count() > 0:
        return os.fork()
    gc.freeze()
    pid = os.fork()
    if pid != 0:
        gc.unfreeze()
    return pid


def _reap_later(pid: int) -> None:
    """Wait for the child ``pid`` (so it leaves no zombie) in a daemon thread: its result
    is in, and the kernel's freeing of its memory, some 5-20 ms for a child of a process
    that loaded scipy, need not hold up the next cue."""
    threading.Thread(target=_reap, args=(pid,), name=f"floored reap {pid}", daemon=True).start()


def _reap(pid: int) -> None:
    with contextlib.suppress(ChildProcessError):
        os.waitpid(pid, 0)


def _child(call: Callable[[], Any], write_fd: int, output_fd: int) -> None:
    """The forked child of :func:`isolated`: run ``call``, send the pickled result, and
    end with ``os._exit`` (no atexit handlers, nothing of the parent's flushed)."""
    try:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's clean-up
        os.dup2(output_fd, 1)
        os.dup2(output_fd, 2)
        sys.stdout = open(1, "w", closefd=False, buffering=1, errors="replace")  # noqa: SIM115
        sys.stderr = open(2, "w", closefd=False, buffering=1, errors="replace")  # noqa: SIM115
        import faulthandler

        from floored import progress

        progress.detach()  # the parent's terminal bar is the parent's
        # A crash's Python traceback goes into the captured output (the report shows
        # where the cue crashed), not to a descriptor the parent's faulthandler kept.
        faulthandler.enable(file=sys.stderr, all_threads=False)
        try:
            payload: tuple[str, Any, str] = ("ok", call(), "")
        except BaseException as exc:  # noqa: BLE001 - sys.exit and all: plugin code
            payload = ("error", None, describe(exc))
        try:
            blob = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001 - an unpicklable result
            blob = pickle.dumps(("error", None, f"returned what cannot be sent back: {exc}"))
        for stream in (sys.stdout, sys.stderr):  # the output file is whole before the
            with contextlib.suppress(Exception):  # parent reads it, at the end of the pipe
                stream.flush()
        view = memoryview(blob)
        while view:
            view = view[os.write(write_fd, view) :]
        os.close(write_fd)  # the end of the result now, not once the kernel freed our memory
    finally:
        os._exit(0)


def _collect(pid: int, fd: int, timeout: float | None) -> tuple[bytes, bool]:
    """Read the child's result until it closes the pipe (having sent it all, or at its
    end): (bytes, timed out). Past ``timeout`` the child is killed (and reaped)."""
    deadline = None if timeout is None else time.monotonic() + timeout
    chunks: list[bytes] = []
    while True:
        left = None if deadline is None else deadline - time.monotonic()
        if left is not None and left <= 0:
            _kill(pid)
            return b"", True
        ready, _, _ = select.select([fd], [], [], left)
        if ready:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
    return b"".join(chunks), False


def _kill(pid: int) -> None:
    with contextlib.suppress(OSError):
        os.kill(pid, signal.SIGKILL)
    with contextlib.suppress(OSError):
        os.waitpid(pid, 0)


def _death(status: int, what: str) -> str:
    """Why the child of ``what`` ended without a result, in one line."""
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        extra = {"SIGSEGV": " (segmentation fault)", "SIGABRT": " (abort)"}.get(name, "")
        return f"crashed: its process was killed by {name}{extra}"
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else status
    return f"ended its process (exit status {code}, as os._exit does) without returning"


# ------------------------------------------------------------------ the document


def export_caches(doc: Document) -> tuple[Any, list[tuple[tuple, Any]]] | None:
    """The review engine's caches of ``doc`` (its hallway network and the solves
    remembered for it) in a form that pickles, for :func:`import_caches` in another
    process; None when there are none."""
    cached = doc.__dict__.get("_network")
    if not (isinstance(cached, tuple) and len(cached) == 2 and cached[0] == _network_key(doc)):
        return None
    net = cached[1]
    solutions = doc.__dict__.get("_solutions")
    kept = []
    if isinstance(solutions, dict):
        kept = [
            (key[1:], sol)
            for key, sol in solutions.items()
            if isinstance(key, tuple) and len(key) == 2 and key[0] == id(net)
        ]
    return net, kept


def import_caches(doc: Document, caches: tuple[Any, list[tuple[tuple, Any]]] | None) -> None:
    """Give ``doc`` the caches :func:`export_caches` took from a document with the same
    traces (in another process), keyed for ``doc``."""
    if caches is None:
        return
    net, solutions = caches
    doc.__dict__["_network"] = (_network_key(doc), net)
    doc.__dict__["_solutions"] = {(id(net), *rest): sol for rest, sol in solutions}


# ------------------------------------------------------------------ the document


def _network_key(doc: Document) -> tuple[int, int, int]:
    """The key :func:`floored.adjust.engine.network_of` caches the network under."""
    return (id(doc.traces), len(doc.traces), sum(len(t.points) for t in doc.traces))


def carry_caches(src: Document, dst: Document, memo: dict[int, Any] | None = None) -> None:
    """Give ``dst`` the review engine's caches of ``src``, re-keyed for ``dst``: its
    hallway network (a copy when ``memo`` is given, for cues read it; the same object
    otherwise) and the solves remembered for it (shared: derived data no cue is given).
    Valid because both have the same traces. Should the engine's cache keys ever
    change, ``dst`` only builds and solves afresh."""
    cached = src.__dict__.get("_network")
    if not (isinstance(cached, tuple) and len(cached) == 2 and cached[0] == _network_key(src)):
        return
    net = cached[1]
    new_net = fast_copy(net, memo) if memo is not None else net
    dst.__dict__["_network"] = (_network_key(dst), new_net)
    solutions = src.__dict__.get("_solutions")
    if isinstance(solutions, dict):
        dst.__dict__["_solutions"] = {
            (id(new_net), *key[1:]): sol
            for key, sol in solutions.items()
            if isinstance(key, tuple) and len(key) == 2 and key[0] == id(net)
        }


def snapshot(doc: Document) -> Document:
    """A deep copy of ``doc`` for a cue to run on, with the review engine's caches
    (:func:`carry_caches`) and no others."""
    memo: dict[int, Any] = {}
    out = Document(
        **{f.name: _field_copy(f.name, getattr(doc, f.name), memo) for f in dataclasses.fields(doc)}
    )
    carry_caches(doc, out, memo)
    return out


_ATOMS = (str, int, float, bool, complex, bytes, type(None))


def fast_copy(obj: Any, memo: dict[int, Any]) -> Any:
    """``copy.deepcopy`` for the model's plain dataclasses, lists, dicts and arrays, some
    ten times faster (as :meth:`FloorMap.clone` is); shared references stay shared
    through ``memo``. Immutable values (numbers, strings, shapely geometries) are
    shared; anything else is handed to ``copy.deepcopy``."""
    t = type(obj)
    if t in _ATOMS or isinstance(obj, np.generic | BaseGeometry):
        return obj
    key = id(obj)
    if key in memo:
        return memo[key]
    if t is np.ndarray and obj.dtype.kind != "O":
        new: Any = obj.copy()
    elif t is list:
        new = memo[key] = []
        new.extend(fast_copy(x, memo) for x in obj)
    elif t is dict:
        new = memo[key] = {}
        for k, v in obj.items():
            new[fast_copy(k, memo)] = fast_copy(v, memo)
    elif t is tuple:
        new = tuple(fast_copy(x, memo) for x in obj)
    elif dataclasses.is_dataclass(t) and hasattr(obj, "__dict__") and not hasattr(t, "__slots__"):
        new = memo[key] = object.__new__(t)
        new.__dict__.update({k: _field_copy(k, v, memo) for k, v in obj.__dict__.items()})
    else:
        return copy.deepcopy(obj, memo)
    memo[key] = new
    return new


def _field_copy(name: str, value: Any, memo: dict[int, Any]) -> Any:
    """A field's copy: an ``extra`` (a JSON-like tree, the plan's largest part on a
    large floor) by :func:`~floored.model.elements.tree_copy`, the rest by
    :func:`fast_copy`."""
    if name == "extra" and type(value) is dict:
        return tree_copy(value)
    return fast_copy(value, memo)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def differences(
    a: Any, b: Any, path: str = "", fields: tuple[str, ...] | None = None, limit: int = 3
) -> list[str]:
    """Where ``b`` differs from ``a``: up to ``limit`` sentences such as ``name: 'lab' ->
    'HIJACKED'`` or ``landmarks: 24 -> 0 items``. Dataclasses are compared by their
    fields (``fields`` picks some at the top), arrays by value (NaN equal to NaN)."""
    out: list[str] = []
    _diff(a, b, path, out, limit, fields)
    return out


_SCALARS = (str, int, bool, type(None))
_FIELDS: dict[type, tuple[str, ...] | None] = {}


def _field_names(t: type) -> tuple[str, ...] | None:
    """The fields of a dataclass type (None for other types), remembered per type."""
    if t not in _FIELDS:
        is_dc = dataclasses.is_dataclass(t)
        _FIELDS[t] = tuple(f.name for f in dataclasses.fields(t)) if is_dc else None
    return _FIELDS[t]


def _equal(a: Any, b: Any) -> bool:
    """``a == b`` for containers, False where the comparison cannot say (an array inside
    raises on ``bool``); then :func:`_diff` walks them item by item. Identical items
    compare equal (a NaN shared by a copy included), as :func:`_diff` wants."""
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001 - arrays, or a plugin's odd __eq__
        return False


def _diff(
    a: Any, b: Any, path: str, out: list[str], limit: int, fields: tuple[str, ...] | None = None
) -> None:
    if len(out) >= limit or a is b:
        return
    where = path or "document"
    t = type(a)
    if t is not type(b):
        out.append(f"{where}: {t.__name__} -> {type(b).__name__} {_short(b)}")
    elif t in _SCALARS:
        if a != b:
            out.append(f"{where}: {_short(a)} -> {_short(b)}")
    elif t is float:
        if a != b and not (math.isnan(a) and math.isnan(b)):
            out.append(f"{where}: {_short(a)} -> {_short(b)}")
    elif t is np.ndarray:
        if a.dtype.kind == "O" or b.dtype.kind == "O":
            same = a.shape == b.shape and bool(np.array_equal(a, b))
        else:  # bit for bit (NaN equals NaN): much cheaper than array_equal
            same = a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
        if not same:
            out.append(f"{where}: values changed")
    elif (t is list or t is tuple or t is dict) and _equal(a, b):
        return  # compared in C: the common case, nothing changed
    elif t is list or t is tuple:
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} -> {len(b)} items")
            return
        for i in range(len(a)):
            _diff(a[i], b[i], f"{path}[{i}]", out, limit)
    elif t is dict:
        if a.keys() != b.keys():
            gone, new = sorted(map(str, a.keys() - b.keys())), sorted(map(str, b.keys() - a.keys()))
            out.append(f"{where}: keys removed {gone}, added {new}")
            return
        for key in a:
            _diff(a[key], b[key], f"{path}.{key}" if path else str(key), out, limit)
    elif (names := fields or _field_names(t)) is not None:
        for name in names:
            _diff(
                getattr(a, name), getattr(b, name), f"{path}.{name}" if path else name, out, limit
            )
    elif isinstance(a, BaseGeometry):
        if not a.equals_exact(b, 0.0):
            out.append(f"{where}: geometry changed")
    else:
        try:
            same = bool(a == b)
        except Exception:  # noqa: BLE001 - an odd value: call it changed
            same = False
        if not same:
            out.append(f"{where}: {_short(a)} -> {_short(b)}")
