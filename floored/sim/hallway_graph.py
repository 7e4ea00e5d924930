"""The walkable graph of a floor's hallways: centrelines joined at junctions.

Each hallway contributes its centreline (the long axis of its minimum rotated rectangle);
nodes are hallway ends and junctions, edges the centreline pieces between them, plus
short connectors where two touching hallways' centrelines do not meet (a jog between
parallel hallways).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from floored.sim.geometry import Rect, clip_convex, line_intersection, rects_touch

#: Walkers turn around this far before a hallway's end wall.
END_INSET_M = 0.8
#: A hallway end this close (along the centreline) to a junction is not a node of its own.
END_MERGE_M = 1.5
#: Nodes on one hallway closer than this are merged.
NODE_MERGE_M = 0.3


@dataclass
class HallwayGraph:
    """Nodes (positions) and undirected edges ``(a, b, length)`` of the hallway network."""

    nodes: list[np.ndarray] = field(default_factory=list)
    edges: list[tuple[int, int, float]] = field(default_factory=list)
    alias: dict[int, int] = field(default_factory=dict)

    def find(self, n: int) -> int:
        """The node that ``n`` was merged into (itself when never merged)."""
        while n in self.alias:
            n = self.alias[n]
        return n

    def add_node(self, p: np.ndarray) -> int:
        """Append a node and return its index."""
        self.nodes.append(np.asarray(p, dtype=float))
        return len(self.nodes) - 1

    def adjacency(self) -> list[list[tuple[int, int]]]:
        """For each node, its ``(edge index, neighbour)`` pairs."""
        adj: list[list[tuple[int, int]]] = [[] for _ in self.nodes]
        for k, (a, b, _) in enumerate(self.edges):
            adj[a].append((k, b))
            adj[b].append((k, a))
        return adj


def _param(r: Rect, p: np.ndarray) -> float:
    """Position of ``p`` along a rectangle's centreline, clamped to the walkable range."""
    t = float((p - r.center) @ r.u)
    lim = max(r.half_len - END_INSET_M, 0.0)
    return float(np.clip(t, -lim, lim))


def build_graph(rects: list[Rect]) -> HallwayGraph:
    """Build the hallway graph from hallway rectangles."""
    g = HallwayGraph()
    on: list[list[tuple[float, int]]] = [[] for _ in rects]  # (param, node) per hallway
    connectors: list[tuple[int, int]] = []
    for i, ri in enumerate(rects):
        for j in range(i + 1, len(rects)):
            rj = rects[j]
            if not rects_touch(ri, rj):
                continue
            x = line_intersection(ri.center, ri.u, rj.center, rj.u)
            if x is not None and (
                ri.contains(x, rj.half_wid + 0.1) and rj.contains(x, ri.half_wid + 0.1)
            ):
                ti, tj = _param(ri, x), _param(rj, x)
                pi, pj = ri.center + ti * ri.u, rj.center + tj * rj.u
                if np.linalg.norm(pi - pj) < 0.5:
                    n = g.add_node((pi + pj) / 2)
                    on[i].append((ti, n))
                    on[j].append((tj, n))
                    continue
            # Centrelines miss each other: meet at the overlap's centre with a connector.
            ov = clip_convex(ri.grown(0.01).corners(), rj.grown(0.01).corners())
            c = ov.mean(axis=0) if len(ov) else (ri.center + rj.center) / 2
            ti, tj = _param(ri, c), _param(rj, c)
            ni = g.add_node(ri.center + ti * ri.u)
            nj = g.add_node(rj.center + tj * rj.u)
            on[i].append((ti, ni))
            on[j].append((tj, nj))
            connectors.append((ni, nj))
    for i, r in enumerate(rects):
        _add_ends(g, rects, i, r, on[i])
        _chain(g, on[i])
    for a, b in connectors:
        g.edges.append((a, b, float(np.linalg.norm(g.nodes[a] - g.nodes[b]))))
    g.edges = [(g.find(a), g.find(b), w) for a, b, w in g.edges]
    g.edges = [(a, b, w) for a, b, w in g.edges if a != b]
    return g


def _add_ends(
    g: HallwayGraph, rects: list[Rect], i: int, r: Rect, nodes: list[tuple[float, int]]
) -> None:
    """Add a hallway's two end nodes unless a junction or another hallway is already there."""
    lim = max(r.half_len - END_INSET_M, 0.0)
    for t in (-lim, lim) if lim > 0 else (0.0,):
        if any(abs(t - s) < END_MERGE_M for s, _ in nodes):
            continue
        p = r.center + t * r.u
        if any(k != i and bool(o.contains(p)) for k, o in enumerate(rects)):
            continue
        nodes.append((t, g.add_node(p)))


def _chain(g: HallwayGraph, nodes: list[tuple[float, int]]) -> None:
    """Join a hallway's nodes in centreline order, merging near-coincident ones."""
    nodes.sort()
    prev: tuple[float, int] | None = None
    for t, n in nodes:
        if prev is not None:
            if t - prev[0] < NODE_MERGE_M:
                _merge(g, keep=prev[1], drop=n)
                continue
            g.edges.append((prev[1], n, t - prev[0]))
        prev = (t, n)


def _merge(g: HallwayGraph, keep: int, drop: int) -> None:
    """Record that node ``drop`` is the same place as ``keep``; edges are remapped at the end."""
    keep, drop = g.find(keep), g.find(drop)
    if keep != drop:
        g.alias[drop] = keep
