"""How long each export takes on a large synthetic floor of 500 rooms.

Ten parallel 100 m hallways, each with 25 rooms on either side (every tenth room round),
a door per room and the hallways' walls: about 1,000 m² of hallway and 10,000 m² of
rooms. Prints a markdown table of the time per format (best of ``--repeat`` runs): wall
time, and the process's CPU time, which a loaded machine inflates less.

    python bench/export_speed.py [--repeat 3] [--resolution 0.05]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from floored.export import export_document  # noqa: E402
from floored.geometry import circle_ring  # noqa: E402
from floored.io.geojson import export_geojson  # noqa: E402
from floored.model import (  # noqa: E402
    Circle,
    Document,
    FloorMap,
    Hallway,
    Landmark,
    LandmarkEstimate,
    Room,
    Samples,
    Wall,
)

HALLWAYS, ROOMS_PER_SIDE = 10, 25
ROOM_W, ROOM_D, HALL_W = 4.0, 5.0, 2.4


def _rect(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def synthetic_floor() -> Document:
    """The 500-room floor described in the module docstring."""
    hallways, rooms, walls, estimates, landmarks = [], [], [], [], []
    length = ROOMS_PER_SIDE * ROOM_W
    pitch = HALL_W + 2 * ROOM_D
    one = np.ones(1)
    for h in range(HALLWAYS):
        y0 = h * pitch + ROOM_D
        y1 = y0 + HALL_W
        hallways.append(Hallway(f"H{h}", _rect(0, y0, length, y1)))
        walls += [Wall(f"W{h}a", (0.0, y0), (length, y0)), Wall(f"W{h}b", (0.0, y1), (length, y1))]
        for i in range(ROOMS_PER_SIDE):
            x0 = i * ROOM_W
            for side, (ya, yb, wall_y) in enumerate(((y0 - ROOM_D, y0, y0), (y1, y1 + ROOM_D, y1))):
                rid, did = f"R{h}_{i}_{side}", f"D{h}_{i}_{side}"
                if (i + side) % 10 == 0:
                    r = ROOM_W / 2 - 0.1
                    cy = wall_y - r if side == 0 else wall_y + r
                    rooms.append(
                        Room(
                            rid,
                            circle_ring(x0 + ROOM_W / 2, cy, r),
                            "circle",
                            did,
                            Circle(x0 + ROOM_W / 2, cy, r),
                        )
                    )
                else:
                    rooms.append(Room(rid, _rect(x0, ya, x0 + ROOM_W, yb), "rectangle", did))
                x = x0 + ROOM_W / 2
                estimates.append(LandmarkEstimate(did, x, wall_y, 0.0))
                landmarks.append(
                    Landmark(
                        did,
                        "door",
                        Samples.create(one * x, one * wall_y, 0 * one, one, one, one),
                        room=rid,
                    )
                )
    fmap = FloorMap(
        walls=walls, hallways=hallways, rooms=rooms, landmarks=estimates, source="optimized"
    )
    # The indoor-map exports (imdf, osm) need a georef; the others ignore it.
    georef = {"origin_lat": 52.52, "origin_lon": 13.405, "rotation_deg": 30.0}
    return Document(landmarks=landmarks, name="synthetic 500 rooms", map=fmap, georef=georef)


def _export(doc: Document, to: str, path: Path, style: str, resolution: float) -> list[Path]:
    """One export as ``floored export`` runs it (GeoJSON is floored.io's)."""
    if to == "geojson":
        export_geojson(doc, path)
        return [path]
    return export_document(doc, to, path, style=style, resolution=resolution)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--resolution", type=float, default=0.05)
    parser.add_argument("--only", metavar="F,G", help="only these formats (e.g. dxf,gpkg)")
    args = parser.parse_args()
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    doc = synthetic_floor()
    cases = [
        ("dxf", "dxf", "plan"),
        ("png plan", "png", "plan"),
        ("png occupancy", "png", "occupancy"),
        ("svg", "svg", "plan"),
        ("gpkg", "gpkg", "plan"),
        ("geojson", "geojson", "plan"),
        ("imdf", "imdf", "plan"),
        ("osm", "osm", "plan"),
    ]
    print(
        f"{len(doc.map.rooms)} rooms, {len(doc.map.walls)} walls, "
        f"{len(doc.map.landmarks)} doors; resolution {args.resolution} m/px\n"
    )
    print("| format | time (s) | cpu (s) | output (MB) | files |")
    print("| --- | ---: | ---: | ---: | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        only = set(args.only.split(",")) if args.only else None
        for label, to, style in cases:
            if only is not None and to not in only and label not in only:
                continue
            best = cpu = float("inf")
            for _ in range(args.repeat):
                t0, c0 = time.perf_counter(), time.process_time()
                paths = _export(doc, to, Path(tmp) / f"bench.{to}", style, args.resolution)
                best = min(best, time.perf_counter() - t0)
                cpu = min(cpu, time.process_time() - c0)
            size = sum(p.stat().st_size for p in paths) / 1e6
            names = ", ".join(p.suffix for p in paths)
            print(f"| {label} | {best:.2f} | {cpu:.2f} | {size:.2f} | {names} |")


if __name__ == "__main__":
    main()
