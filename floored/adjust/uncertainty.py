"""How sure the solve is of what it drew: standard errors of the hallways, their walls
and the landmarks, from the solve's own Jacobian and the particle samples.

- Hallways and free walls: the Gauss-Newton covariance of their parameters
  (orientation, centreline offset, width; a free wall's orientation and offset), the
  inverse of J^T J over those columns, with J the Jacobian that ``least_squares``
  returns at the solution (already weighted by the robust loss, so a landmark the loss
  set aside adds no certainty). It is the covariance *given the warp*: the floor's
  place and turn as a whole (the gauge) are not in it, being fixed by the least
  movement from the input rather than measured. It says how well a wall is supported
  by its landmarks and walks: what a surveyor needs to know before trusting it.
- A landmark on a solved wall: across the wall, the wall's own standard error at the
  landmark's station; along it, the spread of the landmark's particle samples along the
  wall (the structure says nothing along a wall, the particle filter does). A landmark
  on no wall: the spread of its samples, across and along its own orientation.

Kept in ``plan.extra["adjustment"]["standard_errors"]`` (:func:`standard_errors`), shown
by the editor and summarised by ``floored optimize``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

from floored.adjust.constraints import HALLWAY_SIDES, hallway_wall_id

if TYPE_CHECKING:
    from floored.adjust.solver import Solution
    from floored.model import Document, LandmarkEstimate

RIDGE = 1e-9
"""Added to the diagonal of J^T J so that a parameter no residual touches cannot make the
factorisation fail (its standard error then comes out huge, as it should)."""
CHUNK = 256
"""Columns of the inverse solved for at a time (memory: parameters x CHUNK floats)."""


def covariance_blocks(jac: sparse.spmatrix, blocks: list[np.ndarray]) -> list[np.ndarray]:
    """For each block of column indices of ``jac``, that block of (J_s^T J_s)^-1, where
    J_s is ``jac`` restricted to the columns of all blocks: the parameters' covariance
    given every other unknown (one sparse LU, solved for the blocks' columns only)."""
    if not blocks:
        return []
    cols = np.unique(np.concatenate(blocks))
    where = {int(c): k for k, c in enumerate(cols)}
    js = sparse.csc_matrix(jac)[:, cols]
    a = (js.T @ js).tocsc() + RIDGE * sparse.identity(len(cols), format="csc")
    lu = splu(a)
    local = [np.array([where[int(c)] for c in b], dtype=int) for b in blocks]
    out: list[np.ndarray] = [np.zeros((len(b), len(b))) for b in blocks]
    start = 0
    while start < len(blocks):
        stop, width = start, 0
        while stop < len(blocks) and (width == 0 or width + len(local[stop]) <= CHUNK):
            width += len(local[stop])
            stop += 1
        idx = np.concatenate(local[start:stop])
        rhs = np.zeros((len(cols), len(idx)))
        rhs[idx, np.arange(len(idx))] = 1.0
        x = lu.solve(rhs)
        k = 0
        for b in range(start, stop):
            n = len(local[b])
            out[b] = x[local[b], k : k + n]
            out[b] = 0.5 * (out[b] + out[b].T)
            k += n
        start = stop
    return out


def line_sd(cov: np.ndarray, gradient: np.ndarray) -> float:
    """The standard error of a linear function of parameters with covariance ``cov``."""
    return float(np.sqrt(max(float(gradient @ cov @ gradient), 0.0)))


def sample_spread(x: np.ndarray, y: np.ndarray, w: np.ndarray, phi: float) -> tuple[float, float]:
    """Weighted standard deviations of samples (across, along) a direction ``phi``."""
    w = np.asarray(w, dtype=np.float64)
    total = float(w.sum())
    if total <= 0 or not np.isfinite(total):
        return 0.0, 0.0
    w = w / total
    u = np.array([np.cos(phi), np.sin(phi)])
    n = np.array([-u[1], u[0]])
    p = np.column_stack([x, y])
    p = p - (w[:, None] * p).sum(axis=0)
    along, across = p @ u, p @ n
    return float(np.sqrt((w * across**2).sum())), float(np.sqrt((w * along**2).sum()))


def standard_errors(
    sol: Solution, landmarks: list[LandmarkEstimate], doc: Document
) -> dict[str, dict[str, dict[str, float]]]:
    """The plan's standard errors, rounded for the document: per hallway (by id) its
    centreline's place and its width (m); per hallway wall (by plan wall id) its place
    at the hallway's middle (m); per landmark its place across and along its wall (m).
    Orientations are left out: given the warp, a hallway's turn is held by the gauge
    and by every corner tied to it, so its standard error says nothing about its own
    support (it came out below 0.01 degrees on every simulated floor)."""
    halls: dict[str, dict[str, float]] = {}
    walls: dict[str, dict[str, float]] = {}
    for seg_id in sorted(sol.hallways):
        cov = sol.covariance.get(seg_id)
        if cov is None:
            continue
        halls[seg_id] = {
            "centreline_m": round(line_sd(cov, np.array([0.0, 1.0, 0.0])), 4),
            "width_m": round(line_sd(cov, np.array([0.0, 0.0, 1.0])), 4),
        }
        for side, tag in HALLWAY_SIDES:
            walls[hallway_wall_id(seg_id, tag)] = {
                "across_m": round(line_sd(cov, np.array([0.0, 1.0, 0.5 * side])), 4)
            }
    marks: dict[str, dict[str, float]] = {}
    for e in landmarks:
        lm = doc.landmark(e.id)
        s = lm.samples
        key = sol.wall_of.get(e.id, "")
        wall = sol.walls.get(key)
        across, along = sample_spread(s.x, s.y, s.weight, e.phi)
        xy = np.array([e.x, e.y])
        if wall is not None and wall.segment in sol.covariance:  # a hallway's wall
            h = sol.hallways[wall.segment]
            station = float((xy - h.origin()) @ h.direction())
            g = np.array([-station, 1.0, 0.5 * wall.side])
            across = line_sd(sol.covariance[wall.segment], g)
        elif wall is not None and key in sol.covariance:  # a free wall
            station = float((xy - wall.origin) @ [np.cos(wall.theta), np.sin(wall.theta)])
            across = line_sd(sol.covariance[key], np.array([-station, 1.0]))
        marks[e.id] = {"across_m": round(across, 4), "along_m": round(along, 4)}
    return {"hallways": halls, "walls": walls, "landmarks": marks}
