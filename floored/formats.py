"""The export formats: the one list that ``floored export --to``, ``floored batch --to``
and :func:`floored.export.export_document` are built from.

Deliberately light (no imports at all), so the command line can build its parser, and
``floored batch`` check its ``--to``, without loading the exporters (numpy, shapely,
ezdxf). The editor's Export dialog (:mod:`floored.app.export_formats`) lists the same
formats with their labels; its test checks it against the command line's choices.
"""

from __future__ import annotations

EXPORT_FORMATS: tuple[str, ...] = ("dxf", "png", "svg", "geojson", "gpkg", "imdf", "osm")
"""Every format ``floored export --to`` and ``floored batch --to`` take, in the order
the help lists them."""

GEOJSON = "geojson"
"""Written by :func:`floored.io.geojson.export_geojson` (the plan's own GIS frame); every
other format by :func:`floored.export.export_document`."""

DOCUMENT_EXPORTS: tuple[str, ...] = tuple(f for f in EXPORT_FORMATS if f != GEOJSON)
"""The formats :func:`floored.export.export_document` writes."""

STYLES: dict[str, tuple[str, ...]] = {fmt: ("plan",) for fmt in EXPORT_FORMATS} | {
    "png": ("plan", "occupancy"),
}
"""The styles each format can be drawn in (``--style``); the first is the default."""

ALL_STYLES: tuple[str, ...] = tuple(dict.fromkeys(s for styles in STYLES.values() for s in styles))
"""Every style some format takes: ``--style``'s choices."""

GEOREF_REQUIRED: tuple[str, ...] = ("imdf", "osm")
"""Formats that need a georeference (the document's, or ``--georef``)."""

__all__ = [
    "ALL_STYLES",
    "DOCUMENT_EXPORTS",
    "EXPORT_FORMATS",
    "GEOJSON",
    "GEOREF_REQUIRED",
    "STYLES",
]
