"""Export the current map as DXF, a PNG plan or occupancy map, or an SVG plan.

One drawing walk (:mod:`floored.export.drawing`) feeds one backend per format
(ARCHITECTURE.md point 7): :mod:`~floored.export.dxf_backend` (ezdxf),
:mod:`~floored.export.qt_backend` (QPainter, for the PNG and SVG plan; the only module
that imports Qt, and only when such a file is asked for) and
:mod:`~floored.export.occupancy` (OpenCV). GeoJSON is :mod:`floored.io.geojson`'s, and
the GeoPackage (:mod:`~floored.export.gpkg`, GDAL through pyogrio) carries its layers.
The indoor maps, IMDF (:mod:`~floored.export.imdf`) and OSM Simple Indoor Tagging
(:mod:`~floored.export.osm`), are written from the plan's rooms, hallways and doors
(:mod:`~floored.export.indoor`), not drawn.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

from floored import formats
from floored.errors import InputError, OutputError
from floored.export import verify
from floored.export.drawing import CadOptions, Scene, build_scene, render
from floored.export.files import write_all
from floored.export.sheet import parse_scale
from floored.export.walls import check_thickness
from floored.model import Document

FORMATS: tuple[str, ...] = formats.DOCUMENT_EXPORTS
"""The formats :func:`export_document` writes: every one of :mod:`floored.formats`
but GeoJSON (:func:`floored.io.geojson.export_geojson`)."""
STYLES: dict[str, tuple[str, ...]] = {fmt: formats.STYLES[fmt] for fmt in FORMATS}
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
    wall_thickness: float = 0.15,
    scale: str | int | None = None,
) -> list[Path]:
    """Export ``doc``'s current map to ``path`` as ``to`` (dxf, png, svg, or the indoor
    maps imdf and osm, which need the document's georef); return the files written.

    ``style`` is ``"plan"`` (presentation plan) or, for png, ``"occupancy"``: a trinary
    occupancy map with a world file (``.pgw``) and a ROS map_server ``.yaml`` beside it,
    written all together or not at all. ``resolution`` is metres per pixel and
    ``margin`` metres around the map (rasters only); ``robot_radius`` (occupancy only)
    inflates the occupied cells by that many metres. ``wall_thickness`` (metres, dxf) and
    ``scale`` (``"1:N"``, dxf; None: the finest standard scale that fits) shape the CAD
    drawing; ``gpkg`` writes a GeoPackage (:mod:`floored.export.gpkg`). Raises InputError for an unknown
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
    # dxf: walls ``wall_thickness`` metres thick, plotted at ``scale`` ("1:N"; None: the
    # finest standard scale that fits); checked for every format, so a typo never passes.
    cad = CadOptions(check_thickness(wall_thickness), parse_scale(scale))
    target = Path(path)
    if fmt == "gpkg":  # GIS layers, not drawn (floored.export.gpkg)
        from floored.export.gpkg import export_gpkg

        return export_gpkg(doc, target)
    if fmt in ("imdf", "osm"):  # indoor maps, georeferenced; no drawing walk
        from floored.export.imdf import export_imdf
        from floored.export.osm import export_osm

        return (export_imdf if fmt == "imdf" else export_osm)(doc, target)
    if fmt == "dxf":
        scene = build_scene(doc, cad=cad)
        return _write_checked({target: _dxf_bytes(scene)}, {target: verify.check_dxf})
    scene = build_scene(doc)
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
