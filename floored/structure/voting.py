"""Majority voting for a wall line over all particle samples (paper section IV-A-2).

Every sample of every landmark on a wall votes on a (theta, rho) accumulator; the peak
is the line that the most samples support. Choices where the paper is silent:

- Offsets are measured from the group's centroid, not the world origin, so that a small
  change of orientation does not swing the offset of a wall far from the origin
  (orientation and offset decouple; the line is converted back to world form at the end).
- Each landmark's weights sum to one, so every landmark has an equal say however many
  particles it has, and within a landmark the likelier particles count more.
- ``spread_deg`` = 0 is the paper's vote: a sample votes once, at its own orientation.
  ``spread_deg`` > 0 lets each sample also vote for the lines through its point at nearby
  orientations, weighted by a Gaussian of the angle to its own: a Hough vote for
  collinearity, so that landmarks spread along a wall fix its orientation by their
  positions, over a long baseline, and not only by their noisy individual orientations.
- Bins of :data:`BIN_DEG` and :data:`BIN_M` (0.1 degree, 0.05 m), so the binning does
  not limit accuracy, smoothed by a Gaussian of :data:`SMOOTH_M` and :data:`SMOOTH_DEG`
  (0.75 m, 0.5 degree). The smoothing sets what "agree" means. Particle
  clouds are often tighter than their error (a filter's samples share its biases: in
  the simulated floors one landmark's cloud spans +-0.3 m across its wall while
  landmarks of one wall sit up to a metre apart). With little smoothing the peak sits
  on the single tightest cloud (every landmark has the same total vote, so a
  concentrated one makes the highest spike); smoothed over about the spread between
  the landmarks of one wall, the clouds add up and the peak is where most of them
  agree, a robust (mean-shift) mode. It stays well below the width of a hallway, so
  the two sides of one hallway never blur into one.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from floored.model.samples import normalise_phi
from floored.structure.lines import Line, angle_diff_pi, normal, offsets

SPREAD_DEG = 2.0
"""Each sample also votes for the lines through its point this many degrees (a Gaussian's
sigma) either side of its own orientation: the collinearity vote above."""
BIN_DEG = 0.1
"""Orientation bin of the accumulator, degrees."""
BIN_M = 0.05
"""Offset bin of the accumulator, metres."""
SMOOTH_M = 0.75
"""Smoothing of the accumulator across offsets (metres): what "agree" means, above."""
SMOOTH_DEG = 0.5
"""Smoothing of the accumulator across orientations (degrees)."""
WINDOW_DEG = 8.0
"""The orientation search reaches this far either side of the expected orientation."""


@dataclass
class Vote:
    """The winning line and how many samples support it."""

    line: Line
    support: float
    """Share of the total vote weight within two bins of the peak line."""
    samples: int
    supporting_samples: int


@dataclass
class Accumulator:
    """Votes of one group of samples on a (theta, local offset) grid."""

    acc: np.ndarray  # (n_theta, n_rho), smoothed
    thetas: np.ndarray
    d_max: float
    bin_m: float
    centre: np.ndarray  # the local origin (weighted centroid of the samples)


def accumulate(
    x: np.ndarray,
    y: np.ndarray,
    phi: np.ndarray,
    weight: np.ndarray,
    thetas: np.ndarray,
    *,
    spread_deg: float = SPREAD_DEG,
    bin_deg: float = BIN_DEG,
    bin_m: float = BIN_M,
) -> Accumulator:
    """Cast the votes of a group of samples for the orientations ``thetas``."""
    x, y, phi, w = _capped(*(np.asarray(a, dtype=np.float64) for a in (x, y, phi, weight)))
    cx, cy = float(np.average(x, weights=w)), float(np.average(y, weights=w))
    x, y = x - cx, y - cy
    delta = angle_diff_pi(phi[None, :], thetas[:, None])  # (n_theta, n)
    if spread_deg > 0:
        g = np.exp(-0.5 * (delta / np.radians(spread_deg)) ** 2)
    else:
        nearest = np.argmin(np.abs(delta), axis=0)
        g = np.zeros_like(delta)
        inside = np.abs(delta[nearest, np.arange(len(phi))]) <= np.radians(bin_deg)
        g[nearest[inside], np.arange(len(phi))[inside]] = 1.0
    votes = g * w[None, :]
    d = offsets(x[None, :], y[None, :], thetas[:, None])  # (n_theta, n)
    d_max = float(np.max(np.abs(d[votes > 1e-6]))) if (votes > 1e-6).any() else 1.0
    n_rho = int(np.ceil(2 * d_max / bin_m)) + 3
    rho_index = np.clip(np.round((d + d_max) / bin_m).astype(int) + 1, 0, n_rho - 1)
    flat = (np.arange(len(thetas))[:, None] * n_rho + rho_index).ravel()
    acc = np.bincount(flat, weights=votes.ravel(), minlength=len(thetas) * n_rho)
    acc = acc.reshape(len(thetas), n_rho)
    step_deg = float(np.degrees(thetas[1] - thetas[0])) if len(thetas) > 1 else bin_deg
    if SMOOTH_M > 0 or SMOOTH_DEG > 0:
        acc = cv2.GaussianBlur(
            acc,
            (0, 0),
            sigmaX=max(SMOOTH_M / bin_m, 0.3),
            sigmaY=max(SMOOTH_DEG / step_deg, 0.3),
            borderType=cv2.BORDER_CONSTANT,
        )
    return Accumulator(acc, thetas, d_max, bin_m, np.array([cx, cy]))


MAX_VOTERS = 20_000
"""Samples of one vote at most: a larger group is resampled by weight (deterministically),
which keeps the vote's density and bounds the time on floors of thousands of landmarks."""


def _capped(
    x: np.ndarray, y: np.ndarray, phi: np.ndarray, w: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    if len(x) <= MAX_VOTERS:
        return x, y, phi, w
    keep = np.random.default_rng(0).choice(len(x), MAX_VOTERS, replace=False, p=w / w.sum())
    return x[keep], y[keep], phi[keep], np.full(MAX_VOTERS, w.sum() / MAX_VOTERS)


COARSE_STEPS = 5
"""The orientation search first steps 5 bins at a time, then refines +-5 bins around the
best: the same peak for a smooth accumulator, at a fraction of the rows."""


def theta_grid(phi0: float, window_deg: float, bin_deg: float) -> np.ndarray:
    """Orientations ``phi0`` +- ``window_deg`` every ``bin_deg``."""
    n_theta = int(round(2 * window_deg / bin_deg)) + 1
    return phi0 + np.radians(np.linspace(-window_deg, window_deg, n_theta))


def _line_at(a: Accumulator, i: float, j: float) -> Line:
    """The world line of accumulator cell (i, j), fractional."""
    theta = float(np.interp(i, np.arange(len(a.thetas)), a.thetas))
    rho_local = (j - 1) * a.bin_m - a.d_max
    # The line through q = centroid + rho_local * n(theta). Expressing it from a point
    # keeps it right when theta wraps into [0, pi) (the normal flips).
    q = a.centre + rho_local * normal(theta)
    wrapped = float(normalise_phi(theta))
    return Line(phi=wrapped, d=float(offsets(q[0], q[1], wrapped)))


def _support(
    x,
    y,
    phi,
    w,
    line: Line,
    bin_deg: float,
    spread_deg: float,  # noqa: ANN001
    bin_m: float,
) -> tuple[float, int]:
    near = (np.abs(angle_diff_pi(phi, line.phi)) <= np.radians(2 * max(bin_deg, spread_deg))) & (
        np.abs(offsets(x, y, line.phi) - line.d) <= 4 * bin_m + 0.1
    )
    return float(w[near].sum() / w.sum()), int(near.sum())


def vote_line(
    x: np.ndarray,
    y: np.ndarray,
    phi: np.ndarray,
    weight: np.ndarray,
    phi0: float,
    *,
    window_deg: float = WINDOW_DEG,
    spread_deg: float = SPREAD_DEG,
    bin_deg: float = BIN_DEG,
    bin_m: float = BIN_M,
) -> Vote:
    """Vote for the wall line of a group of samples whose orientations are near ``phi0``
    (the one-wall case of :func:`vote_parallel`)."""
    return vote_parallel(
        [(x, y, phi, weight)],
        phi0,
        window_deg=window_deg,
        spread_deg=spread_deg,
        bin_deg=bin_deg,
        bin_m=bin_m,
    )[0]


def vote_parallel(
    groups: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
    phi0: float,
    *,
    window_deg: float = WINDOW_DEG,
    spread_deg: float = SPREAD_DEG,
    bin_deg: float = BIN_DEG,
    bin_m: float = BIN_M,
) -> list[Vote]:
    """One vote for several parallel walls (the two sides of a hallway): the orientation
    is the one where the walls' best lines together gather the most votes, and each wall
    then takes its best offset at that orientation. Parallelism is imposed in the vote
    instead of averaging two separately fitted orientations afterwards."""
    coarse = theta_grid(phi0, window_deg, bin_deg * COARSE_STEPS)
    score = _parallel_score(groups, coarse, spread_deg, bin_deg, bin_m)[0]
    thetas = theta_grid(float(coarse[int(np.argmax(score))]), bin_deg * COARSE_STEPS, bin_deg)
    score, accs = _parallel_score(groups, thetas, spread_deg, bin_deg, bin_m)
    i = int(np.argmax(score))
    di = _subbin(np.asarray(score)[:, None].repeat(3, axis=1), i, 1)[0]
    votes = []
    for a, (x, y, phi, w) in zip(accs, groups, strict=True):
        j = int(np.argmax(a.acc[i]))
        dj = _subbin(a.acc, i, j)[1]
        line = _line_at(a, i + di, j + dj)
        support, n = _support(
            x, y, phi, np.asarray(w, dtype=float), line, bin_deg, spread_deg, bin_m
        )
        votes.append(Vote(line=line, support=support, samples=len(x), supporting_samples=n))
    return votes


def _parallel_score(
    groups: list[tuple[np.ndarray, ...]],
    thetas: np.ndarray,
    spread_deg: float,
    bin_deg: float,
    bin_m: float,
) -> tuple[np.ndarray, list[Accumulator]]:
    """For each orientation, how strongly the walls' best lines there are supported
    together, and the walls' accumulators. Each wall's profile is normalised to its peak
    and weighted by its landmarks (each landmark's weights sum to one, so a wall's total
    vote is its landmark count)."""
    accs = [
        accumulate(
            *g,
            thetas,
            spread_deg=spread_deg,
            bin_deg=bin_deg,
            bin_m=bin_m,
        )
        for g in groups
    ]
    score = sum(
        a.acc.max(axis=1) / max(a.acc.max(), 1e-12) * float(g[3].sum())
        for a, g in zip(accs, groups, strict=True)
    )
    return np.asarray(score), accs


def _subbin(acc: np.ndarray, i: int, j: int) -> tuple[float, float]:
    """Parabolic refinement of a peak position (fractions of a bin in each axis)."""

    def refine(a: float, b: float, c: float) -> float:
        denom = a - 2 * b + c
        return 0.0 if denom >= 0 else float(np.clip(0.5 * (a - c) / denom, -0.5, 0.5))

    di = refine(acc[i - 1, j], acc[i, j], acc[i + 1, j]) if 0 < i < acc.shape[0] - 1 else 0.0
    dj = refine(acc[i, j - 1], acc[i, j], acc[i, j + 1]) if 0 < j < acc.shape[1] - 1 else 0.0
    return di, dj
