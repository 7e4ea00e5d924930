"""GeoJSON export of the current map (FORMAT.md section 2, RFC 7946).

Rooms carry their ``name``, ``number`` and ``use`` and doors their ``door_width`` (metres)
and ``door_type`` as properties when they are set (:mod:`floored.model.attributes`), so
a GIS user gets the survey's attributes, not only its shapes.

Without ``georef`` the coordinates stay local metres and the collection says so with the
foreign member ``"floored:frame": "local-m"`` and, for GDAL (and so QGIS), with the
legacy GeoJSON 2008 ``"crs"`` member naming a local engineering CRS in metres
(:data:`LOCAL_CRS_WKT`): without it GDAL takes every GeoJSON for EPSG:4326 and reads the
metres as degrees. With ``georef`` they become WGS 84 longitude/latitude through a local
tangent plane at the origin: east and north metres from the rotated local frame, then
degrees with the WGS 84 lengths of a degree at the origin's latitude. Over a building
(< 1 km) that is exact to well under a centimetre.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from floored.errors import InputError, OutputError
from floored.geometry import circle_ring
from floored.io.atomic import write_bytes_atomic
from floored.mapping import current_map
from floored.model import Document, FloorMap, Landmark
from floored.model.attributes import (
    DOOR_TYPE_KEY,
    DOOR_WIDTH_KEY,
    door_type,
    door_width,
    room_attributes,
)
from floored.model.samples import normalise_phi

CIRCLE_VERTICES = 72

LOCAL_CRS_WKT = (
    'LOCAL_CS["floored local plan (metres)",LOCAL_DATUM["floored local origin",0],'
    'UNIT["metre",1],AXIS["x",EAST],AXIS["y",NORTH]]'
)
"""The local engineering CRS of a plan without georef (WKT 1, which GDAL 2 and 3 read):
x and y in metres, +y taken as north only nominally, the origin nowhere on Earth."""


def parse_georef(text: str) -> dict[str, float]:
    """``--georef LAT,LON,BEARING`` as a document ``georef`` (FORMAT.md section 1).

    BEARING is degrees clockwise from north to the plan's +y axis (``rotation_deg``).
    Raises InputError naming the option for anything else than three finite numbers
    with the latitude in [-90, 90] and the longitude in [-180, 180].
    """
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 3:
        raise InputError(f"--georef {text!r}: expected LAT,LON,BEARING (three numbers)")
    try:
        lat, lon, bearing = (float(p) for p in parts)
    except ValueError:
        raise InputError(f"--georef {text!r}: LAT, LON and BEARING must be numbers") from None
    if not all(math.isfinite(v) for v in (lat, lon, bearing)):
        raise InputError(f"--georef {text!r}: LAT, LON and BEARING must be finite")
    if not -90 <= lat <= 90:
        raise InputError(f"--georef {text!r}: latitude must be within [-90, 90]")
    if not -180 <= lon <= 180:
        raise InputError(f"--georef {text!r}: longitude must be within [-180, 180]")
    return {"origin_lon": lon, "origin_lat": lat, "rotation_deg": bearing}


GEOREF_REACH_M = 20_000.0
"""How far from its georef origin (local 0, 0) a plan may reach: the local tangent plane
that places it on Earth is good to centimetres over a campus, not over a country. A
plan beyond it is in some other grid's coordinates (a UTM northing puts it 5,000 km
away, beyond the pole), and its export would be nowhere near the building."""


def check_georef_reach(doc: Document, m: FloorMap) -> None:
    """InputError (at ``georef``) when ``m``, the document's plan as exported, lies
    farther than ``GEOREF_REACH_M`` from its georef origin; nothing without a georef.
    The caller passes the plan it exports: a raw input's uncorrected map costs seconds
    on a large floor, and is built once."""
    if doc.georef is None:
        return
    rings = [h.polygon for h in m.hallways] + [r.polygon for r in m.rooms]
    rings.append(np.array([[e.x, e.y] for e in m.landmarks]).reshape(-1, 2))
    xy = np.vstack([np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings])
    if len(xy) == 0:
        return
    reach = float(np.hypot(xy[:, 0], xy[:, 1]).max())
    if reach > GEOREF_REACH_M:
        raise InputError(
            f"the plan reaches {reach / 1000:,.0f} km from local (0, 0), which the georef "
            f"places on Earth; a georef's origin must be on the floor (within "
            f"{GEOREF_REACH_M / 1000:.0f} km of all of it), and these look like projected "
            "coordinates (UTM or a national grid), which a georef cannot place",
            where="georef",
        )


class GeoFrame:
    """Local metres to output coordinates: WGS 84 longitude and latitude with a georef
    (the local tangent plane at its origin, turned by its bearing), else the metres
    themselves. The one projection of every GIS export (GeoJSON, GeoPackage, IMDF, OSM)
    and of the editor's georeference dialog."""

    def __init__(self, georef: dict[str, float] | None):
        self.georef = georef
        if georef is not None:
            lat = math.radians(georef["origin_lat"])
            self.m_per_deg_lat = (
                111132.954 - 559.822 * math.cos(2 * lat) + 1.175 * math.cos(4 * lat)
            )
            self.m_per_deg_lon = 111412.84 * math.cos(lat) - 93.5 * math.cos(3 * lat)
            rot = math.radians(georef.get("rotation_deg", 0.0))
            self.cos, self.sin = math.cos(rot), math.sin(rot)

    def coords(self, xy: np.ndarray) -> list[list[float]]:
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        if self.georef is None:
            return np.round(xy, 4).tolist()
        # local +y is turned clockwise from north by rotation_deg.
        east = xy[:, 0] * self.cos + xy[:, 1] * self.sin
        north = -xy[:, 0] * self.sin + xy[:, 1] * self.cos
        lon = self.georef["origin_lon"] + east / self.m_per_deg_lon
        lat = self.georef["origin_lat"] + north / self.m_per_deg_lat
        return np.round(np.column_stack([lon, lat]), 9).tolist()

    def polygon(
        self, ring: np.ndarray, holes: list[np.ndarray] | None = None
    ) -> dict[str, Any] | None:
        """A GeoJSON Polygon, or None (a feature without geometry, as RFC 7946 allows)
        for a ring of fewer than 3 vertices, which no Polygon can hold, or one that
        encloses no area (a walk out and back), which would be an invalid Polygon."""
        if len(np.unique(np.asarray(ring).reshape(-1, 2), axis=0)) < 3:
            return None
        if Polygon(ring).area <= 1e-12:
            return None
        holes = [
            h for h in holes or [] if len(np.unique(np.asarray(h).reshape(-1, 2), axis=0)) >= 3
        ]
        # RFC 7946: exterior rings counter-clockwise, holes clockwise, rings closed.
        # Rotation and the lon/lat scaling preserve orientation, so orient in metres.
        poly = shapely.geometry.polygon.orient(Polygon(ring, holes), sign=1.0)
        rings = [poly.exterior, *poly.interiors]
        return {
            "type": "Polygon",
            "coordinates": [self.coords(np.asarray(r.coords)) for r in rings],
        }


def georef_from_control_points(
    a_xy: tuple[float, float],
    a_lonlat: tuple[float, float],
    b_xy: tuple[float, float],
    b_lonlat: tuple[float, float],
) -> dict[str, float]:
    """The ``georef`` that puts local point ``a_xy`` at ``a_lonlat`` (longitude,
    latitude) and turns the plan so that ``b_xy`` lies towards ``b_lonlat``: the inverse
    of :class:`GeoFrame` for two control points (origin and bearing; the plan keeps its
    metres). Iterates because the metres per degree are taken at the origin."""
    (ax, ay), (bx, by) = a_xy, b_xy
    if math.hypot(bx - ax, by - ay) < 1e-6:
        raise InputError("the two control points are at the same local place")
    georef = {"origin_lon": a_lonlat[0], "origin_lat": a_lonlat[1], "rotation_deg": 0.0}
    for _ in range(4):
        f = GeoFrame(georef)
        east = (b_lonlat[0] - a_lonlat[0]) * f.m_per_deg_lon
        north = (b_lonlat[1] - a_lonlat[1]) * f.m_per_deg_lat
        if math.hypot(east, north) < 1e-6:
            raise InputError("the two control points are at the same place on Earth")
        rot = math.atan2(by - ay, bx - ax) - math.atan2(north, east)
        c, s = math.cos(rot), math.sin(rot)
        origin_east, origin_north = -(ax * c + ay * s), -(-ax * s + ay * c)
        georef = {
            "origin_lon": a_lonlat[0] + origin_east / f.m_per_deg_lon,
            "origin_lat": a_lonlat[1] + origin_north / f.m_per_deg_lat,
            "rotation_deg": math.degrees(rot) % 360.0,
        }
    return georef


def door_properties(lm: Landmark) -> dict[str, Any]:
    """A door's ``door_width`` (metres) and ``door_type``, each only when set and valid
    (:mod:`floored.model.attributes`): a property never claims the 0.9 m default."""
    props: dict[str, Any] = {}
    if lm.extra.get(DOOR_WIDTH_KEY) is not None and door_width(lm) == _number(
        lm.extra[DOOR_WIDTH_KEY]
    ):
        props[DOOR_WIDTH_KEY] = door_width(lm)
    kind = door_type(lm)
    if kind is not None:
        props[DOOR_TYPE_KEY] = kind
    return props


def _number(value: Any) -> float | None:
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _feature(geometry: dict[str, Any] | None, layer: str, fid: str, **props: Any) -> dict[str, Any]:
    return {
        "type": "Feature",
        "geometry": geometry,
        "properties": {"layer": layer, "id": fid, **props},
    }


def map_feature_collection(doc: Document) -> dict[str, Any]:
    """The FeatureCollection of the document's current map."""
    m = current_map(doc)
    check_georef_reach(doc, m)
    frame = GeoFrame(doc.georef)
    kinds = {lm.id: lm.kind for lm in doc.landmarks}
    doors = {lm.id: door_properties(lm) for lm in doc.landmarks if lm.kind == "door"}
    features = []
    for h in m.hallways:
        features.append(_feature(frame.polygon(h.polygon, h.holes), "hallway", h.id))
    for r in m.rooms:
        ring = (
            circle_ring(r.circle.cx, r.circle.cy, r.circle.r, CIRCLE_VERTICES)
            if r.circle is not None
            else r.polygon
        )
        features.append(
            _feature(
                frame.polygon(ring), "room", r.id, shape=r.shape, door=r.door, **room_attributes(r)
            )
        )
    for w in m.walls:
        geom = {"type": "LineString", "coordinates": frame.coords(np.array([w.a, w.b]))}
        features.append(_feature(geom, "wall", w.id, landmarks=list(w.landmarks)))
    for e in m.landmarks:
        geom = {"type": "Point", "coordinates": frame.coords(np.array([e.x, e.y]))[0]}
        features.append(
            _feature(
                geom,
                "landmark",
                e.id,
                kind=kinds.get(e.id, "other"),
                phi=float(normalise_phi(e.phi)),
                **doors.get(e.id, {}),
            )
        )
    for c in m.corners:
        geom = {"type": "Point", "coordinates": frame.coords(np.array([c.x, c.y]))[0]}
        features.append(_feature(geom, "corner", c.id, angle_deg=c.angle_deg, status=c.status))
    for t in doc.traces:
        geom = {"type": "LineString", "coordinates": frame.coords(t.points)}
        features.append(_feature(geom, "trace", t.id, kind=t.kind))
    collection: dict[str, Any] = {"type": "FeatureCollection"}
    if doc.name:
        collection["name"] = doc.name
    if doc.georef is None:
        collection["floored:frame"] = "local-m"
        collection["crs"] = {"type": "name", "properties": {"name": LOCAL_CRS_WKT}}
    collection["features"] = features
    return collection


def export_geojson(doc: Document, path: str | os.PathLike[str]) -> None:
    """Write the current map as GeoJSON, atomically, after reading the bytes back
    (:func:`check_geojson`); on OutputError nothing is written."""
    try:
        text = json.dumps(map_feature_collection(doc), ensure_ascii=False, allow_nan=False)
        data = text.encode("utf-8") + b"\n"
        check_geojson(data)
    except (ValueError, UnicodeEncodeError) as exc:
        raise OutputError(f"the GeoJSON would not read back: {exc}", file=str(path)) from None
    except OutputError as exc:
        exc.file = str(path)
        raise
    write_bytes_atomic(path, data)


_MIN_POSITIONS = {"Point": 1, "LineString": 2}


def check_geojson(data: bytes) -> None:
    """Raise OutputError unless ``data`` is a FeatureCollection that ``json`` reads and
    whose every geometry shapely builds, as RFC 7946 shapes it (closed rings of at least
    four positions, lines of two)."""
    collection = json.loads(data.decode("utf-8"))
    if collection.get("type") != "FeatureCollection":
        raise OutputError("the GeoJSON is not a FeatureCollection")
    for i, feature in enumerate(collection["features"]):
        geometry = feature.get("geometry")
        if geometry is None:
            continue
        where = f"features[{i}].geometry"
        kind, coords = geometry.get("type"), geometry.get("coordinates")
        if kind == "Polygon":
            for k, ring in enumerate(coords):
                if len(ring) < 4 or ring[0] != ring[-1]:
                    raise OutputError(f"{where}.coordinates[{k}]: not a closed ring of >= 4")
        elif kind == "LineString" and len(coords) < _MIN_POSITIONS[kind]:
            raise OutputError(f"{where}: a LineString needs two positions")
        try:
            shapely.geometry.shape(geometry)
        except (ValueError, TypeError, shapely.errors.GEOSException) as exc:
            raise OutputError(f"{where}: shapely cannot read it: {exc}") from None
