"""How floored's costs grow with the floor: the bundled lab tiled into larger floors.

Run: ``python bench/scale.py [--tiles 1,4,16,64,209] [--grid 5000x100,20000x100]
[--repeat 2]`` (``--tiles ''`` or ``--grid ''`` leaves either out, so that one size can
be measured alone). Each floor is k copies of the simulated lab (24 landmarks x 500
samples, 26 walks with their rooms), side by side, with their truth, so that every stage
has realistic work: hallways, walls, corners, rooms, traces; 209 tiles is the 5,016 x
500 floor of issue 12. ``--connected`` joins the tiles into one building by walked
hallways (each main corridor on to the next tile's, each north hallway up to the tile
above: one hallway network, as a real building has). ``--grid N x S,...`` adds the many-landmarks documents:
``bench/optimize_speed.py``'s grid of straight hallways with N landmarks of S samples
each (no rooms), with the truth that ``grid_floor`` lays out with it (its hallways and
the landmarks' places before the noise), so it is evaluated too. The grid is square
and its hallways run its whole width, so its walks, hallway area and blocks grow as
N squared (the 20,000-landmark grid is 4 km wide, with 40,000 blocks): its table's
slopes are against the walk points.

Each stage is one process (loading the document, ``floored optimize``, ``floored
evaluate``, and the DXF, GeoJSON, PNG plan, PNG occupancy and SVG exports), measured for
wall time and peak resident memory (``wait4``'s ``ru_maxrss``); ``--repeat N`` runs each
stage N times and keeps the fastest (a shared machine only ever makes a run slower).
Prints a markdown table (wall time, CPU time, peak memory) and, per stage, the log-log
slope of CPU time against the floor's size (1 is linear, 2 quadratic), over all sizes
and over the last step alone; a stage past ``--stage-timeout`` seconds is shown as
stopped, one that floored refuses (exit 2: a raster past its pixel limit) as refused.
Standard error has each run as it ends, with the machine's load average (1 minute)
when it started.
"""

from __future__ import annotations

import argparse
import contextlib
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


LINKS = (((80.0, 24.5), (TILE_DX, 24.5)), ((63.25, 48.0), (63.25, TILE_DY + 24.5)))
"""With ``connected``, the walked hallways that join a lab tile to its neighbours: its
main corridor (y 23-26 m, x 0-80 m) on to the next tile's, and its north hallway (x
62-64.5 m, up to y 48 m) on to the main corridor of the tile above."""
LINK_WIDTH = 2.5


def _links(k: int, cols: int, seed: int = 7) -> tuple[list[dict], list[dict]]:
    """Hallway walks (1 m steps, 0.1 m of noise) and their true hallways joining the
    tiles of a ``k``-tile floor into one building."""
    rng = np.random.default_rng(seed)
    walks, halls = [], []
    for t in range(k):
        dx, dy = (t % cols) * TILE_DX, (t // cols) * TILE_DY
        for n, ((x0, y0), (x1, y1)) in enumerate(LINKS):
            target = t + 1 if n == 0 else t + cols
            if target >= k or (n == 0 and target % cols == 0):
                continue  # no tile there to join
            a, b = np.array([x0 + dx, y0 + dy]), np.array([x1 + dx, y1 + dy])
            steps = int(np.ceil(np.hypot(*(b - a))))
            pts = a + np.linspace(0.0, 1.0, steps + 1)[:, None] * (b - a)
            walks.append(
                {
                    "id": f"link{n}_{t}",
                    "kind": "hallway",
                    "points": (pts + rng.normal(0, 0.1, pts.shape)).round(4).tolist(),
                }
            )
            h = LINK_WIDTH / 2
            across = np.array([0.0, h]) if n == 0 else np.array([h, 0.0])
            lo, hi = np.minimum(a, b) - across, np.maximum(a, b) + across
            ring = [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]
            halls.append({"id": f"link{n}_{t}", "polygon": ring})
    return walks, halls


def tiled(doc: dict, k: int, connected: bool = False) -> dict:
    """``k`` copies of ``doc`` on a grid, ids suffixed with the copy's number; with
    ``connected``, joined into one building by walked hallways (:data:`LINKS`)."""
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
    if connected:
        walks, halls = _links(k, cols)
        out["traces"].extend(walks)
        truth["hallways"].extend(halls)
    out["truth"] = truth
    out.pop("map", None)
    return out


LOAD = "import sys; from floored.io.native import load_document; load_document(sys.argv[1])"
"""The load stage: parse and validate the document, nothing else."""


def run(args: list[str], timeout: float) -> tuple[float, float, float, str]:
    """Wall seconds, peak memory (MB), CPU seconds (user + system) of one floored command
    in its own process (``args[0] == "-c"``: a Python snippet instead), and what became
    of it when it did not finish: NaN seconds and "stopped" at ``timeout``, "refused"
    for exit 2 (a limit, such as the raster size), "failed, exit N" otherwise."""
    what = "load" if args[0] == "-c" else " ".join(args[:1] + args[-2:])
    print(f"    load average {os.getloadavg()[0]:.1f}: {what}", file=sys.stderr, flush=True)
    start = time.perf_counter()
    command = (
        [sys.executable, *args] if args[0] == "-c" else [sys.executable, "-m", "floored", *args]
    )
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL)
    deadline = start + timeout
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() > deadline:
            proc.kill()
            _, status, usage = os.wait4(proc.pid, 0)
            return float("nan"), usage.ru_maxrss / 1024.0, float("nan"), "stopped"
        time.sleep(0.05)
    seconds = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 3):  # shown as stopped; the other stages go on
        print(f"floored {' '.join(args)} exited {code}", file=sys.stderr, flush=True)
        note = "refused (exit 2)" if code == 2 else f"failed, exit {code}"
        return float("nan"), usage.ru_maxrss / 1024.0, float("nan"), note
    return seconds, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime, ""


def best_of(args: list[str], timeout: float, repeat: int) -> tuple[float, float, float, str]:
    """:func:`run` ``repeat`` times: the fastest run (by wall time; stopped runs last)."""
    runs = [run(args, timeout) for _ in range(max(1, repeat))]
    return min(runs, key=lambda r: r[0] if np.isfinite(r[0]) else np.inf)


STAGES = (
    "load",
    "optimize",
    "evaluate",
    "export dxf",
    "export geojson",
    "export png plan",
    "export png occupancy",
    "export svg",
)
EXPORTS = {
    "export dxf": ["--to", "dxf"],
    "export geojson": ["--to", "geojson"],
    # 0.2 m a pixel at every size: the 209-tile floor (1.5 x 1 km) at 0.05 m is past the
    # raster limit (100 megapixels).
    "export png plan": ["--to", "png", "--resolution", "0.2"],
    "export png occupancy": ["--to", "png", "--style", "occupancy", "--resolution", "0.2"],
    "export svg": ["--to", "svg", "--resolution", "0.2"],
}
SUFFIX = {"dxf": "dxf", "geojson": "geojson", "png": "png", "svg": "svg"}


def measure(src: Path, tmp: str, tag: str, timeout: float, truth: bool, repeat: int = 1) -> dict:
    """Every stage on one document: {stage: (seconds, MB, CPU seconds)}, the fastest of
    ``repeat`` runs each."""
    limits = ["--max-extent", "100000"]
    opt = Path(tmp, f"{tag}-opt.floored.json")
    out: dict[str, tuple[float, float, float, str]] = {}
    out["load"] = best_of(["-c", LOAD, str(src)], timeout, repeat)
    print(f"  {tag}: load {out['load'][0]:.1f} s", file=sys.stderr, flush=True)
    # A cue time limit far beyond the stage's: the default 120 s stops the walls cue of
    # the 5,016-landmark floor on a loaded machine, and the plan is then left out.
    cue_time = ["--cue-timeout", str(timeout)]
    out["optimize"] = best_of(
        ["optimize", str(src), "-o", str(opt), *limits, *cue_time], timeout, repeat
    )
    print(f"  {tag}: optimize {out['optimize'][0]:.1f} s", file=sys.stderr, flush=True)
    if not opt.exists():  # optimise stopped: export and evaluate the input instead
        opt = src
    if truth:
        out["evaluate"] = best_of(["evaluate", str(opt), *limits], timeout, repeat)
    for stage, extra in EXPORTS.items():
        target = Path(tmp, f"{tag}-{stage.replace(' ', '-')}.{SUFFIX[extra[1]]}")
        out[stage] = best_of(
            ["export", str(opt), "-o", str(target), "--force", *limits, *extra], timeout, repeat
        )
    return out


def _table(
    sizes: list[int], rows: dict[str, list[tuple[float, float, float, str]]], head: str
) -> None:
    print(f"| stage | {head} | slope | slope, last step |")
    print("|---|" + "---|" * len(sizes) + "---|---|")
    for s in STAGES:
        if not rows.get(s):
            continue
        # The slopes are of CPU time: on a shared machine wall time also counts the others.
        secs = np.array([c for _, _, c, _ in rows[s]])
        ok = np.isfinite(secs)
        slope = last = float("nan")
        if ok.sum() > 1:
            slope = np.polyfit(np.log(np.array(sizes)[ok]), np.log(secs[ok]), 1)[0]
        # The fit over all sizes is pulled down by each command's fixed start-up (about
        # a second of imports); the last step shows the growth where the floor dominates.
        if len(sizes) > 1 and ok[-1] and ok[-2]:
            last = np.log(secs[-1] / secs[-2]) / np.log(sizes[-1] / sizes[-2])
        cells = " | ".join(
            (f"{t:.1f} s ({c:.1f} s CPU), {m:.0f} MB" if np.isfinite(t) else f"{note}, {m:.0f} MB")
            for t, m, c, note in rows[s]
        )
        fmt = lambda v: f"{v:.2f}" if np.isfinite(v) else "-"  # noqa: E731
        print(f"| {s} | {cells} | {fmt(slope)} | {fmt(last)} |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiles", default="1,4,16,64,209")
    parser.add_argument(
        "--grid",
        default="5000x100,20000x100",
        help="landmarks x samples of each grid, comma-separated ('' for none)",
    )
    parser.add_argument("--stage-timeout", type=float, default=1800.0, metavar="SECONDS")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each stage; the fastest")
    parser.add_argument("--keep", metavar="DIR", help="write the documents here and keep them")
    parser.add_argument(
        "--connected",
        action="store_true",
        help="join the tiles into one building by walked hallways (see LINKS)",
    )
    args = parser.parse_args()
    tile = json.loads((ROOT / "resources" / "lab.floored.json").read_text())
    counts = [int(t) for t in args.tiles.split(",") if t]
    table: dict[str, list[tuple[float, float, float, str]]] = {s: [] for s in STAGES}
    sizes = []
    keep = contextlib.nullcontext(args.keep) if args.keep else tempfile.TemporaryDirectory()
    with keep as tmp:
        Path(tmp).mkdir(parents=True, exist_ok=True)
        for k in counts:
            doc = tiled(tile, k, args.connected)
            sizes.append(len(doc["landmarks"]))
            src = Path(tmp, f"{'c' if args.connected else 't'}{k}.floored.json")
            src.write_text(json.dumps(doc))
            del doc
            stages = measure(
                src, tmp, src.name.split(".")[0], args.stage_timeout, True, args.repeat
            )
            for stage, value in stages.items():
                table[stage].append(value)
                print(
                    f"  {k} tiles: {stage} {value[0]:.1f} s ({value[2]:.1f} s CPU), "
                    f"{value[1]:.0f} MB",
                    file=sys.stderr,
                )
            print(f"{k} tiles ({sizes[-1]} landmarks) done", file=sys.stderr, flush=True)
        if counts:
            _table(sizes, table, " | ".join(f"{n} landmarks" for n in sizes))
        grids = [g for g in args.grid.split(",") if g]
        if grids:
            sys.path.insert(0, str(ROOT / "bench"))
            from optimize_speed import grid_floor

            rows: dict[str, list[tuple[float, float, float, str]]] = {s: [] for s in STAGES}
            walked, heads = [], []
            for g in grids:
                n, samples = (int(v) for v in g.split("x"))
                src = Path(tmp, f"grid{n}.floored.json")
                doc = grid_floor(n, samples)
                src.write_text(json.dumps(doc))
                points = sum(len(t["points"]) for t in doc["traces"])
                walked.append(points)
                heads.append(
                    f"{len(doc['landmarks'])} x {samples}, {len(doc['traces'])} hallways, "
                    f"{points} walk points"
                )
                del doc
                grid = measure(src, tmp, f"grid{n}", args.stage_timeout, True, args.repeat)
                for stage, value in grid.items():
                    rows[stage].append(value)
            print()
            # The grid's hallways are as long as the grid is wide, so its walks (and its
            # hallway network, area and holes) grow as the square of its landmarks: the
            # slopes are against the walk points, the size that grows fastest.
            print("Grids (slopes against the walk points):\n")
            _table(walked, rows, " | ".join(heads))


if __name__ == "__main__":
    main()
