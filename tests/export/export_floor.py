"""A small hand-built floor for the export tests (no simulator output needed).

The floor (metres, y up): hallway H1 (0..30 x 0..3) and the loop hallway H2 east of it
(30..44 x -6..9 around a hole 33..41 x -3..6); room R1 (2..8 x 3..8) above H1 through
door L1, room R2 (10..18 x -5..0) below it through door L2, circular room R3 (centre
24, 6, radius 3) through door L3; a poster L4 and an "other" landmark L5; the two
walls of H1 and three walls of R1; one hallway and one room trace.
"""

from __future__ import annotations

import numpy as np

from floored.geometry import circle_ring
from floored.model import (
    Circle,
    Document,
    FloorMap,
    Hallway,
    Landmark,
    LandmarkEstimate,
    Room,
    Samples,
    Trace,
    Wall,
)


def _landmark(
    lid: str, kind: str, x: float, y: float, phi: float, room: str | None = None
) -> Landmark:
    one = np.ones(1)
    return Landmark(
        id=lid,
        kind=kind,
        room=room,
        samples=Samples.create(one * x, one * y, one * phi, one, one, one),
    )


def _rect(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def make_floor(rotation_deg: float | None = None) -> Document:
    """The test floor; with ``rotation_deg`` the document is georeferenced and turned."""
    landmarks = [
        _landmark("L1", "door", 5.0, 3.0, 0.0, room="R1"),
        _landmark("L2", "door", 14.0, 0.0, 0.0, room="R2"),
        _landmark("L3", "door", 24.0, 3.0, 0.0, room="R3"),
        _landmark("L4", "poster", 20.0, 0.0, 0.0),
        _landmark("L5", "other", 28.0, 3.0, 0.0),
    ]
    estimates = [
        LandmarkEstimate(
            lm.id, float(lm.samples.x[0]), float(lm.samples.y[0]), float(lm.samples.phi[0])
        )
        for lm in landmarks
    ]
    fmap = FloorMap(
        walls=[
            Wall("W1", (0.0, 0.0), (30.0, 0.0), ["L2", "L4"]),
            Wall("W2", (0.0, 3.0), (30.0, 3.0), ["L1", "L3", "L5"]),
            Wall("W3", (2.0, 3.0), (2.0, 8.0)),
            Wall("W4", (2.0, 8.0), (8.0, 8.0)),
            Wall("W5", (8.0, 8.0), (8.0, 3.0)),
        ],
        hallways=[
            Hallway("H1", _rect(0, 0, 30, 3), walls=["W1", "W2"]),
            Hallway("H2", _rect(30, -6, 44, 9), holes=[_rect(33, -3, 41, 6)]),
        ],
        rooms=[
            Room("R1", _rect(2, 3, 8, 8), shape="rectangle", door="L1"),
            Room("R2", _rect(10, -5, 18, 0), shape="rectangle", door="L2"),
            Room(
                "R3",
                circle_ring(24.0, 6.0, 3.0),
                shape="circle",
                door="L3",
                circle=Circle(24.0, 6.0, 3.0),
            ),
        ],
        landmarks=estimates,
        source="optimized",
    )
    traces = [
        Trace("T1", "hallway", np.array([[0.5, 1.5], [29.5, 1.4], [37.0, -4.5]])),
        Trace(
            "T2",
            "room",
            np.array([[5.0, 3.4], [7.6, 3.4], [7.6, 7.6], [2.4, 7.6], [2.4, 3.4]]),
            room="R1",
            door="L1",
        ),
    ]
    georef = None
    if rotation_deg is not None:
        georef = {"origin_lon": 11.0, "origin_lat": 48.0, "rotation_deg": rotation_deg}
    return Document(landmarks=landmarks, traces=traces, name="test floor", georef=georef, map=fmap)
