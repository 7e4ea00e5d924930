"""Small floors with known answers for the cues' golden tests (built in code)."""

from __future__ import annotations

from typing import Any

import numpy as np


def _cloud(
    rng: np.random.Generator,
    x: float,
    y: float,
    phi: float,
    n: int,
    sd: float,
    wl: float = 2.0,
    wr: float = 2.0,
) -> dict[str, list[float]]:
    return {
        "x": (x + rng.normal(0, sd, n)).tolist(),
        "y": (y + rng.normal(0, sd, n)).tolist(),
        "phi": (phi + rng.normal(0, np.radians(1.0), n)).tolist(),
        "wl": np.full(n, wl).tolist(),
        "wr": np.full(n, wr).tolist(),
        "weight": np.full(n, 1.0).tolist(),
    }


def l_floor(second_deg: float, *, seed: int = 0, n: int = 80, sd: float = 0.15) -> dict[str, Any]:
    """Two 2.5 m hallways meeting at the origin: H1 along +x for 40 m, H2 leaving the
    corner at ``second_deg`` from +x for 24 m (90 is a right angle). Landmarks sit on
    both walls of both, and a walk runs down each centreline."""
    rng = np.random.default_rng(seed)
    half = 1.25
    landmarks, traces = [], []

    def hallway(angle_deg: float, length: float, start: float, tag: str) -> None:
        a = np.radians(angle_deg)
        u, nrm = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
        for k, s in enumerate(np.arange(start + 4.0, length, 6.0)):
            for side in (-1, 1):
                p = s * u + side * half * nrm
                landmarks.append(
                    {
                        "id": f"L{tag}{k}{'ab'[side > 0]}",
                        "kind": "poster",
                        "samples": _cloud(rng, p[0], p[1], a % np.pi, n, sd),
                    }
                )
        s = np.linspace(start, length, int(length - start) + 1)
        pts = s[:, None] * u + rng.normal(0, 0.1, (len(s), 1)) * nrm
        traces.append({"id": f"T{tag}", "kind": "hallway", "points": pts.tolist()})

    hallway(0.0, 40.0, -half, "a")
    hallway(second_deg, 24.0, half, "b")
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": "golden-L",
        "landmarks": landmarks,
        "traces": traces,
    }


def room_walk(
    ring: np.ndarray, step: float = 0.7, noise: float = 0.05, seed: int = 0
) -> np.ndarray:
    """A closed walk along a room outline, starting at its first vertex."""
    rng = np.random.default_rng(seed)
    closed = np.vstack([ring, ring[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0], np.cumsum(seg)])
    t = np.arange(0, s[-1], step)
    pts = np.column_stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])])
    return pts + rng.normal(0, noise, pts.shape)


def row_floor(
    rooms: list[tuple[float, float, float]],
    *,
    side: int = 1,
    length: float = 50.0,
    seed: int = 0,
) -> dict[str, Any]:
    """A 2.5 m corridor along y = 0 from x = 0 to ``length`` (walked down its middle,
    posters on both walls every 6 m) and rooms on its ``side`` (+1 north, -1 south),
    each ``(x0, x1, depth)``: the room from x0 to x1 whose walk follows its outline
    ``depth`` metres behind the corridor's wall, starting at its door in the middle of
    its wall. All of one true depth a row would have; the walks' depths are its
    evidence. The truth holds each room at its walked depth."""
    from adjust_floors import walked_floor

    data = walked_floor([((0.0, 0.0), (length, 0.0))], seed=seed)
    rng = np.random.default_rng(seed + 7)
    wall = side * 1.25
    truth_rooms = []
    for k, (x0, x1, depth) in enumerate(rooms, start=1):
        door = 0.5 * (x0 + x1)
        lid, rid = f"D{k}", f"R{k}"
        data["landmarks"].append(
            {
                "id": lid,
                "kind": "door",
                "room": rid,
                "samples": _cloud(rng, door, wall, 0.0, 60, 0.1, 1.0, 1.0),
            }
        )
        back = wall + side * depth
        ring = np.array([[door, wall], [x1, wall], [x1, back], [x0, back], [x0, wall]])
        walk = room_walk(ring, seed=seed + k)
        data["traces"].append(
            {"id": f"TR{k}", "kind": "room", "room": rid, "door": lid, "points": walk.tolist()}
        )
        data["truth"]["landmarks"].append({"id": lid, "x": door, "y": wall, "phi": 0.0})
        truth_rooms.append({"id": rid, "polygon": ring[[4, 1, 2, 3]].tolist(), "door": lid})
    data["truth"]["rooms"] = truth_rooms
    return data
