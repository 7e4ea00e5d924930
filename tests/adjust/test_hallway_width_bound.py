"""A hallway never comes out of the solve narrower than MIN_HALLWAY_WIDTH_M: on a
simulated grid (seed 104, 100 particles) one came out -2.9 m wide (its walls'
landmarks pulled across each other), a plan that does not read back, and the whole
walls cue was rolled back."""

from __future__ import annotations

from floored.adjust.solver import MIN_HALLWAY_WIDTH_M
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate


def test_a_hallway_pulled_inside_out_stays_a_hallway() -> None:
    doc = parse_document(simulate(BUILDINGS["grid"](), seed=104, n_particles=100))
    report = optimize(doc, Registry.discover(), cue_ids=["walls"])
    (walls,) = report.runs
    assert not walls.error and not walls.rolled_back
    widths = [h.width for h in doc.map.hallways if h.width is not None]
    assert widths and min(widths) >= MIN_HALLWAY_WIDTH_M - 1e-9
