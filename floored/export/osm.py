"""OSM export: ``floored export DOC --to osm -o FILE.osm``, Simple Indoor Tagging in
OSM XML 0.6 that JOSM opens as a new, never-uploaded layer.

- Rooms: closed ways ``indoor=room``, ``level=0``, ``ref`` (the room's ``number``, else
  its id) and ``name`` (when the room has one).
- Hallways: closed ways ``indoor=corridor``, ``level=0``; a hallway with holes (or in
  several parts) is a ``type=multipolygon`` relation with those tags, of untagged
  ``outer`` and ``inner`` ways.
- Doors: nodes ``door=*`` (``yes``, or :data:`OSM_DOOR` of the door's ``door_type``),
  ``width`` in metres, ``level=0``, that are vertices of their room's way, and of the
  corridor's way too where the hallway's boundary passes within
  :data:`floored.checks.DOOR_REACH` of the door (the same node in both: the corridor's
  ring bends through it). See :mod:`floored.export.indoor` for the placement.
- Every object is new: negative ids, unique across nodes, ways and relations (as JOSM
  numbers new objects), no version, ``upload="never"`` on the root so JOSM refuses to
  upload it as it is. Nodes where two outlines have the same
  coordinates (7 decimals, about 1 cm) are one node.
- Coordinates: WGS 84 through the GeoJSON export's projection, 7 decimals (OSM's own
  precision); the export needs a georef like IMDF's (exit 2 without).
- Text (names, refs) is shown text (:func:`floored.export.text.display_text`: control
  characters as control pictures, which XML 1.0 cannot hold raw), XML-escaped.

The written file is read back with ``xml.etree`` before it replaces anything
(:func:`check_osm`); the tests read it with pyosmium as well.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from xml.etree import ElementTree
from xml.sax.saxutils import quoteattr

import numpy as np

from floored import __version__
from floored.errors import OutputError
from floored.export.files import write_all
from floored.export.indoor import IndoorDoor, IndoorPlan, indoor_plan, require_georef
from floored.export.text import display_text
from floored.io.geojson import GeoFrame
from floored.model import Document

LEVEL = "0"
OSM_DOOR = {
    "swinging": "hinged",
    "sliding": "sliding",
    "revolving": "revolving",
    "open": "no",
    "movablepartition": "folding",
    "shutter": "overhead",
}
"""OSM ``door=*`` for each floored (IMDF) door type; an unset type is ``door=yes``."""
SAME_POINT = 1e-3
"""Metres within which a door is put on an existing vertex rather than beside it."""


class _Nodes:
    """Node ids by rounded coordinates (one node per place), negative, from -1."""

    def __init__(self, frame: GeoFrame) -> None:
        self.frame = frame
        self.by_place: dict[tuple[str, str], int] = {}
        self.tags: dict[int, dict[str, str]] = {}

    def place_ids(self, xy: np.ndarray) -> list[int]:
        """The node id of each point (a new one for a new place)."""
        out = []
        for lon, lat in self.frame.coords(xy):
            place = (f"{lat:.7f}", f"{lon:.7f}")
            out.append(self.by_place.setdefault(place, -(len(self.by_place) + 1)))
        return out


def _ring_with_doors(
    ring: np.ndarray, doors: list[tuple[str, tuple[float, float]]]
) -> tuple[np.ndarray, list[str | None]]:
    """The open ring ``ring`` with each door's point inserted on its nearest edge (or on
    a vertex within SAME_POINT); returns the points and, per point, its door id."""
    pts = [tuple(p) for p in ring]
    keys: list[str | None] = [None] * len(pts)
    a = np.asarray(ring, dtype=np.float64)
    b = np.roll(a, -1, axis=0)
    ab = b - a
    length2 = np.maximum((ab**2).sum(axis=1), 1e-18)
    inserts: dict[int, list[tuple[float, str, tuple[float, float]]]] = {}
    for did, p in doors:
        t = np.clip(((np.asarray(p) - a) * ab).sum(axis=1) / length2, 0.0, 1.0)
        dist = np.hypot(*(a + t[:, None] * ab - np.asarray(p)).T)
        i = int(np.argmin(dist))
        near = np.hypot(*(a - np.asarray(p)).T)
        j = int(np.argmin(near))
        if near[j] <= SAME_POINT:
            keys[j] = keys[j] or did
            continue
        inserts.setdefault(i, []).append((float(t[i]), did, p))
    out_pts: list[tuple[float, float]] = []
    out_keys: list[str | None] = []
    for i, (p, k) in enumerate(zip(pts, keys)):
        out_pts.append(p)
        out_keys.append(k)
        for _, did, q in sorted(inserts.get(i, [])):
            out_pts.append(q)
            out_keys.append(did)
    return np.asarray(out_pts), out_keys


class _OsmBuilder:
    """Collects nodes, ways and relations, then writes them as OSM XML."""

    def __init__(self, frame: GeoFrame) -> None:
        self.nodes = _Nodes(frame)
        self.door_node: dict[str, int] = {}
        self.ways: list[tuple[list[int], dict[str, str]]] = []
        """Each way's node ids and tags; a way's id is given on writing (:meth:`way_id`)."""
        self.relations: list[tuple[list[tuple[int, str]], dict[str, str]]] = []
        """Each relation's members (way index, role) and tags."""

    def way_id(self, index: int) -> int:
        """The OSM id of the ``index``-th way: ids are unique across nodes, ways and
        relations (as JOSM numbers new objects), so ways follow the nodes."""
        return -(len(self.nodes.by_place) + index + 1)

    def way(self, ring: np.ndarray, keys: list[str | None], tags: dict[str, str]) -> int:
        """A closed way through ``ring``'s points; door points become the doors' nodes."""
        ids: list[int] = []
        for nid, k in zip(self.nodes.place_ids(ring), keys):
            if k is not None:
                nid = self.door_node.setdefault(k, nid)
            if not ids or ids[-1] != nid:
                ids.append(nid)
        if len(ids) > 1 and ids[-1] == ids[0]:
            ids.pop()
        self.ways.append(([*ids, ids[0]], tags))
        return len(self.ways) - 1

    def xml(self) -> bytes:
        return "".join(self._lines()).encode("utf-8")

    def _lines(self) -> Iterator[str]:
        yield "<?xml version='1.0' encoding='UTF-8'?>\n"
        yield f'<osm version="0.6" generator="floored {__version__}" upload="never">\n'
        for (lat, lon), nid in self.nodes.by_place.items():
            tags = self.nodes.tags.get(nid)
            if not tags:
                yield f'  <node id="{nid}" lat="{lat}" lon="{lon}"/>\n'
                continue
            yield f'  <node id="{nid}" lat="{lat}" lon="{lon}">\n'
            yield from _tags(tags)
            yield "  </node>\n"
        for index, (refs, tags) in enumerate(self.ways):
            yield f'  <way id="{self.way_id(index)}">\n'
            yield from (f'    <nd ref="{r}"/>\n' for r in refs)
            yield from _tags(tags)
            yield "  </way>\n"
        for index, (members, tags) in enumerate(self.relations):
            yield f'  <relation id="{self.way_id(len(self.ways) + index)}">\n'
            for way, role in members:
                yield f'    <member type="way" ref="{self.way_id(way)}" role="{role}"/>\n'
            yield from _tags(tags)
            yield "  </relation>\n"
        yield "</osm>\n"


def _tags(tags: dict[str, str]) -> Iterator[str]:
    for k, v in tags.items():
        yield f"    <tag k={quoteattr(k)} v={quoteattr(display_text(v))}/>\n"


def _width(metres: float) -> str:
    return f"{metres:.2f}".rstrip("0").rstrip(".")


def osm_xml(doc: Document) -> bytes:
    """The OSM XML of ``doc``'s current map. Raises InputError without a georef."""
    georef = require_georef(doc, "OSM")
    plan = indoor_plan(doc)
    b = _OsmBuilder(GeoFrame(georef))
    by_room: dict[str, list[IndoorDoor]] = {}
    by_ring: dict[tuple[str, int, int], list[IndoorDoor]] = {}
    for d in plan.doors:
        by_room.setdefault(d.room, []).append(d)
        if d.hallway is not None:
            by_ring.setdefault(d.hallway, []).append(d)
    _rooms(b, plan, by_room)
    _hallways(b, plan, by_ring)
    for d in plan.doors:
        nid = b.door_node.get(d.id)
        if nid is not None:
            door = OSM_DOOR.get(d.type or "", "yes")
            b.nodes.tags[nid] = {"door": door, "width": _width(d.width), "level": LEVEL}
    return b.xml()


def _rooms(b: _OsmBuilder, plan: IndoorPlan, by_room: dict[str, list[IndoorDoor]]) -> None:
    for room in plan.rooms:
        ring = np.asarray(room.parts[0].exterior.coords)[:-1]
        doors = [(d.id, d.point) for d in by_room.get(room.id, [])]
        pts, keys = _ring_with_doors(ring, doors)
        tags = {"indoor": "room", "level": LEVEL, "ref": room.attributes.get("number", room.id)}
        if "name" in room.attributes:
            tags["name"] = room.attributes["name"]
        b.way(pts, keys, tags)


def _hallways(
    b: _OsmBuilder, plan: IndoorPlan, by_ring: dict[tuple[str, int, int], list[IndoorDoor]]
) -> None:
    tags = {"indoor": "corridor", "level": LEVEL}
    for h in plan.hallways:
        parts = h.parts
        simple = len(parts) == 1 and not parts[0].interiors
        members: list[tuple[int, str]] = []
        for k, part in enumerate(parts):
            for j, ring in enumerate((part.exterior, *part.interiors)):
                doors = [(d.id, d.point) for d in by_ring.get((h.id, k, j), [])]
                pts, keys = _ring_with_doors(np.asarray(ring.coords)[:-1], doors)
                wid = b.way(pts, keys, dict(tags) if simple else {})
                members.append((wid, "outer" if j == 0 else "inner"))
        if not simple:
            b.relations.append((members, {"type": "multipolygon", **tags}))


def check_osm(data: bytes) -> None:
    """Raise OutputError unless ``data`` is well-formed OSM XML 0.6 whose ways are
    closed and refer to nodes in the file, and whose relations refer to its ways."""
    try:
        root = ElementTree.fromstring(data)
    except ElementTree.ParseError as exc:
        raise OutputError(f"the OSM XML is not well-formed: {exc}") from None
    if root.tag != "osm" or root.get("version") != "0.6":
        raise OutputError("the OSM XML's root is not <osm version='0.6'>")
    nodes = {n.get("id") for n in root.iter("node")}
    ways = set()
    for way in root.iter("way"):
        refs = [nd.get("ref") for nd in way.iter("nd")]
        if len(refs) < 4 or refs[0] != refs[-1] or not set(refs) <= nodes:
            raise OutputError(f"the OSM way {way.get('id')} is not a closed ring of its nodes")
        ways.add(way.get("id"))
    for rel in root.iter("relation"):
        if any(m.get("ref") not in ways for m in rel.iter("member")):
            raise OutputError(f"the OSM relation {rel.get('id')} names a way not in the file")


def export_osm(doc: Document, path: str | os.PathLike[str]) -> list[Path]:
    """Write the OSM XML to ``path`` (atomically, after :func:`check_osm`)."""
    target = Path(path)
    data = osm_xml(doc)
    try:
        check_osm(data)
    except OutputError as exc:
        exc.file = str(target)
        raise
    return write_all({target: data})
