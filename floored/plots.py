"""Plots of evaluations, drawn with matplotlib's headless Agg backend (no Qt)."""

from __future__ import annotations

import io
import os

import numpy as np

from floored.evaluate import Evaluation
from floored.io.atomic import write_bytes_atomic
from floored.model import FloorMap, Truth


def plot_error_cdfs(
    curves: dict[str, Evaluation], path: str | os.PathLike[str], title: str = ""
) -> None:
    """CDFs of landmark orientation and location errors, one curve per map (paper Fig. 6)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.6), dpi=120, layout="constrained")
    ax_o, ax_l = fig.subplots(1, 2)
    for label, ev in curves.items():
        for ax, values in ((ax_o, ev.orientation_errors), (ax_l, ev.location_errors)):
            v = np.sort(np.asarray(values))
            if len(v):
                ax.step(
                    np.concatenate([[0], v]),
                    np.linspace(0, 1, len(v) + 1),
                    where="post",
                    label=label,
                )
    ax_o.set_xlabel("orientation error (degrees)")
    ax_l.set_xlabel("location error (m)")
    for ax in (ax_o, ax_l):
        ax.set_ylabel("CDF")
        ax.set_ylim(0, 1.02)
        ax.set_xlim(left=0)
        ax.grid(alpha=0.3)
        ax.axhline(0.9, color="grey", lw=0.8, ls=":")
        ax.legend(loc="lower right")
    if title:
        fig.suptitle(title)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    write_bytes_atomic(path, buffer.getvalue())


def plot_map_overlay(
    panels: dict[str, tuple[FloorMap, Truth | None]], path: str | os.PathLike[str], title: str = ""
) -> None:
    """Maps drawn over their truth, one panel each (like the paper's Figs. 7 and 8)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5 * len(panels), 4.6), dpi=110, layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (label, (floor_map, truth)) in zip(axes, panels.items(), strict=True):
        if truth is not None:
            for area in [*truth.hallways, *truth.rooms]:
                ring = np.vstack([area.polygon, area.polygon[:1]])
                ax.fill(ring[:, 0], ring[:, 1], color="0.85", lw=0)
        for h in floor_map.hallways:
            for ring in [h.polygon, *h.holes]:
                r = np.vstack([ring, ring[:1]])
                ax.plot(r[:, 0], r[:, 1], color="tab:blue", lw=0.9)
        for room in floor_map.rooms:
            r = np.vstack([room.polygon, room.polygon[:1]])
            ax.plot(r[:, 0], r[:, 1], color="tab:orange", lw=0.9)
        for w in floor_map.walls:
            ax.plot([w.a[0], w.b[0]], [w.a[1], w.b[1]], color="k", lw=1.4)
        if floor_map.landmarks:
            ax.plot(
                [e.x for e in floor_map.landmarks],
                [e.y for e in floor_map.landmarks],
                "o",
                ms=3,
                color="tab:red",
            )
        if truth is not None and truth.landmarks:
            ax.plot(
                [t.x for t in truth.landmarks],
                [t.y for t in truth.landmarks],
                "x",
                ms=4,
                color="0.3",
            )
        for c in floor_map.corners:
            ax.annotate(f"{c.angle_deg:.0f}°", (c.x, c.y), fontsize=7, color="tab:green")
        ax.set_title(label)
        ax.set_aspect("equal")
        ax.grid(alpha=0.25)
    if title:
        fig.suptitle(title)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    write_bytes_atomic(path, buffer.getvalue())
