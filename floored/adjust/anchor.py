"""Where the solved floor sits: the shift that moves its landmarks least from the input.

The solve decides the floor's shape and orientation (the hallway-turn gauge keeps the
median orientation of the walked hallways). Its place is then the shift that moves
the landmarks least from where the input put them, with Huber weights (``HUBER_M``), so
that the landmarks of a hallway the cues had to move far do not drag the floor; a door
that its room put on the far wall of its hallway is not counted at all.

Only a shift, not a turn. A rigid fit (turn and shift) was measured too: over the 30
simulated floors it cut the mean landmark p90 from 3.05 to 2.97 m, but on a floor
whose longest hallway alone is skewed it turned the whole floor 2.4 of the 3 degrees
onto that hallway, which the gauge exists to prevent.
"""

from __future__ import annotations

import numpy as np

from floored.adjust.assign import band_offsets
from floored.adjust.network import HallwayNetwork
from floored.adjust.solver import HallwayFit, Solution, WallFit

HUBER_M = 1.0
"""Landmark moves up to this count in full (least squares); beyond, as their distance."""
ITERATIONS = 30


def robust_shift(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The shift that moves points ``p`` onto ``q`` with the least Huber cost
    (iteratively reweighted mean)."""
    d = q - p
    w = np.ones(len(d))
    shift = d.mean(axis=0)
    for _ in range(ITERATIONS):
        shift = (w[:, None] * d).sum(0) / w.sum()
        dist = np.hypot(*(d - shift).T)
        new = np.where(dist <= HUBER_M, 1.0, HUBER_M / np.maximum(dist, 1e-12))
        if np.allclose(new, w, atol=1e-6):
            break
        w = new
    return shift


def _rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def moved(sol: Solution, net: HallwayNetwork, angle: float, shift: np.ndarray) -> Solution:
    """``sol`` with the whole floor turned by ``angle`` about the origin and shifted."""
    r = _rotation(angle)
    g = net.nodes
    translation = (g + sol.translation) @ r.T + shift - g
    hallways = {
        k: HallwayFit(k, h.theta + angle, r @ h.origin() + shift, 0.0, h.width, h.bias)
        for k, h in sol.hallways.items()
    }
    walls = {
        k: WallFit(k, w.theta + angle, r @ w.origin + shift, w.segment, w.side)
        for k, w in sol.walls.items()
    }
    return Solution(
        rotation=sol.rotation + angle,
        translation=translation,
        hallways=hallways,
        walls=walls,
        landmark_binding=sol.landmark_binding,
        evidence=sol.evidence,
        wall_of=sol.wall_of,
        seconds=sol.seconds,
        iterations=sol.iterations,
        cost=sol.cost,
        ignored=sol.ignored,
        covariance=sol.covariance,
    )


def _across(sol: Solution, net: HallwayNetwork, lid: str, xy: np.ndarray) -> bool:
    """Whether landmark ``lid``'s input place lies across its hallway's walked
    centreline from the wall it is on: a door that its room put on the far wall
    (:func:`floored.adjust.assign.assign_landmarks`). Its move across the hallway is
    that correction, not a sign of where the floor sits, so it is not counted."""
    wall = sol.walls.get(sol.wall_of.get(lid, ""))
    if wall is None or wall.segment is None:
        return False
    return float(band_offsets(net.segment(wall.segment), xy[None])[0]) * wall.side <= 0


def anchored(sol: Solution, net: HallwayNetwork, evidence: dict) -> Solution:
    """``sol`` posed as a whole where its landmarks move least from ``evidence`` (each
    landmark's input place, :func:`floored.adjust.plan.landmark_evidence`)."""
    from floored.adjust.plan import solved_landmarks

    ids = [
        lid
        for lid in sol.landmark_binding
        if lid in evidence and not _across(sol, net, lid, evidence[lid].xy)
    ]
    if len(ids) < 2:
        return sol
    plan = {e.id: e for e in solved_landmarks(net, sol, ids)}
    p = np.array([[plan[i].x, plan[i].y] for i in ids])
    q = np.array([evidence[i].xy for i in ids])
    return moved(sol, net, 0.0, robust_shift(p, q))
