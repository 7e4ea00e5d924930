"""checked_union: GEOS's floating overlay where it provably kept every input, the
gridded union where it did not; overlays that repair what GEOS cannot node."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import LineString, box

from floored import geometry
from floored.geometry import checked_union, union

DATA = Path(__file__).parent / "data"


def _walks() -> list:
    return [
        LineString([(0, 0), (30, 0.4), (31, 20)]).buffer(1.2, cap_style="flat"),
        LineString([(5, -3), (5.2, 12)]).buffer(1.2, cap_style="flat"),
        box(40, 40, 45, 44),
    ]


def test_checked_union_is_the_union() -> None:
    walks = _walks()
    fast, exact = checked_union(walks), union(walks)
    assert abs(fast.area - exact.area) < 1e-3  # the grid moves vertices by a micrometre
    assert fast.symmetric_difference(exact).area < 1e-3


def test_a_floating_union_that_drops_an_area_is_not_taken(monkeypatch) -> None:
    real = shapely.union_all

    def dropping(geoms, grid_size=None, **kw):  # the GEOS failure: one input lost whole
        if grid_size is None:
            return real(list(geoms)[:-1], **kw)
        return real(geoms, grid_size=grid_size, **kw)

    monkeypatch.setattr(geometry.shapely, "union_all", dropping)
    walks = _walks()
    assert checked_union(walks).intersects(walks[-1])
    assert checked_union(walks).equals(union(walks))


def test_an_overlay_with_an_invalid_buffer_is_repaired_not_raised() -> None:
    """GEOS's mitre buffer of this room (from a simulated grid) crosses itself, and the
    floating overlay of its outline with it failed the whole solve of the walls cue."""
    room = shapely.from_wkt((DATA / "grid-room-mitre-buffer.wkt").read_text())
    near = shapely.buffer(room, 0.005, join_style="mitre")
    meet = geometry.overlay_intersection(room.exterior, near)  # the room's own walls
    assert abs(meet.length - room.exterior.length) < 0.01
    pieces = geometry.overlay_difference(np.array([room, near]), np.array([near, room]))
    assert all(p.is_valid for p in pieces) and pieces[1].area < 1.0
