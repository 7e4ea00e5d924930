"""The native document format, ``*.floored.json`` (FORMAT.md section 1).

``parse_document`` validates as it reads and names the JSON path of the first problem;
``document_to_dict`` writes back every key that was read, the unknown ones included.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import orjson

from floored.errors import InputError, OutputError
from floored.io import jsonread as jr
from floored.io.atomic import write_atomic
from floored.io.limits import Limits, check_limits
from floored.model import (
    CORNER_STATUSES,
    FORMAT_NAME,
    FORMAT_VERSION,
    LANDMARK_KINDS,
    ROOM_SHAPES,
    SAMPLE_FIELDS,
    TRACE_KINDS,
    Circle,
    Corner,
    Document,
    FloorMap,
    Hallway,
    Landmark,
    LandmarkEstimate,
    Room,
    Samples,
    Trace,
    Truth,
    TruthArea,
    TruthLandmark,
    Wall,
)
from floored.model.samples import normalise_phi

TOP_KEYS = ("format", "version", "units", "name", "georef", "landmarks", "traces", "map", "truth")


# ---------------------------------------------------------------- reading


def load_document(path: str | os.PathLike[str], limits: Limits | None = None) -> Document:
    """Read and validate a document file; every problem is an InputError naming the file.

    The document must also keep ``limits`` (default: the active ones, see
    :mod:`floored.io.limits`), checked before any command works on it.
    """
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror or exc}", file=str(path)) from None
    try:
        doc = loads_document(raw)
        check_limits(doc, limits)
    except InputError as exc:
        raise exc.in_file(str(path)) from None
    return doc


def _number_classes() -> bytes:
    """A byte table for ``bytes.translate``: digits become "0", the bytes that continue
    a number as a float ("." "e" "E") "f", every other byte "s"."""
    table = bytearray(b"s" * 256)
    table[ord("0") : ord("9") + 1] = b"0" * 10
    for c in b".eE":
        table[c] = ord("f")
    return bytes(table)


_NUMBER_CLASSES = _number_classes()
LONG_INTEGER = b"s" + b"0" * 19
"""The start of an integer of 19 digits or more, in the translated text: one that may
lie beyond 64 bits, which orjson reads as a float (-9223372036854775809 already is).
Digits after a "." (a fraction: 0.00018929857627027414 has 20) do not match it.
Found with ``bytes.translate`` and ``bytes.find``, some five times faster than a
regular expression."""


def _may_hold_a_long_integer(raw: bytes) -> bool:
    """Whether ``raw`` may hold an integer of 19 digits or more (a run that ends as an
    integer, not in a "." or an exponent). Digits inside strings count too: the
    standard library then reads the document, which is only slower."""
    classes = b"s" + raw.translate(_NUMBER_CLASSES)  # "s": a number may start the text
    at = classes.find(LONG_INTEGER)
    while at != -1:
        end = at + len(LONG_INTEGER)
        while end < len(classes) and classes[end] == ord("0"):  # the run goes on
            end += 1
        if end == len(classes) or classes[end] != ord("f"):  # it ends as an integer
            return True
        at = classes.find(LONG_INTEGER, end)
    return False


def fast_json(raw: bytes) -> Any:
    """``raw`` parsed by orjson, some four times as fast as the standard library on a
    large floor; None when orjson refuses it or could read it differently (an integer
    beyond 64 bits), so that :mod:`json` parses it and says exactly what is wrong.
    Both keep the last of duplicate keys, and refuse NaN, infinities and lone
    surrogates (the standard library reads those, and the validation names their JSON
    path)."""
    if _may_hold_a_long_integer(raw):
        return None
    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError:
        return None


def loads_document(raw: bytes | str) -> Document:
    """Parse a document from JSON text."""
    if isinstance(raw, bytes):
        data = fast_json(raw)
        if data is not None:
            return parse_document(data, text_checked=True)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(f"not UTF-8 text (byte {exc.start})") from None
    else:
        text = raw
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno} column {exc.colno}"
        raise InputError(f"malformed JSON: {exc.msg}", where=where) from None
    except RecursionError:
        raise InputError("malformed JSON: nested too deeply") from None
    return parse_document(data)


def parse_document(data: Any, text_checked: bool = False) -> Document:
    """Build a Document from parsed JSON, validating it against FORMAT.md.

    ``text_checked``: ``data`` comes from orjson, which refuses NaN, infinities and
    lone surrogates, so the walk through every kept unknown value for those
    (:func:`_check_kept_values`, a second of a 5,000-landmark floor's read-back) is
    skipped. Anything else (the standard library's reader, a dict made in Python) is
    walked."""
    top = jr.obj(data, "")
    if jr.required(top, "format", "") != FORMAT_NAME:
        raise InputError(f"expected the string {FORMAT_NAME!r}", where="format")
    version = jr.integer(jr.required(top, "version", ""), "version")
    if version > FORMAT_VERSION:
        raise InputError(
            f"version {version} is newer than this floored reads ({FORMAT_VERSION}); "
            "upgrade floored to open it",
            where="version",
        )
    if version < 1:
        raise InputError(f"unknown version {version}", where="version")
    if jr.required(top, "units", "") != "m":
        raise InputError("expected the string 'm' (metres)", where="units")

    name = top.get("name")
    if name is not None:
        if not isinstance(name, str):
            raise InputError("expected a string", where="name")
        jr.unicode_text(name, "name")
    georef = _georef(top["georef"]) if top.get("georef") is not None else None

    landmark_items = jr.array(jr.required(top, "landmarks", ""), "landmarks")
    landmarks = [_landmark(v, jr.child("landmarks", i)) for i, v in enumerate(landmark_items)]
    jr.unique_ids(landmarks, "landmarks")
    trace_items = jr.array(jr.required(top, "traces", ""), "traces")
    traces = [_trace(v, jr.child("traces", i)) for i, v in enumerate(trace_items)]
    jr.unique_ids(traces, "traces")

    floor_map = _map(top["map"], "map") if top.get("map") is not None else None
    truth = _truth(top["truth"], "truth") if top.get("truth") is not None else None
    doc = Document(
        landmarks=landmarks,
        traces=traces,
        name=name,
        georef=georef,
        map=floor_map,
        truth=truth,
        extra=jr.extra(top, TOP_KEYS),
    )
    _check_references(doc)
    if not text_checked:
        _check_kept_values(doc)
    return doc


def _check_kept(value: Any, path: str) -> None:
    """Raise InputError at the first value inside ``value`` that cannot be written back
    as JSON in UTF-8: a NaN or infinity, or a key or string that is not valid Unicode."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError("not a finite number (JSON has no NaN or Infinity)", where=path)
    elif isinstance(value, str):
        jr.unicode_text(value, path)
    elif isinstance(value, dict):
        for k, v in value.items():
            key_path = jr.child(path, str(k))
            jr.unicode_text(str(k), key_path)
            _check_kept(v, key_path)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_kept(v, jr.child(path, i))


def _check_kept_values(doc: Document) -> None:
    """Unknown keys are kept and written back, so they too must be valid JSON: Python's
    reader accepts NaN and Infinity, which JSON (RFC 8259) has no words for."""
    places: list[tuple[str, dict[str, Any]]] = [("", doc.extra)]
    places += [(jr.child("landmarks", i), lm.extra) for i, lm in enumerate(doc.landmarks)]
    places += [(jr.child("traces", i), t.extra) for i, t in enumerate(doc.traces)]
    if doc.georef is not None:
        places.append(("georef", doc.georef))
    if doc.map is not None:
        m = doc.map
        places.append(("map", m.extra))
        for key, items in (
            ("walls", m.walls),
            ("hallways", m.hallways),
            ("rooms", m.rooms),
            ("landmarks", m.landmarks),
            ("corners", m.corners),
        ):
            places += [(jr.child(jr.child("map", key), i), x.extra) for i, x in enumerate(items)]
    if doc.truth is not None:
        t = doc.truth
        places.append(("truth", t.extra))
        for key, items in (
            ("landmarks", t.landmarks),
            ("hallways", t.hallways),
            ("rooms", t.rooms),
        ):
            places += [(jr.child(jr.child("truth", key), i), x.extra) for i, x in enumerate(items)]
    for path, extra in places:
        _check_kept(extra, path)


def _georef(value: Any) -> dict[str, float]:
    g = jr.obj(value, "georef")
    out = {
        k: jr.number(jr.required(g, k, "georef"), f"georef.{k}")
        for k in ("origin_lon", "origin_lat")
    }
    out["rotation_deg"] = jr.number(g.get("rotation_deg", 0.0), "georef.rotation_deg")
    if not -180 <= out["origin_lon"] <= 180:
        raise InputError("longitude must be within [-180, 180]", where="georef.origin_lon")
    if not -90 <= out["origin_lat"] <= 90:
        raise InputError("latitude must be within [-90, 90]", where="georef.origin_lat")
    out.update(jr.extra(g, ("origin_lon", "origin_lat", "rotation_deg")))
    return out


def _landmark(value: Any, path: str) -> Landmark:
    d = jr.obj(value, path)
    lm_id = jr.string(jr.required(d, "id", path), jr.child(path, "id"))
    kind = jr.choice(jr.required(d, "kind", path), LANDMARK_KINDS, jr.child(path, "kind"))
    room = jr.optional_string(d, "room", path)
    spath = jr.child(path, "samples")
    s = jr.obj(jr.required(d, "samples", path), spath)
    arrays = {}
    for key in SAMPLE_FIELDS:
        arrays[key] = jr.numbers(
            jr.required(s, key, spath),
            jr.child(spath, key),
            nonnegative=key in ("wl", "wr", "weight"),
        )
    n = len(arrays["x"])
    if n == 0:
        raise InputError("needs at least one sample", where=jr.child(spath, "x"))
    for key in SAMPLE_FIELDS[1:]:
        if len(arrays[key]) != n:
            raise InputError(
                f"has {len(arrays[key])} samples but x has {n}", where=jr.child(spath, key)
            )
    if not arrays["weight"].max() > 0:  # the sum of huge weights would overflow
        raise InputError("weights must have a positive sum", where=jr.child(spath, "weight"))
    samples = Samples.create(**arrays)
    extra = jr.extra(d, ("id", "kind", "room", "samples"))
    sample_extra = jr.extra(s, SAMPLE_FIELDS)
    if sample_extra:
        extra["samples"] = sample_extra
    return Landmark(id=lm_id, kind=kind, samples=samples, room=room, extra=extra)


def _trace(value: Any, path: str) -> Trace:
    d = jr.obj(value, path)
    trace_id = jr.string(jr.required(d, "id", path), jr.child(path, "id"))
    kind = jr.choice(jr.required(d, "kind", path), TRACE_KINDS, jr.child(path, "kind"))
    minimum = 3 if kind == "room" else 2
    pts = jr.points(jr.required(d, "points", path), jr.child(path, "points"), minimum=minimum)
    room = jr.optional_string(d, "room", path)
    door = jr.optional_string(d, "door", path)
    if kind == "room":
        if room is None:
            raise InputError("a room trace needs 'room'", where=path)
        if door is None:
            raise InputError("a room trace needs 'door'", where=path)
    t = None
    if d.get("t") is not None:
        t = jr.numbers(d["t"], jr.child(path, "t"))
        if len(t) != len(pts):
            raise InputError(
                f"has {len(t)} timestamps for {len(pts)} points", where=jr.child(path, "t")
            )
    extra = jr.extra(d, ("id", "kind", "points", "room", "door", "t"))
    return Trace(id=trace_id, kind=kind, points=pts, room=room, door=door, t=t, extra=extra)


def _map(value: Any, path: str) -> FloorMap:
    d = jr.obj(value, path)

    def items(key: str) -> list[tuple[dict[str, Any], str]]:
        p = jr.child(path, key)
        return [
            (jr.obj(v, jr.child(p, i)), jr.child(p, i))
            for i, v in enumerate(jr.array(d.get(key, []), p))
        ]

    def ident(item: dict[str, Any], p: str) -> str:
        return jr.string(jr.required(item, "id", p), jr.child(p, "id"))

    walls = [
        Wall(
            id=ident(w, p),
            a=jr.point(jr.required(w, "a", p), jr.child(p, "a")),
            b=jr.point(jr.required(w, "b", p), jr.child(p, "b")),
            landmarks=jr.string_list(w.get("landmarks", []), jr.child(p, "landmarks")),
            extra=jr.extra(w, ("id", "a", "b", "landmarks")),
        )
        for w, p in items("walls")
    ]
    hallways = [
        Hallway(
            id=ident(h, p),
            polygon=jr.ring(jr.required(h, "polygon", p), jr.child(p, "polygon")),
            walls=jr.string_list(h.get("walls", []), jr.child(p, "walls")),
            holes=[
                jr.ring(v, jr.child(jr.child(p, "holes"), i))
                for i, v in enumerate(jr.array(h.get("holes", []), jr.child(p, "holes")))
            ],
            axis=_axis(h, p),
            width=_positive(h, "width", p),
            extra=jr.extra(h, ("id", "polygon", "walls", "holes", "axis", "width")),
        )
        for h, p in items("hallways")
    ]
    rooms = [_map_room(r, p) for r, p in items("rooms")]
    estimates = [
        LandmarkEstimate(
            id=ident(e, p),
            x=jr.number(jr.required(e, "x", p), jr.child(p, "x")),
            y=jr.number(jr.required(e, "y", p), jr.child(p, "y")),
            phi=float(normalise_phi(jr.number(jr.required(e, "phi", p), jr.child(p, "phi")))),
            extra=jr.extra(e, ("id", "x", "y", "phi")),
        )
        for e, p in items("landmarks")
    ]
    corners = [
        Corner(
            id=ident(c, p),
            x=jr.number(jr.required(c, "x", p), jr.child(p, "x")),
            y=jr.number(jr.required(c, "y", p), jr.child(p, "y")),
            angle_deg=jr.number(jr.required(c, "angle_deg", p), jr.child(p, "angle_deg")),
            status=jr.choice(c.get("status", "proposed"), CORNER_STATUSES, jr.child(p, "status")),
            hallways=jr.string_list(c.get("hallways", []), jr.child(p, "hallways")),
            extra=jr.extra(c, ("id", "x", "y", "angle_deg", "status", "hallways")),
        )
        for c, p in items("corners")
    ]
    for key, group in (
        ("walls", walls),
        ("hallways", hallways),
        ("rooms", rooms),
        ("landmarks", estimates),
        ("corners", corners),
    ):
        jr.unique_ids(group, jr.child(path, key))
    source = d.get("source", "uncorrected")
    if not isinstance(source, str):
        raise InputError("expected a string", where=jr.child(path, "source"))
    jr.unicode_text(source, jr.child(path, "source"))
    return FloorMap(
        walls=walls,
        hallways=hallways,
        rooms=rooms,
        landmarks=estimates,
        corners=corners,
        source=source,
        extra=jr.extra(d, ("walls", "hallways", "rooms", "landmarks", "corners", "source")),
    )


def _axis(h: dict[str, Any], p: str) -> tuple[tuple[float, float], tuple[float, float]] | None:
    if h.get("axis") is None:
        return None
    ap = jr.child(p, "axis")
    items = jr.array(h["axis"], ap)
    if len(items) != 2:
        raise InputError("expected two end points", where=ap)
    return jr.point(items[0], jr.child(ap, 0)), jr.point(items[1], jr.child(ap, 1))


def _positive(d: dict[str, Any], key: str, p: str) -> float | None:
    if d.get(key) is None:
        return None
    value = jr.number(d[key], jr.child(p, key))
    if value <= 0:
        raise InputError("must be > 0", where=jr.child(p, key))
    return value


def _map_room(r: dict[str, Any], p: str) -> Room:
    circle = None
    if r.get("circle") is not None:
        cp = jr.child(p, "circle")
        c = jr.obj(r["circle"], cp)
        cx, cy = jr.point(jr.required(c, "center", cp), jr.child(cp, "center"))
        radius = jr.number(jr.required(c, "radius", cp), jr.child(cp, "radius"))
        if radius <= 0:
            raise InputError("must be > 0", where=jr.child(cp, "radius"))
        circle = Circle(cx, cy, radius)
    return Room(
        id=jr.string(jr.required(r, "id", p), jr.child(p, "id")),
        polygon=jr.ring(jr.required(r, "polygon", p), jr.child(p, "polygon")),
        shape=jr.choice(r.get("shape", "polygon"), ROOM_SHAPES, jr.child(p, "shape")),
        door=jr.optional_string(r, "door", p),
        circle=circle,
        extra=jr.extra(r, ("id", "polygon", "shape", "door", "circle")),
    )


def _truth(value: Any, path: str) -> Truth:
    d = jr.obj(value, path)
    lpath, hpath, rpath = (jr.child(path, k) for k in ("landmarks", "hallways", "rooms"))
    landmarks = []
    for i, v in enumerate(jr.array(d.get("landmarks", []), lpath)):
        p = jr.child(lpath, i)
        e = jr.obj(v, p)
        landmarks.append(
            TruthLandmark(
                id=jr.string(jr.required(e, "id", p), jr.child(p, "id")),
                x=jr.number(jr.required(e, "x", p), jr.child(p, "x")),
                y=jr.number(jr.required(e, "y", p), jr.child(p, "y")),
                phi=float(normalise_phi(jr.number(jr.required(e, "phi", p), jr.child(p, "phi")))),
                extra=jr.extra(e, ("id", "x", "y", "phi")),
            )
        )

    def areas(items: Any, apath: str, rooms: bool) -> list[TruthArea]:
        out = []
        for i, v in enumerate(jr.array(items, apath)):
            p = jr.child(apath, i)
            a = jr.obj(v, p)
            shape = None
            if rooms and a.get("shape") is not None:
                shape = jr.choice(a["shape"], ROOM_SHAPES, jr.child(p, "shape"))
            out.append(
                TruthArea(
                    id=jr.string(jr.required(a, "id", p), jr.child(p, "id")),
                    polygon=jr.ring(jr.required(a, "polygon", p), jr.child(p, "polygon")),
                    door=jr.optional_string(a, "door", p) if rooms else None,
                    shape=shape,
                    extra=jr.extra(
                        a, ("id", "polygon", "door", "shape") if rooms else ("id", "polygon")
                    ),
                )
            )
        return out

    truth = Truth(
        landmarks=landmarks,
        hallways=areas(d.get("hallways", []), hpath, rooms=False),
        rooms=areas(d.get("rooms", []), rpath, rooms=True),
        extra=jr.extra(d, ("landmarks", "hallways", "rooms")),
    )
    jr.unique_ids(truth.landmarks, lpath)
    jr.unique_ids(truth.hallways, hpath)
    jr.unique_ids(truth.rooms, rpath)
    truth_ids = {lm.id for lm in truth.landmarks}
    for i, room in enumerate(truth.rooms):
        if room.door is not None and room.door not in truth_ids:
            raise InputError(
                f"door {room.door!r} is not a truth landmark",
                where=jr.child(jr.child(rpath, i), "door"),
            )
    return truth


def _check_references(doc: Document) -> None:
    """A room trace's door must be a door landmark, and the room it names must be that
    door's room when the door says which room it opens into. (A room named only by its
    traces is fine: FORMAT.md makes a door's ``room`` optional.)"""
    landmarks = doc.landmark_index()
    for i, trace in enumerate(doc.traces):
        path = jr.child("traces", i)
        if trace.door is not None:
            if trace.door not in landmarks:
                raise InputError(
                    f"unknown door {trace.door!r}: no landmark has that id",
                    where=jr.child(path, "door"),
                )
            door_room = landmarks[trace.door].room
            if trace.room is not None and door_room is not None and door_room != trace.room:
                raise InputError(
                    f"room {trace.room!r} differs from the room of door {trace.door!r} "
                    f"({door_room!r})",
                    where=jr.child(path, "room"),
                )
            if landmarks[trace.door].kind != "door":
                raise InputError(
                    f"landmark {trace.door!r} is a {landmarks[trace.door].kind}, not a door",
                    where=jr.child(path, "door"),
                )


# ---------------------------------------------------------------- writing


def _array_out(values: np.ndarray, arrays: bool) -> Any:
    """Numbers for the JSON object: nested lists, or with ``arrays`` a contiguous float
    array, which :func:`json_bytes` writes without making a Python float of every
    number (the writer's form; the lists are the object that callers compare)."""
    out = np.ascontiguousarray(values, dtype=np.float64)
    return out if arrays else out.tolist()


def _ring_out(polygon: np.ndarray, arrays: bool = False) -> Any:
    return _array_out(polygon, arrays)


def document_to_dict(doc: Document, arrays: bool = False) -> dict[str, Any]:
    """The JSON object for ``doc``, unknown keys included (``arrays``: see
    :func:`_array_out`)."""
    out: dict[str, Any] = {"format": FORMAT_NAME, "version": FORMAT_VERSION, "units": "m"}
    if doc.name is not None:
        out["name"] = doc.name
    if doc.georef is not None:
        out["georef"] = dict(doc.georef)
    out["landmarks"] = [_landmark_out(lm, arrays) for lm in doc.landmarks]
    out["traces"] = [_trace_out(t, arrays) for t in doc.traces]
    if doc.map is not None:
        out["map"] = map_to_dict(doc.map, arrays)
    if doc.truth is not None:
        out["truth"] = truth_to_dict(doc.truth, arrays)
    for key, value in doc.extra.items():
        out.setdefault(key, value)
    return out


def _landmark_out(lm: Landmark, arrays: bool) -> dict[str, Any]:
    out: dict[str, Any] = {"id": lm.id, "kind": lm.kind}
    if lm.room is not None:
        out["room"] = lm.room
    samples = {k: _array_out(getattr(lm.samples, k), arrays) for k in SAMPLE_FIELDS}
    extra = dict(lm.extra)
    samples.update(extra.pop("samples", {}))
    out["samples"] = samples
    out.update(extra)
    return out


def _trace_out(t: Trace, arrays: bool) -> dict[str, Any]:
    out: dict[str, Any] = {"id": t.id, "kind": t.kind}
    if t.room is not None:
        out["room"] = t.room
    if t.door is not None:
        out["door"] = t.door
    out["points"] = _array_out(t.points, arrays)
    if t.t is not None:
        out["t"] = _array_out(t.t, arrays)
    out.update(t.extra)
    return out


def _hallway_out(h: Hallway, arrays: bool) -> dict[str, Any]:
    out: dict[str, Any] = {
        "id": h.id,
        "polygon": _ring_out(h.polygon, arrays),
        "walls": list(h.walls),
    }
    if h.holes:
        out["holes"] = [_ring_out(hole, arrays) for hole in h.holes]
    if h.axis is not None:
        out["axis"] = [list(h.axis[0]), list(h.axis[1])]
    if h.width is not None:
        out["width"] = h.width
    return {**out, **h.extra}


def map_to_dict(m: FloorMap, arrays: bool = False) -> dict[str, Any]:
    """The JSON object of a floor plan (floored's own design; see README)."""
    rooms = []
    for r in m.rooms:
        room: dict[str, Any] = {
            "id": r.id,
            "shape": r.shape,
            "polygon": _ring_out(r.polygon, arrays),
        }
        if r.door is not None:
            room["door"] = r.door
        if r.circle is not None:
            room["circle"] = {"center": [r.circle.cx, r.circle.cy], "radius": r.circle.r}
        rooms.append({**room, **r.extra})
    return {
        "source": m.source,
        "walls": [
            {"id": w.id, "a": list(w.a), "b": list(w.b), "landmarks": list(w.landmarks), **w.extra}
            for w in m.walls
        ],
        "hallways": [_hallway_out(h, arrays) for h in m.hallways],
        "rooms": rooms,
        "landmarks": [
            {"id": e.id, "x": e.x, "y": e.y, "phi": e.phi, **e.extra} for e in m.landmarks
        ],
        "corners": [
            {
                "id": c.id,
                "x": c.x,
                "y": c.y,
                "angle_deg": c.angle_deg,
                "status": c.status,
                "hallways": list(c.hallways),
                **c.extra,
            }
            for c in m.corners
        ],
        **m.extra,
    }


def truth_to_dict(t: Truth, arrays: bool = False) -> dict[str, Any]:
    """The JSON object of a ground truth."""

    def area(a: TruthArea) -> dict[str, Any]:
        out: dict[str, Any] = {"id": a.id, "polygon": _ring_out(a.polygon, arrays)}
        if a.door is not None:
            out["door"] = a.door
        if a.shape is not None:
            out["shape"] = a.shape
        return {**out, **a.extra}

    return {
        "landmarks": [
            {"id": lm.id, "x": lm.x, "y": lm.y, "phi": lm.phi, **lm.extra} for lm in t.landmarks
        ],
        "hallways": [area(h) for h in t.hallways],
        "rooms": [area(r) for r in t.rooms],
        **t.extra,
    }


def dumps_document(doc: Document) -> bytes:
    """The document as compact UTF-8 JSON text.

    Raises OutputError when the document cannot be written as JSON (a NaN in the plan, a
    string that is not valid Unicode): a bug upstream, since loading refuses both.
    """
    try:
        return json_bytes(document_to_dict(doc, arrays=True))
    except (ValueError, TypeError, UnicodeEncodeError) as exc:
        raise OutputError(f"the document cannot be written as JSON: {exc}") from None


def json_bytes(data: Any) -> bytes:
    """``data`` (numpy arrays included) as compact UTF-8 JSON text with a final newline,
    as ``json.dumps(..., allow_nan=False)`` would write it, and raising as it would:
    ValueError for a NaN or an infinity (naming where), UnicodeEncodeError for a lone
    surrogate, TypeError for what JSON cannot hold.

    orjson writes it, ten times as fast on a large floor (0.6 s instead of 6.5 s for a
    170 MB document), after a check for numbers that are not finite, since orjson
    writes those as ``null`` without a word. What orjson refuses (a lone surrogate, a
    key that is not a string, an integer beyond 64 bits) the standard library writes
    or refuses as before."""
    where = non_finite_at(data)
    if where is not None:
        raise ValueError(f"{where} is not a finite number")
    try:
        return orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_APPEND_NEWLINE)
    except TypeError:  # orjson.JSONEncodeError is one
        text = json.dumps(
            data,
            ensure_ascii=False,
            separators=(",", ":"),
            allow_nan=False,
            default=_listed,
        )
        return text.encode("utf-8") + b"\n"


def _listed(value: Any) -> Any:
    """numpy values for the standard library's writer (its ``default`` hook)."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


def non_finite_at(data: Any) -> str | None:
    """The JSON path of the first NaN or infinity in ``data`` (dicts, lists, tuples,
    numbers, numpy arrays), or None. Arrays are checked whole, in C; paths are only
    made once there is something to find."""
    if not _any_non_finite(data):
        return None
    stack: list[tuple[Any, str]] = [(data, "")]
    while stack:
        value, path = stack.pop()
        if not _any_non_finite(value):
            continue
        if isinstance(value, float | np.floating | np.ndarray) and np.ndim(value) == 0:
            return path or "the value"
        if isinstance(value, dict):
            stack.extend((v, f"{path}.{k}" if path else str(k)) for k, v in value.items())
        elif isinstance(value, list | tuple):
            stack.extend((v, f"{path}[{i}]") for i, v in enumerate(value))
        else:
            bad = int(np.flatnonzero(~np.isfinite(value).reshape(-1))[0])
            return path + "".join(f"[{int(i)}]" for i in np.unravel_index(bad, value.shape))
    return None


def _any_non_finite(data: Any) -> bool:
    """Whether ``data`` holds a NaN or an infinity anywhere."""
    isfinite = math.isfinite
    stack = [data]
    while stack:
        value = stack.pop()
        kind = type(value)
        if kind is float:
            if not isfinite(value):
                return True
        elif kind is dict:
            stack.extend(value.values())
        elif kind is list or kind is tuple:
            stack.extend(value)
        elif kind is str or kind is int or kind is bool or value is None:
            continue
        elif isinstance(value, np.ndarray):
            if value.dtype.kind in "fc" and not np.isfinite(value).all():
                return True
        elif isinstance(value, float | np.floating):
            if not isfinite(value):
                return True
        elif isinstance(value, dict):
            stack.extend(value.values())
        elif isinstance(value, list | tuple):
            stack.extend(value)
    return False


def checked_document_bytes(doc: Document) -> bytes:
    """The document's bytes, after reading them back with floored's own reader.

    Whatever floored writes, floored reads back: a plan that does not validate (an
    empty room polygon, a duplicate id) raises OutputError naming the JSON path, so that
    the caller writes nothing and the old file stays.
    """
    data = dumps_document(doc)
    try:
        loads_document(data)
    except InputError as exc:
        raise OutputError(f"the document would not read back: {exc}") from None
    return data


def save_document(doc: Document, path: str | os.PathLike[str]) -> None:
    """Write ``doc`` to ``path`` atomically (temporary file, fsync, rename), after
    checking that the bytes read back (:func:`checked_document_bytes`); on OutputError
    nothing is written."""
    try:
        data = checked_document_bytes(doc)
    except OutputError as exc:
        exc.file = str(path)
        raise
    write_atomic(path, lambda handle: handle.write(data))
