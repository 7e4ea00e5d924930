"""The built-in truth floors: the paper's two buildings (section V) and four test floors.

``office``: 90 x 50 m, Manhattan, 16 landmarks, rectangular rooms, a hallway figure-eight
whose bottom hallway has two segments joined by a small jog at the right.
``lab``: 80 x 50 m, 24 landmarks, an 80 m long hallway with three spurs, rectangular,
polygonal and L-shaped rooms and one circular room.

The others try the simulator and the cues on layouts the paper's floors lack:
``grid`` (160 x 107.5 m, 4 x 4 hallways with loops and X, T and L junctions, 87 rooms,
117 landmarks), ``corridor`` (one straight 130 m corridor, 23 rooms), ``wing45`` (a main
hallway and a wing at 45 degrees, 27 rooms) and ``lshape`` (an L-shaped floor, two
hallways meeting at one corner, 20 rooms).

Run ``python -m floored.sim.buildings [DIR]`` to (re)write the bundled truth files.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

Poly = list[list[float]]

H = 0.0  # wall orientation of a horizontal wall
V = math.pi / 2  # wall orientation of a vertical wall


def _box(x0: float, y0: float, x1: float, y1: float) -> Poly:
    """Axis-aligned rectangle as a counter-clockwise ring."""
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def _circle(cx: float, cy: float, r: float, n: int = 64) -> Poly:
    """Regular n-gon approximating a circle; vertex n/4 is the top point."""
    return [
        [cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)]
        for k in range(n)
    ]


def _document(
    name: str,
    hallways: list[Poly],
    rooms: list[tuple[Poly, str, tuple[float, float, float]]],
    posters: list[tuple[float, float, float]],
) -> dict:
    """Assemble a FORMAT.md truth document; doors come first in landmark numbering."""
    landmarks, room_list = [], []
    for i, (poly, shape, (x, y, phi)) in enumerate(rooms, start=1):
        lid = f"L{len(landmarks) + 1}"
        landmarks.append({"id": lid, "x": x, "y": y, "phi": phi, "kind": "door"})
        room_list.append({"id": f"R{i}", "polygon": poly, "door": lid, "shape": shape})
    for x, y, phi in posters:
        lid = f"L{len(landmarks) + 1}"
        landmarks.append({"id": lid, "x": x, "y": y, "phi": phi, "kind": "poster"})
    truth = {
        "landmarks": landmarks,
        "hallways": [{"id": f"H{i}", "polygon": p} for i, p in enumerate(hallways, start=1)],
        "rooms": room_list,
    }
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": name,
        "landmarks": [],
        "traces": [],
        "truth": _rounded(truth),
    }


def office_truth() -> dict:
    """The 90 x 50 m office: Manhattan, 12 rectangular rooms, 12 doors and 4 posters."""
    hallways = [
        _box(0, 10, 62, 12.5),  # bottom, left segment
        _box(60, 11.5, 90, 14),  # bottom, right segment, after a 1.5 m jog
        _box(87.5, 12, 90, 43),  # right
        _box(0, 41.5, 90, 44),  # top
        _box(0, 11, 2.5, 43),  # left
        _box(40, 11, 42.5, 43),  # middle
    ]
    rooms = [
        (_box(0, 0, 20, 10), "rectangle", (10, 10, H)),
        (_box(20, 0, 40, 10), "rectangle", (30, 10, H)),
        (_box(40, 0, 62, 10), "rectangle", (51, 10, H)),
        (_box(62, 0, 90, 11.5), "rectangle", (76, 11.5, H)),
        (_box(0, 44, 45, 50), "rectangle", (22, 44, H)),
        (_box(45, 44, 90, 50), "rectangle", (67, 44, H)),
        (_box(2.5, 12.5, 40, 27), "rectangle", (2.5, 20, V)),
        (_box(2.5, 27, 40, 41.5), "rectangle", (21, 41.5, H)),
        (_box(42.5, 12.5, 60, 27), "rectangle", (42.5, 20, V)),
        (_box(60, 14, 87.5, 27), "rectangle", (87.5, 20, V)),
        (_box(42.5, 27, 65, 41.5), "rectangle", (54, 41.5, H)),
        (_box(65, 27, 87.5, 41.5), "rectangle", (87.5, 34, V)),
    ]
    posters = [(40, 30, V), (30, 12.5, H), (75, 14, H), (0, 30, V)]
    return _document("office", hallways, rooms, posters)


def lab_truth() -> dict:
    """The 80 x 50 m lab: one long hallway, 14 rooms (L-shaped, polygons, a circle)."""
    hallways = [
        _box(0, 23, 80, 26),  # the long hallway
        _box(14, 2, 16.5, 24.5),  # spur down, left
        _box(50, 2, 52.5, 24.5),  # spur down, right
        _box(62, 24.5, 64.5, 48),  # spur up, right
    ]
    l_room = [[16.5, 0], [42, 0], [42, 4], [24, 4], [24, 23], [16.5, 23]]
    chamfered = [[66, 0], [80, 0], [80, 18], [74, 23], [66, 23]]
    pentagon = [[30, 26], [46, 26], [46, 44], [40, 50], [30, 50]]
    rooms = [
        (_box(0, 12, 14, 23), "rectangle", (7, 23, H)),
        (_box(0, 0, 14, 12), "rectangle", (14, 6, V)),
        (_circle(33, 14, 9), "circle", (33, 23, H)),
        (l_room, "polygon", (16.5, 12, V)),
        (_box(42, 0, 50, 23), "rectangle", (50, 14, V)),
        (_box(52.5, 11, 66, 23), "rectangle", (52.5, 17, V)),
        (_box(52.5, 0, 66, 11), "rectangle", (52.5, 6, V)),
        (chamfered, "polygon", (70, 23, H)),
        (_box(0, 26, 14, 50), "rectangle", (9, 26, H)),
        (_box(14, 26, 30, 50), "rectangle", (22, 26, H)),
        (pentagon, "polygon", (36, 26, H)),
        (_box(46, 26, 54, 50), "rectangle", (50, 26, H)),
        (_box(54, 26, 62, 50), "rectangle", (58, 26, H)),
        (_box(64.5, 26, 80, 50), "rectangle", (64.5, 38, V)),
    ]
    posters = [
        (4, 26, H),
        (27, 23, H),
        (44, 26, H),
        (58, 23, H),
        (74, 26, H),
        (14, 18, V),
        (16.5, 5, V),
        (50, 5, V),
        (62, 42, V),
        (64.5, 30, V),
    ]
    return _document("lab", hallways, rooms, posters)


Point = tuple[float, float]
Door = tuple[float, float, float]  # x, y, phi
RoomSpec = tuple[Poly, str, Door]  # polygon, shape, door

#: Hallway width of the new floors (m).
HALL_W = 2.5


def _row(
    x0: float, y0: float, y1: float, widths: list[float], door_y: float, turn: int = 0
) -> list[RoomSpec]:
    """Rectangular rooms side by side from ``x0``, doors on the horizontal wall ``door_y``.

    Doors alternate (by ``turn``) between the middle and 1.5 m from either end, as real
    doors do, so that the doors along a hallway are not evenly spaced.
    """
    out, x = [], x0
    for k, w in enumerate(widths):
        out.append((_box(x, y0, x + w, y1), "rectangle", (x + _door_at(w, k + turn), door_y, H)))
        x += w
    return out


def _column(
    y0: float, x0: float, x1: float, heights: list[float], door_x: float, turn: int = 0
) -> list[RoomSpec]:
    """Rectangular rooms stacked from ``y0``, doors on the vertical wall ``door_x``."""
    out, y = [], y0
    for k, h in enumerate(heights):
        out.append((_box(x0, y, x1, y + h), "rectangle", (door_x, y + _door_at(h, k + turn), V)))
        y += h
    return out


def _door_at(length: float, k: int) -> float:
    """Where a door sits along a room's wall of ``length``: middle, near one end, near the other."""
    return (length / 2, 1.5, length - 1.5)[k % 3] if length >= 5 else length / 2


def _turned(widths: list[float], k: int) -> list[float]:
    """``widths`` rotated by ``k`` places: the same room sizes in another order."""
    k %= len(widths)
    return widths[k:] + widths[:k]


def _wall_doors(rooms: list[RoomSpec], a: Point, b: Point) -> list[float]:
    """Distances from ``a`` of the doors of ``rooms`` on wall a-b (within 1 cm), sorted."""
    length = math.dist(a, b)
    ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    out = []
    for _, _, (x, y, _) in rooms:
        t, off = (x - a[0]) * ux + (y - a[1]) * uy, abs((y - a[1]) * ux - (x - a[0]) * uy)
        if -1e-6 <= t <= length + 1e-6 and off < 0.01:
            out.append(t)
    return sorted(out)


def _longest_gap(a: Point, b: Point, doors: list[float]) -> tuple[float, float]:
    """The longest stretch (from, to; distances from ``a``) of wall a-b without a door."""
    stops = [0.0, *doors, math.dist(a, b)]
    return max(zip(stops[:-1], stops[1:]), key=lambda g: g[1] - g[0])


#: Left edges of the grid's vertical hallways and bottom edges of its horizontal ones (m).
GRID_XS = (0.0, 52.5, 105.0, 157.5)
GRID_YS = (0.0, 35.0, 70.0, 105.0)


def _grid_block(x0: float, y0: float, x1: float, y1: float, kind: int, k: int) -> list[RoomSpec]:
    """Rooms filling one 50 x 32.5 m block, each door on a wall of the hallway it touches.

    Three layouts (``kind``): two rows of rooms (doors on the bottom and top hallways);
    end rooms on the left and right hallways with two rows between; stacks of rooms on
    the left and right hallways with two rows between. ``k`` reorders room sizes.
    """
    w, h = x1 - x0, y1 - y0
    if kind == 0:
        low = 15.0 if k % 2 else 17.5
        return _row(x0, y0, y0 + low, _fit([12, 10, 14, 14], w, k), y0, k) + _row(
            x0, y0 + low, y1, _fit([9, 11, 10, 9, 11], w, k), y1, k + 1
        )
    if kind == 1:
        left, right, mid = 10.0, 12.0, h / 2
        return (
            _column(y0, x0, x0 + left, _fit([16, 16.5], h, k), x0, k)
            + [(_box(x1 - right, y0, x1, y1), "rectangle", (x1, y0 + h * 0.4, V))]
            + _row(x0 + left, y0, y0 + mid, _fit([9, 10, 9], w - left - right, k), y0, k)
            + _row(x0 + left, y0 + mid, y1, _fit([14, 14], w - left - right, k), y1, k + 2)
        )
    side, mid = 11.0, h / 2
    return (
        _column(y0, x0, x0 + side, _fit([12, 10.5, 10], h, k), x0, k)
        + _column(y0, x1 - side, x1, _fit([16.25, 16.25], h, k), x1, k + 1)
        + _row(x0 + side, y0, y0 + mid, _fit([7, 7, 7, 7], w - 2 * side, k), y0, k)
        + _row(x0 + side, y0 + mid, y1, _fit([10, 8, 10], w - 2 * side, k), y1, k + 1)
    )


def _fit(sizes: list[float], total: float, k: int) -> list[float]:
    """``sizes`` reordered by ``k`` and scaled to add up to ``total`` exactly."""
    sizes = _turned([float(s) for s in sizes], k)
    scale = total / sum(sizes)
    out = [round(s * scale, 3) for s in sizes[:-1]]
    return [*out, total - sum(out)]


def grid_truth() -> dict:
    """A 160 x 107.5 m grid: 4 x 4 hallways (loops; X, T and L junctions), 3 x 3 blocks.

    The outer hallways run round the building's edge, so their crossings are L corners
    and T junctions and the inner ones X junctions. Every block is filled with 8 to 12
    rectangular rooms; posters hang on the outer walls and in the longest door-free
    stretch of two walls of every block.
    """
    width, height = GRID_XS[-1] + HALL_W, GRID_YS[-1] + HALL_W
    hallways = [_box(0, y, width, y + HALL_W) for y in GRID_YS]
    hallways += [_box(x, 0, x + HALL_W, height) for x in GRID_XS]
    rooms: list[RoomSpec] = []
    posters: list[Door] = []
    for j in range(3):
        for i in range(3):
            x0, x1 = GRID_XS[i] + HALL_W, GRID_XS[i + 1]
            y0, y1 = GRID_YS[j] + HALL_W, GRID_YS[j + 1]
            block = _grid_block(x0, y0, x1, y1, (i + j) % 3, 3 * j + i)
            rooms += block
            sides = [((x0, y0), (x1, y0), H), ((x1, y0), (x1, y1), V)]
            sides += [((x0, y1), (x1, y1), H), ((x0, y0), (x0, y1), V)]
            gaps = [_longest_gap(a, b, _wall_doors(block, a, b)) for a, b, _ in sides]
            # Posters in the middle of the longest door-free stretches of two sides.
            for s in sorted(range(4), key=lambda s: gaps[s][0] - gaps[s][1])[:2]:
                (a, b, phi), t = sides[s], sum(gaps[s]) / 2
                f = t / math.dist(a, b)
                posters.append((a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), phi))
    for i in range(3):
        cx = (GRID_XS[i] + HALL_W + GRID_XS[i + 1]) / 2
        cy = (GRID_YS[i] + HALL_W + GRID_YS[i + 1]) / 2
        posters += [(cx, 0.0, H), (cx, height, H), (0.0, cy, V), (width, cy, V)]
    return _document("grid", hallways, rooms, posters)


def corridor_truth() -> dict:
    """A 130 x 20.5 m floor: one straight 130 m corridor, 11 rooms below it and 12 above.

    Rooms 8 to 16 m wide, 10 m deep below and 8 m above; three posters.
    """
    hallways = [_box(0, 10, 130, 10 + HALL_W)]
    below = [10, 12, 8, 14, 10, 16, 9, 13, 11, 15, 12]
    above = [9, 11, 13, 8, 12, 10, 14, 9, 11, 12, 10, 11]
    rooms = _row(0, 0, 10, below, 10) + _row(0, 12.5, 20.5, above, 12.5, 1)
    posters = [(33.0, 10, H), (71.0, 12.5, H), (107.0, 10, H)]
    return _document("corridor", hallways, rooms, posters)


#: The 45-degree wing: where its centreline leaves the main hallway's, its length (m).
WING_ORIGIN = (30.0, 21.25)
WING_LEN = 45.0
WING_PHI = math.pi / 4


def _wing(s: float, n: float) -> list[float]:
    """The point ``s`` along the wing's centreline and ``n`` to its left (m)."""
    c, d = math.cos(WING_PHI), math.sin(WING_PHI)
    return [WING_ORIGIN[0] + c * s - d * n, WING_ORIGIN[1] + d * s + c * n]


def _wing_s(n: float, y: float) -> float:
    """Where the wing's line at offset ``n`` crosses the horizontal line ``y`` (its ``s``)."""
    c, d = math.cos(WING_PHI), math.sin(WING_PHI)
    return (y - WING_ORIGIN[1] - c * n) / d


def _wing_box(s0: float | tuple[float, float], s1: float, n0: float, n1: float) -> Poly:
    """A room of the wing, rectangular in its frame; ``s0`` may be a (s at n0, s at n1) pair."""
    a0, a1 = s0 if isinstance(s0, tuple) else (s0, s0)
    return [_wing(a0, n0), _wing(s1, n0), _wing(s1, n1), _wing(a1, n1)]


def wing45_truth() -> dict:
    """A 100 x 65 m floor: a 100 m main hallway and a 45 m wing leaving it at 45 degrees.

    The wing's rooms are rectangles in its frame (walls at 45 degrees), a room closes its
    far end, and the rooms next to the junction are trapezoids cut by the main hallway's
    wall; the main hallway has rooms below and, either side of the wing, above.
    """
    main_top, band = 22.5, 32.5
    hw, depth = HALL_W / 2, 8.0
    hallways = [_box(0, 20, 100, main_top), _wing_box(0, WING_LEN, -hw, hw)]
    wing_phi = WING_PHI % math.pi

    def wing_door(s: float, n: float) -> Door:
        x, y = _wing(s, n)
        return (x, y, wing_phi)

    rooms = _row(0, 0, 20, [12, 10, 14, 10, 12, 16, 10, 16], 20)
    # Above the main hallway, left of the wing: two rooms and a trapezoid along its rooms.
    out_l = _wing(_wing_s(hw + depth, main_top), hw + depth)[0]
    out_l_top = _wing(_wing_s(hw + depth, band), hw + depth)[0]
    rooms += _row(0, main_top, band, [8, 6], main_top)
    rooms.append(
        (
            [[14, main_top], [out_l, main_top], [out_l_top, band], [14, band]],
            "polygon",
            (16.0, main_top, H),
        )
    )
    # Left of the wing.
    cuts = [8.0, 16.0, 24.0, 34.5, WING_LEN]
    first = (_wing_s(hw, main_top), _wing_s(hw + depth, main_top))
    starts = [first, *cuts[:-1]]
    for k, (s0, s1) in enumerate(zip(starts, cuts)):
        lo = s0[0] if isinstance(s0, tuple) else s0
        shape = "polygon" if k == 0 else "rectangle"
        door = wing_door(lo + _door_at(s1 - lo, k), hw)
        rooms.append((_wing_box(s0, s1, hw, hw + depth), shape, door))
    # Right of the wing.
    cuts = [16.0, 23.0, 30.0, 37.5, WING_LEN]
    first = (_wing_s(-hw - depth, main_top), _wing_s(-hw, main_top))
    starts = [first, *cuts[:-1]]
    for k, (s0, s1) in enumerate(zip(starts, cuts)):
        lo = s0[1] if isinstance(s0, tuple) else s0
        shape = "polygon" if k == 0 else "rectangle"
        door = wing_door(lo + _door_at(s1 - lo, k + 2), -hw)
        rooms.append((_wing_box(s0, s1, -hw - depth, -hw), shape, door))
    # The wing's end room, entered from the end wall.
    x, y = _wing(WING_LEN, 0.0)
    rooms.append(
        (
            _wing_box(WING_LEN, WING_LEN + 8.0, -hw - depth, hw + depth),
            "rectangle",
            (x, y, (WING_PHI + math.pi / 2) % math.pi),
        )
    )
    # Above the main hallway, right of the wing: a trapezoid, then four rooms.
    out_r = _wing(_wing_s(-hw - depth, main_top), -hw - depth)[0]
    out_r_top = _wing(_wing_s(-hw - depth, band), -hw - depth)[0]
    rooms.append(
        (
            [[out_r, main_top], [58, main_top], [58, band], [out_r_top, band]],
            "polygon",
            (52.0, main_top, H),
        )
    )
    rooms += _row(58, main_top, band, [12, 10, 10, 10], main_top, 1)
    posters = [
        (25.0, 20, H),
        (75.0, 20, H),
        (64.0, main_top, H),
        wing_door(12.0, hw),
        wing_door(30.0, -hw),
        (0.0, 21.25, V),
    ]
    return _document("wing45", hallways, rooms, posters)


def lshape_truth() -> dict:
    """An 80 x 60 m L-shaped floor: a 70 m and a 50 m hallway meeting at one L corner.

    Rooms on both sides of both hallways; an L-shaped room wraps the outer corner and
    a square room fills the inner one (entered from the 50 m hallway).
    """
    hallways = [_box(0, 10, 70, 12.5), _box(67.5, 10, 70, 60)]
    corner_out = [[60, 0], [80, 0], [80, 20], [70, 20], [70, 10], [60, 10]]
    rooms = (
        _row(0, 0, 10, [10, 12, 9, 14, 15], 10)
        + [(corner_out, "polygon", (65.0, 10, H))]
        + _column(20, 70, 80, [10, 8, 12, 10], 70)
        + _row(0, 12.5, 22.5, [11, 9, 13, 12, 12.5], 12.5, 1)
        + [(_box(57.5, 12.5, 67.5, 22.5), "rectangle", (67.5, 17.5, V))]
        + _column(22.5, 57.5, 67.5, [9, 10, 8.5, 10], 67.5, 2)
    )
    posters = [(27.0, 10, H), (50.0, 12.5, H), (70.0, 45.0, V), (67.5, 52.0, V)]
    return _document("lshape", hallways, rooms, posters)


BUILDINGS = {
    "office": office_truth,
    "lab": lab_truth,
    "grid": grid_truth,
    "corridor": corridor_truth,
    "wing45": wing45_truth,
    "lshape": lshape_truth,
}


def _rounded(obj: object, nd: int = 3) -> object:
    """Round every coordinate in a JSON-like tree to mm; angles (``phi``) to 1e-6 rad."""
    if isinstance(obj, (float, int)) and not isinstance(obj, bool):
        r = round(float(obj), nd)
        return 0.0 if r == 0 else r
    if isinstance(obj, list):
        return [_rounded(v, nd) for v in obj]
    if isinstance(obj, dict):
        return {k: _rounded(v, 6 if k == "phi" else nd) for k, v in obj.items()}
    return obj


def write_resources(directory: Path) -> list[Path]:
    """Write ``<name>.truth.floored.json`` for every built-in building into ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, make in BUILDINGS.items():
        path = directory / f"{name}.truth.floored.json"
        path.write_text(json.dumps(make(), indent=2) + "\n", encoding="utf-8")
        paths.append(path)
    return paths


if __name__ == "__main__":
    target = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parents[2] / "resources"
    for written in write_resources(target):
        print(written)
