"""Redraw the README's figures: each building's uncorrected and optimised map over its
truth (like the paper's Figs. 7 and 8) and the lab's landmark error CDFs (Fig. 6).

Run: ``python bench/figures.py [--seed 1] [--out docs]`` (``make figures``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from floored.evaluate import evaluate_map
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.pipeline import optimize
from floored.plots import plot_error_cdfs, plot_map_overlay
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent.parent / "docs")
    args = parser.parse_args()
    registry = Registry.discover()
    for building in ("lab", "office"):
        doc = parse_document(simulate_building(building, args.seed))
        before = build_uncorrected_map(doc)
        optimize(doc, registry)
        path = args.out / f"{building}-before-after.png"
        plot_map_overlay(
            {
                f"{building}, seed {args.seed}: uncorrected input": (before, doc.truth),
                f"{building}: after the structure cues": (doc.map, doc.truth),
            },
            path,
        )
        print(f"wrote {path}")
        if building == "lab":
            path = args.out / "lab-errors.png"
            plot_error_cdfs(
                {
                    "uncorrected": evaluate_map(before, doc.truth),
                    "optimized": evaluate_map(doc.map, doc.truth),
                },
                path,
                title=f"lab, seed {args.seed}",
            )
            print(f"wrote {path}")


def simulate_building(building: str, seed: int) -> dict:
    """A simulated input of a built-in building."""
    from floored.sim.simulate import simulate

    return simulate(BUILDINGS[building](), seed=seed)


if __name__ == "__main__":
    main()
