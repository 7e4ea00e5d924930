"""The embedded deformation graph (Sumner, Schmid and Pauly 2007), in the plane.

Every node ``g_j`` of the hallway network carries a rotation ``a_j`` and a translation
``t_j``. A point bound to nodes j with weights w_j moves to

    p' = sum_j w_j (R(a_j) (p - g_j) + g_j + t_j),

and a direction bound the same way turns by sum_j w_j a_j. Everything attached to the
network (landmarks, traces, doors, rooms) moves with one smooth warp, so nothing walked
is left behind and junctions stay joined.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from floored.adjust.network import Segment

NEAREST = 4
"""Nodes a free point is bound to (Sumner et al. use k + 1 = 5 in 3-D; 4 in the plane
blends across a junction without reaching the hallway beyond the next one)."""


@dataclass
class Binding:
    """Nodes and weights of n points: (n, K) each; weights of a row sum to 1."""

    nodes: np.ndarray
    weights: np.ndarray

    def __len__(self) -> int:
        return len(self.nodes)


def bind_nearest(nodes: np.ndarray, points: np.ndarray, k: int = NEAREST) -> Binding:
    """Bind points to their k nearest nodes, weighted (1 - d / d_max)^2 with d_max the
    distance to the (k+1)-th nearest (Sumner et al.), so the warp is smooth."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(nodes)
    if n == 0:
        raise ValueError("a deformation graph needs at least one node")
    kk = min(k + 1, n)
    dist, idx = cKDTree(nodes).query(points, k=kk)
    dist, idx = dist.reshape(len(points), kk), idx.reshape(len(points), kk)
    if kk == 1:
        return Binding(idx, np.ones_like(dist))
    dmax = dist[:, -1:] + 1e-9
    w = (1.0 - dist[:, :-1] / dmax) ** 2 + 1e-12
    w /= w.sum(axis=1, keepdims=True)
    return Binding(idx[:, :-1], w)


def bind_along(segment: Segment, points: np.ndarray) -> Binding:
    """Bind points to the two nodes of ``segment`` around their station (linear
    weights), so that a landmark on a hallway's wall moves with that hallway and not
    with the one that crosses it nearby."""
    return bind_along_chain(
        segment.nodes, segment.stations, segment.station(np.asarray(points, dtype=np.float64))
    )


def bind_along_chain(nodes: list[int], stations: list[float], s: np.ndarray) -> Binding:
    """Bind points at stations ``s`` along a chain of ``nodes`` at ``stations`` to the
    two nodes around each (linear weights; beyond the ends, to the end node)."""
    s = np.asarray(s, dtype=np.float64).reshape(-1)
    st = np.asarray(stations, dtype=np.float64)
    nodes_a = np.asarray(nodes)
    s = np.clip(s, st[0], st[-1])
    if len(st) == 1:
        return Binding(np.repeat(nodes_a[None, :1], len(s), 0), np.ones((len(s), 1)))
    k = np.clip(np.searchsorted(st, s, side="right") - 1, 0, len(st) - 2)
    f = (s - st[k]) / np.maximum(st[k + 1] - st[k], 1e-9)
    return Binding(np.column_stack([nodes_a[k], nodes_a[k + 1]]), np.column_stack([1.0 - f, f]))


def stack(bindings: list[Binding]) -> Binding:
    """One binding of all rows of several (padded with zero weights)."""
    if not bindings:
        return Binding(np.zeros((0, 1), dtype=int), np.zeros((0, 1)))
    k = max(b.nodes.shape[1] for b in bindings)
    # Filled in place, not padded one binding at a time (np.pad per landmark cost
    # seconds on a 5,000-landmark floor).
    total = sum(len(b.nodes) for b in bindings)
    nodes = np.zeros((total, k), dtype=int)
    weights = np.zeros((total, k))
    start = 0
    for b in bindings:
        end = start + len(b.nodes)
        nodes[start:end, : b.nodes.shape[1]] = b.nodes
        weights[start:end, : b.weights.shape[1]] = b.weights
        start = end
    return Binding(nodes, weights)


def warp_points(
    binding: Binding,
    points: np.ndarray,
    nodes: np.ndarray,
    rotation: np.ndarray,
    translation: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Warped points and the angle each turns by."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    a = rotation[binding.nodes]  # (n, K)
    g = nodes[binding.nodes]  # (n, K, 2)
    t = translation[binding.nodes]
    d = points[:, None, :] - g
    c, s = np.cos(a), np.sin(a)
    rx = c * d[..., 0] - s * d[..., 1]
    ry = s * d[..., 0] + c * d[..., 1]
    moved = np.stack([rx, ry], axis=-1) + g + t
    w = binding.weights[..., None]
    return (w * moved).sum(axis=1), (binding.weights * a).sum(axis=1)
