"""A floor with landmarks on free walls beside those on hallway walls: the solve's
Jacobian handled them with arrays of different lengths (corridor seed 163 at 100
particles: the walls cue's accepting raised and was rolled back, and optimize exited
3)."""

from __future__ import annotations

from floored.adjust.engine import accepted_keys_of
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate


def test_free_walls_and_hallway_walls_solve_together() -> None:
    doc = parse_document(simulate(BUILDINGS["corridor"](), seed=163, n_particles=100))
    report = optimize(doc, Registry.discover(), cue_ids=["walls"])
    (walls,) = report.runs
    assert not walls.error and not walls.rolled_back
    keys = accepted_keys_of(doc)
    assert "walls:hallway:S1" in keys
    assert "walls:wall:L1,L3,L4" in keys  # the free wall, off the hallway
