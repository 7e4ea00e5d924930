"""Golden floors for the structure adjustment, built in code: straight hallways given by
their true centrelines, walked down the middle, with landmarks on both walls, then
distorted by a known warp (the dead-reckoning error the adjustment must undo)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

Warp = Callable[[np.ndarray], np.ndarray]


def rotate_about(
    centre: tuple[float, float],
    degrees: float,
    where: Callable[[np.ndarray], np.ndarray] | None = None,
) -> Warp:
    """Turn points (all, or those ``where`` selects) about ``centre``."""
    a = np.radians(degrees)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    c = np.asarray(centre, dtype=float)

    def warp(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1, 2)
        out = p.copy()
        mask = np.ones(len(p), bool) if where is None else where(p)
        out[mask] = (p[mask] - c) @ r.T + c
        return out

    return warp


def skewed_spine(degrees: float, spine_max_y: float) -> Warp:
    """A spine hallway along y = 0 turned by ``degrees`` about the origin (a bad turn
    into it), and everything beyond it (points above ``spine_max_y``) carried along
    without turning, as walks placed by the spine's landmarks would be: a consistent
    input whose one skewed hallway is the spine."""
    a = np.radians(degrees)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])

    def warp(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1, 2)
        turned = p @ r.T
        foot = np.column_stack([p[:, 0], np.zeros(len(p))])
        carried = p + (foot @ r.T - foot)
        return np.where((p[:, 1] < spine_max_y)[:, None], turned, carried)

    return warp


def shear(k: float) -> Warp:
    """x += k y: a rectangle becomes a parallelogram (every corner off by atan k)."""
    return lambda p: np.asarray(p, dtype=float).reshape(-1, 2) @ np.array([[1.0, 0.0], [k, 1.0]])


def walked_floor(
    centrelines: list[tuple[tuple[float, float], tuple[float, float]]],
    warp: Warp | None = None,
    *,
    half: float = 1.25,
    spacing: float = 6.0,
    landmarks: bool = True,
    n: int = 60,
    seed: int = 0,
) -> dict[str, Any]:
    """A document: one walk per centreline (0.7 m steps, 5 cm lateral noise) and, with
    ``landmarks``, a poster on each wall every ``spacing`` metres (samples 10 cm
    apart), all moved by ``warp``; the truth is the undistorted floor."""
    rng = np.random.default_rng(seed)
    warp = warp or (lambda p: np.asarray(p, dtype=float).reshape(-1, 2))
    lms, traces, truth_lms, truth_halls = [], [], [], []
    for k, (p0, p1) in enumerate(centrelines):
        p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
        length = float(np.hypot(*(p1 - p0)))
        u = (p1 - p0) / length
        nrm = np.array([-u[1], u[0]])
        phi = float(np.mod(np.arctan2(u[1], u[0]), np.pi))
        s = np.arange(0.0, length + 1e-9, 0.7)
        pts = p0 + s[:, None] * u + rng.normal(0, 0.05, (len(s), 1)) * nrm
        traces.append({"id": f"T{k}", "kind": "hallway", "points": warp(pts).tolist()})
        ring = [p0 - half * nrm, p1 - half * nrm, p1 + half * nrm, p0 + half * nrm]
        truth_halls.append({"id": f"H{k}", "polygon": [list(map(float, q)) for q in ring]})
        if not landmarks:
            continue
        for j, st in enumerate(np.arange(3.0, length - 2.0, spacing)):
            for side in (-1, 1):
                p = p0 + st * u + side * half * nrm
                q = warp(p[None])[0]
                turn = warp(np.array([p, p + u]))
                phi_in = float(np.mod(np.arctan2(*(turn[1] - turn[0])[::-1]), np.pi))
                lid = f"L{k}.{j}{'ab'[side > 0]}"
                lms.append(
                    {
                        "id": lid,
                        "kind": "poster",
                        "samples": {
                            "x": (q[0] + rng.normal(0, 0.1, n)).tolist(),
                            "y": (q[1] + rng.normal(0, 0.1, n)).tolist(),
                            "phi": (phi_in + rng.normal(0, np.radians(1.0), n)).tolist(),
                            "wl": [2.0] * n,
                            "wr": [2.0] * n,
                            "weight": [1.0] * n,
                        },
                    }
                )
                truth_lms.append({"id": lid, "x": float(p[0]), "y": float(p[1]), "phi": phi})
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": "golden",
        "landmarks": lms,
        "traces": traces,
        "truth": {"landmarks": truth_lms, "hallways": truth_halls, "rooms": []},
    }


LOOP = [((0, 0), (40, 0)), ((40, 0), (40, 30)), ((40, 30), (0, 30)), ((0, 30), (0, 0))]
"""A 40 x 30 m loop of four hallways."""


def landmark(
    lid: str,
    x: float,
    y: float,
    phi: float = 0.0,
    *,
    kind: str = "poster",
    room: str | None = None,
    n: int = 60,
    sd: float = 0.1,
    seed: int = 0,
) -> dict[str, Any]:
    """A landmark of ``n`` samples spread ``sd`` metres about (x, y), all at wall
    orientation ``phi`` (a door when ``room`` is given)."""
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {
        "id": lid,
        "kind": "door" if room is not None else kind,
        "samples": {
            "x": (x + rng.normal(0, sd, n)).tolist(),
            "y": (y + rng.normal(0, sd, n)).tolist(),
            "phi": [float(np.mod(phi, np.pi))] * n,
            "wl": [1.0] * n,
            "wr": [1.0] * n,
            "weight": [1.0] * n,
        },
    }
    if room is not None:
        out["room"] = room
    return out
