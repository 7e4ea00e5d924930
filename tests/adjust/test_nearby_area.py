"""NearbyArea: inside its box, what it returns is the whole area, whether the area is
many small parts or one connected part as large as the floor (then clipped to the
box)."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from floored.adjust.nearby import BIG_PART_VERTICES, NearbyArea
from floored.geometry import union


def _connected_grid(n: int) -> list:
    """``n`` x ``n`` crossing hallways 2.5 m wide, 20 m apart, with a few bends: one
    connected area."""
    pieces = []
    for k in range(n):
        pieces.append(box(0, 20 * k, 20 * (n - 1) + 2.5, 20 * k + 2.5))
        pieces.append(box(20 * k, 0, 20 * k + 2.5, 20 * (n - 1) + 2.5))
        if k < n - 1:  # a recess beside the hallway
            pieces.append(box(20 * k + 5, 20 * k + 2.5, 20 * k + 8, 20 * k + 6))
    return pieces


def test_around_is_the_whole_area_inside_its_box_and_small() -> None:
    pieces = _connected_grid(12)
    area = union(pieces)
    assert len(shapely.get_parts(area)) == 1
    assert shapely.get_num_coordinates(area) > BIG_PART_VERTICES
    nearby = NearbyArea(area)
    rng = np.random.default_rng(3)
    for xy in rng.uniform(0, 230, (40, 2)):
        r = float(rng.uniform(3, 15))
        square = box(xy[0] - r, xy[1] - r, xy[0] + r, xy[1] + r)
        near = nearby.around(xy, r)
        inside, whole = near.intersection(square), area.intersection(square)
        assert inside.symmetric_difference(whole).area < 1e-9
        assert shapely.get_num_coordinates(near) < shapely.get_num_coordinates(area) / 4
        # The area's own vertices inside the box, not new ones (a room's geometry there
        # meets the same edges as it meets the whole area).
        own = {tuple(c) for c in shapely.get_coordinates(area)}
        strictly = Polygon(square.buffer(-1e-6).exterior)
        for c in shapely.get_coordinates(near):
            if strictly.contains(shapely.Point(c)):
                assert tuple(c) in own


def test_small_parts_are_returned_whole() -> None:
    area = union(_connected_grid(3))
    assert shapely.get_num_coordinates(area) <= 256
    assert NearbyArea(area).around(np.array([10.0, 10.0]), 5.0) is area
