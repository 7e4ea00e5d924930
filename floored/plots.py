"""Plots of evaluations, drawn with matplotlib's headless Agg backend (no Qt)."""

from __future__ import annotations

import io
import os

import numpy as np

from floored.evaluate import Evaluation
from floored.io.atomic import write_bytes_atomic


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
