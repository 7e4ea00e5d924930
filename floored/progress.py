"""Progress of a long command on the terminal: a one-line bar on standard error when it
is a terminal, nothing at all otherwise (a pipe, a file, a batch job's log, ``--quiet``).

The bar appears only once the command has run for :data:`DELAY_S`, so quick commands
(an export of a small floor) print nothing, and a ticker redraws it with the elapsed
time every :data:`TICK_S` while a long step reports nothing. It is cleared when the
command ends, before the command's own output. No dependency: a carriage return and an
erase-line escape, as every terminal understands.

The command line keeps one bar per command (:func:`start`, :func:`finish`): commands
report to it through :func:`update` or :func:`feedback_progress` and end it with
:func:`finish` before they print their results. Until something reports a fraction the
bar only shows that the command is alive (a moving block and the elapsed time).
"""

from __future__ import annotations

import os
import sys
import threading
import time
from types import TracebackType
from typing import TextIO

DELAY_S = 0.5
"""Seconds before the bar first shows."""
TICK_S = 0.5
"""Seconds between redraws while nothing is reported."""


def is_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is an interactive terminal that can draw a bar."""
    try:
        tty = bool(stream.isatty())
    except (AttributeError, ValueError, OSError):  # closed, or not a real stream
        return False
    return tty and os.environ.get("TERM") != "dumb"


class Bar:
    """``label [#####.....]  42%  note  12 s`` on one line, redrawn in place.

    Thread-safe: :meth:`update` may be called from any thread (the pipeline reports
    from its cues' worker threads). Use it as a context manager, or call :meth:`close`.
    """

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        quiet: bool = False,
        width: int = 30,
        delay: float = DELAY_S,
    ) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.active = not quiet and is_terminal(self.stream)
        self.width = width
        self.fraction: float | None = None
        """None until something reports how far it is."""
        self.note = ""
        self._start = time.monotonic()
        self._delay = delay
        self._shown = False
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._ticker: threading.Thread | None = None
        if self.active:
            self._ticker = threading.Thread(target=self._tick, name="floored progress", daemon=True)
            self._ticker.start()

    def update(self, fraction: float | None = None, note: str | None = None) -> None:
        """Set the fraction done (in [0, 1]) and/or the note, and redraw."""
        with self._lock:
            if fraction is not None:
                self.fraction = min(1.0, max(0.0, float(fraction)))
            if note is not None:
                self.note = note
        self._draw()

    def _tick(self) -> None:
        if self._stop.wait(self._delay):
            return
        while True:
            self._draw()
            if self._stop.wait(TICK_S):
                return

    def _draw(self) -> None:
        if not self.active or self._stop.is_set():
            return
        elapsed = time.monotonic() - self._start
        if elapsed < self._delay:
            return
        with self._lock:
            if self._stop.is_set():  # closed meanwhile: the line stays cleared
                return
            if self.fraction is None:  # alive, no fraction known: a block moving along
                at = int(elapsed / TICK_S) % self.width
                bar, share = "." * at + "#" + "." * (self.width - at - 1), "    "
            else:
                filled = int(self.width * self.fraction)
                bar, share = "#" * filled + "." * (self.width - filled), f"{self.fraction:4.0%}"
            note = f"  {self.note}" if self.note else ""
            line = f"{self.label} [{bar}] {share}{note}  {elapsed:.0f} s"
            try:
                self.stream.write("\r\x1b[K" + line)
                self.stream.flush()
            except (OSError, ValueError):  # the terminal went away: stop drawing
                self.active = False
                return
            self._shown = True

    def close(self) -> None:
        """Stop drawing and clear the bar's line."""
        with self._lock:
            self._stop.set()
        if self._ticker is not None and self._ticker is not threading.current_thread():
            self._ticker.join(1.0)
        with self._lock:
            if self._shown:
                try:
                    self.stream.write("\r\x1b[K")
                    self.stream.flush()
                except (OSError, ValueError):
                    pass
                self._shown = False

    def __enter__(self) -> Bar:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


_current: Bar | None = None


def start(label: str, quiet: bool = False, stream: TextIO | None = None) -> Bar:
    """Begin the command's bar (ending any earlier one) and return it."""
    global _current
    finish()
    _current = Bar(label, stream=stream, quiet=quiet)
    return _current


def update(fraction: float | None = None, note: str | None = None) -> None:
    """Report to the command's bar, if there is one."""
    if _current is not None:
        _current.update(fraction, note)


def feedback_progress(fraction: float) -> None:
    """``Feedback(on_progress=...)`` for the pipeline: the fraction to the bar."""
    update(fraction)


def finish() -> None:
    """End the command's bar and clear its line (before the command prints)."""
    global _current
    bar, _current = _current, None
    if bar is not None:
        bar.close()


def detach() -> None:
    """Forget the command's bar without drawing or clearing anything: in a child
    process forked from the command (floored.cues.contain.isolated), whose terminal
    output is not its own."""
    global _current
    _current = None
