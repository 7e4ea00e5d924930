"""Occupancy map backend (OpenCV): a trinary grid a ROS map_server loads as it is.

Free (255, white) is the interior of hallways and rooms, occupied (0, black) is walls
and the area boundaries, unknown (205, grey) is everything beyond, as ROS's map_saver
writes them. Doorways are carved free through the boundary, so that a planner can drive
from a hallway into a room. Beside the PNG go an ESRI world file (.pgw) and a
map_server YAML whose ``origin`` is the lower left corner of the lower left pixel.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import cv2
import numpy as np
from shapely.geometry.base import BaseGeometry

from floored.errors import InputError
from floored.export.backend import Backend
from floored.export.drawing import Scene, door_shape, render
from floored.export.frame import Frame, make_frame
from floored.export.layers import HALL
from floored.export.primitives import Circle, Door, Line, Polygon
from floored.geometry import polygon_parts, ring_polygon, union

FREE, OCCUPIED, UNKNOWN = 255, 0, 205
WALL_THICKNESS = 0.10
"""Metres drawn as occupied along every wall and area boundary; at least two pixels, so
that the pixel holding the true wall line is occupied however the wall meets the grid."""
SHIFT = 4
"""Fixed-point fraction bits for OpenCV drawing: 1/16 pixel precision."""
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196
"""map_server's trinary thresholds on p = (255 - value) / 255 (negate: 0)."""


@dataclass(frozen=True)
class OccupancyFiles:
    """The encoded occupancy map and its two sidecar files."""

    png: bytes
    pgw: bytes
    yaml: bytes
    frame: Frame


class OccupancyBackend(Backend):
    """Collects areas, walls and doors, and rasterises them on :meth:`finish`.

    The order matters and is the backend's own: free areas first; then as occupied the
    outline of each room (a room is walled all round but for its door), the outline of
    the hallways' union (two hallways that meet stay open to each other) and the walls;
    then the doorways carved free again.
    """

    def __init__(self, frame: Frame) -> None:
        self.frame = frame
        self.image = np.full((frame.height, frame.width), UNKNOWN, dtype=np.uint8)
        self.thickness = max(2, round(WALL_THICKNESS / frame.res))
        self.hallways: list[BaseGeometry] = []
        self.rooms: list[list[np.ndarray]] = []
        self.circles: list[tuple[tuple[int, int], int]] = []
        self.walls: list[np.ndarray] = []
        self.doors: list[Door] = []

    def _px(self, xy: np.ndarray) -> np.ndarray:
        """World metres to OpenCV fixed-point pixels (integer coordinates are pixel centres)."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        f = self.frame
        cols = (xy[:, 0] - f.x0) / f.res - 0.5
        rows = (f.ytop - xy[:, 1]) / f.res - 0.5
        return np.round(np.column_stack([cols, rows]) * (1 << SHIFT)).astype(np.int32)

    def _rings(self, rings: list[np.ndarray]) -> list[np.ndarray]:
        return [self._px(r) for r in rings if len(r) >= 3]

    def draw_polygon(self, item: Polygon) -> None:
        if item.layer == HALL:
            self.hallways.append(ring_polygon(item.exterior, item.holes))
        else:
            self.rooms.append(self._rings([item.exterior, *item.holes]))

    def draw_circle(self, item: Circle) -> None:
        cx, cy = self._px(np.array(item.center))[0]
        radius = round(item.radius / self.frame.res * (1 << SHIFT))
        self.circles.append(((int(cx), int(cy)), radius))

    def draw_line(self, item: Line) -> None:
        self.walls.append(self._px(np.array([item.a, item.b])))

    def draw_door(self, item: Door) -> None:
        self.doors.append(item)

    def finish(self) -> None:
        img, t = self.image, self.thickness
        hall_rings = [
            self._rings(
                [
                    np.asarray(poly.exterior.coords)[:-1],
                    *(np.asarray(h.coords)[:-1] for h in poly.interiors),
                ]
            )
            for poly in polygon_parts(union(self.hallways))
        ]
        for rings in (*hall_rings, *self.rooms):
            if rings:
                cv2.fillPoly(img, rings, FREE, cv2.LINE_8, SHIFT)
        for center, radius in self.circles:
            cv2.circle(img, center, radius, FREE, -1, cv2.LINE_8, SHIFT)
        for rings in (*hall_rings, *self.rooms):
            if rings:
                cv2.polylines(img, rings, True, OCCUPIED, t, cv2.LINE_8, SHIFT)
        for center, radius in self.circles:
            cv2.circle(img, center, radius, OCCUPIED, t, cv2.LINE_8, SHIFT)
        for a, b in self.walls:
            cv2.line(
                img, (int(a[0]), int(a[1])), (int(b[0]), int(b[1])), OCCUPIED, t, cv2.LINE_8, SHIFT
            )
        for d in self.doors:
            self._carve(d)

    def _carve(self, d: Door) -> None:
        """Free the doorway: the opening's length, a wall thickness and a pixel to each side."""
        shape = door_shape(d)
        a, b = shape.opening
        u = (b - a) / max(np.linalg.norm(b - a), 1e-12)
        n = np.array([-u[1], u[0]]) * (self.thickness + 1) * self.frame.res
        quad = np.array([a - n, b - n, b + n, a + n])
        cv2.fillPoly(self.image, [self._px(quad)], FREE, cv2.LINE_8, SHIFT)


def render_occupancy(
    scene: Scene, image_name: str, resolution: float, margin: float
) -> OccupancyFiles:
    """Rasterise ``scene`` as an occupancy map; ``image_name`` is what the YAML points to."""
    frame = make_frame(scene.bounds, resolution, margin)
    backend = OccupancyBackend(frame)
    render(scene, backend, visible_only=True)
    ok, png = cv2.imencode(".png", backend.image)
    if not ok:  # pragma: no cover - OpenCV fails only on memory exhaustion
        raise InputError("could not encode the occupancy map as PNG")
    return OccupancyFiles(
        png.tobytes(), frame.world_file().encode(), ros_yaml(frame, image_name).encode(), frame
    )


def ros_yaml(frame: Frame, image_name: str) -> str:
    """A ROS map_server map description for the PNG beside it."""
    return (
        f"image: {json.dumps(image_name)}\n"
        "mode: trinary\n"
        f"resolution: {frame.res:.10g}\n"
        f"origin: [{frame.x0:.10g}, {frame.ybottom:.10g}, 0.0]\n"
        "negate: 0\n"
        f"occupied_thresh: {OCCUPIED_THRESH}\n"
        f"free_thresh: {FREE_THRESH}\n"
    )
