"""A floor with landmarks on free walls beside those on hallway walls: the solve's
Jacobian handled them with arrays of different lengths (corridor seed 163 at 100
particles: the walls cue's accepting raised and was rolled back, and optimize exited
3). That floor's free wall is now a bundle's wall (its landmarks lie beside a walk the
input placed apart), so the floor here is made to have one."""

from __future__ import annotations

from adjust_floors import landmark, walked_floor

from floored.adjust.engine import accepted_keys_of
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry


def test_free_walls_and_hallway_walls_solve_together() -> None:
    data = walked_floor([((0, 0), (60, 0))], spacing=9.0)
    for k, x in enumerate((20.0, 26.0, 32.0)):  # a wall 9 m north, along no walk
        data["landmarks"].append(landmark(f"F{k}", x, 9.0, seed=7 + k))
    doc = parse_document(data)
    reg = Registry()
    assert reg.add(CollinearWalls, "test").loaded
    report = optimize(doc, reg)
    (walls,) = report.runs
    assert not walls.error and not walls.rolled_back
    keys = accepted_keys_of(doc)
    assert "walls:hallway:S1" in keys
    assert "walls:wall:F0,F1,F2" in keys  # the free wall, off the hallway
    held = [k for k in keys if k.startswith("walls:wall:L")]
    assert len(held) == 2  # both of the hallway's walls
    (free,) = [w for w in doc.map.walls if "F0" in w.landmarks]
    assert abs(free.a[1] - 9.0) < 0.3 and abs(free.b[1] - 9.0) < 0.3
