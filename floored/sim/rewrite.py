"""The same simulated floor written the way another generator might write it.

A document says nothing about how its numbers were chosen: another generator, or a
survey in site coordinates, may give the same floor turned by any angle, kilometres
from the origin, and its walks written at every step, at 10 Hz or every few metres.
None of that should change the plan beyond rounding. These rewrites of a document
(the FORMAT.md dictionary, truth included) let the tests and ``bench/robustness.py``
check that.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from floored.model.samples import normalise_phi


def turned(raw: dict[str, Any], degrees: float, shift: tuple[float, float]) -> dict[str, Any]:
    """The document turned by ``degrees`` counter-clockwise about the origin, then
    moved by ``shift`` metres: samples (their wall orientations with them), walks and
    the truth. A raw input: ValueError for a document with a plan, which it would leave
    behind."""
    if raw.get("map") is not None:
        raise ValueError("turned() rewrites a raw input, and this document has a map")
    out = copy.deepcopy(raw)
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)

    def move(x: Any, y: Any) -> tuple[list[float], list[float]]:
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return (c * x - s * y + shift[0]).tolist(), (s * x + c * y + shift[1]).tolist()

    def move_points(points: list) -> list:
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        xs, ys = move(p[:, 0], p[:, 1])
        return [list(q) for q in zip(xs, ys, strict=True)]

    for lm in out["landmarks"]:
        sm = lm["samples"]
        sm["x"], sm["y"] = move(sm["x"], sm["y"])
        sm["phi"] = (np.asarray(sm["phi"], dtype=float) + a).tolist()
    for t in out["traces"]:
        t["points"] = move_points(t["points"])
    truth = out.get("truth")
    if truth:
        for lm in truth.get("landmarks", []):
            (lm["x"],), (lm["y"],) = move([lm["x"]], [lm["y"]])
            lm["phi"] = float(normalise_phi(lm["phi"] + a))
        for kind in ("hallways", "rooms"):
            for item in truth.get(kind, []):
                item["polygon"] = move_points(item["polygon"])
    return out


def densified(raw: dict[str, Any], k: int) -> dict[str, Any]:
    """Every walk with ``k - 1`` points put evenly between each two of its points (a
    phone writing ``k`` times as often)."""
    out = copy.deepcopy(raw)
    if k <= 1:
        return out
    f = np.linspace(0.0, 1.0, k, endpoint=False)
    for t in out["traces"]:
        p = np.asarray(t["points"], dtype=float).reshape(-1, 2)
        if len(p) < 2:
            continue
        between = p[:-1, None, :] * (1 - f)[None, :, None] + p[1:, None, :] * f[None, :, None]
        t["points"] = np.vstack([between.reshape(-1, 2), p[-1:]]).tolist()
    return out


def thinned(raw: dict[str, Any], k: int) -> dict[str, Any]:
    """Every walk with only every ``k``-th point kept, its last point too (a phone
    writing every few metres)."""
    out = copy.deepcopy(raw)
    if k <= 1:
        return out
    for t in out["traces"]:
        p = t["points"]
        kept = list(range(0, len(p), k))
        if kept[-1] != len(p) - 1:
            kept.append(len(p) - 1)
        t["points"] = [p[i] for i in kept]
    return out


def repeated(raw: dict[str, Any], k: int) -> dict[str, Any]:
    """Every walk with each point written ``k`` times (a phone writing at a fixed rate
    while its owner stands still)."""
    out = copy.deepcopy(raw)
    if k <= 1:
        return out
    for t in out["traces"]:
        t["points"] = [list(q) for q in t["points"] for _ in range(k)]
    return out
