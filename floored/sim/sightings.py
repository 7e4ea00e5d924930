"""Landmark sightings: what a walker measures when passing a door or poster.

A sighting gives the landmark's position in the walker's frame (forward, left), the
wall's orientation relative to the walking direction, the wall lengths either side and
a rough compass heading, all with noise. It is measured against the true pose; the
particle filter turns it into the world frame with each particle's own pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.sim.noise import NoiseModel
from floored.sim.pdr import Steps

#: Two passes of one landmark in one walk are at least this many steps apart.
MIN_PASS_GAP_STEPS = 6


@dataclass(frozen=True)
class TruthLandmarks:
    """True landmark attributes, one row per landmark (``xy``: (N, 2), others (N,))."""

    xy: np.ndarray
    phi: np.ndarray
    wl: np.ndarray
    wr: np.ndarray


@dataclass(frozen=True)
class Sighting:
    """One measurement of landmark ``landmark`` at walk point ``step``.

    ``wl``/``wr`` are along the observed wall direction, heading + ``rel_phi``.
    """

    step: int
    landmark: int
    rel: np.ndarray
    rel_sd: float
    rel_phi: float
    wl: float
    wr: float
    wall_sd: tuple[float, float]
    compass: float


def sight(
    steps: Steps, k: int, j: int, lm: TruthLandmarks, rng: np.random.Generator, noise: NoiseModel
) -> Sighting:
    """Measure landmark ``j`` from point ``k`` of a walk."""
    h = float(steps.heading[k])
    d = lm.xy[j] - steps.pos[k]
    c, s = np.cos(h), np.sin(h)
    rel_true = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    sd = noise.sight_pos_sd + noise.sight_pos_sd_per_m * float(np.linalg.norm(d))
    deg = np.pi / 180.0
    rel_phi = float((lm.phi[j] - h + rng.normal(0.0, noise.sight_phi_sd * deg)) % np.pi)
    flipped = int(round((h + rel_phi - lm.phi[j]) / np.pi)) % 2 == 1
    wl, wr = (lm.wr[j], lm.wl[j]) if flipped else (lm.wl[j], lm.wr[j])
    wsd = (
        noise.sight_wall_rel_sd * wl + noise.sight_wall_abs_sd,
        noise.sight_wall_rel_sd * wr + noise.sight_wall_abs_sd,
    )
    return Sighting(
        step=k,
        landmark=j,
        rel=rel_true + rng.normal(0.0, sd, 2),
        rel_sd=sd,
        rel_phi=rel_phi,
        wl=max(0.0, wl + rng.normal(0.0, wsd[0])),
        wr=max(0.0, wr + rng.normal(0.0, wsd[1])),
        wall_sd=wsd,
        compass=h + rng.normal(0.0, noise.compass_sd * deg),
    )


def passes(steps: Steps, xy: np.ndarray, max_range: float) -> list[tuple[int, int]]:
    """``(point, landmark)`` of every closest approach within ``max_range``, in walk order."""
    dist = np.linalg.norm(steps.pos[:, None, :] - xy[None, :, :], axis=2)
    found: list[tuple[int, int]] = []
    for j in range(xy.shape[0]):
        dj = dist[:, j]
        left = np.concatenate([[np.inf], dj[:-1]])
        right = np.concatenate([dj[1:], [np.inf]])
        cand = np.flatnonzero((dj <= left) & (dj < right) & (dj < max_range))
        chosen: list[int] = []
        for k in cand[np.argsort(dj[cand])]:
            if all(abs(int(k) - c) >= MIN_PASS_GAP_STEPS for c in chosen):
                chosen.append(int(k))
        found.extend((k, j) for k in chosen)
    return sorted(found)


def hallway_sightings(
    steps: Steps, lm: TruthLandmarks, rng: np.random.Generator, noise: NoiseModel
) -> list[Sighting]:
    """Sightings of every landmark a hallway walk passes close by."""
    return [
        sight(steps, k, j, lm, rng, noise) for k, j in passes(steps, lm.xy, noise.sight_range_m)
    ]


def room_sightings(
    steps: Steps, door: int, lm: TruthLandmarks, rng: np.random.Generator, noise: NoiseModel
) -> list[Sighting]:
    """A room walk sees its door where it starts and again where it ends."""
    return [sight(steps, 0, door, lm, rng, noise), sight(steps, steps.n, door, lm, rng, noise)]
