#!/usr/bin/env python3
"""Drive the editor under a real X server the way a person would, and check it held up.

Starts Xvfb, opens a copy of the bundled lab in ``floored gui`` with
``QT_QPA_PLATFORM=xcb``, and with xdotool (real key presses and clicks through the X
server's XTEST, nothing inside the app) goes through: open, run the cues (F5), review
(accept, reject, next, accept all), validate (the validator dock), measure, edit (drag on
the canvas, undo, redo), save (Ctrl+S), export (File > Export's first entry, its dialog's default), edit and
undo back to the saved state, reopen (File > Open Recent > 1) and quit (Ctrl+Q). What it
checks is what a person sees: the window title (``*`` while there are unsaved changes),
the files written, and a terminal without a traceback.

    scripts/xvfb-walkthrough.py [--python .venv/bin/python] [--keep DIR]

Exit status 0 when every step held; 1 with the failing step on standard error; 77 when
Xvfb or xdotool is missing (the test suite skips then). Needs ``xvfb`` and ``xdotool``
(scripts/system-packages.txt).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "resources" / "lab.floored.json"
SCREEN = (1600, 1000)
SKIP = 77


class Failed(Exception):
    """A step did not do what a person would expect."""


class Walk:
    """One editor process on one X display, driven by xdotool."""

    def __init__(self, display: str, work: Path, python: str):
        self.display = display
        self.work = work
        self.python = python
        self.env = {
            **os.environ,
            "DISPLAY": display,
            "QT_QPA_PLATFORM": "xcb",
            "HOME": str(work / "home"),  # settings and recovery copies: never the user's
            "XDG_CONFIG_HOME": str(work / "home" / "config"),
            "XDG_DATA_HOME": str(work / "home" / "data"),
            "XDG_RUNTIME_DIR": str(work / "home" / "runtime"),
        }
        for key in ("XDG_CONFIG_HOME", "XDG_DATA_HOME", "XDG_RUNTIME_DIR"):
            Path(self.env[key]).mkdir(parents=True, exist_ok=True, mode=0o700)
        self.app: subprocess.Popen | None = None
        self.window = ""
        self.log = work / "editor.log"

    # -- xdotool

    def xdo(self, *args: str) -> str:
        done = subprocess.run(
            ["xdotool", *args], env=self.env, capture_output=True, text=True, timeout=60
        )
        return done.stdout.strip()

    def key(self, *keys: str, pause: float = 0.6) -> None:
        """Press keys (xdotool names: F5, ctrl+s, shift+a) in the focused window."""
        for k in keys:
            self.xdo("key", "--clearmodifiers", k)
            time.sleep(pause)

    def title(self) -> str:
        return self.xdo("getwindowname", self.window)

    def windows(self) -> list[str]:
        """The editor's visible top-level windows, oldest first."""
        assert self.app is not None
        out = self.xdo("search", "--onlyvisible", "--pid", str(self.app.pid), "--name", ".")
        return [w for w in out.split() if w]

    def focus(self, window: str) -> None:
        """Point at a window and give it the keyboard (there is no window manager)."""
        self.xdo("mousemove", "--window", window, "60", "60")
        self.xdo("windowfocus", "--sync", window)
        time.sleep(0.4)

    def dialog(self, timeout: float = 10.0) -> str | None:
        """The newest window other than the main one (a dialog), focused; None if none
        shows within ``timeout`` seconds."""
        end = time.time() + timeout
        while time.time() < end:
            others = [w for w in self.windows() if w != self.window]
            if others:
                self.focus(others[-1])
                return others[-1]
            time.sleep(0.3)
        return None

    def canvas_point(self, dx: int = 0, dy: int = 0) -> tuple[int, int]:
        """A point in the canvas (the middle of the window, left of the right docks),
        offset by (dx, dy) pixels."""
        geometry = self.xdo("getwindowgeometry", "--shell", self.window)
        values = dict(line.split("=", 1) for line in geometry.splitlines() if "=" in line)
        w, h = int(values["WIDTH"]), int(values["HEIGHT"])
        return int(w * 0.45) + dx, int(h * 0.5) + dy

    def drag(self, start: tuple[int, int], end: tuple[int, int]) -> None:
        """Press, move in steps, release: a person's drag on the canvas."""
        self.xdo("mousemove", "--window", self.window, str(start[0]), str(start[1]))
        time.sleep(0.2)
        self.xdo("mousedown", "1")
        for i in range(1, 9):
            x = start[0] + (end[0] - start[0]) * i // 8
            y = start[1] + (end[1] - start[1]) * i // 8
            self.xdo("mousemove", "--window", self.window, str(x), str(y))
            time.sleep(0.05)
        self.xdo("mouseup", "1")
        time.sleep(0.8)

    def click(self, point: tuple[int, int]) -> None:
        self.xdo("mousemove", "--window", self.window, str(point[0]), str(point[1]))
        time.sleep(0.1)
        self.xdo("click", "1")
        time.sleep(0.3)

    # -- the editor

    def launch(self, doc: Path) -> None:
        self.app = subprocess.Popen(
            [self.python, "-m", "floored", "gui", str(doc)],
            env=self.env,
            stdout=self.log.open("w"),
            stderr=subprocess.STDOUT,
            cwd=self.work,
        )
        end = time.time() + 60
        while time.time() < end:
            if self.app.poll() is not None:
                raise Failed(f"the editor exited at start (status {self.app.returncode})")
            found = self.xdo("search", "--onlyvisible", "--name", " — floored$")
            if found:
                self.window = found.split()[0]
                self.focus(self.window)
                time.sleep(2.0)  # the first paint and the first validation
                return
            time.sleep(0.5)
        raise Failed("no editor window within 60 s")

    def expect_title(self, wanted: str, modified: bool, timeout: float = 15.0) -> None:
        """Wait until the title names ``wanted``, with ``*`` exactly when ``modified``."""
        end = time.time() + timeout
        title = ""
        while time.time() < end:
            title = self.title()
            if title.startswith(wanted) and ("*" in title) == modified:
                return
            time.sleep(0.3)
        raise Failed(
            f"title {title!r}: expected {wanted!r} {'with' if modified else 'without'} '*'"
        )

    def answer_errors_box(self) -> None:
        """A save or export with validator errors asks first: go on (Alt+S / Alt+E)."""
        box = self.dialog(timeout=2.5)
        if box is not None and "errors" in self.xdo("getwindowname", box):
            name = self.xdo("getwindowname", box)
            self.key("alt+s" if name.startswith("Save") else "alt+e")
            self.focus(self.window)

    def quit(self) -> int:
        assert self.app is not None
        self.focus(self.window)
        self.key("ctrl+q")
        box = self.dialog(timeout=2.0)
        if box is not None:  # unsaved changes: Don't Save
            self.key("alt+n")
        try:
            return self.app.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.app.kill()
            raise Failed("the editor did not quit within 30 s") from None


def walk(display: str, work: Path, python: str, shot: Path | None = None) -> list[str]:
    """Every step in order; returns what was done, raises Failed. ``shot``: a PNG of
    the screen after the review."""
    done: list[str] = []
    doc = work / "lab.floored.json"
    shutil.copyfile(SAMPLE, doc)
    w = Walk(display, work, python)
    try:
        w.launch(doc)
        w.expect_title("lab.floored.json", modified=False)
        done.append("open: the lab, titled 'lab.floored.json — floored'")

        w.key("F5", pause=0.5)
        time.sleep(12)  # the cues run off the GUI thread
        w.key("a", pause=2.0)  # accept the first proposal: a solve
        w.expect_title("lab.floored.json", modified=True)
        w.key("r", "n", "a", pause=1.5)
        w.key("shift+a", pause=3.0)
        done.append("run cues (F5) and review: accept, reject, next, accept, accept all")
        if shot is not None:
            save_screen(work / "fb", shot)

        w.key("alt+shift+v", "alt+shift+v", pause=0.8)
        done.append("validate: the validator dock hidden and shown (Alt+Shift+V)")

        w.key("m")
        w.click(w.canvas_point(-80, -40))
        w.click(w.canvas_point(60, 30))
        w.key("Escape")
        done.append("measure: M, two clicks, Esc")

        w.drag(w.canvas_point(), w.canvas_point(25, 10))
        w.key("ctrl+z", "ctrl+shift+z")
        done.append("edit: a drag on the canvas, undo, redo")

        before = doc.stat().st_mtime_ns
        w.key("ctrl+s", pause=0.3)
        w.answer_errors_box()
        w.expect_title("lab.floored.json", modified=False)
        saved = json.loads(doc.read_text())
        if doc.stat().st_mtime_ns == before or saved.get("map", {}).get("source") != "optimized":
            raise Failed("Ctrl+S did not write the optimised plan over the copy")
        done.append("save: Ctrl+S wrote the optimised plan; the title lost its '*'")

        exported = set(work.iterdir())
        w.key("alt+f", "e", "Return", pause=0.5)  # File > Export > its first entry
        w.answer_errors_box()
        dialog = w.dialog(timeout=8)
        if dialog is None:
            raise Failed("File > Export showed no dialog")
        w.key("Return", pause=3.0)  # the dialog's default format and file
        new = sorted(p.name for p in set(work.iterdir()) - exported if p.is_file())
        if not new:
            raise Failed("the export dialog's default wrote no file beside the document")
        w.focus(w.window)
        done.append(f"export: File > Export, Return wrote {', '.join(new)}")

        for dx, dy in ((0, 70), (0, -90), (-120, 70), (120, -90), (-200, -90), (200, 70)):
            w.drag(w.canvas_point(dx, dy), w.canvas_point(dx + 30, dy + 12))  # a room?
            if "*" in w.title():
                break
        w.expect_title("lab.floored.json", modified=True, timeout=2)
        w.key("ctrl+z")
        w.expect_title("lab.floored.json", modified=False)
        w.key("ctrl+shift+z")
        w.expect_title("lab.floored.json", modified=True)
        w.key("ctrl+z")
        w.expect_title("lab.floored.json", modified=False)
        done.append("edit: dragging a room marks the title '*'; undo clears it, redo sets it")

        w.key("alt+f", "r", "1", pause=0.8)
        w.focus(w.window)
        w.expect_title("lab.floored.json", modified=False)
        done.append("reopen: File > Open Recent > 1")

        status = w.quit()
        if status != 0:
            raise Failed(f"the editor exited with status {status}")
        done.append("quit: Ctrl+Q, exit status 0")
    finally:
        if w.app is not None and w.app.poll() is None:
            w.app.kill()
            w.app.wait()
    log = w.log.read_text(errors="replace")
    if "Traceback" in log:
        raise Failed("a traceback on the terminal:\n" + log[log.index("Traceback") :][:3000])
    done.append("terminal: no traceback")
    return done


def save_screen(fbdir: Path, png: Path) -> None:
    """Write Xvfb's screen (``-fbdir``: an XWD file, 32-bit pixels) as a PNG, with Qt."""
    import struct

    from PySide6.QtGui import QImage

    data = (fbdir / "Xvfb_screen0").read_bytes()
    header = struct.unpack(">25I", data[:100])
    size, width, height = header[0], header[4], header[5]
    bits, stride, ncolours = header[11], header[12], header[19]
    if bits != 32:
        raise Failed(f"Xvfb screen of {bits} bits per pixel: expected 32")
    start = size + ncolours * 12
    pixels = data[start : start + stride * height]
    QImage(pixels, width, height, stride, QImage.Format.Format_RGB32).copy().save(str(png))


def start_xvfb(fbdir: Path | None = None) -> tuple[subprocess.Popen, str]:
    """Xvfb on a free display (it picks the number and writes it to a pipe); with
    ``fbdir`` it keeps its screen there as a file (for :func:`save_screen`)."""
    read, write = os.pipe()
    server = subprocess.Popen(
        [
            "Xvfb",
            *(["-fbdir", str(fbdir)] if fbdir is not None else []),
            "-displayfd",
            str(write),
            "-screen",
            "0",
            f"{SCREEN[0]}x{SCREEN[1]}x24",
            "-nolisten",
            "tcp",
        ],
        pass_fds=(write,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(write)
    with os.fdopen(read) as pipe:
        number = pipe.readline().strip()
    if not number:
        server.kill()
        raise Failed("Xvfb did not start")
    return server, f":{number}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--python", default=sys.executable, help="the editor's interpreter")
    parser.add_argument("--keep", type=Path, help="work in DIR and keep it (logs, files)")
    parser.add_argument("--shot", type=Path, help="a PNG of the screen after the review")
    args = parser.parse_args(argv)
    missing = [tool for tool in ("Xvfb", "xdotool") if shutil.which(tool) is None]
    if missing:
        print(f"xvfb-walkthrough: {', '.join(missing)} not installed", file=sys.stderr)
        return SKIP
    work = args.keep or Path(tempfile.mkdtemp(prefix="floored-xvfb-"))
    work.mkdir(parents=True, exist_ok=True)
    fbdir = work / "fb" if args.shot else None
    if fbdir is not None:
        fbdir.mkdir(exist_ok=True)
    server, display = start_xvfb(fbdir)
    try:
        for step in walk(display, work, args.python, args.shot):
            print(f"ok  {step}")
    except Failed as exc:
        print(f"xvfb-walkthrough: FAILED: {exc} (files in {work})", file=sys.stderr)
        return 1
    finally:
        server.terminate()
        server.wait(timeout=10)
        if args.keep is None:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
