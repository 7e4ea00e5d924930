"""The OSM export: Simple Indoor Tagging in OSM XML 0.6, read back by pyosmium
(libosmium's parser, as OSM software reads it) and by ``xml.etree``.

Rooms are closed ``indoor=room`` ways, hallways ``indoor=corridor`` ways (or multipolygon
relations around their holes), doors ``door=*`` nodes on their room's way and, where the
door touches a hallway, on the corridor's way as the same node. Planted faults show the
membership checks can fail.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import osmium
import pytest
from export_floor import make_floor
from indoor_lab import optimised_lab

from floored.cli import main
from floored.errors import InputError, OutputError
from floored.export import export_document
from floored.export.indoor import indoor_plan
from floored.export.osm import check_osm, osm_xml
from floored.io.geojson import GeoFrame
from floored.io.native import save_document


@dataclass
class Osm:
    """What pyosmium read: nodes (id -> (lon, lat), tags), ways and relations."""

    nodes: dict[int, tuple[float, float]] = field(default_factory=dict)
    node_tags: dict[int, dict[str, str]] = field(default_factory=dict)
    ways: dict[int, list[int]] = field(default_factory=dict)
    way_tags: dict[int, dict[str, str]] = field(default_factory=dict)
    closed: dict[int, bool] = field(default_factory=dict)
    relations: dict[int, tuple[list[tuple[str, int, str]], dict[str, str]]] = field(
        default_factory=dict
    )

    def ways_tagged(self, **tags: str) -> dict[int, list[int]]:
        return {
            w: refs
            for w, refs in self.ways.items()
            if all(self.way_tags[w].get(k) == v for k, v in tags.items())
        }


def read_osm(path: Path) -> Osm:
    out = Osm()
    for o in osmium.FileProcessor(str(path)):
        if o.is_node():
            out.nodes[o.id] = (o.location.lon, o.location.lat)
            out.node_tags[o.id] = dict(o.tags)
        elif o.is_way():
            out.ways[o.id] = [n.ref for n in o.nodes]
            out.way_tags[o.id] = dict(o.tags)
            out.closed[o.id] = o.is_closed()
        elif o.is_relation():
            members = [(m.type, m.ref, m.role) for m in o.members]
            out.relations[o.id] = (members, dict(o.tags))
    return out


@pytest.fixture(scope="module")
def lab():
    return optimised_lab()


@pytest.fixture(scope="module")
def lab_osm(lab, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("osm") / "lab.osm"
    export_document(lab, "osm", path)
    return path


def room_way(osm: Osm, ref: str) -> list[int]:
    (refs,) = [
        r for w, r in osm.ways_tagged(indoor="room").items() if osm.way_tags[w]["ref"] == ref
    ]
    return refs


def door_problems(osm: Osm, doc) -> list[str]:
    """Doors that are not a node of their room's way, or (where the plan puts them on a
    hallway) not the same node of the corridor's way."""
    plan = indoor_plan(doc)
    rooms = {r.id: r.attributes.get("number", r.id) for r in plan.rooms}
    corridors = [set(refs) for refs in osm.ways_tagged(indoor="corridor").values()]
    problems = []
    for d in plan.doors:
        refs = room_way(osm, rooms[d.room])
        on_room = [n for n in refs if "door" in osm.node_tags[n]]
        if not on_room:
            problems.append(f"{d.id}: no door node on room {d.room}'s way")
            continue
        near = min(on_room, key=lambda n: _dist(osm.nodes[n], d.point, doc.georef))
        if d.hallway is not None and not any(near in c for c in corridors):
            problems.append(f"{d.id}: its node is not on the corridor's way")
    return problems


def _dist(lonlat, xy, georef) -> float:
    want = GeoFrame(georef).coords(np.asarray([xy]))[0]
    return float(np.hypot(lonlat[0] - want[0], lonlat[1] - want[1]))


# ---------------------------------------------------------------- read back


def test_pyosmium_reads_every_room_hallway_and_door(lab, lab_osm):
    osm = read_osm(lab_osm)
    rooms = osm.ways_tagged(indoor="room", level="0")
    corridors = osm.ways_tagged(indoor="corridor", level="0")
    assert len(rooms) == len(lab.map.rooms) and len(corridors) == len(lab.map.hallways)
    assert len(osm.ways) == len(rooms) + len(corridors) and not osm.relations
    doors = [n for n, tags in osm.node_tags.items() if "door" in tags]
    assert len(doors) == len({r.door for r in lab.map.rooms if r.door})
    assert all(osm.closed[w] and len(refs) >= 4 for w, refs in osm.ways.items())
    every_id = [*osm.nodes, *osm.ways, *osm.relations]
    assert all(i < 0 for i in every_id) and len(set(every_id)) == len(every_id)
    used = {n for refs in osm.ways.values() for n in refs}
    assert used == set(osm.nodes)  # no stray node, no missing one


def test_room_tags_carry_ref_and_name(lab_osm):
    osm = read_osm(lab_osm)
    by_ref = {t["ref"]: t for t in osm.way_tags.values() if t.get("indoor") == "room"}
    assert by_ref["1.07"] == {
        "indoor": "room",
        "level": "0",
        "ref": "1.07",
        "name": "Seminar & <Lab>",
    }
    assert by_ref["R2"]["name"] == "Nap\u240aroom"  # a line break, as its control picture
    assert "name" not in by_ref["R3"]


def test_doors_are_nodes_of_their_room_and_of_the_corridor_they_touch(lab, lab_osm):
    osm = read_osm(lab_osm)
    assert door_problems(osm, lab) == []
    plan = indoor_plan(lab)
    touching = [d for d in plan.doors if d.hallway is not None]
    assert len(touching) >= len(plan.doors) // 2  # the optimised lab's rooms abut its hallway
    corridors = osm.ways_tagged(indoor="corridor").values()
    shared = {n for refs in corridors for n in refs if "door" in osm.node_tags[n]}
    assert len(shared) == len(touching)


def test_door_tags_map_the_door_type_and_width(lab, lab_osm):
    osm = read_osm(lab_osm)
    tags = {}
    for ref in ("1.07", "R2", "R3"):
        (door,) = [n for n in room_way(osm, ref) if "door" in osm.node_tags[n]]
        tags[ref] = osm.node_tags[door]
    assert tags["1.07"] == {"door": "sliding", "width": "1.2", "level": "0"}
    assert tags["R2"]["door"] == "hinged"
    assert tags["R3"] == {"door": "yes", "width": "0.9", "level": "0"}


def test_a_door_planted_off_its_ways_is_found(lab, lab_osm):
    osm = read_osm(lab_osm)
    plan = indoor_plan(lab)
    touching = next(d for d in plan.doors if d.hallway is not None)
    number = {r.id: r.attributes.get("number", r.id) for r in plan.rooms}[touching.room]
    refs = room_way(osm, number)
    (door,) = [n for n in refs if "door" in osm.node_tags[n]]
    for w, way in osm.ways.items():
        if osm.way_tags[w].get("indoor") == "corridor":
            osm.ways[w] = [n for n in way if n != door]
    assert any("corridor" in p for p in door_problems(osm, lab))
    for w, way in osm.ways.items():
        if way is refs:
            osm.ways[w] = [n for n in way if n != door]
    assert any("no door node" in p for p in door_problems(osm, lab))


def test_etree_reads_a_josm_layer_of_new_objects(lab_osm):
    root = ElementTree.parse(lab_osm).getroot()
    assert root.tag == "osm" and root.get("version") == "0.6"
    assert root.get("upload") == "never" and root.get("generator").startswith("floored")
    for node in root.iter("node"):
        assert int(node.get("id")) < 0 and node.get("version") is None
        assert re.fullmatch(r"-?\d+\.\d{7}", node.get("lat"))
        assert re.fullmatch(r"-?\d+\.\d{7}", node.get("lon"))


def test_nodes_are_where_the_geojson_projection_puts_them(lab, lab_osm):
    osm = read_osm(lab_osm)
    frame = GeoFrame(lab.georef)
    for d in indoor_plan(lab).doors[:3]:
        lon, lat = frame.coords(np.asarray([d.point]))[0]
        best = min(osm.nodes.values(), key=lambda p: abs(p[0] - lon) + abs(p[1] - lat))
        assert best == pytest.approx((lon, lat), abs=1e-7)


def test_a_hallway_with_a_hole_is_a_multipolygon(tmp_path):
    doc = make_floor(rotation_deg=20.0)
    path = tmp_path / "floor.osm"
    export_document(doc, "osm", path)
    osm = read_osm(path)
    ((members, tags),) = osm.relations.values()
    assert tags == {"type": "multipolygon", "indoor": "corridor", "level": "0"}
    roles = sorted(role for _, _, role in members)
    assert roles == ["inner", "outer"] and all(kind == "w" for kind, _, _ in members)
    for _, ref, _ in members:
        assert osm.closed[ref] and osm.way_tags[ref] == {}
    assert len(osm.ways_tagged(indoor="corridor")) == 1  # H1, a plain way


# ---------------------------------------------------------------- faults and the CLI


def test_the_read_back_refuses_an_open_way():
    bad = (
        b'<osm version="0.6"><node id="-1" lat="0" lon="0"/><node id="-2" lat="0" lon="1"/>'
        b'<way id="-1"><nd ref="-1"/><nd ref="-2"/></way></osm>'
    )
    with pytest.raises(OutputError, match="closed"):
        check_osm(bad)
    with pytest.raises(OutputError, match="well-formed"):
        check_osm(b"<osm version='0.6'><node></osm>")


def test_without_a_georef_it_is_an_input_error_and_no_file(lab, tmp_path):
    with pytest.raises(InputError, match="georef"):
        osm_xml(replace(lab, georef=None))
    out = tmp_path / "lab.osm"
    doc_path = tmp_path / "lab.floored.json"
    save_document(replace(lab, georef=None), doc_path)
    assert main(["export", str(doc_path), "--to", "osm", "-o", str(out)]) == 2
    assert not out.exists()
    assert main(["export", str(doc_path), "--to", "osm", "-o", str(out), "--georef=52,13,0"]) == 0
    check_osm(out.read_bytes())
