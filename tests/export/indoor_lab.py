"""The bundled lab, optimised once per test session, for the IMDF and OSM export tests.

Optimising takes a few seconds, so the plan is made once (:func:`optimised_lab` caches
it) and each test gets its own copy, georeferenced in Berlin and with a few surveyor's
attributes: names, numbers and uses of rooms (one use that IMDF does not know), door
types and widths.
"""

from __future__ import annotations

import copy
import math
from functools import cache
from pathlib import Path

from floored.io.geojson import GeoFrame
from floored.io.native import load_document
from floored.model import Document
from floored.model.attributes import set_door_attributes, set_room_attribute

LAB = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"
GEOREF = {"origin_lat": 52.52, "origin_lon": 13.405, "rotation_deg": 30.0}


@cache
def _optimised() -> Document:
    from floored.pipeline import optimize
    from floored.registry import Registry

    doc = load_document(LAB)
    optimize(doc, Registry.discover())
    return doc


def optimised_lab() -> Document:
    """A fresh copy of the optimised lab, georeferenced, with attributes set on its first
    rooms (R1 named, numbered, a classroom; R2 a "bedroom", which IMDF has not) and
    their doors (sliding, 1.2 m; hinged/swinging)."""
    doc = copy.deepcopy(_optimised())
    doc.georef = dict(GEOREF)
    rooms = {r.id: r for r in doc.map.rooms}
    set_room_attribute(rooms["R1"], "name", "Seminar & <Lab>")
    set_room_attribute(rooms["R1"], "number", "1.07")
    set_room_attribute(rooms["R1"], "use", "classroom")
    set_room_attribute(rooms["R2"], "use", "bedroom")
    set_room_attribute(rooms["R2"], "name", "Nap\nroom")
    doors = {lm.id: lm for lm in doc.landmarks}
    set_door_attributes(doors[rooms["R1"].door], width=1.2, kind="sliding")
    set_door_attributes(doors[rooms["R2"].door], kind="swinging")
    return doc


def to_local(lonlat, georef: dict[str, float] = GEOREF) -> list[tuple[float, float]]:
    """WGS 84 lon/lat back to the plan's local metres: the inverse of the GeoJSON
    export's projection (floored.io.geojson.GeoFrame), for geometry checks in metres."""
    f = GeoFrame(georef)
    rot = math.radians(georef["rotation_deg"])
    out = []
    for lon, lat in lonlat:
        east = (lon - georef["origin_lon"]) * f.m_per_deg_lon
        north = (lat - georef["origin_lat"]) * f.m_per_deg_lat
        out.append(
            (
                east * math.cos(rot) - north * math.sin(rot),
                east * math.sin(rot) + north * math.cos(rot),
            )
        )
    return out
