"""Where a hallway steps sideways: a jog, found in the walks that pass it.

Two straight hallways offset by less than their width (a building's wings meeting a
metre or two out of line) are walked as one band: the network groups their walks into
one segment, the solve holds it straight, and the plan draws one straight hallway over
both, too wide at the step and beside each of them on the way (the simulated office's
south hallway, a 1.5 m jog at x = 60-62 m: about 6 points of its hallway F).

The evidence of a jog is that *every* walk passing it steps across by the same amount
at the same station. Per walk and per candidate station ``c``, the walk's offsets in a
window either side of ``c`` (leaving out the step itself, where people cross over) are
fitted by a line plus a step at ``c`` (least squares, from prefix sums of each walk's
points sorted along, so a hallway costs n log n in its points). A walk turned a little
off the axis has a slope, not a step; a hallway bowed by drift steps by nothing at any
station; one walk placed beside the others steps where it starts or ends, but only
that walk. A jog is the station where at least ``jog_min_walks`` walks cross, their
steps agree within ``jog_agree_m`` and their median is at least ``jog_min_m``.

Choices beyond the paper (it has no jogs): windows of ``jog_window_m`` either side,
``jog_transition_m`` left out either side of the step, candidates every half metre at
least ``jog_min_side_m`` from the segment's ends. Measured on the 30 bench floors (seeds
1-5): the office's jog is found on all five seeds, 1.43-1.58 m (truth 1.5), and nothing
on the 25 other floors. On the robustness sweep's seeds 100-109 at 300 particles it is
found on all 10 offices at the default noise (1.38-1.73 m) and on 7 of 10 with the
phone's errors twice it, and on none of the 100 other floors. Without the slope term (the step between two windows' medians),
walks turned a few degrees on the grids stepped 0.6-1.2 m on three of the 30 floors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CANDIDATE_STEP_M = 0.5
"""Distance between the stations tested for a jog."""
PLATEAU = 0.8
"""Stations whose step is within a fifth of the largest one's see the whole step."""


@dataclass(frozen=True)
class JogParams:
    """How a jog is told from the walks."""

    min_m: float = 0.6
    """The least step across: about a quarter of a hallway's width, beyond the walks'
    own lateral wander over a window."""
    window_m: float = 8.0
    transition_m: float = 1.5
    agree_m: float = 0.4
    min_walks: int = 2
    min_side_m: float = 8.0


@dataclass(frozen=True)
class Jog:
    """A jog at ``station`` along a segment's axis, stepping ``step`` across (positive:
    to the left of the axis) as the station grows; ``walks``: how many walks pass it."""

    station: float
    step: float
    walks: int


def walk_steps(st: np.ndarray, off: np.ndarray, c: np.ndarray, p: JogParams) -> np.ndarray:
    """One walk's step across at each candidate station ``c`` (NaN where the walk has
    fewer than four points in either window): the step of the least-squares fit
    offset = a + b (s - c) + step [s > c] over both windows."""
    order = np.argsort(st, kind="stable")
    s, y = st[order], off[order]

    def prefix(v: np.ndarray) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum(v)])

    sums = [prefix(v) for v in (np.ones_like(s), s, s * s, y, s * y)]

    def window(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, ...]:
        i = np.searchsorted(s, lo, side="left")
        j = np.searchsorted(s, hi, side="right")
        n, s1, s2, y0, y1 = (q[j] - q[i] for q in sums)
        # In x = s - c: sum x, sum x^2, sum x y.
        return n, s1 - c * n, s2 - 2 * c * s1 + c * c * n, y0, y1 - c * y0

    g, w = p.transition_m, p.window_m
    nl, xl, xxl, yl, xyl = window(c - g - w, c - g)
    nr, xr, xxr, yr, xyr = window(c + g, c + g + w)
    out = np.full(len(c), np.nan)
    ok = (nl >= 4) & (nr >= 4)
    if not ok.any():
        return out
    a = np.zeros((int(ok.sum()), 3, 3))
    n, x, xx = (nl + nr)[ok], (xl + xr)[ok], (xxl + xxr)[ok]
    a[:, 0] = np.column_stack([n, x, nr[ok]])
    a[:, 1] = np.column_stack([x, xx, xr[ok]])
    a[:, 2] = np.column_stack([nr[ok], xr[ok], nr[ok]])
    b = np.column_stack([(yl + yr)[ok], (xyl + xyr)[ok], yr[ok]])
    solvable = np.abs(np.linalg.det(a)) > 1e-9 * np.maximum(n, 1.0) ** 3
    steps = np.full(len(a), np.nan)
    if solvable.any():
        steps[solvable] = np.linalg.solve(a[solvable], b[solvable][..., None])[:, 2, 0]
    out[ok] = steps
    return out


def find_jog(
    walks: list[tuple[np.ndarray, np.ndarray]], s0: float, s1: float, p: JogParams
) -> Jog | None:
    """The largest jog along an axis from ``s0`` to ``s1`` (module docstring), or None.
    ``walks``: each walk's (stations, offsets) along the axis."""
    lo, hi = s0 + p.min_side_m, s1 - p.min_side_m
    if hi < lo or len(walks) < p.min_walks:
        return None
    c = np.arange(lo, hi + 1e-9, CANDIDATE_STEP_M)
    steps = np.full((len(walks), len(c)), np.nan)
    for k, (st, off) in enumerate(walks):  # each at the stations it passes only
        i, j = np.searchsorted(c, [st.min() + p.transition_m, st.max() - p.transition_m])
        if j > i:
            steps[k, i:j] = walk_steps(st, off, c[i:j], p)
    crossing = np.isfinite(steps)
    count = crossing.sum(axis=0)
    enough = count >= p.min_walks
    if not enough.any():
        return None
    med = np.full(len(c), np.nan)
    med[enough] = np.nanmedian(steps[:, enough], axis=0)
    spread = np.where(crossing, np.abs(steps - med[None, :]), 0.0).max(axis=0)
    found = enough & (np.abs(med) >= p.min_m) & (spread <= p.agree_m)
    if not found.any():
        return None
    k = int(np.flatnonzero(found)[np.argmax(np.abs(med[found]))])
    # Every station within the left-out transition of the step sees all of it: the jog
    # is the middle of that plateau, not wherever the noise put its largest value.
    plateau = found & (np.abs(med) >= PLATEAU * abs(med[k])) & (np.sign(med) == np.sign(med[k]))
    lo = hi = k
    while lo > 0 and plateau[lo - 1]:
        lo -= 1
    while hi < len(c) - 1 and plateau[hi + 1]:
        hi += 1
    mid = (lo + hi) // 2
    return Jog(float(0.5 * (c[lo] + c[hi])), float(med[mid]), int(count[mid]))
