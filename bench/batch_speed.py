"""Throughput of ``floored batch`` (Dask, 1 and 2 workers) against one ``floored
optimize`` process per floor.

Run: ``python bench/batch_speed.py [--floors 200] [--building corridor] [--particles 100]
[--workers 1,2]``. Simulates the floors (seeds 1..N) into a temporary folder, then times,
from the outside (wall clock, process start-up and the Dask cluster's included):

- ``floored optimize IN -o OUT`` as a new process per floor, one at a time and two at a
  time (what a shell loop or ``xargs -P 2`` does);
- ``floored batch IN_DIR -o OUT_DIR --workers W --no-evaluate`` for each W, and once
  with the evaluation that the report carries (the other rows do not evaluate).

Prints a markdown table: seconds, floors per second and the speed-up against the
one-process-per-floor loop.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate


def make_floors(folder: Path, n: int, building: str, particles: int) -> list[Path]:
    """``n`` simulated floors of ``building``, seeds 1..n."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for seed in range(1, n + 1):
        path = folder / f"{building}-{seed:04d}.floored.json"
        doc = simulate(BUILDINGS[building](), seed=seed, n_particles=particles)
        path.write_text(json.dumps(doc))
        paths.append(path)
    return paths


def floored(*args: str) -> list[str]:
    """The command line of ``floored ARGS`` with this interpreter."""
    return [sys.executable, "-m", "floored", *args]


def per_process(paths: list[Path], outdir: Path, parallel: int) -> float:
    """Seconds for one ``floored optimize`` process per floor, ``parallel`` at a time."""
    outdir.mkdir(parents=True, exist_ok=True)

    def one(path: Path) -> tuple[int, str]:
        out = outdir / path.name
        done = subprocess.run(
            floored("optimize", str(path), "-o", str(out)), capture_output=True, text=True
        )
        return done.returncode, (done.stderr.strip() or done.stdout.strip())[-300:]

    start = time.perf_counter()
    with ThreadPoolExecutor(parallel) as pool:
        codes = list(pool.map(one, paths))
    seconds = time.perf_counter() - start
    # A floor that fails is named with its error and the timing goes on: one bad floor
    # must not hide the others' figures (it is a finding, to fix in floored).
    for path, (code, text) in zip(paths, codes, strict=True):
        if code != 0:
            print(f"{path.name}: floored optimize exited {code}: {text}", file=sys.stderr)
    return seconds


def batch(folder: Path, outdir: Path, workers: int, evaluate: bool) -> float:
    """Seconds for ``floored batch`` on ``folder`` with ``workers`` worker processes."""
    cmd = floored("batch", str(folder), "-o", str(outdir), "--workers", str(workers))
    if not evaluate:
        cmd.append("--no-evaluate")
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"floored batch exited {done.returncode}: {done.stderr.strip()}")
    report = json.loads((outdir / "batch-report.json").read_text())
    if report["ok"] != report["floors"]:
        raise SystemExit(f"floored batch: {report['ok']} of {report['floors']} floors ok")
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--floors", type=int, default=200)
    parser.add_argument("--building", default="corridor", choices=sorted(BUILDINGS))
    parser.add_argument("--particles", type=int, default=100)
    parser.add_argument("--workers", default="1,2", help="worker counts to time (default 1,2)")
    args = parser.parse_args()
    counts = [int(w) for w in args.workers.split(",") if w.strip()]

    with tempfile.TemporaryDirectory(prefix="floored-batch-bench-") as tmp:
        root = Path(tmp)
        t0 = time.perf_counter()
        paths = make_floors(root / "in", args.floors, args.building, args.particles)
        print(
            f"{args.floors} simulated {args.building} floors x {args.particles} particles "
            f"(simulated in {time.perf_counter() - t0:.0f} s)\n",
            file=sys.stderr,
        )
        rows: list[tuple[str, float]] = []
        base = per_process(paths, root / "loop1", 1)
        rows.append(("`floored optimize`, one process per floor, 1 at a time", base))
        rows.append(
            (
                "`floored optimize`, one process per floor, 2 at a time",
                per_process(paths, root / "loop2", 2),
            )
        )
        for w in counts:
            rows.append(
                (
                    f"`floored batch --workers {w} --no-evaluate`",
                    batch(root / "in", root / f"b{w}", w, False),
                )
            )
        w = max(counts)
        rows.append(
            (
                f"`floored batch --workers {w}` (with the evaluation)",
                batch(root / "in", root / "be", w, True),
            )
        )

    print(f"| run ({args.floors} floors) | seconds | floors/s | speed-up |")
    print("| --- | ---: | ---: | ---: |")
    for name, seconds in rows:
        print(f"| {name} | {seconds:.1f} | {args.floors / seconds:.2f} | {base / seconds:.1f}x |")


if __name__ == "__main__":
    main()
