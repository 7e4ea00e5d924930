"""Accuracy on the simulated floors, beside the paper's Tables I and II.

Run: ``python bench/accuracy.py [--seeds 5] [--particles 500] [--cues A,B]`` (``make
bench``), and ``--turn DEG --shift X,Y --densify K --thin K --repeat K`` for the same
floors written another way (``floored.sim.rewrite``). For each building and seed it simulates a crowdsourced input, evaluates the
uncorrected map, runs the structure cues (``floored optimize``'s pipeline, every loaded
cue at its defaults, or only those ``--cues`` names) and evaluates the result. It prints markdown tables: the mean over seeds with the paper's
figures, then every seed, and the seeds where the optimised map is worse than its input.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from floor_set import add_floor_options, add_writing_options, rewritten, worse, writing, written_as

from floored.cli import _parse_sets
from floored.evaluate import Evaluation, evaluate_map
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

# The paper's figures (Zhou and Ye, section V): Tables I and II, and Fig. 6 as read from
# its text ("around 2 m at 90-percentile" before, "less than 1 m" after; lab maximum from
# "more than 2 m" to "around 0.5 m"; orientation errors "completely" (office) and "most"
# (lab) corrected).
PAPER = {
    ("lab", "input"): {"hall": (67.44, 54.80, 60.46), "map": (87.73, 85.51, 86.61), "loc90": "~2"},
    ("lab", "optimized"): {
        "hall": (84.86, 75.86, 79.93),
        "map": (89.27, 92.23, 90.72),
        "loc90": "< 1",
    },
    ("office", "input"): {
        "hall": (78.28, 81.75, 79.97),
        "map": (75.16, 95.96, 84.30),
        "loc90": "~2",
    },
    ("office", "optimized"): {
        "hall": (85.53, 79.50, 82.40),
        "map": (83.72, 93.42, 88.30),
        "loc90": "< 1",
    },
}


@dataclass
class Run:
    building: str
    seed: int
    input: Evaluation
    optimized: Evaluation | None
    seconds: float


def one_run(
    building: str,
    seed: int,
    particles: int,
    registry: Registry,
    params: dict[str, dict[str, str]],
    cue_ids: list[str] | None = None,
    how: dict[str, Any] | None = None,
) -> Run:
    data = simulate(BUILDINGS[building](), seed=seed, n_particles=particles)
    doc = parse_document(rewritten(data, how) if how else data)
    before = evaluate_map(build_uncorrected_map(doc), doc.truth)
    after, seconds = None, 0.0
    if registry.loaded():
        start = time.perf_counter()
        optimize(doc, registry, cue_ids=cue_ids, params=params)
        seconds = time.perf_counter() - start
        after = evaluate_map(doc.map, doc.truth)
    return Run(building, seed, before, after, seconds)


COLUMNS: list[tuple[str, Callable[[Evaluation], float], int]] = [
    ("loc p90 m", lambda ev: ev.location_error_m.p90, 2),
    ("loc p90 m, aligned", lambda ev: ev.location_error_aligned_m.p90, 2),
    ("loc max m", lambda ev: ev.location_error_m.max, 2),
    ("orient p90 deg", lambda ev: ev.orientation_error_deg.p90, 2),
    ("hall P", lambda ev: 100 * ev.hallway.precision, 1),
    ("hall R", lambda ev: 100 * ev.hallway.recall, 1),
    ("hall F", lambda ev: 100 * ev.hallway.f_score, 1),
    ("hall F, aligned", lambda ev: 100 * ev.hallway_aligned.f_score, 1),
    ("map P", lambda ev: 100 * ev.whole_map.precision, 1),
    ("map R", lambda ev: 100 * ev.whole_map.recall, 1),
    ("map F", lambda ev: 100 * ev.whole_map.f_score, 1),
    ("room IoU", lambda ev: float(np.mean(list(ev.room_iou.values()) or [0])), 3),
    ("shape ok %", lambda ev: 100 * ev.room_shape_accuracy, 0),
]
HEADER = "| building | map | " + " | ".join(c[0] for c in COLUMNS) + " |"
RULE = "|" + "---|" * (len(COLUMNS) + 2)


def _row(ev: Evaluation) -> list[float]:
    return [fn(ev) for _, fn, _ in COLUMNS]


def _fmt(values: list[float]) -> str:
    return " | ".join(f"{v:.{c[2]}f}" for v, c in zip(values, COLUMNS, strict=True))


def _paper_row(paper: dict) -> str:
    """The paper's figures in the same columns (blank where it has none)."""
    cells = {
        "loc p90 m": paper["loc90"],
        "hall P": paper["hall"][0],
        "hall R": paper["hall"][1],
        "hall F": paper["hall"][2],
        "map P": paper["map"][0],
        "map R": paper["map"][1],
        "map F": paper["map"][2],
    }
    out = []
    for name, _, digits in COLUMNS:
        v = cells.get(name, "")
        out.append(f"{v:.{digits}f}" if isinstance(v, float) else str(v))
    return " | ".join(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    add_floor_options(parser, workers=False)
    add_writing_options(parser)
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="CUE.PARAM=VALUE",
        help="a cue parameter, as for floored optimize (repeatable)",
    )
    parser.add_argument(
        "--cues", metavar="A,B", help="run only these cues (ids, comma-separated), as optimize"
    )
    args = parser.parse_args()
    registry = Registry.discover()
    cue_ids = [c.strip() for c in args.cues.split(",") if c.strip()] if args.cues else None
    ran = [r for r in registry.loaded() if cue_ids is None or r.id in cue_ids]
    cues = ", ".join(f"{r.id} {r.version}" for r in ran) or "none"
    params = _parse_sets(args.set)
    how = writing(args)
    runs = [
        one_run(b, s, args.particles, registry, params, cue_ids, how)
        for b in args.buildings.split(",")
        for s in range(1, args.seeds + 1)
    ]
    settings = " ".join(args.set) or "defaults"
    if written_as(how):
        settings += f"; written {written_as(how)}"
    print(
        f"## Accuracy: mean over seeds 1-{args.seeds}, {args.particles} particles "
        f"(cues: {cues}; settings: {settings})\n"
    )
    print(HEADER)
    print(RULE)
    for building in args.buildings.split(","):
        mine = [r for r in runs if r.building == building]
        for stage in ("input", "optimized"):
            if (building, stage) in PAPER:
                print(f"| {building} | paper {stage} | {_paper_row(PAPER[(building, stage)])} |")
            evs = [r.input if stage == "input" else r.optimized for r in mine]
            if all(ev is not None for ev in evs):
                mean = np.mean([_row(ev) for ev in evs], axis=0)  # type: ignore[arg-type]
                print(f"| {building} | floored {stage} | {_fmt(list(mean))} |")

    print("\n## Every seed\n")
    print(HEADER.replace("| map |", "| seed, map |"))
    print(RULE)
    worse_floors = []
    for r in runs:
        print(f"| {r.building} | {r.seed} input | {_fmt(_row(r.input))} |")
        if r.optimized is not None:
            print(f"| {r.building} | {r.seed} optimized | {_fmt(_row(r.optimized))} |")
            why = ", ".join(worse(r.input, r.optimized))
            if why:
                worse_floors.append(f"{r.building} seed {r.seed} ({why})")
    if any(r.optimized is not None for r in runs):
        times = [r.seconds for r in runs]
        print(f"\noptimize time per floor: mean {np.mean(times):.2f} s, max {max(times):.2f} s")
        print(
            f"\n{len(worse_floors)} of {len(runs)} seeds where the optimised map is worse than its "
            "input (hallway F, map F or location p90):"
        )
        print("\n".join(f"- {w}" for w in worse_floors) or "none")


if __name__ == "__main__":
    main()
