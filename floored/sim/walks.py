"""Plan the true paths that simulated users walk through a truth floor.

Hallway walks follow hallway centrelines (with a small sideways offset per walk) until
every hallway piece has been walked in both directions. Each room gets one closed walk
along the inside of its perimeter, starting and ending at its door, kept off the walls
and pushed inward by furniture in corners and along walls (paper, section IV-C), so its
trace comes out smaller than the room.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.sim.geometry import (
    closest_on_polyline,
    inset_ring,
    offset_polyline,
    point_in_ring,
    ring,
    signed_area,
)
from floored.sim.hallway_graph import HallwayGraph
from floored.sim.noise import NoiseModel

MAX_HALLWAY_WALKS = 200


@dataclass
class PlannedWalk:
    """One user's true path; room walks name their room and door landmark index."""

    kind: str
    path: np.ndarray
    room: str | None = None
    door: int | None = None


def plan_hallway_walks(
    graph: HallwayGraph, half_widths: list[float], rng: np.random.Generator, noise: NoiseModel
) -> list[PlannedWalk]:
    """Random walks on the hallway graph until every edge is walked often enough both ways.

    ``half_widths`` bounds each walk's sideways offset (the narrowest hallway's).
    """
    adj = graph.adjacency()
    done = np.zeros((len(graph.edges), 2), dtype=int)  # traversals a->b, b->a
    degree = np.array([len(a) for a in adj])
    walks: list[PlannedWalk] = []
    max_off = min([noise.lateral_offset_max, *(w - 0.4 for w in half_widths)])
    while (done < noise.hallway_passes).any() and len(walks) < MAX_HALLWAY_WALKS:
        todo = np.argwhere(done == done.min())
        starts = np.array([graph.edges[k][d] for k, d in todo])
        dead = degree[starts] == 1
        pick = (
            todo[rng.choice(np.flatnonzero(dead))] if dead.any() else todo[rng.integers(len(todo))]
        )
        route = _random_route(graph, adj, done, int(pick[0]), int(pick[1]), rng, noise)
        path = np.array([graph.nodes[n] for n in route])
        off = float(np.clip(rng.normal(0.0, noise.lateral_offset_sd), -max_off, max_off))
        walks.append(PlannedWalk("hallway", offset_polyline(path, max(off, -max_off))))
    return walks


def _random_route(
    graph: HallwayGraph,
    adj: list[list[tuple[int, int]]],
    done: np.ndarray,
    edge: int,
    direction: int,
    rng: np.random.Generator,
    noise: NoiseModel,
) -> list[int]:
    """Node sequence of one walk starting along ``edge``; prefers edges not yet walked."""
    a, b, _ = graph.edges[edge]
    cur = a if direction == 0 else b
    route = [cur]
    target = rng.uniform(*noise.walk_length_m)
    length = 0.0
    while True:
        ea, eb, w = graph.edges[edge]
        nxt = eb if cur == ea else ea
        done[edge, 0 if cur == ea else 1] += 1
        length += w
        route.append(nxt)
        options = [(k, nb) for k, nb in adj[nxt] if k != edge]
        if not options or length >= 1.5 * target:
            break
        least = min(done[k, 0 if nxt == graph.edges[k][0] else 1] for k, _ in options)
        fresh = [
            (k, nb)
            for k, nb in options
            if done[k, 0 if nxt == graph.edges[k][0] else 1] == least
            and least < noise.hallway_passes
        ]
        if length >= target and not fresh:
            break
        pool = fresh or options
        edge, _ = pool[rng.integers(len(pool))]
        cur = nxt
    return route


def plan_room_walk(
    polygon: np.ndarray,
    door_xy: np.ndarray,
    door_phi: float,
    rng: np.random.Generator,
    noise: NoiseModel,
) -> np.ndarray:
    """Closed perimeter walk of a room: door -> inside -> around -> inside -> door."""
    room = ring(polygon)
    perim = float(np.linalg.norm(np.diff(np.vstack([room, room[:1]]), axis=0), axis=1).sum())
    width = 2.0 * abs(signed_area(room)) / max(perim, 1e-9)  # ~half the short side
    inset = min(rng.uniform(*noise.room_inset_m), 0.4 * width)
    normal = np.array([-np.sin(door_phi), np.cos(door_phi)])
    if not point_in_ring(door_xy + 0.2 * normal, room):
        normal = -normal
    inner = inset_ring(room, inset)
    entry = door_xy + inset * normal
    i, c = closest_on_polyline(inner, entry, closed=True)
    loop = np.vstack([c, inner[i + 1 :], inner[: i + 1]])
    loop = _furnish(loop, rng, noise, width)
    if rng.random() < 0.5:
        loop = np.vstack([loop[:1], loop[:0:-1]])
    return np.vstack([door_xy, loop, loop[:1], door_xy])


def _furnish(
    loop: np.ndarray, rng: np.random.Generator, noise: NoiseModel, width: float
) -> np.ndarray:
    """Push a CCW perimeter loop (open, loop[0] at the door) inward around furniture."""
    if len(loop) >= 16:
        loop = _chords(loop, rng)
    n = len(loop)
    out = [loop[0]]
    for k in range(1, n + 1):
        a, b = loop[k - 1], loop[k % n]
        out.extend(_wall_desk(a, b, loop[0], rng, noise, width))
        if k < n:
            out.extend(_corner(a, b, loop[(k + 1) % n], loop[0], rng, noise))
    return np.asarray(out)


def _corner(
    p: np.ndarray,
    v: np.ndarray,
    q: np.ndarray,
    start: np.ndarray,
    rng: np.random.Generator,
    noise: NoiseModel,
) -> list[np.ndarray]:
    """Vertex ``v`` as walked: itself, or cut by a chamfer or a rectangular notch."""
    e1, e2 = v - p, q - v
    l1, l2 = float(np.linalg.norm(e1)), float(np.linalg.norm(e2))
    if l1 < 1e-6 or l2 < 1e-6:
        return [v]
    e1, e2 = e1 / l1, e2 / l2
    convex = e1[0] * e2[1] - e1[1] * e2[0] > np.sin(np.radians(45))
    if not convex or np.linalg.norm(v - start) < 2.0 or rng.random() >= noise.corner_obstacle_prob:
        return [v]
    a = min(rng.uniform(*noise.corner_obstacle_m), 0.3 * l1)
    b = min(rng.uniform(*noise.corner_obstacle_m), 0.3 * l2)
    if rng.random() < 0.5:
        return [v - a * e1, v + b * e2]
    return [v - a * e1, v - a * e1 + b * e2, v + b * e2]


def _wall_desk(
    a: np.ndarray,
    b: np.ndarray,
    start: np.ndarray,
    rng: np.random.Generator,
    noise: NoiseModel,
    width: float,
) -> list[np.ndarray]:
    """Detour points inward around a desk on the walk's edge a->b (none when no desk)."""
    e = b - a
    length = float(np.linalg.norm(e))
    if length < 4.0 or rng.random() >= noise.wall_obstacle_prob:
        return []
    e = e / length
    n = np.array([-e[1], e[0]])
    # Keep clear of the corners' furniture, which takes at most 30% of an edge.
    size = min(rng.uniform(*noise.wall_obstacle_len_m), 0.4 * length - 0.4)
    depth = min(rng.uniform(*noise.wall_obstacle_depth_m), 0.5 * width)
    lo = 0.3 * length + 0.2
    s = rng.uniform(lo, max(lo, 0.7 * length - 0.2 - size))
    pts = [a + s * e, a + s * e + depth * n, a + (s + size) * e + depth * n, a + (s + size) * e]
    if min(np.linalg.norm(pt - start) for pt in pts) < 1.5:
        return []
    return pts


def _chords(loop: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """On a many-sided (round) room, cut one or two short arcs by straight chords."""
    keep = np.ones(len(loop), dtype=bool)
    n = len(loop)
    for _ in range(int(rng.integers(1, 3))):
        k = int(rng.integers(3, 6))
        s = int(rng.integers(2, n - k - 2))
        keep[s + 1 : s + k] = False
    return loop[keep]
