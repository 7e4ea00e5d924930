"""JSON Schemas (draft 2020-12) of the IMDF 1.0.0 files floored writes, written from OGC
Community Standard 20-094: one per file of the archive (``manifest.json`` and each
``<feature type>.geojson``, a FeatureCollection), sharing the value types of
``defs.json``. Every MUST rule of the standard that applies to these features and that a
schema can state is in them: required members and property keys, geometry types,
categories, id, label and language formats. Rules about geometry (closed valid rings, an
opening on its unit's boundary, a level containing its units) and references between
features are checked with shapely in the tests.

They ship with the package (``package-data`` in pyproject.toml); validate with any
draft 2020-12 validator, e.g. ``jsonschema`` with a ``referencing`` registry of
:func:`schemas` (``$ref`` to ``defs.json`` resolves by each schema's ``$id``).
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Any

FILES = ("manifest", "address", "venue", "building", "footprint", "level", "unit", "opening")
"""The schemas of the archive's files, by the file's stem; ``defs`` holds shared types."""


@cache
def _load(name: str) -> str:
    return resources.files(__package__).joinpath(f"{name}.json").read_text(encoding="utf-8")


def schema(name: str) -> dict[str, Any]:
    """The schema of one archive file (``"unit"`` for unit.geojson) or ``"defs"``."""
    return json.loads(_load(name))


def schemas() -> dict[str, dict[str, Any]]:
    """Every schema by name, ``defs`` included (a fresh copy each call)."""
    return {name: schema(name) for name in ("defs", *FILES)}
