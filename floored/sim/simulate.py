"""Simulate a crowdsourced input document (landmark samples and traces) from a truth floor.

Pipeline: plan walks through the truth (hallways end to end both ways, one perimeter walk
per room), step and measure them with PDR noise, generate landmark sightings, run the
landmark particle filter, and write the result as a FORMAT.md document whose traces are
the best particle's trajectories, in the same frame as the landmark samples.

How walks are placed makes the errors structured, as in a real crowdsourced map. One or
three hallway dead ends are entrances: a walk starting there gets a good fix of its start
pose. The filter takes the entrance walks first, then always the walk that sees the most
landmarks mapped so far; a hallway walk that does not start at an entrance is placed by
fitting it to those landmarks (``LandmarkFilter.match_start``) and its re-sightings
weight the particles by their agreement with the map. So the map is in the frame of the
early walks and keeps their turn errors (each walk's, plus a gyroscope scale error shared
by all walks): a hallway reached after a turn is rotated about that turn, with its
landmarks and the rooms off it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from floored.sim.floor import Floor, read_floor
from floored.sim.hallway_graph import HallwayGraph, build_graph
from floored.sim.noise import NoiseModel
from floored.sim.particle_filter import LandmarkFilter
from floored.sim.pdr import Steps, simulate_steps
from floored.sim.sightings import Sighting, hallway_sightings, room_sightings, sight
from floored.sim.walks import PlannedWalk, plan_hallway_walks, plan_room_walk

DECIMALS = 4
#: A survey walk passes unseen landmarks this far off their wall.
SURVEY_OFFSET_M = 1.2


@dataclass(eq=False)
class SimWalk:
    """A planned walk with its PDR record and its sightings."""

    plan: PlannedWalk
    steps: Steps
    sightings: list[Sighting]
    #: The walk starts at an entrance, where it gets a good fix of its start pose.
    entrance: bool = False


def simulate(
    truth_doc: dict, seed: int, n_particles: int = 500, noise: NoiseModel | None = None
) -> dict:
    """Return a FORMAT.md document simulated from ``truth_doc`` (which must have ``truth``).

    Deterministic for a given ``seed``. The document's ``truth`` is a copy of the input's.
    """
    noise = noise or NoiseModel()
    rng = np.random.default_rng(seed)
    truth = truth_doc["truth"]
    floor = read_floor(truth)
    walks = simulate_walks(floor, rng, noise)
    pf = LandmarkFilter(len(floor.ids), n_particles, noise, rng)
    order = _order(walks, len(floor.ids))
    for w in order:
        start = None
        if w.entrance:
            start = _start_fix(w.steps, rng, noise.entrance_pos_sd, noise.entrance_heading_sd)
        elif w.plan.kind != "room" or not pf.known[w.plan.door]:
            start = pf.match_start(w.steps, w.sightings)
            if start is None:
                start = _start_fix(w.steps, rng, noise.rough_pos_sd, noise.rough_heading_sd)
        pf.process_walk(w.steps, w.sightings, start, loop=w.plan.kind == "room")
    by_walk = {id(w): t for w, t in zip(order, pf.best_trajectories())}
    doc = {
        "format": "floored",
        "version": 1,
        "units": "m",
        "name": str(truth_doc.get("name", "simulated")),
        "landmarks": _landmarks(floor, pf),
        "traces": [_trace(f"T{i + 1}", w, by_walk[id(w)], floor) for i, w in enumerate(walks)],
        "truth": copy.deepcopy(truth),
    }
    if "georef" in truth_doc:
        doc["georef"] = copy.deepcopy(truth_doc["georef"])
    return doc


def simulate_walks(floor: Floor, rng: np.random.Generator, noise: NoiseModel) -> list[SimWalk]:
    """Plan, step and measure every walk: hallways first, then rooms, then a survey walk.

    All walks share one gyroscope scale error (the phone model), drawn here.
    """
    out: list[SimWalk] = []
    lm = floor.landmarks
    gyro = float(rng.normal(noise.gyro_scale_shared, noise.gyro_scale_shared_sd))
    if floor.hallways:
        graph = build_graph(floor.hallways)
        plans = plan_hallway_walks(graph, [r.half_wid for r in floor.hallways], rng, noise)
        doors = _entrances(graph, rng, noise)
        for p in plans:
            steps = simulate_steps(p.path, rng, noise, gyro)
            near = np.linalg.norm(doors - p.path[0], axis=1).min() < noise.entrance_radius_m
            out.append(SimWalk(p, steps, hallway_sightings(steps, lm, rng, noise), bool(near)))
        if out and not any(w.entrance for w in out):
            out[0].entrance = True  # the first walk's start is the entrance
    for room in floor.rooms:
        door = room.door
        path = plan_room_walk(room.ring, lm.xy[door], float(lm.phi[door]), rng, noise)
        p = PlannedWalk("room", path, room=room.id, door=door)
        steps = simulate_steps(path, rng, noise, gyro)
        out.append(SimWalk(p, steps, room_sightings(steps, door, lm, rng, noise)))
    seen = {s.landmark for w in out for s in w.sightings}
    unseen = [j for j in range(len(floor.ids)) if j not in seen]
    if unseen:
        out.append(_survey(floor, unseen, rng, noise, gyro))
    return out


def _entrances(graph: HallwayGraph, rng: np.random.Generator, noise: NoiseModel) -> np.ndarray:
    """Positions of the floor's entrances: some hallway dead ends (any nodes when none)."""
    nodes = np.array(graph.nodes).reshape(-1, 2)
    degree = np.array([len(a) for a in graph.adjacency()], dtype=int)
    pool = np.flatnonzero(degree == 1)
    if len(pool) == 0:
        pool = np.arange(len(nodes))
    n = min(len(pool), int(rng.integers(noise.entrances[0], noise.entrances[1] + 1)))
    return nodes[rng.choice(pool, size=n, replace=False)]


def _survey(
    floor: Floor, unseen: list[int], rng: np.random.Generator, noise: NoiseModel, gyro: float
) -> SimWalk:
    """A walk that visits landmarks no other walk sees (only for unusual truth files)."""
    lm = floor.landmarks
    normal = np.stack([-np.sin(lm.phi), np.cos(lm.phi)], axis=1)
    stops = lm.xy[unseen] + SURVEY_OFFSET_M * normal[unseen]
    if len(stops) == 1:
        u = np.array([np.cos(lm.phi[unseen[0]]), np.sin(lm.phi[unseen[0]])])
        stops = np.vstack([stops - u, stops + u])
    steps = simulate_steps(stops, rng, noise, gyro)
    found = []
    for j in unseen:
        k = int(np.argmin(np.linalg.norm(steps.pos - lm.xy[j], axis=1)))
        found.append(sight(steps, k, j, lm, rng, noise))
    return SimWalk(PlannedWalk("hallway", stops), steps, sorted(found, key=lambda s: s.step))


def _order(walks: list[SimWalk], n_landmarks: int) -> list[SimWalk]:
    """Processing order: entrance walks first, then always the walk that sees most mapped ones.

    Among entrance walks, and then among the rest, the walk seeing the most distinct mapped
    landmarks goes next (ties: the earlier walk); the first walk is an entrance walk.
    """
    known = np.zeros(n_landmarks, dtype=bool)
    left, out = list(range(len(walks))), []
    while left:
        score = [
            (
                walks[i].entrance,
                len({s.landmark for s in walks[i].sightings if known[s.landmark]}),
                walks[i].entrance,
            )
            for i in left
        ]
        best = max(score)
        if best[1] == 0:
            i = next((i for i in left if walks[i].entrance), left[0])
        else:
            i = left[score.index(best)]
        left.remove(i)
        pick = walks[i]
        out.append(pick)
        for s in pick.sightings:
            known[s.landmark] = True
    return out


def _start_fix(
    steps: Steps, rng: np.random.Generator, pos_sd: float, heading_sd: float
) -> tuple[np.ndarray, float]:
    """A measurement of where a walk starts (m) and which way it heads (sd in deg)."""
    pos = steps.pos[0] + rng.normal(0.0, pos_sd, 2)
    return pos, float(steps.heading[0] + rng.normal(0.0, heading_sd * np.pi / 180))


def _r(a: np.ndarray) -> list:
    """Round an array for output and turn it into (nested) lists."""
    return np.round(np.asarray(a, dtype=float), DECIMALS).tolist()


def _landmarks(floor: Floor, pf: LandmarkFilter) -> list[dict]:
    """Landmark entries with their M samples; weights scaled so that the best is 1."""
    s = pf.samples()
    best = pf.best()
    w = s["weight"][:, 0] / s["weight"][:, 0].max()
    w = np.round(w, DECIMALS)
    w = np.where(w >= 1.0, 1.0 - 10.0**-DECIMALS, w)  # keep the best particle the unique max
    w[best] = 1.0
    out = []
    for j, lid in enumerate(floor.ids):
        entry: dict = {"id": lid, "kind": floor.kinds[j]}
        if j in floor.door_room:
            entry["room"] = floor.door_room[j]
        entry["samples"] = {k: _r(s[k][:, j]) for k in ("x", "y", "phi", "wl", "wr")}
        entry["samples"]["weight"] = w.tolist()
        out.append(entry)
    return out


def _trace(tid: str, w: SimWalk, points: np.ndarray, floor: Floor) -> dict:
    """One trace entry; room traces name their room and door landmark."""
    if w.plan.kind == "room" and w.plan.door is not None:
        return {
            "id": tid,
            "kind": "room",
            "room": w.plan.room,
            "door": floor.ids[w.plan.door],
            "points": _r(points),
        }
    return {"id": tid, "kind": "hallway", "points": _r(points)}
