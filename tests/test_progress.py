"""Progress on the terminal: a bar on a TTY, nothing when standard error is not one, or
with --quiet."""

from __future__ import annotations

import io
import os
import pty
import select
import subprocess
import sys
import time
from pathlib import Path

from floored import progress

LAB = Path(__file__).resolve().parent.parent / "resources" / "lab.floored.json"


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_bar_draws_on_a_terminal_and_clears_its_line(monkeypatch):
    monkeypatch.delenv("TERM", raising=False)
    shown = _Terminal()
    with progress.Bar("optimize", stream=shown, delay=0.0, width=10) as bar:
        bar.update(0.5, "walls")
    text = shown.getvalue()
    assert "optimize [#####.....]  50%  walls" in text
    assert text.endswith("\r\x1b[K")  # cleared before the command prints


def test_no_bar_off_a_terminal_or_when_quiet():
    for stream, quiet in ((io.StringIO(), False), (_Terminal(), True)):
        with progress.Bar("optimize", stream=stream, quiet=quiet, delay=0.0) as bar:
            bar.update(0.5)
            time.sleep(0.05)
        assert stream.getvalue() == ""


def test_a_quick_command_shows_no_bar_even_on_a_terminal():
    shown = _Terminal()
    with progress.Bar("export", stream=shown):  # ends before the delay
        pass
    assert shown.getvalue() == ""


def _optimize(tmp_path: Path, stderr: int | None, *extra: str) -> subprocess.Popen:
    args = ["optimize", str(LAB), "-o", str(tmp_path / "out.json"), "--cues", "walls", *extra]
    env = {**os.environ, "TERM": "xterm"}
    return subprocess.Popen(
        [sys.executable, "-m", "floored", *args],
        stdout=subprocess.DEVNULL,
        stderr=stderr,
        env=env,
    )


def _read_all(fd: int, proc: subprocess.Popen) -> str:
    chunks = []
    while True:
        ready, _, _ = select.select([fd], [], [], 0.1)
        if ready:
            try:
                data = os.read(fd, 4096)
            except OSError:  # the other end closed
                break
            if not data:
                break
            chunks.append(data)
        elif proc.poll() is not None:
            break
    return b"".join(chunks).decode("utf-8", "replace")


def test_optimize_draws_a_bar_on_a_pseudo_terminal_and_nothing_on_a_pipe(tmp_path):
    master, slave = pty.openpty()
    proc = _optimize(tmp_path, slave)
    os.close(slave)
    shown = _read_all(master, proc)
    os.close(master)
    assert proc.wait(timeout=60) == 0
    assert "optimize [" in shown and "\r\x1b[K" in shown

    piped = _optimize(tmp_path, subprocess.PIPE)
    _, err = piped.communicate(timeout=60)
    assert piped.returncode == 0 and err == b""
