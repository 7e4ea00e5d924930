"""The static manifest of a cue package: what floored lists without importing the cue.

As npe2 reads a plugin's validated ``napari.yaml`` instead of importing it, floored
reads ``floored-cues.json`` from the folder of the module an entry point names
(``floored_diagonals/cue.py`` -> ``floored_diagonals/floored-cues.json``): each cue's
entry point, id, name, version, API version, order, description and options. The cue's
code is imported only when it first runs, and then checked against its manifest.

The manifest is generated from the code, never written by hand, so every default is
still written once, in the cue's ``Options`` dataclass::

    python -m floored.cues.manifest --dist floored-diagonals     # write it
    python -m floored.cues.manifest --dist floored-diagonals --check

A test (``tests/cues/test_manifest.py``, and one in each plugin) runs the check. Like
:mod:`floored.cues.options`, this module imports nothing heavy.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import importlib.machinery
import importlib.util
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from floored.cues.options import OptionSpec
from floored.errors import InputError

MANIFEST_NAME = "floored-cues.json"
MANIFEST_VERSION = 1
ENTRY_POINT_GROUP = "floored.cues"


@dataclass(frozen=True)
class CueManifest:
    """One cue as its package's manifest declares it."""

    entry: str
    """The entry point's object reference, ``module:Class``."""
    id: str
    name: str
    version: str
    api_version: int
    order: int
    description: str
    options: tuple[OptionSpec, ...]

    def to_json(self) -> dict[str, Any]:
        """The manifest's form of this cue."""
        out = dataclasses.asdict(self)
        out["options"] = [o.to_json() for o in self.options]
        return out


_CUE_FIELDS = {"entry": str, "id": str, "name": str, "version": str, "description": str}


def parse_manifest(data: Any, where: str = "manifest") -> list[CueManifest]:
    """The cues of a manifest's JSON, checked (:class:`InputError` with the JSON path)."""
    if not isinstance(data, dict):
        raise InputError("expected an object", where=where)
    if data.get("manifest_version") != MANIFEST_VERSION:
        raise InputError(
            f"expected {MANIFEST_VERSION}, got {data.get('manifest_version')!r}",
            where=f"{where}.manifest_version",
        )
    cues = data.get("cues")
    if not isinstance(cues, list):
        raise InputError("expected a list", where=f"{where}.cues")
    out = []
    for i, cue in enumerate(cues):
        at = f"{where}.cues[{i}]"
        if not isinstance(cue, dict):
            raise InputError("expected an object", where=at)
        for key, kind in _CUE_FIELDS.items():
            if not isinstance(cue.get(key), kind):
                raise InputError("expected a string", where=f"{at}.{key}")
        for key in ("api_version", "order"):
            value = cue.get(key)
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError("expected an integer", where=f"{at}.{key}")
        if not isinstance(cue.get("options"), list):
            raise InputError("expected a list", where=f"{at}.options")
        options = tuple(
            OptionSpec.from_json(o, f"{at}.options[{k}]") for k, o in enumerate(cue["options"])
        )
        out.append(CueManifest(**{**cue, "options": options}))
    return out


def read_manifest(path: Path) -> list[CueManifest]:
    """The cues of the manifest file ``path`` (:class:`InputError` naming the place)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"cannot read it: {exc}", where=str(path)) from None
    return parse_manifest(data, where=path.name)


def manifest_of(cue_class: type, entry: str) -> CueManifest:
    """The manifest entry of an imported cue class (a version-1 class through its
    adapter)."""
    from floored.cues.v1 import as_v2, is_v1

    cls = as_v2(cue_class)
    return CueManifest(
        entry=entry,
        id=cls.id,
        name=cls.name,
        version=cls.version,
        api_version=1 if is_v1(cue_class) else int(cue_class.api_version),
        order=cls.order,
        description=cls.description,
        options=tuple(cls.option_specs()),
    )


def mismatch(declared: CueManifest, actual: CueManifest) -> str | None:
    """What differs between a manifest entry and the imported class's, or None."""
    for f in dataclasses.fields(CueManifest):
        a, b = getattr(declared, f.name), getattr(actual, f.name)
        if a != b:
            if f.name == "options":
                names = {o.name for o in a} ^ {o.name for o in b}
                changed = names or {x.name for x in a for y in b if x.name == y.name and x != y}
                return f"options differ ({', '.join(sorted(changed))})"
            return f"{f.name} is {b!r} in the code, {a!r} in the manifest"
    return None


# -- finding a module without importing it


def locate(module: str) -> importlib.machinery.ModuleSpec | None:
    """The spec of ``module`` without importing it or its packages (None: not found).

    ``importlib.util.find_spec`` imports a dotted name's parents, which for a plugin
    package is its ``__init__`` (and whatever that imports); this walks the path
    instead, so a missing module is found missing without running any plugin code."""
    parts = module.split(".")
    try:
        if parts[0] in sys.modules and sys.modules[parts[0]].__spec__ is not None:
            spec = sys.modules[parts[0]].__spec__
        else:
            spec = importlib.util.find_spec(parts[0])  # top level: imports nothing
        for k in range(1, len(parts)):
            if spec is None or not spec.submodule_search_locations:
                return None
            name = ".".join(parts[: k + 1])
            spec = importlib.machinery.PathFinder.find_spec(
                name, list(spec.submodule_search_locations)
            )
    except (ImportError, ValueError):
        return None
    return spec


def manifest_path(module: str) -> Path | None:
    """Where the manifest of the package holding ``module`` is (None: module not found)."""
    spec = locate(module)
    if spec is None or not spec.origin or not spec.has_location:
        return None
    return Path(spec.origin).parent / MANIFEST_NAME


# -- generating


def import_entry(entry: str) -> type:
    """Import the object an entry point names (``module:attr``)."""
    module, _, attr = entry.partition(":")
    obj: Any = importlib.import_module(module)
    for part in attr.split(".") if attr else ():
        obj = getattr(obj, part)
    return obj


def generated(entries: Sequence[str]) -> dict[Path, dict[str, Any]]:
    """The manifests of these entry points, by file: imports each cue."""
    out: dict[Path, dict[str, Any]] = {}
    for entry in entries:
        path = manifest_path(entry.partition(":")[0])
        if path is None:
            raise InputError("module not found", where=entry)
        doc = out.setdefault(path, {"manifest_version": MANIFEST_VERSION, "cues": []})
        doc["cues"].append(manifest_of(import_entry(entry), entry).to_json())
    return out


def dist_entries(dist: str) -> list[str]:
    """The ``floored.cues`` entry points of an installed distribution."""
    eps = [ep for ep in entry_points(group=ENTRY_POINT_GROUP) if ep.dist and ep.dist.name == dist]
    return [ep.value for ep in eps]


def dumps(doc: dict[str, Any]) -> str:
    """A manifest's text, as written (stable, so that a check can compare texts)."""
    return json.dumps(doc, indent=2, ensure_ascii=False) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m floored.cues.manifest``: write or check the manifests of cue entries."""
    parser = argparse.ArgumentParser(
        prog="python -m floored.cues.manifest",
        description="Write (or --check) floored-cues.json beside each cue's module, "
        "generated from the cue classes.",
    )
    parser.add_argument("entries", nargs="*", metavar="MODULE:CLASS")
    parser.add_argument("--dist", action="append", default=[], help="every cue of a distribution")
    parser.add_argument("--check", action="store_true", help="exit 1 if a manifest is stale")
    parser.add_argument(
        "--readme",
        metavar="FILE",
        help="also write (or --check) each cue's option table in FILE, between "
        "'<!-- options: CUE -->' and '<!-- /options -->'",
    )
    args = parser.parse_args(argv)
    entries = [*args.entries, *(e for d in args.dist for e in dist_entries(d))]
    if not entries:
        parser.error("no cue entries (name MODULE:CLASS or --dist DIST)")
    stale = 0
    if args.readme:
        stale += _readme(Path(args.readme), entries, args.check)
    for path, doc in generated(entries).items():
        text = dumps(doc)
        old = path.read_text(encoding="utf-8") if path.is_file() else None
        if args.check:
            if old != text:
                print(f"stale: {path}", file=sys.stderr)
                stale += 1
        elif old != text:
            path.write_text(text, encoding="utf-8")
            print(f"wrote {path}")
    return 1 if stale else 0


def readme_tables(text: str, tables: dict[str, str]) -> str:
    """``text`` with the table between ``<!-- options: ID -->`` and ``<!-- /options -->``
    replaced by ``tables[ID]``, for every ID marked in it."""
    out, rest = [], text
    while (start := rest.find("<!-- options: ")) >= 0:
        head_end = rest.index("-->", start) + 3
        cue_id = rest[start + len("<!-- options: ") : head_end - 3].strip()
        end = rest.index("<!-- /options -->", head_end)
        out.append(rest[:head_end] + "\n" + tables.get(cue_id, "(unknown cue)") + "\n")
        rest = rest[end:]
    return "".join(out) + rest


def _readme(path: Path, entries: Sequence[str], check: bool) -> int:
    """Write or check the option tables of ``path``; 1 if stale (when checking)."""
    from floored.cues.options import markdown_table
    from floored.cues.v1 import as_v2

    tables = {}
    for entry in entries:
        cls = as_v2(import_entry(entry))
        tables[cls.id] = markdown_table(cls.option_specs())
    old = path.read_text(encoding="utf-8")
    new = readme_tables(old, tables)
    if new == old:
        return 0
    if check:
        print(f"stale option tables: {path}", file=sys.stderr)
        return 1
    path.write_text(new, encoding="utf-8")
    print(f"wrote the option tables of {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
