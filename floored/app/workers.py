"""Work off the GUI thread: cue runs, evaluations, autosaves.

A :class:`Task` runs a function on a QThreadPool and reports back by Qt signals, which
reach the GUI thread queued, so the window never freezes and never sees a half result.
Workers only get private copies of the document (Session.snapshot), never the live one.
"""

from __future__ import annotations

import copy
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal, Slot

from floored.cues.api import Cue, Feedback
from floored.errors import one_line_error
from floored.model import Document, FloorMap, Truth
from floored.pipeline import CueRun, propose


class _TaskSignals(QObject):
    done = Signal(object)
    failed = Signal(str)
    progress = Signal(float)
    step = Signal(object)
    ended = Signal(object)


class Task(QRunnable):
    """``fn(task)`` on a pool thread; its return value arrives by :attr:`signals.done`.

    ``fn`` may call :meth:`progress` and :meth:`step` to report as it goes.
    """

    def __init__(self, fn: Callable[[Task], Any]):
        super().__init__()
        self.setAutoDelete(False)
        self.fn = fn
        self.signals = _TaskSignals()

    def progress(self, fraction: float) -> None:
        self.signals.progress.emit(fraction)

    def step(self, value: object) -> None:
        self.signals.step.emit(value)

    def run(self) -> None:
        try:
            try:
                result = self.fn(self)
            except Exception as exc:  # noqa: BLE001 - reported to the GUI, never raised
                self.signals.failed.emit(one_line_error(exc))
            else:
                self.signals.done.emit(result)
            self.signals.ended.emit(self)
        except RuntimeError:  # the window went away while this ran: nobody to tell
            pass


class Pool(QObject):
    """A private thread pool that keeps its tasks alive until they finish."""

    def __init__(self, parent: QObject | None = None, threads: int = 2):
        super().__init__(parent)
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(threads)
        self._running: set[Task] = set()

    def start(self, task: Task) -> Task:
        self._running.add(task)
        task.signals.ended.connect(self._ended)
        self.pool.start(task)
        return task

    @Slot(object)
    def _ended(self, task: object) -> None:
        self._running.discard(task)  # type: ignore[arg-type]

    @property
    def busy(self) -> bool:
        return bool(self._running)

    def wait(self, msecs: int = 10000) -> bool:
        """Block until every task finished (on close, after cancelling them)."""
        return self.pool.waitForDone(msecs)


@dataclass
class CueJob:
    """One cue to run, with its parameter values."""

    cue_class: type[Cue]
    params: dict[str, Any]


CANCEL_GRACE_S = 1.0
"""Seconds a cue gets after Cancel to stop at its next feedback check before it is
abandoned."""


def _abandonable(
    call: Callable[[], CueRun], cancel: threading.Event, grace: float
) -> CueRun | None:
    """``call()`` in a daemon thread; None when ``cancel`` is set and the call has not
    returned ``grace`` seconds later. Python cannot kill a thread: an abandoned cue
    runs (or sleeps) on in the background, holding only its snapshot, and never keeps
    the pool, the window or the process from closing."""
    box: list[CueRun] = []
    worker = threading.Thread(target=lambda: box.append(call()), name="floored cue", daemon=True)
    worker.start()
    while worker.is_alive():
        if cancel.wait(0.05):
            worker.join(grace)
            break
    return box[0] if box else None


class CueRunner(QObject):
    """Runs cues one after another on a snapshot, off the GUI thread; cancellable.

    Cancel asks the running cue to stop (its feedback) and, should it not stop within
    :data:`CANCEL_GRACE_S` (a cue that never checks its feedback, or hangs), abandons
    it: the batch ends at once with that cue marked canceled, so Run all works again
    and closing the window does not wait for it."""

    started = Signal(list)
    """The ids of the cues about to run."""
    progress = Signal(float)
    """Overall progress in [0, 1]."""
    cueFinished = Signal(object)
    """One CueRun, as soon as its cue is done."""
    finished = Signal(list)
    """Every CueRun of the batch."""

    def __init__(self, pool: Pool, parent: QObject | None = None, grace: float = CANCEL_GRACE_S):
        super().__init__(parent)
        self._pool = pool
        self._grace = grace
        self._cancel = threading.Event()
        self._current: Feedback | None = None
        self._task: Task | None = None

    @property
    def running(self) -> bool:
        return self._task is not None

    def run(self, snapshot: Document, jobs: list[CueJob]) -> bool:
        """Start a batch; False when one is already running."""
        if self._task is not None or not jobs:
            return False
        cancel = self._cancel = threading.Event()  # a batch of its own: one abandoned
        # earlier never sees this one's cancel, nor this one the earlier's

        def work(task: Task) -> list[CueRun]:
            runs = []
            for i, job in enumerate(jobs):
                sub = Feedback(on_progress=lambda f, i=i: task.progress((i + f) / len(jobs)))
                self._current = sub
                if cancel.is_set():  # canceled: the cues after it do not start
                    run = CueRun(job.cue_class.id, job.cue_class.name, canceled=True)
                    task.step(run)
                    runs.append(run)
                    continue
                run = _abandonable(
                    lambda job=job, sub=sub: propose(snapshot, job.cue_class, job.params, sub),
                    cancel,
                    self._grace,
                )
                if run is None:
                    run = CueRun(job.cue_class.id, job.cue_class.name, canceled=True)
                    run.error = (
                        f"did not stop within {self._grace:g} s of Cancel; abandoned (it may "
                        "still run in the background, on its own copy of the document)"
                    )
                task.step(run)
                runs.append(run)
                task.progress((i + 1) / len(jobs))
            self._current = None
            return runs

        self._task = Task(work)
        self._task.signals.progress.connect(self._on_progress)
        self._task.signals.step.connect(self._on_step)
        self._task.signals.done.connect(self._on_done)
        self._task.signals.failed.connect(self._on_failed)
        self.started.emit([job.cue_class.id for job in jobs])
        self._pool.start(self._task)
        return True

    def cancel(self) -> None:
        """Ask the running cue to stop (at its next feedback check)."""
        self._cancel.set()
        current = self._current
        if current is not None:
            current.cancel()

    @Slot(float)
    def _on_progress(self, fraction: float) -> None:
        self.progress.emit(fraction)

    @Slot(object)
    def _on_step(self, run: object) -> None:
        self.cueFinished.emit(run)

    @Slot(object)
    def _on_done(self, runs: object) -> None:
        self._task = None
        self.finished.emit(list(runs))  # type: ignore[call-overload]

    @Slot(str)
    def _on_failed(self, error: str) -> None:
        self._task = None
        self.finished.emit([CueRun("?", "?", error=error)])


class Evaluator(QObject):
    """Evaluates maps against a truth off the GUI thread, debounced and latest-wins.

    :meth:`request` may be called after every edit; only the newest map is evaluated,
    at most one evaluation runs at a time, and results of stale requests are dropped.
    """

    evaluated = Signal(str, object, float)
    """(label, Evaluation, seconds) of a finished evaluation."""
    failed = Signal(str, str)
    busy = Signal(bool)

    def __init__(self, pool: Pool, delay_ms: int = 250, parent: QObject | None = None):
        super().__init__(parent)
        self._pool = pool
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(delay_ms)
        self._timer.timeout.connect(self._start_pending)
        self._pending: dict[str, tuple[FloorMap, Truth, int]] = {}
        self._running = False
        self._stopped = False
        self._latest: dict[str, int] = {}

    def forget(self) -> None:
        """Drop what is pending and ignore what is running (another document opened)."""
        self._timer.stop()
        self._pending.clear()
        self._latest.clear()

    def stop(self) -> None:
        """Start nothing more (the window is closing)."""
        self._stopped = True
        self._timer.stop()
        self._pending.clear()

    @property
    def idle(self) -> bool:
        return not self._running and not self._pending and not self._timer.isActive()

    def request(
        self, label: str, fmap: FloorMap, truth: Truth, revision: int, now: bool = False
    ) -> None:
        """Evaluate ``fmap`` (copied now) under ``label`` soon."""
        if self._stopped:
            return
        self._latest[label] = revision
        self._pending[label] = (copy.deepcopy(fmap), truth, revision)
        if now:
            self._timer.stop()
            self._start_pending()
        else:
            self._timer.start()

    def _start_pending(self) -> None:
        if self._running or not self._pending or self._stopped:
            return
        label, (fmap, truth, revision) = next(iter(self._pending.items()))
        del self._pending[label]
        self._running = True
        self.busy.emit(True)

        def work(_task: Task) -> tuple[str, object, float, int]:
            import time

            from floored.evaluate import evaluate_map

            start = time.perf_counter()
            result = evaluate_map(fmap, truth)
            return label, result, time.perf_counter() - start, revision

        task = Task(work)
        task.signals.done.connect(self._on_done)
        task.signals.failed.connect(self._on_failed)
        self._pool.start(task)

    @Slot(object)
    def _on_done(self, out: object) -> None:
        label, result, seconds, revision = out  # type: ignore[misc]
        self._running = False
        if revision == self._latest.get(label):
            self.evaluated.emit(label, result, seconds)
        self._next()

    @Slot(str)
    def _on_failed(self, error: str) -> None:
        self._running = False
        self.failed.emit("", error)
        self._next()

    def _next(self) -> None:
        if self._pending:
            self._start_pending()
        else:
            self.busy.emit(False)
