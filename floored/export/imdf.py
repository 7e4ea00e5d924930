"""IMDF export: ``floored export DOC --to imdf -o FILE.zip``.

An IMDF archive is a ZIP whose root holds ``manifest.json`` and one GeoJSON
FeatureCollection per feature type (``unit.geojson`` ...), UTF-8, WGS 84. The features
are :mod:`floored.export.imdf_features`'; the plan needs a georef (the document's or
``--georef``), without one the export is an InputError (exit 2) and writes nothing.

Before the archive replaces anything it is read back by :func:`check_imdf` (an
independent reading of the bytes: ZIP directory and CRCs, every member's JSON, every
geometry through shapely, the ids and the references between features); a failed check
is an OutputError and the old file stays. The full rule set of the specification
(JSON Schemas in :mod:`floored.export.imdf_schema`, geometry rules) is what the tests
check.
"""

from __future__ import annotations

import io
import json
import os
import uuid
import zipfile
from datetime import datetime
from pathlib import Path
from typing import Any

from floored.errors import InputError, OutputError
from floored.export.files import write_all
from floored.export.imdf_features import FEATURE_TYPES, imdf_features, manifest
from floored.export.indoor import indoor_plan, require_georef
from floored.io.geojson import check_geojson
from floored.model import Document

# A fixed time for every member, so that the archive's bytes depend on the plan (and
# the manifest's "created") only.
_ZIP_TIME = (2020, 1, 1, 0, 0, 0)


def imdf_archive(doc: Document, key: str, created: datetime | None = None) -> bytes:
    """The IMDF archive of ``doc``'s current map; ``key`` names the document in the ids
    (its ``name`` wins when set). Raises InputError without a georef or a plan."""
    georef = require_georef(doc, "IMDF")
    plan = indoor_plan(doc)
    if not plan.rooms and not plan.hallways:
        raise InputError("the IMDF export needs a plan with rooms or hallways; this one has none")
    features = imdf_features(plan, georef, doc.name or key)
    members: dict[str, Any] = {"manifest.json": manifest(created)}
    for kind in FEATURE_TYPES:
        members[f"{kind}.geojson"] = {"type": "FeatureCollection", "features": features[kind]}
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, content in members.items():
            text = json.dumps(content, ensure_ascii=False, allow_nan=False)
            info = zipfile.ZipInfo(name, date_time=_ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, text.encode("utf-8"))
    return buffer.getvalue()


def check_imdf(data: bytes) -> None:
    """Raise OutputError unless ``data`` reads back as the IMDF archive floored writes:
    a whole ZIP of ``manifest.json`` (version 1.0.0) and the feature files, each a
    FeatureCollection of features of its own type whose geometries shapely reads, with
    unique UUID ids and every ``*_id`` reference resolved."""
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            bad = archive.testzip()
            if bad is not None:
                raise OutputError(f"the IMDF archive's member {bad} has a wrong CRC")
            names = set(archive.namelist())
            files = {n: archive.read(n) for n in names}
    except zipfile.BadZipFile as exc:
        raise OutputError(f"the IMDF archive is not a ZIP: {exc}") from None
    want = {"manifest.json", *(f"{k}.geojson" for k in FEATURE_TYPES)}
    if names != want:
        raise OutputError(f"the IMDF archive holds {sorted(names)}, not {sorted(want)}")
    try:
        if json.loads(files["manifest.json"].decode("utf-8")).get("version") != "1.0.0":
            raise OutputError("the IMDF manifest's version is not 1.0.0")
        ids: dict[str, str] = {}
        refs: list[tuple[str, str]] = []
        for kind in FEATURE_TYPES:
            raw = files[f"{kind}.geojson"]
            check_geojson(raw)
            for feature in json.loads(raw.decode("utf-8"))["features"]:
                fid = feature.get("id")
                if feature.get("feature_type") != kind:
                    raise OutputError(f"{kind}.geojson holds a {feature.get('feature_type')!r}")
                if not isinstance(fid, str) or str(uuid.UUID(fid)) != fid or fid in ids:
                    raise OutputError(f"{kind}.geojson: id {fid!r} is not a new UUID")
                ids[fid] = kind
                refs.extend(_references(feature))
    except (ValueError, UnicodeDecodeError, KeyError, TypeError, AttributeError) as exc:
        raise OutputError(f"the IMDF archive would not read back: {exc}") from None
    for fid, kind in refs:
        if ids.get(fid) != kind:
            raise OutputError(f"a reference to {kind} {fid} that is not in the archive")


def _references(feature: dict[str, Any]) -> list[tuple[str, str]]:
    """(id, feature type) of every feature that ``feature`` refers to."""
    props = feature["properties"]
    out = [(props[f"{k}_id"], k) for k in ("address", "level") if props.get(f"{k}_id")]
    out += [(b, "building") for b in props.get("building_ids") or []]
    return out


def export_imdf(doc: Document, path: str | os.PathLike[str]) -> list[Path]:
    """Write the IMDF archive to ``path`` (all or nothing, after :func:`check_imdf`)."""
    target = Path(path)
    key = target.name.split(".")[0] or "floored"
    data = imdf_archive(doc, key)
    try:
        check_imdf(data)
    except OutputError as exc:
        exc.file = str(target)
        raise
    return write_all({target: data})
