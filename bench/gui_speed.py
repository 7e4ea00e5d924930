"""How fast the editor's canvas draws particle samples: first paint, a pan frame and a
zoom frame, with 500,000 (and 1,000,000) samples on screen. Prints a markdown table.

    QT_QPA_PLATFORM=offscreen .venv/bin/python bench/gui_speed.py [--samples 500000 ...]

The floor is the bundled lab (or a simulated one) with each landmark's particle cloud
resampled to the requested total, so that the samples sit where a real floor has them.
Settings go to a temporary folder, never the user's.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import numpy as np  # noqa: E402

from floored.model import Document, Samples  # noqa: E402


def floor_with_samples(total: int, seed: int = 0) -> Document:
    """The lab, with ``total`` samples spread over its landmarks like its own clouds."""
    from floored.app.launch import load_sample

    doc, _path, _title = load_sample()
    rng = np.random.default_rng(seed)
    per = total // len(doc.landmarks)
    extra = total - per * len(doc.landmarks)
    for i, lm in enumerate(doc.landmarks):
        n = per + (1 if i < extra else 0)
        s = lm.samples
        pick = rng.integers(0, len(s), n)
        jitter = rng.normal(0.0, 0.05, (2, n))
        lm.samples = Samples.create(
            s.x[pick] + jitter[0],
            s.y[pick] + jitter[1],
            s.phi[pick],
            s.wl[pick],
            s.wr[pick],
            np.full(n, 1.0 / n),
        )
    return doc


def timed(fn, repeat: int = 1) -> list[float]:  # noqa: ANN001
    out = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        out.append((time.perf_counter() - start) * 1000.0)
    return out


def measure(total: int, size: tuple[int, int]) -> dict[str, str]:
    from PySide6.QtWidgets import QApplication

    from floored.app.main_window import MainWindow
    from floored.registry import Registry

    doc = floor_with_samples(total)
    app = QApplication.instance()
    window = MainWindow(registry=Registry(), autosave_ms=3_600_000)
    window.resize(*size)
    window.default_dock_sizes()
    window.show()
    app.processEvents()
    canvas = window.canvas
    viewport = canvas.viewport()
    start = time.perf_counter()
    window.open_document(doc)
    window.flush()
    window.fit()
    opened = time.perf_counter()
    viewport.repaint()  # the first frame: every cache cold, the samples rasterised
    painted = time.perf_counter()
    open_ms, first = (opened - start) * 1000, (painted - opened) * 1000
    app.processEvents()
    samples = window.scene.samples
    on_screen = int(np.count_nonzero(_visible(canvas, doc)))
    renders_before = samples.renders
    pans, scrolls = [], []
    for i in range(40):
        dx = 24 if (i // 10) % 2 == 0 else -24
        canvas.pan_by(dx, 6 if i % 2 else -6)
        pans += timed(viewport.repaint)  # worst case: the whole viewport repainted
    for i in range(40):  # what a drag does: the view scrolls and paints the new strip
        dx = 24 if (i // 10) % 2 == 0 else -24
        scrolls += timed(
            lambda dx=dx, i=i: (canvas.pan_by(dx, 6 if i % 2 else -6), app.processEvents())
        )
    pan_renders = samples.renders - renders_before
    zooms = []
    for i in range(10):
        canvas.zoom_by(1.08 if i % 2 == 0 else 1 / 1.08)
        zooms += timed(viewport.repaint)
    window.session.stack.setClean()
    window.close()
    app.processEvents()
    return {
        "canvas": f"{viewport.width()}x{viewport.height()}",
        "samples": f"{total:,}",
        "on screen": f"{on_screen:,}",
        "open + build scene": f"{open_ms:.0f} ms",
        "first paint": f"{first:.0f} ms",
        "open to first frame": f"{open_ms + first:.0f} ms",
        "pan frame, full repaint (median / max)": f"{statistics.median(pans):.1f} / {max(pans):.1f} ms",
        "pan frame, scrolled (median / max)": f"{statistics.median(scrolls):.1f} / {max(scrolls):.1f} ms",
        "sample rasters in 80 pans": str(pan_renders),
        "zoom frame (median)": f"{statistics.median(zooms):.0f} ms",
    }


def _visible(canvas, doc: Document) -> np.ndarray:  # noqa: ANN001
    r = canvas.visible_rect()
    x = np.concatenate([lm.samples.x for lm in doc.landmarks])
    y = np.concatenate([lm.samples.y for lm in doc.landmarks])
    return (x >= r.left()) & (x <= r.right()) & (y >= r.top()) & (y <= r.bottom())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, nargs="+", default=[500_000, 1_000_000])
    parser.add_argument("--size", type=int, nargs=2, default=[1600, 1000])
    args = parser.parse_args()

    from floored.app import settings
    from floored.app.launch import application

    app = application()
    settings.use_directory(tempfile.mkdtemp(prefix="floored-bench-"))
    measure(min(args.samples), tuple(args.size))  # warm up Qt, fonts and numpy
    rows = [measure(n, tuple(args.size)) for n in args.samples]
    keys = [k for k in rows[0] if k != "canvas"]
    print(
        f"GUI speed, window {args.size[0]}x{args.size[1]} (canvas {rows[0]['canvas']}), "
        f"platform {app.platformName()}, {os.cpu_count()} CPUs\n"
    )
    print("| " + " | ".join(keys) + " |")
    print("| " + " | ".join("---:" for _ in keys) + " |")
    for row in rows:
        print("| " + " | ".join(row[k] for k in keys) + " |")


if __name__ == "__main__":
    main()
