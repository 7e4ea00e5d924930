"""Where the solved floor sits: the shift that moves the walks' starts least from the
input.

The solve decides the floor's shape and orientation (the hallway-turn gauge keeps the
median orientation of the walked hallways). Its place is then the shift that moves
every hallway walk's first point least from where the input put it, with Huber weights
(``HUBER_M``). Dead reckoning is surest where a walk starts, at its fix (an entrance, a
matched landmark, a Wi-Fi position), and drifts with every step after; the landmarks
were seen from the walks' drifted middles, so a floor whose walks all drifted the same
way has its landmarks off together, and placing the floor by them keeps that error.
Measured over the simulated floors (session 13, the shift alone changed): the 30 bench
floors' hallway F in the document's frame 64.8 -> 67.4%, landmark p90 2.85 -> 2.79 m
(a single corridor whose four walks all drifted north: hallway F 0 -> 46%); 60 floors at
300 particles 62.8 -> 64.4%, 2.65 -> 2.63 m, floors worse than their input 22 -> 18.
The landmarks together with the starts (each set half the weight) gave less (66.1%,
63.7%); the starts' first 5 or 15 m instead of their first point, or all walk points
weighted down with distance walked, the same or less. With the entrances' fixes made
poor (2 m, 3 degrees; 30 floors at 100 particles), the starts still placed the floors
better than the landmarks (floors worse than their input 20 -> 17): a start's error is
its own, where the landmarks share their walks' drift. The Huber scale hardly matters
(0.3 to 2 m: landmark p90 2.79-2.81 m, hallway F 67.0-67.4% on the 30 floors); the
plain mean, which lets a walk matched to the map metres off pull in full, gives 2.83 m
and 66.0%.

Only a shift, not a turn. A rigid fit (turn and shift) was measured too: over the 30
simulated floors, by the landmarks, it cut the mean landmark p90 from 3.05 to 2.97 m,
but on a floor whose longest hallway alone is skewed it turned the whole floor 2.4 of
the 3 degrees onto that hallway, which the gauge exists to prevent. By the walks'
starts (their place and their first 8 m's heading) it made 12 of the 30 floors worse
than their input instead of 10.
"""

from __future__ import annotations

import numpy as np

from floored.adjust.network import HallwayNetwork
from floored.adjust.solver import HallwayFit, Solution, WallFit

HUBER_M = 1.0
"""Start moves up to this count in full (least squares); beyond, as their distance, so
that a walk the input placed beside the others (matched to the map with an error)
does not drag the floor."""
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


def anchored(sol: Solution, net: HallwayNetwork, starts: tuple[np.ndarray, np.ndarray]) -> Solution:
    """``sol`` posed as a whole where the walks' starts move least from the input
    (``starts``: each hallway walk's first point in the input and in ``sol``'s plan,
    :func:`floored.adjust.plan.walk_starts`; the network has nodes only where there are
    hallway walks, so there is always one)."""
    inp, plan = starts
    if not len(inp):
        return sol
    return moved(sol, net, 0.0, robust_shift(plan, inp))
