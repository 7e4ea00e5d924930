"""GeoPackage export: the GeoJSON layers as GIS layers that know their CRS.

One layer per FORMAT.md GeoJSON layer (hallway, room, wall, landmark, corner, trace),
each with the same features and properties as the GeoJSON export
(:func:`floored.io.geojson.map_feature_collection`: the one place that turns local metres
into WGS 84, so there is no second projection here). Without georef the layers carry
the local engineering CRS in metres (:data:`floored.io.geojson.LOCAL_CRS_WKT`, the
GeoPackage standard's "undefined Cartesian" case given its unit), so QGIS and ogrinfo
show metres, not degrees; with georef they are EPSG:4326.

Written by GDAL's GPKG driver through pyogrio (the GDAL that its wheel bundles), never
by hand. GDAL writes a temporary beside the target, the temporary is read back (layers,
feature counts, CRS) and only then renamed over the target, so a failed export leaves
the old file as it was. List properties (a wall's landmarks) are JSON text: GeoPackage
has no list type.
"""

from __future__ import annotations

import contextlib
import json
import os
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyogrio
import shapely
from pyogrio import raw

from floored.errors import InputError, OutputError
from floored.io.atomic import discard_temporary, fsync_folder, new_temporary
from floored.io.geojson import LOCAL_CRS_WKT, map_feature_collection
from floored.model import Document

LAYERS: dict[str, str] = {
    "hallway": "Polygon",
    "room": "Polygon",
    "wall": "LineString",
    "landmark": "Point",
    "corner": "Point",
    "trace": "LineString",
}
"""FORMAT.md's GeoJSON layers and their geometry types, in that order."""
WGS84 = "EPSG:4326"
GPKG_VERSION = "1.2"
"""The GeoPackage version written: the bundled GDAL would write 1.4, which GDAL before
3.7 (Debian 12's ogrinfo, QGIS on it) reads with a warning; 1.2 has all we use."""


def export_gpkg(doc: Document, path: str | os.PathLike[str]) -> list[Path]:
    """Write ``doc``'s current map to ``path`` as a GeoPackage; return ``[path]``.

    Raises InputError when the file cannot be written, OutputError when it does not read
    back as written; either way ``path`` is left as it was.
    """
    target = Path(path)
    collection = map_feature_collection(doc)
    crs = WGS84 if doc.georef is not None else LOCAL_CRS_WKT
    layers = _layers(collection["features"])
    try:
        fd, tmp = new_temporary(target)
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror or exc}", file=str(target)) from None
    os.close(fd)
    os.unlink(tmp)  # GDAL creates the GeoPackage itself; the unique name stays reserved
    try:
        with warnings.catch_warnings():  # the temporary's name does not end in .gpkg
            warnings.filterwarnings("ignore", ".*extension", RuntimeWarning)
            for i, (name, features) in enumerate(layers.items()):
                _write_layer(tmp, name, features, crs, append=i > 0)
            counts = {k: len(v) for k, v in layers.items()}
            check_gpkg(tmp, counts, geographic=doc.georef is not None)
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except OutputError as exc:
        exc.file = str(target)
        raise
    except (OSError, pyogrio.errors.DataSourceError, pyogrio.errors.DataLayerError) as exc:
        raise InputError(f"cannot write the GeoPackage: {exc}", file=str(target)) from None
    finally:
        discard_temporary(tmp)
        for side in ("-journal", "-wal", "-shm"):
            with contextlib.suppress(OSError):
                os.unlink(tmp + side)
    fsync_folder(target.parent if str(target.parent) else Path("."))
    return [target]


def _layers(features: Sequence[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {name: [] for name in LAYERS}
    for f in features:
        out[f["properties"]["layer"]].append(f)
    return out


def _write_layer(
    path: str, name: str, features: list[dict[str, Any]], crs: str, *, append: bool
) -> None:
    """One layer: WKB geometries (None for a feature without one) and typed fields."""
    geometry = np.array(
        [
            shapely.to_wkb(shapely.geometry.shape(f["geometry"])) if f["geometry"] else None
            for f in features
        ],
        dtype=object,
    )
    keys: list[str] = []
    for f in features:
        keys.extend(k for k in f["properties"] if k != "layer" and k not in keys)
    if not keys:
        keys = ["id"]
    fields, data = [], []
    for key in keys:
        values = [f["properties"].get(key) for f in features]
        fields.append(key)
        data.append(_column(values))
    raw.write(
        path,
        geometry,
        data,
        fields,
        layer=name,
        driver="GPKG",
        geometry_type=LAYERS[name],
        crs=crs,
        append=append,
        dataset_options=None if append else {"VERSION": GPKG_VERSION},
        encoding="UTF-8",
        promote_to_multi=False,
    )


def _column(values: list[Any]) -> np.ndarray:
    """A field's values as a numpy column: float64 (missing: NaN, written as null) when
    every set value is a number, else text (lists and objects as JSON)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    text = [
        None if v is None else v if isinstance(v, str) else json.dumps(v, ensure_ascii=False)
        for v in values
    ]
    return np.array(text, dtype=object)


def check_gpkg(path: str, counts: dict[str, int], *, geographic: bool) -> None:
    """Raise OutputError unless ``path`` reads back with GDAL with every layer of
    ``counts``, its feature count, and the CRS asked for (EPSG:4326 or local metres)."""
    try:
        names = [str(n) for n, _g in pyogrio.list_layers(path)]
    except pyogrio.errors.DataSourceError as exc:
        raise OutputError(f"the GeoPackage would not read back: {exc}") from None
    if names != list(counts):
        raise OutputError(f"the GeoPackage has layers {names}, not {list(counts)}")
    for name, count in counts.items():
        info = pyogrio.read_info(path, layer=name, force_feature_count=True)
        if info["features"] != count:
            raise OutputError(f"layer {name}: {info['features']} features, not {count}")
        crs = str(info.get("crs") or "")
        if geographic != (crs == WGS84):
            raise OutputError(f"layer {name}: CRS {crs or 'none'}, not the one written")
