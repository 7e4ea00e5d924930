"""The IMDF 1.0.0 features of a plan (OGC Community Standard 20-094): address, venue,
building, footprint, one level, a unit per room and hallway, an opening per door.

Coordinates are WGS 84 through the GeoJSON export's own local-tangent-plane projection
(:class:`floored.io.geojson.GeoFrame`), so the two exports place every point alike.

Choices where IMDF asks for what a floored plan does not know (written here, and in
the README):

- **Ids**: UUID 5 in :data:`NAMESPACE` of ``"<document key>/<feature type>/<element
  id>"``; the document key is its ``name`` (else the caller's file stem), so a second
  export of the same document gives the same ids, and two documents different ones.
- **Address**: IMDF requires one for the venue, with a locality and an ISO 3166
  country; a plan has none, so the address is ``"unknown"``, the locality
  ``"unknown"`` and the country ``"ZZ"`` (ISO 3166's user-assigned code, "unknown
  region" in Unicode CLDR) until the surveyor edits it.
- **Venue** category ``businesscampus`` (IMDF has no "unspecified" venue); building,
  level ``unspecified``; footprint ``ground``; every opening ``pedestrian``.
- **Outline** of the venue, footprint and level: the rooms and hallways, grown by
  :data:`WALL_MARGIN` (the walls around them) and with their courtyards filled, so the
  level contains every unit.
- **Names**: a room's ``name`` is the unit's ``name``, its ``number`` the ``alt_name``,
  both as ``{"en": ...}`` (the manifest's language) and as shown text
  (:func:`floored.export.text.display_text`). A room ``use`` that is an IMDF unit
  category is the unit's ``category``, any other use ``room``; hallways are ``walkway``.
- **Doors**: an opening's ``door`` is null unless the door has a ``door_type``; then
  ``{"type": door_type, "automatic": false, "material": null}`` (floored records no
  automation, and a surveyed door is a manual one unless said otherwise).
- ``display_point``: a point inside each area (shapely's ``point_on_surface``), the
  middle of each opening.
"""

from __future__ import annotations

import uuid
from datetime import UTC, datetime
from typing import Any

import shapely
from shapely.geometry import LineString, MultiPolygon, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from floored import __version__
from floored.export.indoor import IndoorPlan
from floored.export.text import display_text
from floored.geometry import polygon_parts
from floored.io.geojson import GeoFrame

NAMESPACE = uuid.UUID("6f1e0c9a-3c52-5d8e-9a8b-1c6d2f9e4b70")
"""Fixed namespace of every IMDF id floored writes (never change: ids would change)."""
IMDF_VERSION = "1.0.0"
LANGUAGE = "en"
WALL_MARGIN = 0.25
"""Metres the level's outline reaches beyond the rooms and hallways."""

UNIT_CATEGORIES = frozenset(
    """auditorium brick classroom column concrete conferenceroom drywall elevator escalator
    fieldofplay firstaid fitnessroom foodservice footbridge glass huddleroom kitchen
    laboratory library lobby lounge mailroom mothersroom movietheater movingwalkway
    nonpublic office opentobelow parking phoneroom platform privatelounge ramp recreation
    restroom restroom.family restroom.female restroom.female.wheelchair restroom.male
    restroom.male.wheelchair restroom.transgender restroom.transgender.wheelchair
    restroom.unisex restroom.unisex.wheelchair restroom.wheelchair road room serverroom
    shower smokingarea stairs steps storage structure terrace theater unenclosedarea
    unspecified vegetation waitingroom walkway walkway.island wood""".split()
)
"""IMDF 1.0.0's UNIT-CATEGORY values (Categories, "unit")."""

FEATURE_TYPES = ("address", "venue", "building", "footprint", "level", "unit", "opening")
"""The feature types floored writes, one ``<type>.geojson`` each, in reference order."""


def feature_id(key: str, kind: str, element: str) -> str:
    """The stable UUID of one feature (see the module docstring)."""
    return str(uuid.uuid5(NAMESPACE, f"{key}/{kind}/{element}"))


def labels(text: str | None) -> dict[str, str] | None:
    """An IMDF LABELS object for ``text`` (None for no text)."""
    return None if not text else {LANGUAGE: display_text(text)}


def unit_category(use: str | None) -> str:
    """The unit category of a room's ``use``: itself when IMDF has it, else ``room``."""
    return use if use in UNIT_CATEGORIES else "room"


class _Writer:
    """Local shapely geometry to GeoJSON in WGS 84, and features around it."""

    def __init__(self, georef: dict[str, float], key: str) -> None:
        self.frame = GeoFrame(georef)
        self.key = key

    def id(self, kind: str, element: str) -> str:
        return feature_id(self.key, kind, element)

    def geometry(self, geom: BaseGeometry) -> dict[str, Any]:
        if isinstance(geom, Polygon):
            return {"type": "Polygon", "coordinates": self._rings(geom)}
        if isinstance(geom, MultiPolygon):
            return {"type": "MultiPolygon", "coordinates": [self._rings(p) for p in geom.geoms]}
        if isinstance(geom, LineString):
            return {"type": "LineString", "coordinates": self.frame.coords(geom.coords)}
        if isinstance(geom, Point):
            return {"type": "Point", "coordinates": self.frame.coords(geom.coords)[0]}
        raise TypeError(f"no IMDF geometry for {geom.geom_type}")

    def _rings(self, poly: Polygon) -> list[list[list[float]]]:
        return [self.frame.coords(r.coords) for r in (poly.exterior, *poly.interiors)]

    def point(self, geom: BaseGeometry) -> dict[str, Any]:
        """A DISPLAY-POINT inside ``geom`` (on it, for a line)."""
        if isinstance(geom, LineString):
            return self.geometry(geom.interpolate(0.5, normalized=True))
        return self.geometry(geom.point_on_surface())

    @staticmethod
    def feature(
        fid: str, kind: str, geometry: dict[str, Any] | None, props: dict[str, Any]
    ) -> dict[str, Any]:
        return {
            "id": fid,
            "type": "Feature",
            "feature_type": kind,
            "geometry": geometry,
            "properties": props,
        }


def outline(plan: IndoorPlan) -> Polygon | MultiPolygon:
    """The level's outline: rooms and hallways grown by WALL_MARGIN, courtyards filled."""
    grown = plan.union_area().buffer(WALL_MARGIN, join_style="mitre")
    filled = shapely.union_all([Polygon(p.exterior) for p in polygon_parts(grown)])
    parts = [orient(p, 1.0) for p in polygon_parts(filled)]
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)


def manifest(created: datetime | None = None) -> dict[str, Any]:
    """The archive's manifest.json."""
    when = (created or datetime.now(UTC)).replace(microsecond=0)
    return {
        "version": IMDF_VERSION,
        "created": when.strftime("%Y-%m-%dT%H:%M:%SZ"),
        "generated_by": f"floored {__version__}",
        "language": LANGUAGE,
        "extensions": None,
    }


def imdf_features(
    plan: IndoorPlan, georef: dict[str, float], key: str
) -> dict[str, list[dict[str, Any]]]:
    """Feature type -> its features, for a plan that has rooms or hallways."""
    w = _Writer(georef, key)
    title = plan.name or key
    area = outline(plan)
    address_id, venue_id = w.id("address", "-"), w.id("venue", "-")
    building_id, level_id = w.id("building", "-"), w.id("level", "0")
    out: dict[str, list[dict[str, Any]]] = {k: [] for k in FEATURE_TYPES}
    out["address"].append(
        w.feature(
            address_id,
            "address",
            None,
            {
                "address": "unknown",
                "unit": None,
                "locality": "unknown",
                "province": None,
                "country": "ZZ",
                "postal_code": None,
                "postal_code_ext": None,
                "postal_code_vanity": None,
            },
        )
    )
    out["venue"].append(
        w.feature(
            venue_id,
            "venue",
            w.geometry(area),
            {
                "category": "businesscampus",
                "restriction": None,
                "name": labels(title),
                "alt_name": None,
                "hours": None,
                "phone": None,
                "website": None,
                "display_point": w.point(area),
                "address_id": address_id,
            },
        )
    )
    out["building"].append(
        w.feature(
            building_id,
            "building",
            None,
            {
                "name": labels(title),
                "alt_name": None,
                "category": "unspecified",
                "restriction": None,
                "display_point": w.point(area),
                "address_id": address_id,
            },
        )
    )
    out["footprint"].append(
        w.feature(
            w.id("footprint", "-"),
            "footprint",
            w.geometry(area),
            {"category": "ground", "name": None, "building_ids": [building_id]},
        )
    )
    out["level"].append(
        w.feature(
            level_id,
            "level",
            w.geometry(area),
            {
                "category": "unspecified",
                "restriction": None,
                "outdoor": False,
                "ordinal": 0,
                "name": labels("Level 0"),
                "short_name": labels("0"),
                "display_point": w.point(area),
                "address_id": None,
                "building_ids": [building_id],
            },
        )
    )
    unit_ids: dict[str, str] = {}
    for kind, areas in (("room", plan.rooms), ("hallway", plan.hallways)):
        for a in areas:
            uid = unit_ids[a.id] = w.id("unit", f"{kind}:{a.id}")
            attrs = a.attributes
            out["unit"].append(
                w.feature(
                    uid,
                    "unit",
                    w.geometry(a.shape),
                    {
                        "category": unit_category(attrs.get("use"))
                        if kind == "room"
                        else "walkway",
                        "restriction": None,
                        "accessibility": None,
                        "name": labels(attrs.get("name")),
                        "alt_name": labels(attrs.get("number")),
                        "level_id": level_id,
                        "display_point": w.point(a.shape),
                    },
                )
            )
    for d in plan.doors:
        line = LineString(d.opening)
        door = None if d.type is None else {"type": d.type, "automatic": False, "material": None}
        out["opening"].append(
            w.feature(
                w.id("opening", d.id),
                "opening",
                w.geometry(line),
                {
                    "category": "pedestrian",
                    "accessibility": None,
                    "access_control": None,
                    "door": door,
                    "name": None,
                    "alt_name": None,
                    "display_point": w.point(line),
                    "level_id": level_id,
                },
            )
        )
    return out
