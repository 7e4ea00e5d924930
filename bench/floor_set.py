"""The simulated floors the accuracy studies run on: every building, seeds 1..N, at a
particle count, spread over worker processes. Shared by ``bench/accuracy.py``,
``bench/error_budget.py``, ``bench/frame_estimators.py`` and ``bench/trust.py``."""

from __future__ import annotations

import argparse

from floored.sim.buildings import BUILDINGS


def add_floor_options(parser: argparse.ArgumentParser, workers: bool = True) -> None:
    """``--seeds``, ``--particles``, ``--buildings`` (and ``--workers``)."""
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--particles", type=int, default=500)
    parser.add_argument("--buildings", default=",".join(BUILDINGS))
    if workers:
        parser.add_argument("--workers", type=int, default=2)


def floor_jobs(args: argparse.Namespace, *extra: object) -> list[tuple]:
    """(building, seed, particles, *extra) for every building and seed asked for."""
    return [
        (b, s, args.particles, *extra)
        for b in args.buildings.split(",")
        for s in range(1, args.seeds + 1)
    ]
