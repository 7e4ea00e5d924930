"""Export the current map as DXF, a PNG plan or occupancy map, or an SVG plan.

One drawing walk (:mod:`floored.export.drawing`) feeds one backend per format
(ARCHITECTURE.md point 7): :mod:`~floored.export.dxf_backend` (ezdxf),
:mod:`~floored.export.qt_backend` (QPainter, for the PNG and SVG plan; the only module
that imports Qt, and only when such a file is asked for) and
:mod:`~floored.export.occupancy` (OpenCV). GeoJSON is :mod:`floored.io.geojson`'s.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

from floored.errors import InputError, OutputError
from floored.export import verify
from floored.export.drawing import Scene, build_scene, render
from floored.export.files import write_all
from floored.model import Document

FORMATS = ("dxf", "png", "svg")
STYLES = {"dxf": ("plan",), "png": ("plan", "occupancy"), "svg": ("plan",)}
"""The styles each format can be drawn in."""

__all__ = ["FORMATS", "STYLES", "export_document"]


def export_document(
    doc: Document,
    to: str,
    path: str | os.PathLike[str],
    *,
    style: str = "plan",
    resolution: float = 0.05,
    margin: float = 2.0,
    robot_radius: float = 0.0,
) -> list[Path]:
    """Export ``doc``'s current map to ``path`` as ``to`` (dxf, png or svg); return the
    files written.

    ``style`` is ``"plan"`` (presentation plan) or, for png, ``"occupancy"``: a trinary
    occupancy map with a world file (``.pgw``) and a ROS map_server ``.yaml`` beside it,
    written all together or not at all. ``resolution`` is metres per pixel and
    ``margin`` metres around the map (rasters only); ``robot_radius`` (occupancy only)
    inflates the occupied cells by that many metres. Raises InputError for an unknown
    format or style, a bad resolution, margin or robot radius, a raster too large, or an
    unwritable path; a failed export leaves no file behind.
    """
    fmt = str(to).lower()
    if fmt not in FORMATS:
        raise InputError(f"unknown export format {to!r}: use one of {', '.join(FORMATS)}")
    if style not in STYLES[fmt]:
        raise InputError(f"unknown style {style!r} for {fmt}: use {' or '.join(STYLES[fmt])}")
    _check_number("resolution", resolution, positive=True)
    _check_number("margin", margin, positive=False)
    _check_number("robot_radius", robot_radius, positive=False)
    if robot_radius and style != "occupancy":
        raise InputError("robot_radius is for the occupancy map only (style occupancy)")
    target = Path(path)
    scene = build_scene(doc)
    if fmt == "dxf":
        return _write_checked({target: _dxf_bytes(scene)}, {target: verify.check_dxf})
    if fmt == "png" and style == "occupancy":
        return _write_occupancy(doc, scene, target, resolution, margin, robot_radius)
    from floored.export import qt_backend  # Qt only now, when a plan is drawn

    if fmt == "png":
        data = qt_backend.render_plan_png(scene, resolution, margin)
        return _write_checked({target: data}, {target: verify.check_png})
    data = qt_backend.render_plan_svg(scene, resolution, margin)
    return _write_checked({target: data}, {target: verify.check_svg})


def _write_checked(
    files: dict[Path, bytes], checks: dict[Path, Callable[[bytes], None]]
) -> list[Path]:
    """Read every file back with its check, then write them all (or none); a check that
    fails raises OutputError naming the file, before anything is written."""
    for path, data in files.items():
        try:
            checks[path](data)
        except OutputError as exc:
            exc.file = str(path)
            raise
    return write_all(files)


def _check_number(name: str, value: object, *, positive: bool) -> None:
    ok = isinstance(value, int | float) and not isinstance(value, bool)
    ok = ok and math.isfinite(value) and (value > 0 if positive else value >= 0)  # type: ignore[arg-type]
    if not ok:
        need = "a positive number" if positive else "a number >= 0"
        raise InputError(f"{name} must be {need} of metres{' per pixel' * positive}, not {value!r}")


def _dxf_bytes(scene: Scene) -> bytes:
    from floored.export.dxf_backend import DxfBackend  # ezdxf loads only when needed

    backend = DxfBackend()
    render(scene, backend)
    return backend.to_bytes()


def _write_occupancy(
    doc: Document, scene: Scene, target: Path, resolution: float, margin: float, radius: float
) -> list[Path]:
    from floored.export.occupancy import render_occupancy, room_doors

    if target.suffix.lower() in (".pgw", ".yaml"):
        raise InputError(
            "the occupancy map's path names its PNG; the .pgw and .yaml go beside it",
            file=str(target),
        )
    files = render_occupancy(
        scene, target.name, resolution, margin, doors_of=room_doors(doc), robot_radius=radius
    )
    pgw, yaml = target.with_suffix(".pgw"), target.with_suffix(".yaml")
    return _write_checked(
        {target: files.png, pgw: files.pgw, yaml: files.yaml},
        {
            target: verify.check_png,
            pgw: lambda data: verify.check_ascii_lines(data, "world file"),
            yaml: lambda data: verify.check_ascii_lines(data, "map YAML"),
        },
    )
