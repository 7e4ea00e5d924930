"""A greedy label placer, as QGIS's label engine places labels by priority (no Qt).

Each label comes with its options, largest first (a room's name and area, then its
name alone): the labels are taken in priority order and each gets its first option
whose box overlaps no box placed before it, or is left out. Boxes are screen pixels
relative to the label's anchor, so a zoom only moves the anchors; a spatial hash of
:data:`CELL` pixels keeps the overlap tests local.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

CELL = 64.0
"""Pixels per cell of the spatial hash."""

Box = tuple[float, float, float, float]
"""(left, top, right, bottom), pixels."""


@dataclass(frozen=True)
class Label:
    """One label to place: its anchor (pixels), its priority (higher first) and its
    boxes, one per option, relative to the anchor."""

    anchor: tuple[float, float]
    priority: float
    options: Sequence[Box]


def place(labels: Sequence[Label]) -> list[int | None]:
    """The option each label shows (an index into its options), or None for a label
    left out because every option would overlap a label of higher priority."""
    chosen: list[int | None] = [None] * len(labels)
    grid: dict[tuple[int, int], list[Box]] = {}
    order = sorted(range(len(labels)), key=lambda i: -labels[i].priority)
    for i in order:
        ax, ay = labels[i].anchor
        for k, (left, top, right, bottom) in enumerate(labels[i].options):
            box = (ax + left, ay + top, ax + right, ay + bottom)
            cells = list(_cells(box))
            if any(_overlap(box, other) for c in cells for other in grid.get(c, ())):
                continue
            for c in cells:
                grid.setdefault(c, []).append(box)
            chosen[i] = k
            break
    return chosen


def _cells(box: Box):  # noqa: ANN202 - an iterator of cells
    x0, y0 = math.floor(box[0] / CELL), math.floor(box[1] / CELL)
    x1, y1 = math.floor(box[2] / CELL), math.floor(box[3] / CELL)
    for cx in range(x0, x1 + 1):
        for cy in range(y0, y1 + 1):
            yield (cx, cy)


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
