"""Collinear wall segments (paper section IV-A-1 and 2): landmarks grouped into walls,
each wall fitted by majority voting over all the samples of its landmarks.

Grouping follows the paper: DBSCAN on the highest-weight sample's orientation, then,
within each orientation group, DBSCAN on the perpendicular offset d (eq. 2). Two choices
where the paper is silent, both written down because they change results:

- Side. Before clustering offsets, landmarks are split by the side of the hallway they
  face: the side of the wall on which the nearest hallway trace runs. The two walls of
  one hallway are then never merged, however narrow the hallway and rough the offsets,
  and walls of different parallel hallways are still told apart by d.
- Gaps. A group is split where consecutive landmarks along the wall lie more than
  ``max_gap`` apart: collinear walls of separate wings are not one wall.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString

from floored.model import Document, Landmark
from floored.structure.clustering import cluster_offsets, cluster_orientations, split_by_gaps
from floored.structure.lines import Line, along, angle_diff_pi, circular_mean_pi, normal, offsets
from floored.structure.voting import Vote, vote_line, vote_parallel


@dataclass
class WallFit:
    """One fitted wall: its line, landmarks, the side its hallway is on, and its extent."""

    id: str
    line: Line
    landmarks: list[str]
    side: int
    """+1: the hallway lies on the side of the line's normal; -1: opposite; 0: unknown."""
    s0: float
    s1: float
    vote: Vote
    samples: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = field(repr=False, default=None)
    """All samples of the wall's landmarks (x, y, phi, weight), for later joint votes."""


@dataclass
class WallParams:
    """The walls cue's clustering and voting parameters (see the cue for their help)."""

    orientation_eps_deg: float = 10.0
    offset_eps_m: float = 1.2
    max_gap_m: float = 25.0
    side_range_m: float = 6.0
    vote_window_deg: float = 8.0
    vote_spread_deg: float = 2.0
    vote_bin_deg: float = 0.1
    vote_bin_m: float = 0.05

    def vote_parallel(self, groups: list[tuple[np.ndarray, ...]], phi0: float) -> list[Vote]:
        """One joint vote for parallel walls (see :func:`vote_parallel`), with these
        parameters."""
        return vote_parallel(
            groups,
            phi0,
            window_deg=self.vote_window_deg,
            spread_deg=self.vote_spread_deg,
            bin_deg=self.vote_bin_deg,
            bin_m=self.vote_bin_m,
        )

    def vote(self, samples: tuple[np.ndarray, ...], phi0: float) -> Vote:
        """Majority vote for the line of ``samples`` (x, y, phi, weight) near ``phi0``."""
        return vote_line(
            *samples,
            phi0,
            window_deg=self.vote_window_deg,
            spread_deg=self.vote_spread_deg,
            bin_deg=self.vote_bin_deg,
            bin_m=self.vote_bin_m,
        )


def hallway_lines(doc: Document) -> shapely.Geometry | None:
    """All hallway traces as one multi-line (None without hallway traces)."""
    lines = [LineString(t.points) for t in doc.traces if t.kind == "hallway"]
    return shapely.union_all(lines) if lines else None


def facing_sides(
    xy: np.ndarray, phi: float, traces: shapely.Geometry | None, reach: float
) -> np.ndarray:
    """For each landmark, the side of its wall (sign along the normal) where the nearest
    hallway trace runs; 0 when no trace is within ``reach``."""
    if traces is None or len(xy) == 0:
        return np.zeros(len(xy), dtype=int)
    points = shapely.points(xy)
    nearest = shapely.shortest_line(points, traces)
    coords = shapely.get_coordinates(nearest).reshape(-1, 2, 2)
    delta = coords[:, 1, :] - coords[:, 0, :]
    dist = np.hypot(delta[:, 0], delta[:, 1])
    side = np.sign(delta @ normal(phi)).astype(int)
    side[dist > reach] = 0
    side[dist < 1e-6] = 0
    return side


def landmark_extent(lm: Landmark, line: Line) -> tuple[float, float, float]:
    """Where a landmark's wall segment starts, where the landmark is, and where the
    segment ends, along ``line``: each sample's segment p - wl u .. p + wr u is projected
    onto the line, and the weighted medians of its two ends are taken (samples whose
    orientation wrapped near 0 and pi point u opposite ways, so ends are compared as
    points, not as lengths)."""
    s = lm.samples
    u = np.column_stack([np.cos(s.phi), np.sin(s.phi)])
    p = np.column_stack([s.x, s.y])
    ends = np.stack(
        [along(*(p - s.wl[:, None] * u).T, line.phi), along(*(p + s.wr[:, None] * u).T, line.phi)]
    )
    lo, hi = ends.min(axis=0), ends.max(axis=0)
    centre = float(np.average(along(s.x, s.y, line.phi), weights=s.weight))
    return _weighted_median(lo, s.weight), centre, _weighted_median(hi, s.weight)


def _weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    order = np.argsort(values)
    cum = np.cumsum(weights[order])
    return float(values[order][np.searchsorted(cum, 0.5 * cum[-1])])


def wall_extent(lms: list[Landmark], line: Line) -> tuple[float, float]:
    """The stretch of a wall: from the landmarks' agreed wall ends (the median over
    landmarks of where each says the wall starts and ends: one landmark's bad wall
    length cannot stretch the wall) and covering every landmark."""
    e = np.array([landmark_extent(lm, line) for lm in lms])
    return (
        float(min(np.median(e[:, 0]), e[:, 1].min())),
        float(max(np.median(e[:, 2]), e[:, 1].max())),
    )


def sharpest_orientation(
    xy: np.ndarray, phi0: float, window_deg: float, bin_m: float = 0.25, step_deg: float = 0.1
) -> float:
    """The orientation near ``phi0`` at which the landmarks' offsets bunch up most.

    The mean of single noisy orientations is a poor reference for offsets: a degree off
    moves the offset of a landmark 60 m away by a metre. Parallel walls all look sharpest
    (their landmarks' offsets fall into the fewest bins) when seen along their true
    orientation, as in projection-profile skew detection; the sharpness is the sum of
    squared bin counts of the offset histogram, measured about the group's centroid.
    """
    if len(xy) < 3:
        return phi0
    centred = xy - xy.mean(axis=0)
    best_phi, best_score = phi0, -1.0
    for delta in np.arange(-window_deg, window_deg + 1e-9, step_deg):
        phi = phi0 + np.radians(delta)
        d = offsets(centred[:, 0], centred[:, 1], phi)
        # Two half-shifted histograms, so a bin edge does not split a tight bunch.
        score = 0.0
        for shift in (0.0, 0.5):
            counts = np.bincount(np.floor(d / bin_m + shift - d.min() / bin_m).astype(int))
            score += float(np.sum(counts.astype(float) ** 2))
        if score > best_score + 1e-9:
            best_phi, best_score = phi, score
    return float(np.mod(best_phi, np.pi))


def group_landmarks(doc: Document, params: WallParams) -> list[list[int]]:
    """Indices of the landmarks of each wall."""
    lms = doc.landmarks
    if not lms:
        return []
    best = np.array([lm.samples.best()[:3] for lm in lms])
    traces = hallway_lines(doc)
    groups: list[list[int]] = []
    orientation_labels = cluster_orientations(best[:, 2], params.orientation_eps_deg)
    for label in np.unique(orientation_labels):
        members = np.flatnonzero(orientation_labels == label)
        theta = sharpest_orientation(
            best[members, :2], circular_mean_pi(best[members, 2]), params.vote_window_deg
        )
        sides = facing_sides(best[members, :2], theta, traces, params.side_range_m)
        centre = best[members, :2].mean(axis=0)
        d = offsets(best[members, 0] - centre[0], best[members, 1] - centre[1], theta)
        s = along(best[members, 0], best[members, 1], theta)
        for side in np.unique(sides):
            on_side = np.flatnonzero(sides == side)
            offset_labels = cluster_offsets(d[on_side], params.offset_eps_m)
            for ol in np.unique(offset_labels):
                wall = on_side[offset_labels == ol]
                gap_labels = split_by_gaps(s[wall], params.max_gap_m)
                for gl in np.unique(gap_labels):
                    groups.append(sorted(int(i) for i in members[wall[gap_labels == gl]]))
    return sorted(groups, key=lambda g: g[0])


def _samples(lms: list[Landmark]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """All samples of some landmarks; each landmark's weights sum to one."""
    return (
        np.concatenate([lm.samples.x for lm in lms]),
        np.concatenate([lm.samples.y for lm in lms]),
        np.concatenate([lm.samples.phi for lm in lms]),
        np.concatenate([lm.samples.weight for lm in lms]),
    )


def _fit(
    doc: Document, group: list[int], params: WallParams, traces: shapely.Geometry | None
) -> WallFit:
    lms = [doc.landmarks[i] for i in group]
    samples = _samples(lms)
    phi0 = circular_mean_pi(np.array([lm.samples.best()[2] for lm in lms]))
    vote = params.vote(samples, phi0)
    s0, s1 = wall_extent(lms, vote.line)
    best_xy = np.array([lm.samples.best()[:2] for lm in lms])
    sides = facing_sides(best_xy, vote.line.phi, traces, params.side_range_m)
    side = int(np.sign(sides.sum())) if sides.any() else 0
    return WallFit(
        id="",
        line=vote.line,
        landmarks=[lm.id for lm in lms],
        side=side,
        s0=s0,
        s1=s1,
        vote=vote,
        samples=samples,
    )


def _joins(small: WallFit, big: WallFit, doc: Document, params: WallParams) -> bool:
    """Whether a smaller wall's landmarks lie on a bigger wall: same side, similar
    orientation, every landmark's best sample within the offset radius of the big line,
    and no larger gap along it than the wall may have."""
    if small.side != big.side or small.side == 0:
        return False
    if abs(angle_diff_pi(small.line.phi, big.line.phi)) > np.radians(params.orientation_eps_deg):
        return False
    xy = np.array([doc.landmark(lid).samples.best()[:2] for lid in small.landmarks])
    gap = np.abs(offsets(xy[:, 0], xy[:, 1], big.line.phi) - big.line.d)
    s = along(xy[:, 0], xy[:, 1], big.line.phi)
    return bool(
        gap.max() <= params.offset_eps_m
        and s.min() <= big.s1 + params.max_gap_m
        and s.max() >= big.s0 - params.max_gap_m
    )


def fit_walls(doc: Document, params: WallParams) -> list[WallFit]:
    """Group the landmarks into walls and fit each by majority voting.

    After the paper's two DBSCAN passes, a wall of fewer landmarks whose landmarks lie on
    the fitted line of a wall of more landmarks joins it and the wall is voted again: the
    best samples of landmarks far along a slightly turned wall can fall outside the
    offset radius measured at the group's mean orientation, but not outside the radius
    of the fitted line itself.
    """
    traces = hallway_lines(doc)
    index = {lm.id: i for i, lm in enumerate(doc.landmarks)}
    walls = [_fit(doc, g, params, traces) for g in group_landmarks(doc, params)]
    merged = True
    while merged:
        merged = False
        walls.sort(key=lambda w: -len(w.landmarks))
        for i, small in enumerate(walls):
            for big in walls[:i]:
                if len(big.landmarks) >= len(small.landmarks) and _joins(small, big, doc, params):
                    group = sorted(index[lid] for lid in big.landmarks + small.landmarks)
                    walls = [w for w in walls if w is not small and w is not big]
                    walls.append(_fit(doc, group, params, traces))
                    merged = True
                    break
            if merged:
                break
    walls.sort(key=lambda w: index[w.landmarks[0]])
    for k, w in enumerate(walls, start=1):
        w.id = f"W{k}"
    return walls


def merge_walls(a: WallFit, b: WallFit, params: WallParams) -> WallFit:
    """One wall from two (their samples voted again), e.g. two lone walls along one side
    of a hallway that the offset clustering kept apart."""
    samples = tuple(np.concatenate([a.samples[k], b.samples[k]]) for k in range(4))
    phi0 = circular_mean_pi(
        np.array([a.line.phi, b.line.phi]),
        np.array([len(a.landmarks), len(b.landmarks)], dtype=float),
    )
    vote = params.vote(samples, phi0)
    ends = [along(*w.line.point(t), vote.line.phi) for w in (a, b) for t in (w.s0, w.s1)]
    side = a.side * (1 if np.cos(a.line.phi - vote.line.phi) > 0 else -1)
    return WallFit(
        id=a.id,
        line=vote.line,
        landmarks=sorted(a.landmarks + b.landmarks),
        side=side,
        s0=float(min(ends)),
        s1=float(max(ends)),
        vote=vote,
        samples=samples,
    )  # type: ignore[arg-type]
