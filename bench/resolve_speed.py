"""How long the editor waits after an accept or a reject: one constraint taken back and
accepted again, re-solved, on the lab and on a simulated grid of hallways with loops.

Run: ``python bench/resolve_speed.py [--repeat 3]``. For each floor it runs the cues as
``floored optimize`` does, then for each kind of accepted constraint (a corner, a
hallway's wall, a room shape) takes one back and accepts it again, through the same
``ConstraintCommand`` the editor pushes on its undo stack. A take-back is a new set of
constraints, so it is a full solve and plan; accepting it again is the solution cache.
Prints a markdown table of milliseconds (best of ``--repeat``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from floored.adjust.constraints import Angle, RoomShape, WallLine
from floored.adjust.engine import ConstraintCommand, accepted_constraints, solve_document
from floored.commands import History
from floored.io.native import load_document, parse_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

ROOT = Path(__file__).resolve().parent.parent
KINDS = (("corner", Angle), ("wall", WallLine), ("room shape", RoomShape))


def floors() -> dict:
    """The floors measured: the bundled lab and the grid (seed 1)."""
    return {
        "lab": load_document(ROOT / "resources" / "lab.floored.json"),
        "grid": parse_document(simulate(BUILDINGS["grid"](), seed=1, n_particles=500)),
    }


def timed(history: History, chosen, repeat: int) -> tuple[float, float]:  # noqa: ANN001
    """Milliseconds of a take-back (a new solve and plan) and of accepting it again
    (the solution is remembered, the plan is drawn anew)."""
    back, again = [], []
    for _ in range(repeat):
        history.doc.__dict__.pop("_solutions", None)  # every take-back solves anew ...
        solve_document(history.doc)  # ... and the accepted set is remembered, as after a solve
        start = time.perf_counter()
        history.push(ConstraintCommand(f"take back {chosen.key}", [chosen], remove=True))
        back.append(1000 * (time.perf_counter() - start))
        start = time.perf_counter()
        history.push(ConstraintCommand(f"accept {chosen.key}", [chosen]))
        again.append(1000 * (time.perf_counter() - start))
        history.undo()
        history.undo()
    return min(back), min(again)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    registry = Registry.discover()
    print("| floor | constraint taken back | take back (new solve), ms | accept again, ms |")
    print("|---|---|---|---|")
    for name, doc in floors().items():
        optimize(doc, registry)
        history = History(doc)
        accepted = accepted_constraints(doc)
        for label, kind in KINDS:
            chosen = next(
                (c for c in sorted(accepted, key=lambda c: c.key) if isinstance(c, kind)), None
            )
            if chosen is None:
                print(f"| {name} | {label} | none accepted | |")
                continue
            back, again = timed(history, chosen, args.repeat)
            print(f"| {name} | {label} | {back:.0f} | {again:.0f} |")


if __name__ == "__main__":
    main()
