"""Size limits checked when a document is loaded, before any command starts its work.

Each limit is far beyond any real floor, so that a document that would make a command
run for hours or exhaust memory (coordinates scaled by a million, a single far point,
millions of samples) is refused in a second with exit status 2 and the limit named.
The command line raises them with ``--max-extent``, ``--max-samples`` and
``--max-trace-points``.

- **Extent**: the width and the height of the box holding every coordinate of the
  document (samples, traces, the map, the truth), and every wall length ``wl``/``wr``
  of a sample, are at most ``max_extent`` metres (default 5 km). The rasters
  (alignment, occupancy map, PNG plan) are sized from the extent.
- **Samples**: the landmarks' samples in all (default 5,000,000: ten times a floor of
  1,000 landmarks x 500 samples).
- **Trace points**: the traces' points in all (default 2,000,000).
- **Coordinates**: no coordinate lies farther than ``MAX_COORDINATE`` from the
  origin (fixed; beyond it float64 keeps less than a millimetre).
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from floored.errors import InputError
from floored.model import Document

MAX_EXTENT_M = 5_000.0
MAX_SAMPLES = 5_000_000
MAX_TRACE_POINTS = 2_000_000
MAX_COORDINATE = 1e9
"""Metres from the origin; at 1e9 m a float64 still resolves 0.2 micrometres."""


@dataclass(frozen=True)
class Limits:
    """The limits a loaded document must keep (see the module docstring)."""

    max_extent: float = MAX_EXTENT_M
    max_samples: int = MAX_SAMPLES
    max_trace_points: int = MAX_TRACE_POINTS


_ACTIVE: contextvars.ContextVar[Limits] = contextvars.ContextVar("floored_limits")


def active_limits() -> Limits:
    """The limits in force: the defaults unless :func:`using_limits` set others."""
    return _ACTIVE.get(Limits())


@contextlib.contextmanager
def using_limits(limits: Limits) -> Iterator[None]:
    """Make ``limits`` the active ones inside the block (the command line's options)."""
    token = _ACTIVE.set(limits)
    try:
        yield
    finally:
        _ACTIVE.reset(token)


def check_limits(doc: Document, limits: Limits | None = None) -> None:
    """Raise InputError when ``doc`` is beyond ``limits`` (default: the active ones)."""
    lim = limits or active_limits()
    n_samples = sum(len(lm.samples) for lm in doc.landmarks)
    if n_samples > lim.max_samples:
        raise InputError(
            f"{n_samples:,} samples in all, beyond the limit of {lim.max_samples:,} "
            "(raise it with --max-samples)",
            where="landmarks",
        )
    n_points = sum(len(t.points) for t in doc.traces)
    if n_points > lim.max_trace_points:
        raise InputError(
            f"{n_points:,} trace points in all, beyond the limit of {lim.max_trace_points:,} "
            "(raise it with --max-trace-points)",
            where="traces",
        )
    for i, lm in enumerate(doc.landmarks):
        for key in ("wl", "wr"):
            values = getattr(lm.samples, key)
            if len(values) and values.max() > lim.max_extent:
                j = int(np.argmax(values))
                raise InputError(
                    f"a wall length of {values[j]:.6g} m, beyond the extent limit of "
                    f"{lim.max_extent:g} m (raise it with --max-extent)",
                    where=f"landmarks[{i}].samples.{key}[{j}]",
                )
    groups = list(_coordinates(doc))
    if not groups:
        return
    for group in groups:
        far = np.abs(group[2]) > MAX_COORDINATE
        if far.any():
            row, col = np.argwhere(far)[0]
            raise InputError(
                f"a coordinate of {group[2][row, col]:.6g} m, farther than "
                f"{MAX_COORDINATE:g} m from the origin",
                where=_at(group, int(row), int(col)),
            )
    lo = np.min([xy.min(axis=0) for _, _, xy in groups], axis=0)
    hi = np.max([xy.max(axis=0) for _, _, xy in groups], axis=0)
    span = hi - lo
    if (span <= lim.max_extent).all():
        return
    axis = int(np.argmax(span))
    centre = float(np.median([np.median(xy[:, axis]) for _, _, xy in groups]))
    group, row = _farthest(groups, axis, centre)
    raise InputError(
        f"the floor spans {span[0]:.6g} x {span[1]:.6g} m, beyond the extent limit of "
        f"{lim.max_extent:g} m (raise it with --max-extent)",
        where=_at(group, row, axis),
    )


Group = tuple[str, str, np.ndarray]
"""(style, JSON path, (N, 2) coordinates); the style says how a row maps to a path."""


def _at(group: Group, row: int, col: int) -> str:
    """The JSON path of coordinate ``col`` (0 x, 1 y) of point ``row`` of a group."""
    style, path, _ = group
    if style == "samples":
        return f"{path}.{'xy'[col]}[{row}]"
    if style == "wall":
        return f"{path}.{'ab'[row]}[{col}]"
    if style == "circle":
        return f"{path}.center[{col}]"
    if style == "items":
        return f"{path}[{row}].{'xy'[col]}"
    return f"{path}[{row}][{col}]"


def _farthest(groups: list[Group], axis: int, centre: float) -> tuple[Group, int]:
    """The group and row of the coordinate on ``axis`` farthest from ``centre``."""
    best: tuple[float, Group, int] = (-1.0, groups[0], 0)
    for group in groups:
        d = np.abs(group[2][:, axis] - centre)
        j = int(np.argmax(d))
        if d[j] > best[0]:
            best = (float(d[j]), group, j)
    return best[1], best[2]


def _coordinates(doc: Document) -> Iterator[Group]:
    """Every coordinate of ``doc``, grouped as they are listed in the file."""
    for i, lm in enumerate(doc.landmarks):
        yield "samples", f"landmarks[{i}].samples", np.column_stack([lm.samples.x, lm.samples.y])
    for i, t in enumerate(doc.traces):
        if len(t.points):
            yield "points", f"traces[{i}].points", _xy(t.points)
    m = doc.map
    if m is not None:
        for i, w in enumerate(m.walls):
            yield "wall", f"map.walls[{i}]", np.array([w.a, w.b], dtype=np.float64)
        for i, h in enumerate(m.hallways):
            yield "points", f"map.hallways[{i}].polygon", _xy(h.polygon)
            for k, hole in enumerate(h.holes):
                yield "points", f"map.hallways[{i}].holes[{k}]", _xy(hole)
        for i, r in enumerate(m.rooms):
            if len(r.polygon):
                yield "points", f"map.rooms[{i}].polygon", _xy(r.polygon)
            if r.circle is not None:
                c = r.circle
                box = [[c.cx - c.r, c.cy - c.r], [c.cx + c.r, c.cy + c.r]]
                yield "circle", f"map.rooms[{i}].circle", np.array(box, dtype=np.float64)
        for key, items in (("landmarks", m.landmarks), ("corners", m.corners)):
            if items:
                xy = np.array([[e.x, e.y] for e in items], dtype=np.float64)
                yield "items", f"map.{key}", xy
    t = doc.truth
    if t is not None:
        if t.landmarks:
            xy = np.array([[e.x, e.y] for e in t.landmarks], dtype=np.float64)
            yield "items", "truth.landmarks", xy
        for key, areas in (("hallways", t.hallways), ("rooms", t.rooms)):
            for i, a in enumerate(areas):
                yield "points", f"truth.{key}[{i}].polygon", _xy(a.polygon)


def _xy(points: np.ndarray) -> np.ndarray:
    return np.asarray(points, dtype=np.float64).reshape(-1, 2)
