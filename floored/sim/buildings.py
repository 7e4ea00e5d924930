"""The two built-in truth floors, modelled on the paper's buildings (section V).

``office``: 90 x 50 m, Manhattan, 16 landmarks, rectangular rooms, a hallway figure-eight
whose bottom hallway has two segments joined by a small jog at the right.
``lab``: 80 x 50 m, 24 landmarks, an 80 m long hallway with three spurs, rectangular,
polygonal and L-shaped rooms and one circular room.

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


BUILDINGS = {"office": office_truth, "lab": lab_truth}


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
