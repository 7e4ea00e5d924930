"""Atomic writes: folders refused, stale temporaries cleaned, SIGTERM leaves nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import floored.io.atomic as atomic
from floored.errors import InputError
from floored.io.atomic import (
    atomic_output,
    remove_stale_temporaries,
    write_bytes_atomic,
)


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_a_folder_as_the_output_is_an_input_error_and_stays(tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "inside").write_text("kept")
    with pytest.raises(InputError, match="cannot write: is a folder"):
        write_bytes_atomic(tmp_path / "out", b"data")
    assert (tmp_path / "out" / "inside").read_text() == "kept"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_read_only_folder_is_an_input_error(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("old")

    def refuse(*args: object, **kwargs: object) -> None:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr("tempfile.mkstemp", refuse)  # as root, chmod would not stop us
    with pytest.raises(InputError, match="cannot write: Permission denied"):
        write_bytes_atomic(target, b"new")
    assert target.read_text() == "old"


def test_temporaries_of_a_killed_writer_are_removed_at_the_next_write(tmp_path):
    target = tmp_path / "out.geojson"
    dead = tmp_path / f".out.geojson.{_dead_pid()}.abcd1234.tmp"
    live = tmp_path / f".out.geojson.{os.getppid()}.abcd1234.tmp"  # a running process
    other = tmp_path / f".other.geojson.{_dead_pid()}.abcd1234.tmp"
    for p in (dead, live, other):
        p.write_text("partial")
        before = atomic._STARTED - 60  # left before this process began writing
        os.utime(p, (before, before))
    write_bytes_atomic(target, b"new")
    assert target.read_bytes() == b"new"
    assert not dead.exists() and live.exists() and other.exists()
    assert remove_stale_temporaries(tmp_path / "other.geojson") == [other]


def test_a_fresh_temporary_of_a_pid_not_seen_here_is_kept(tmp_path):
    """A writer on another host (or in another PID namespace) is writing it now: its
    temporary is newer than this process, so it is left alone."""
    fresh = tmp_path / f".out.geojson.{_dead_pid()}.abcd1234.tmp"
    fresh.write_text("being written elsewhere")
    write_bytes_atomic(tmp_path / "out.geojson", b"new")
    assert fresh.exists()


def test_the_temporary_name_carries_the_writer_pid(tmp_path):
    with atomic_output(tmp_path / "a.json") as handle:
        names = [p.name for p in tmp_path.iterdir()]
        handle.write(b"x")
    assert len(names) == 1 and names[0].startswith(f".a.json.{os.getpid()}.")
    assert names[0].endswith(".tmp")


def test_sigterm_during_a_write_removes_the_temporary(tmp_path):
    target = tmp_path / "out.geojson"
    target.write_text("old")
    script = textwrap.dedent(
        f"""
        import sys, time
        from floored.io.atomic import atomic_output, sigterm_cleanup
        with sigterm_cleanup():
            with atomic_output({str(target)!r}) as handle:
                handle.write(b"half")
                print("writing", flush=True)
                time.sleep(30)
        """
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None and proc.stdout.readline().strip() == "writing"
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=20) == 128 + signal.SIGTERM
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.geojson"]


def _run(script: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(script)],
        capture_output=True,
        text=True,
        timeout=20,
    )


def test_a_held_block_holds_a_sigterm_that_another_thread_received():
    """A process-wide SIGTERM may go to any thread that does not block it (numpy's
    workers); Python still runs the handler in the main thread, so a held block there
    must hold it too (it left an occupancy export's roll-back links behind)."""
    done = _run(
        """
        import signal, threading, time
        from floored.io.atomic import sigterm_cleanup, sigterm_held
        worker = threading.Thread(target=time.sleep, args=(5,), daemon=True)
        worker.start()
        with sigterm_cleanup():
            with sigterm_held():
                signal.pthread_kill(worker.ident, signal.SIGTERM)
                time.sleep(0.3)
                print("held through", flush=True)
            print("not reached", flush=True)
        """
    )
    assert done.stdout.splitlines() == ["held through"]
    assert done.returncode == 128 + signal.SIGTERM


def test_another_threads_held_block_does_not_hold_the_main_threads_sigterm():
    done = _run(
        """
        import os, signal, threading, time
        from floored.io.atomic import sigterm_cleanup, sigterm_held
        inside = threading.Event()
        def hold():
            with sigterm_held():
                inside.set()
                time.sleep(30)
        with sigterm_cleanup():
            threading.Thread(target=hold, daemon=True).start()
            inside.wait()
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(10)
            print("not ended", flush=True)
        """
    )
    assert done.stdout == ""
    assert done.returncode == 128 + signal.SIGTERM


def test_sigterm_cleanup_restores_the_previous_handler():
    from floored.io.atomic import sigterm_cleanup

    before = signal.getsignal(signal.SIGTERM)
    with sigterm_cleanup():
        assert signal.getsignal(signal.SIGTERM) is not before
    assert signal.getsignal(signal.SIGTERM) is before


def test_the_cli_cleans_up_on_sigterm(tmp_path):
    """A real `floored export` killed while writing: the old file, no temporary."""
    target = tmp_path / "out.geojson"
    target.write_text("old")
    src = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"
    script = textwrap.dedent(
        """
        import sys, time
        import floored.io.atomic as atomic
        real = atomic.new_temporary
        def slow(target):
            fd, name = real(target)
            print("writing", flush=True)
            time.sleep(30)
            return fd, name
        atomic.new_temporary = slow
        from floored.cli import main
        sys.exit(main(sys.argv[1:]))
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script, "export", str(src), "--to", "geojson", "-o", str(target)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None and proc.stdout.readline().strip() == "writing"
    time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=20) == 143
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.geojson"]
