"""Pedestrian dead reckoning: cut a true path into steps and measure them as a phone would.

The phone counts steps (with a per-walk scale error and per-step noise) and integrates
the gyroscope for heading: a slowly drifting bias, white noise, a scale error and a few
degrees of error at every turn (sometimes much more), plus hand swing, an oscillating
heading error that does not accumulate (paper, section IV-B). The scale error has a part
shared by all walks of a simulation (``gyro_scale``: the phone model), so every walk
under- or over-reads its turns the same way and the map's hallways after turns skew
consistently.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.sim.noise import NoiseModel


@dataclass
class Steps:
    """A walk as steps: the truth and what the phone measured.

    Point k (0..n) is where step k ends (point 0: the start). ``heading[k]`` and
    ``theta[k]`` are the direction of the step that ends at point k (of step 1 at k = 0),
    ``theta`` relative to the walk's unknown initial heading.
    """

    pos: np.ndarray
    heading: np.ndarray
    length: np.ndarray
    theta: np.ndarray
    turn: np.ndarray

    @property
    def n(self) -> int:
        """Number of steps."""
        return len(self.length)


def step_path(
    path: np.ndarray, rng: np.random.Generator, noise: NoiseModel
) -> tuple[np.ndarray, np.ndarray]:
    """True step end points along a polyline, and the true heading at each point."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(arc[-1])
    mean = max(0.3, rng.normal(noise.step_length_m, noise.step_length_user_sd))
    draws = mean + rng.normal(0.0, noise.step_length_step_sd, int(total / mean * 1.5) + 8)
    s = np.cumsum(np.clip(draws, 0.3 * mean, None))
    s = np.concatenate([[0.0], s[s < total - 0.2 * mean], [total]])
    pos = np.stack([np.interp(s, arc, path[:, 0]), np.interp(s, arc, path[:, 1])], axis=1)
    d = np.diff(pos, axis=0)
    h = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return pos, np.concatenate([h[:1], h])


def measure_steps(
    pos: np.ndarray,
    heading: np.ndarray,
    rng: np.random.Generator,
    noise: NoiseModel,
    gyro_scale: float = 0.0,
) -> Steps:
    """Simulate the phone's step lengths and relative headings for a true walk.

    ``gyro_scale``: the shared part of the gyroscope scale error (fraction of each turn).
    """
    n = len(pos) - 1
    true_len = np.linalg.norm(np.diff(pos, axis=0), axis=1)
    scale = 1.0 + rng.normal(0.0, noise.pdr_scale_sd)
    length = np.clip(true_len * scale + rng.normal(0.0, noise.pdr_step_sd, n), 0.05, None)

    h = heading[1:]  # heading of steps 1..n
    dh = np.diff(h)  # true heading change into steps 2..n
    deg = np.pi / 180.0
    # Turn error per 90 degrees of turning, however many steps a corner takes.
    turn_share = np.sqrt(np.abs(dh) / (np.pi / 2)) * (np.abs(dh) > noise.turn_threshold * deg / 2)
    outlier = rng.random(n - 1) < noise.turn_outlier_prob
    turn_sd = np.where(outlier, noise.turn_outlier_sd, noise.turn_error_sd) * deg
    err = (gyro_scale + rng.normal(0.0, noise.gyro_scale_sd)) * dh
    err = err + turn_share * rng.normal(0.0, 1.0, n - 1) * turn_sd
    bias = rng.normal(0.0, noise.gyro_bias_sd * deg) + np.cumsum(
        rng.normal(0.0, noise.gyro_bias_walk_sd * deg, n - 1)
    )
    err = err + bias + rng.normal(0.0, noise.gyro_white_sd * deg, n - 1)
    k = np.arange(n)
    period = rng.uniform(*noise.swing_period_steps)
    swing = noise.swing_amp * deg * np.sin(2 * np.pi * k / period + rng.uniform(0, 2 * np.pi))
    swing = swing + rng.normal(0.0, noise.swing_white_sd * deg, n)
    theta_steps = (h - h[0]) + np.concatenate([[0.0], np.cumsum(err)]) + swing
    theta = np.concatenate([theta_steps[:1], theta_steps])
    measured_turn = np.abs(np.diff(theta_steps)) > noise.turn_threshold * deg
    turn = np.concatenate([[False], measured_turn])
    return Steps(pos=pos, heading=heading, length=length, theta=theta, turn=turn)


def simulate_steps(
    path: np.ndarray, rng: np.random.Generator, noise: NoiseModel, gyro_scale: float = 0.0
) -> Steps:
    """Walk ``path`` and measure it: the PDR record of one user's walk."""
    pos, heading = step_path(path, rng, noise)
    return measure_steps(pos, heading, rng, noise, gyro_scale)
