"""A robustness sweep: many simulated floors optimised, every failure and every topology
problem counted.

Run: ``python bench/robustness.py [--seeds 30] [--first 100] [--particles 100]
[--rough 1] [--noise FIELD=VALUE,...] [--turn DEG] [--shift X,Y] [--densify K]
[--thin K] [--repeat K] [--workers 2]``. Simulates every building of
``floored.sim.buildings`` for seeds FIRST..FIRST+SEEDS-1 (rougher inputs at fewer
particles; ``--rough K`` multiplies the phone's and the sightings' errors by K, and
``--noise`` sets any field of ``floored/sim/noise.py``, for floors whose noise is not
the one the defaults were measured on; ``--turn``, ``--shift``, ``--densify``,
``--thin`` and ``--repeat`` write the same floor the way another generator might,
``floored.sim.rewrite``: turned, in site coordinates, its walks written K times as
often, every K-th point only, or each point K times), runs the whole pipeline in process on each
(every loaded cue, its defaults), and counts per building: cues that failed or were
rolled back (the pipeline contains them, so a crash is a failed cue, and the floor is
left without that cue's structure), the plan's own checks afterwards (overlapping room
pairs, rooms into hallways, unreachable rooms, floors whose hallways are in more than
one part), and against the truth the floors that came out worse than their input
(``floor_set.worse``: landmark p90 up, hallway F or whole-map F down, beyond the
figures' rounding). Prints a markdown table, then each failure with its floor and
message, then each worse floor with what got worse. The seeds differ from the accuracy
bench's 1-5 on purpose: the sweep looks for what those floors never show (a corridor
seed 163 and a grid seed 104 at 100 particles each found a solver bug).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from multiprocessing import Pool
from typing import Any

from floor_set import (
    add_writing_options,
    noise_fields,
    noise_model,
    rewritten,
    worse,
    writing,
    written_as,
)


def one(job: tuple[str, int, int, dict[str, float], dict[str, Any]]) -> dict:
    """Simulate and optimise one floor; what went wrong with it."""
    building, seed, particles, noise, how = job
    from floored.checks import check_plan
    from floored.evaluate import evaluate_map
    from floored.io.native import parse_document
    from floored.mapping import build_uncorrected_map
    from floored.pipeline import optimize
    from floored.registry import Registry
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    data = simulate(
        BUILDINGS[building](), seed=seed, n_particles=particles, noise=noise_model(noise)
    )
    doc = parse_document(rewritten(data, how))
    before = evaluate_map(build_uncorrected_map(doc), doc.truth)
    start = time.perf_counter()
    report = optimize(doc, Registry.discover())
    seconds = time.perf_counter() - start
    checks = check_plan(doc, doc.map)
    after = evaluate_map(doc.map, doc.truth)
    return {
        "building": building,
        "seed": seed,
        "seconds": seconds,
        "failures": [f"{r.cue_id}: {r.error}" for r in report.runs if r.error or r.rolled_back],
        "overlaps": checks.room_overlaps,
        "into_hallways": checks.rooms_into_hallways,
        "unreachable": checks.unreachable_rooms,
        "parts": checks.hallway_components,
        "rooms": len(doc.map.rooms) if doc.map is not None else 0,
        "worse": worse(before, after),
    }


def main() -> None:
    from floored.sim.buildings import BUILDINGS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=30)
    parser.add_argument("--first", type=int, default=100)
    parser.add_argument("--particles", type=int, default=100)
    parser.add_argument("--rough", type=float, default=1.0, help="phone and sighting errors x K")
    parser.add_argument("--noise", default="", help="simulator noise fields, e.g. pdr_scale_sd=0")
    add_writing_options(parser)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    noise = noise_fields(args.noise, args.rough)
    how = writing(args)
    jobs = [
        (b, s, args.particles, noise, how)
        for s in range(args.first, args.first + args.seeds)
        for b in sorted(BUILDINGS)
    ]
    rows: dict[str, list[dict]] = defaultdict(list)
    with Pool(args.workers) as pool:
        for r in pool.imap_unordered(one, jobs):
            rows[r["building"]].append(r)
            print(f"  {r['building']} {r['seed']}: {r['seconds']:.1f} s", file=sys.stderr)
    print(
        "| building | floors | failed cues | overlapping room pairs | rooms into hallways "
        "| unreachable rooms (of rooms drawn) | floors with hallways in parts | "
        "worse than input (landmark p90 / hallway F / map F) | optimise s, mean |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    total: dict[str, float] = defaultdict(float)
    for b in sorted(rows):
        rs = rows[b]
        cells = {
            "floors": len(rs),
            "failed": sum(len(r["failures"]) for r in rs),
            "overlaps": sum(r["overlaps"] for r in rs),
            "into": sum(r["into_hallways"] for r in rs),
            "unreachable": sum(r["unreachable"] for r in rs),
            "rooms": sum(r["rooms"] for r in rs),
            "parts": sum(r["parts"] > 1 for r in rs),
            "seconds": sum(r["seconds"] for r in rs),
            "worse": sum(bool(r["worse"]) for r in rs),
            "worse_loc": sum(any(w.startswith("location") for w in r["worse"]) for r in rs),
            "worse_hall": sum(any(w.startswith("hallway") for w in r["worse"]) for r in rs),
            "worse_map": sum(any(w.startswith("map") for w in r["worse"]) for r in rs),
        }
        for k, v in cells.items():
            total[k] += v
        print(
            f"| {b} | {cells['floors']} | {cells['failed']} | {cells['overlaps']} | "
            f"{cells['into']} | {cells['unreachable']} of {cells['rooms']} | {cells['parts']} | "
            f"{_worse_cell(cells)} | {cells['seconds'] / cells['floors']:.2f} |"
        )
    print(
        f"| **all** | {int(total['floors'])} | {int(total['failed'])} | {int(total['overlaps'])} "
        f"| {int(total['into'])} | {int(total['unreachable'])} of {int(total['rooms'])} | "
        f"{int(total['parts'])} | {_worse_cell(total)} | "
        f"{total['seconds'] / max(total['floors'], 1):.2f} |"
    )
    setting = ", ".join(f"{k}={v:g}" for k, v in noise.items()) or "default noise"
    setting += f"; written {written_as(how)}" if written_as(how) else ""
    print(
        f"\n{args.particles} particles, seeds {args.first}-{args.first + args.seeds - 1}, {setting}"
    )
    for b in sorted(rows):
        for r in sorted(rows[b], key=lambda r: r["seed"]):
            for f in r["failures"]:
                print(f"- {b} seed {r['seed']}: {f}")
    print()
    for b in sorted(rows):
        for r in sorted(rows[b], key=lambda r: r["seed"]):
            if r["worse"]:
                print(f"- {b} seed {r['seed']} worse: {'; '.join(r['worse'])}")


def _worse_cell(c: dict) -> str:
    return f"{int(c['worse'])} ({int(c['worse_loc'])} / {int(c['worse_hall'])} / {int(c['worse_map'])})"


if __name__ == "__main__":
    main()
