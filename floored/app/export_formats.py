"""Every export the editor offers, with its options: the one list the Export menu and the
export dialog are built from, so adding a format is one :class:`ExportFormat` entry.

It mirrors ``floored export``: the same formats (``--to``), the same options with the
same defaults and limits, and the same exporters (:func:`run_export`), so the editor
and the command line never disagree. No Qt here.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from floored.model import Document


@dataclass(frozen=True)
class Option:
    """One export option: ``name`` is export_document's keyword (and, with dashes, the
    command line's ``--name``); ``kind`` is ``number``, ``scale`` or ``georef``."""

    name: str
    label: str
    kind: str
    default: Any
    minimum: float = 0.0
    maximum: float = 0.0
    decimals: int = 2
    step: float = 0.05
    suffix: str = ""
    tip: str = ""


OPTIONS: dict[str, Option] = {
    o.name: o
    for o in (
        Option(
            "resolution",
            "Resolution",
            "number",
            0.05,
            0.005,
            5.0,
            3,
            0.01,
            " m/px",
            "Metres per pixel of the raster",
        ),
        Option("margin", "Margin", "number", 2.0, 0.0, 100.0, 1, 0.5, " m", "Metres round the map"),
        Option(
            "robot_radius",
            "Robot radius",
            "number",
            0.0,
            0.0,
            5.0,
            2,
            0.05,
            " m",
            "Inflate the walls into the free cells by this much, as a costmap does (0: none)",
        ),
        Option(
            "wall_thickness",
            "Wall thickness",
            "number",
            0.15,
            0.01,
            2.0,
            2,
            0.01,
            " m",
            "Walls drawn this thick, with a solid fill and an opening at each door",
        ),
        Option(
            "scale",
            "Scale",
            "scale",
            "auto",
            tip="The plot scale: sizes the sheet and the text (room tags 2.5 mm on paper)",
        ),
        Option(
            "georef",
            "Georeference",
            "georef",
            "",
            tip="LAT,LON,BEARING: where the plan's origin is (WGS 84) and how far its +y axis "
            "is turned clockwise from north; blank: the document's own",
        ),
    )
}
"""Every option any format takes, in the order the dialog shows them."""

SCALE_CHOICES = ("auto", "1:50", "1:100", "1:200", "1:500", "1:1000")
"""The scales the dialog lists; any 1:N may be typed."""


@dataclass(frozen=True)
class ExportFormat:
    """One entry of the Export menu and dialog: ``to`` and ``style`` as ``floored export``
    takes them, the menu's text, the file dialog's filter, the file suffix and the
    options it takes; ``georef_required`` when it cannot be written without one (the
    dialog says so; the exporter refuses)."""

    to: str
    style: str
    text: str
    filter: str
    suffix: str
    options: tuple[str, ...]
    georef_required: bool = False

    @property
    def key(self) -> str:
        """A stable id: ``to``, or ``to-style`` for a style other than plan."""
        return self.to if self.style == "plan" else f"{self.to}-{self.style}"


EXPORT_FORMATS: tuple[ExportFormat, ...] = (
    ExportFormat(
        "dxf",
        "plan",
        "&DXF drawing…",
        "DXF drawings (*.dxf)",
        ".dxf",
        ("scale", "wall_thickness", "georef"),
    ),
    ExportFormat(
        "png",
        "plan",
        "&PNG plan…",
        "PNG images (*.png)",
        ".png",
        ("resolution", "margin", "georef"),
    ),
    ExportFormat(
        "png",
        "occupancy",
        "PNG &occupancy map…",
        "PNG images (*.png)",
        ".png",
        ("resolution", "margin", "robot_radius"),
    ),
    ExportFormat(
        "svg",
        "plan",
        "&SVG plan…",
        "SVG drawings (*.svg)",
        ".svg",
        ("resolution", "margin", "georef"),
    ),
    ExportFormat(
        "geojson", "plan", "&GeoJSON…", "GeoJSON (*.geojson *.json)", ".geojson", ("georef",)
    ),
    ExportFormat("gpkg", "plan", "GeoP&ackage…", "GeoPackage (*.gpkg)", ".gpkg", ("georef",)),
    ExportFormat(
        "imdf", "plan", "&IMDF archive…", "IMDF archives (*.zip)", ".zip", ("georef",), True
    ),
    ExportFormat(
        "osm", "plan", "OS&M indoor…", "OpenStreetMap XML (*.osm)", ".osm", ("georef",), True
    ),
)
"""Every format ``floored export --to`` offers (the occupancy map is png's second style)."""

BY_KEY = {f.key: f for f in EXPORT_FORMATS}


def defaults(fmt: ExportFormat) -> dict[str, Any]:
    """The format's options at their defaults (``floored export``'s)."""
    return {name: OPTIONS[name].default for name in fmt.options}


def clean_options(fmt: ExportFormat, values: Mapping[str, Any] | None) -> dict[str, Any]:
    """``values`` (remembered, perhaps by an older version) reduced to the format's
    options, each of the right type and within its limits, else its default."""
    out = defaults(fmt)
    for name in fmt.options:
        if values is None or name not in values:
            continue
        opt, value = OPTIONS[name], values[name]
        if opt.kind == "number":
            ok = isinstance(value, int | float) and not isinstance(value, bool)
            if ok and math.isfinite(value) and opt.minimum <= value <= opt.maximum:
                out[name] = float(value)
        elif isinstance(value, str):
            out[name] = value
    return out


def run_export(
    doc: Document, fmt: ExportFormat, path: str | Path, options: Mapping[str, Any]
) -> list[Path]:
    """Write ``doc`` as ``fmt`` to ``path`` with ``options``, as ``floored export`` does
    (a georef given overrides the document's for this export only); raises InputError."""
    from floored.io.geojson import parse_georef

    opts = clean_options(fmt, options)
    text = str(opts.pop("georef", "") or "").strip()
    if text:
        doc = copy.copy(doc)  # the editor's document keeps its own georef
        doc.georef = parse_georef(text)
    if "scale" in opts and opts["scale"] == "auto":
        opts["scale"] = None
    if fmt.to == "geojson":
        from floored.io.geojson import export_geojson

        export_geojson(doc, path)
        return [Path(path)]
    from floored.export import export_document

    return export_document(doc, fmt.to, path, style=fmt.style, **opts)
