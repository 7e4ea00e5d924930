"""Cues in a child process of their own (``floored optimize --isolate``, the default):
``os._exit``, a segfault and a cue that spins for ever end only their cue; optimize goes
on without it, writes its output and exits 3 with the reason in the report."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from floored.cues.contain import can_isolate, isolated
from floored.io.native import dumps_document, load_document

ROOT = Path(__file__).resolve().parents[2]
PROCESS_KILLERS = ROOT / "tests" / "bad_plugins" / "process"
LAB = ROOT / "resources" / "lab.floored.json"

pytestmark = pytest.mark.skipif(not can_isolate(), reason="no fork on this platform")


def test_isolated_returns_values_errors_and_deaths():
    assert isolated(lambda: {"a": [1, 2]}, 10).value == {"a": [1, 2]}
    assert isolated(lambda: 1 / 0, 10).error.startswith("ZeroDivisionError: division by zero")
    assert "called sys.exit(0)" in isolated(lambda: sys.exit(0), 10).error
    died = isolated(lambda: os._exit(7), 10)
    assert died.error.startswith("ended its process (exit status 7")
    import ctypes

    crashed = isolated(lambda: ctypes.string_at(0), 10)
    assert "SIGSEGV (segmentation fault)" in crashed.error
    slow = isolated(lambda: __import__("time").sleep(60), 0.5)
    assert slow.timed_out and "its process was killed" in slow.error


def test_isolated_captures_output_at_the_file_descriptors():
    def noisy() -> int:
        print("from print")
        os.write(1, b"from fd 1\n")
        os.write(2, b"from fd 2\n")
        return 5

    outcome = isolated(noisy, 10)
    assert outcome.value == 5
    assert outcome.output.split("\n")[:3] == ["from print", "from fd 1", "from fd 2"]


def test_a_cue_that_kills_or_crashes_its_process_is_reported_and_optimize_goes_on(tmp_path):
    out = tmp_path / "out.floored.json"
    cmd = [sys.executable, "-m", "floored", "optimize", str(LAB), "-o", str(out)]
    cmd += ["--plugins", str(PROCESS_KILLERS), "--cue-timeout", "1"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 3, done.stderr
    assert "floored: done with errors (see the report); exit status 3" in done.stderr
    table = {line.split()[0]: line for line in done.stdout.splitlines() if line.strip()}
    assert "ended its process (exit status 0" in table["os-exit"]
    assert "killed by SIGSEGV (segmentation fault)" in table["segfault"]
    assert "run did not finish within 1 s" in table["spinner"]
    assert int(table["walls"].split()[2]) > 0  # the built-in cues ran and were accepted
    saved = load_document(out)
    assert saved.map is not None and len(saved.map.walls) > 0

    # The same plan as optimising without the bad cues: they changed nothing.
    clean = tmp_path / "clean.floored.json"
    cmd = [sys.executable, "-m", "floored", "optimize", str(LAB), "-o", str(clean)]
    subprocess.run(cmd, capture_output=True, check=False, timeout=120)
    assert dumps_document(load_document(clean)).replace(b" ", b"") == dumps_document(saved).replace(
        b" ", b""
    )


def test_an_isolated_child_is_reaped_and_the_collector_is_left_as_it_was():
    """The result is taken as soon as it is all sent and the child reaped meanwhile (no
    zombie left); the child runs with the parent's objects frozen out of its garbage
    collector, the parent's collector untouched."""
    import gc
    import time

    assert gc.get_freeze_count() == 0
    outcome = isolated(lambda: (os.getpid(), gc.get_freeze_count()), 10)
    pid, frozen_in_child = outcome.value
    assert frozen_in_child > 0 and gc.get_freeze_count() == 0
    deadline = time.monotonic() + 10
    while Path(f"/proc/{pid}").exists() and time.monotonic() < deadline:  # a zombie has one
        time.sleep(0.01)
    assert not Path(f"/proc/{pid}").exists(), "the child was not reaped"
