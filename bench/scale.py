"""How floored's costs grow with the floor: the bundled lab tiled into larger floors.

Run: ``python bench/scale.py [--tiles 1,4,16,64]``. Each floor is k copies of the
simulated lab (24 landmarks x 500 samples, 26 walks with their rooms), side by side,
with their truth, so that every stage has realistic work: hallways, walls, corners,
rooms, traces. Each stage is one ``floored`` command in its own process (optimise,
evaluate, and the DXF, GeoJSON and PNG exports), measured for wall time and peak
resident memory (``wait4``'s ``ru_maxrss``). Prints a markdown table and, per stage,
the log-log slope of time against the number of landmarks (1 is linear, 2 quadratic),
over all sizes and over the last step alone.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TILE_DX, TILE_DY = 100.0, 70.0


def _moved(points: list, dx: float, dy: float) -> list:
    return (np.asarray(points, dtype=float) + (dx, dy)).round(4).tolist()


def tiled(doc: dict, k: int) -> dict:
    """``k`` copies of ``doc`` on a grid, ids suffixed with the copy's number."""
    cols = int(np.ceil(np.sqrt(k)))
    out = copy.deepcopy(doc)
    out["landmarks"], out["traces"] = [], []
    truth = {"landmarks": [], "hallways": [], "rooms": []}
    for t in range(k):
        dx, dy = (t % cols) * TILE_DX, (t // cols) * TILE_DY
        tag = f"_{t}"
        for lm in doc["landmarks"]:
            c = copy.deepcopy(lm)
            c["id"] += tag
            if "room" in c:
                c["room"] += tag
            c["samples"]["x"] = (np.asarray(c["samples"]["x"]) + dx).round(4).tolist()
            c["samples"]["y"] = (np.asarray(c["samples"]["y"]) + dy).round(4).tolist()
            out["landmarks"].append(c)
        for tr in doc["traces"]:
            c = copy.deepcopy(tr)
            c["id"] += tag
            for key in ("room", "door"):
                if key in c:
                    c[key] += tag
            c["points"] = _moved(c["points"], dx, dy)
            out["traces"].append(c)
        src = doc.get("truth") or {}
        for lm in src.get("landmarks", []):
            truth["landmarks"].append(
                {**lm, "id": lm["id"] + tag, "x": lm["x"] + dx, "y": lm["y"] + dy}
            )
        for kind in ("hallways", "rooms"):
            for item in src.get(kind, []):
                c = copy.deepcopy(item)
                c["id"] += tag
                if "door" in c:
                    c["door"] += tag
                c["polygon"] = _moved(c["polygon"], dx, dy)
                truth[kind].append(c)
    out["truth"] = truth
    out.pop("map", None)
    return out


def run(args: list[str]) -> tuple[float, float]:
    """Seconds and peak memory (MB) of one floored command in its own process."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "floored", *args], stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 3):
        raise SystemExit(f"floored {' '.join(args)} exited {code}")
    return seconds, usage.ru_maxrss / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiles", default="1,4,16,64")
    args = parser.parse_args()
    tile = json.loads((ROOT / "resources" / "lab.floored.json").read_text())
    counts = [int(t) for t in args.tiles.split(",")]
    stages = ["optimize", "evaluate", "export dxf", "export geojson", "export png"]
    table: dict[str, list[tuple[float, float]]] = {s: [] for s in stages}
    sizes = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in counts:
            doc = tiled(tile, k)
            sizes.append(len(doc["landmarks"]))
            src, opt = Path(tmp, f"t{k}.floored.json"), Path(tmp, f"t{k}-opt.floored.json")
            src.write_text(json.dumps(doc))
            limits = ["--max-extent", "100000"]
            table["optimize"].append(run(["optimize", str(src), "-o", str(opt), *limits]))
            table["evaluate"].append(run(["evaluate", str(opt), *limits]))
            # PNG at 0.1 m a pixel: a 64-tile floor at the default 0.05 m is past the
            # raster limit (100 megapixels).
            extra = {"dxf": [], "geojson": [], "png": ["--resolution", "0.1"]}
            for fmt in ("dxf", "geojson", "png"):
                out = Path(tmp, f"t{k}.{fmt}")
                table[f"export {fmt}"].append(
                    run(["export", str(opt), "--to", fmt, "-o", str(out), *limits, *extra[fmt]])
                )
            print(f"{k} tiles ({sizes[-1]} landmarks) done", file=sys.stderr, flush=True)
    head = " | ".join(f"{n} landmarks" for n in sizes)
    print(f"| stage | {head} | slope | slope, last step |")
    print("|---|" + "---|" * len(sizes) + "---|---|")
    for s in stages:
        secs = np.array([t for t, _ in table[s]])
        slope = np.polyfit(np.log(sizes), np.log(secs), 1)[0] if len(sizes) > 1 else float("nan")
        # The fit over all sizes is pulled down by each command's fixed start-up (about
        # a second of imports); the last step shows the growth where the floor dominates.
        last = (
            np.log(secs[-1] / secs[-2]) / np.log(sizes[-1] / sizes[-2])
            if len(sizes) > 1
            else float("nan")
        )
        cells = " | ".join(f"{t:.1f} s, {m:.0f} MB" for t, m in table[s])
        print(f"| {s} | {cells} | {slope:.2f} | {last:.2f} |")


if __name__ == "__main__":
    main()
