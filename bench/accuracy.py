"""Accuracy on the simulated floors, beside the paper's Tables I and II.

Run: ``python bench/accuracy.py [--seeds 5] [--particles 500]`` (``make bench``). For each
building and seed it simulates a crowdsourced input, evaluates the uncorrected map, runs
the structure cues (``floored optimize``'s pipeline, every loaded cue at its defaults)
and evaluates the result. It prints markdown tables: the mean over seeds with the paper's
figures, then every seed, and the seeds where the optimised map is worse than its input.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numpy as np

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


def one_run(building: str, seed: int, particles: int, registry: Registry) -> Run:
    doc = parse_document(simulate(BUILDINGS[building](), seed=seed, n_particles=particles))
    before = evaluate_map(build_uncorrected_map(doc), doc.truth)
    after, seconds = None, 0.0
    if registry.loaded():
        start = time.perf_counter()
        optimize(doc, registry)
        seconds = time.perf_counter() - start
        after = evaluate_map(doc.map, doc.truth)
    return Run(building, seed, before, after, seconds)


def _row(ev: Evaluation) -> list[float]:
    return [
        ev.location_error_m.p90,
        ev.location_error_m.max,
        ev.orientation_error_deg.p90,
        100 * ev.hallway.precision,
        100 * ev.hallway.recall,
        100 * ev.hallway.f_score,
        100 * ev.whole_map.precision,
        100 * ev.whole_map.recall,
        100 * ev.whole_map.f_score,
        float(np.mean(list(ev.room_iou.values()) or [0])),
        100 * ev.room_shape_accuracy,
    ]


HEADER = (
    "| building | map | loc p90 m | loc max m | orient p90 deg | hall P | hall R | "
    "hall F | map P | map R | map F | room IoU | shape ok % |"
)
RULE = "|" + "---|" * 13


def _fmt(values: list[float]) -> str:
    digits = [2, 2, 2, 1, 1, 1, 1, 1, 1, 3, 0]
    return " | ".join(f"{v:.{d}f}" for v, d in zip(values, digits, strict=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--particles", type=int, default=500)
    parser.add_argument("--buildings", default="office,lab")
    args = parser.parse_args()
    registry = Registry.discover()
    cues = ", ".join(f"{r.id} {r.version}" for r in registry.loaded()) or "none"
    runs = [
        one_run(b, s, args.particles, registry)
        for b in args.buildings.split(",")
        for s in range(1, args.seeds + 1)
    ]

    print(
        f"## Accuracy: mean over seeds 1-{args.seeds}, {args.particles} particles (cues: {cues})\n"
    )
    print(HEADER)
    print(RULE)
    for building in args.buildings.split(","):
        mine = [r for r in runs if r.building == building]
        for stage in ("input", "optimized"):
            paper = PAPER[(building, stage)]
            p_h, p_m = paper["hall"], paper["map"]
            print(
                f"| {building} | paper {stage} | {paper['loc90']} | | | {p_h[0]:.1f} | "
                f"{p_h[1]:.1f} | {p_h[2]:.1f} | {p_m[0]:.1f} | {p_m[1]:.1f} | "
                f"{p_m[2]:.1f} | | |"
            )
            evs = [r.input if stage == "input" else r.optimized for r in mine]
            if all(ev is not None for ev in evs):
                mean = np.mean([_row(ev) for ev in evs], axis=0)  # type: ignore[arg-type]
                print(f"| {building} | floored {stage} | {_fmt(list(mean))} |")

    print("\n## Every seed\n")
    print(HEADER.replace("| map |", "| seed, map |"))
    print(RULE)
    worse = []
    for r in runs:
        print(f"| {r.building} | {r.seed} input | {_fmt(_row(r.input))} |")
        if r.optimized is not None:
            print(f"| {r.building} | {r.seed} optimized | {_fmt(_row(r.optimized))} |")
            if (
                r.optimized.whole_map.f_score < r.input.whole_map.f_score
                or r.optimized.hallway.f_score < r.input.hallway.f_score
                or r.optimized.location_error_m.p90 > r.input.location_error_m.p90
            ):
                worse.append(f"{r.building} seed {r.seed}")
    if any(r.optimized is not None for r in runs):
        times = [r.seconds for r in runs]
        print(f"\noptimize time per floor: mean {np.mean(times):.2f} s, max {max(times):.2f} s")
        print(
            "seeds where the optimised map is worse than its input (hallway F, map F or "
            f"location p90): {', '.join(worse) or 'none'}"
        )


if __name__ == "__main__":
    main()
