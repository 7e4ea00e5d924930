"""Finding cues: the ``floored.cues`` entry points and plugin folders. Never raises.

As npe2's discover() and QGIS's plugin loader do, every broken plugin becomes a record
with its error (failed to import, declared wrongly, needs another API version) instead
of an exception; ``floored plugins`` lists them all.
"""

from __future__ import annotations

import importlib.util
import inspect
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from types import ModuleType

from floored.cues.api import API_VERSION, Cue, Param
from floored.errors import one_line_error

ENTRY_POINT_GROUP = "floored.cues"


@dataclass
class CueRecord:
    """What the registry knows of one cue, loaded or not."""

    id: str
    name: str
    version: str
    origin: str
    status: str  # "loaded", "failed", "incompatible" or "disabled"
    error: str = ""
    cue_class: type[Cue] | None = None

    @property
    def loaded(self) -> bool:
        """Whether the cue can run."""
        return self.status == "loaded"


def declaration_problem(cls: object) -> str | None:
    """Why ``cls`` is not a usable cue declaration, or None when it is."""
    if not (inspect.isclass(cls) and issubclass(cls, Cue)):
        return f"{cls!r} is not a subclass of floored.cues.Cue"
    for attr in ("id", "name"):
        value = getattr(cls, attr, None)
        if not isinstance(value, str) or not value.strip():
            return f"{cls.__name__}.{attr} must be a non-empty string"
    if not isinstance(getattr(cls, "version", None), str):
        return f"{cls.__name__}.version must be a string"
    if not isinstance(cls.order, int):
        return f"{cls.__name__}.order must be an integer"
    if inspect.isabstract(cls):
        return f"{cls.__name__} does not implement run()"
    params = getattr(cls, "params", ())
    if not isinstance(params, tuple | list) or not all(isinstance(p, Param) for p in params):
        return f"{cls.__name__}.params must be a tuple of floored.cues.Param"
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        return f"{cls.__name__}.params has duplicate names"
    for p in params:
        try:
            p.coerce(p.default)
        except Exception as exc:  # noqa: BLE001 - a bad declaration, reported
            return f"{cls.__name__} parameter {p.name}: default {p.default!r} is invalid ({exc})"
    return None


class Registry:
    """The cues of this process, by id, with a record of everything that failed."""

    def __init__(self) -> None:
        self.records: list[CueRecord] = []

    # -- building

    @classmethod
    def discover(
        cls,
        plugin_dirs: Iterable[str | Path] = (),
        entry_points_too: bool = True,
        disabled: Iterable[str] = (),
    ) -> Registry:
        """Every cue from the entry points and the given folders."""
        registry = cls()
        if entry_points_too:
            registry.load_entry_points()
        for folder in plugin_dirs:
            registry.load_folder(folder)
        for cue_id in disabled:
            registry.disable(cue_id)
        return registry

    def add(self, cue_class: object, origin: str) -> CueRecord:
        """Register one cue class after checking its declaration and API version."""
        ident = str(getattr(cue_class, "id", "") or getattr(cue_class, "__name__", "?"))
        name = str(getattr(cue_class, "name", ident))
        version = str(getattr(cue_class, "version", "?"))
        record = CueRecord(ident, name, version, origin, "loaded")
        problem = declaration_problem(cue_class)
        needed = getattr(cue_class, "api_version", None)
        if problem is not None:
            record.status, record.error = "failed", problem
        elif needed != API_VERSION:
            record.status = "incompatible"
            record.error = f"needs cue API {needed}, this floored has {API_VERSION}"
        elif any(r.id == ident and r.loaded for r in self.records):
            record.status, record.error = "failed", f"a cue with id {ident!r} is already loaded"
        else:
            record.cue_class = cue_class  # type: ignore[assignment]
        self.records.append(record)
        return record

    def add_failure(self, ident: str, origin: str, error: str) -> CueRecord:
        """Record a plugin that could not even be imported."""
        record = CueRecord(ident, ident, "?", origin, "failed", error)
        self.records.append(record)
        return record

    def load_entry_points(self) -> None:
        """Load every cue registered under the ``floored.cues`` entry-point group."""
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            dist = ep.dist.name if ep.dist is not None else "?"
            origin = "built-in" if dist == "floored" else f"package {dist}"
            try:
                obj = ep.load()
            except Exception as exc:  # noqa: BLE001 - never let a plugin take us down
                self.add_failure(ep.name, origin, one_line_error(exc))
                continue
            self.add(obj, origin)

    def load_folder(self, folder: str | Path) -> None:
        """Load the cues defined in every ``*.py`` file and package of a plugin folder."""
        folder = Path(folder)
        if not folder.is_dir():
            self.add_failure(folder.name, f"folder {folder}", "no such folder")
            return
        for path in sorted(folder.iterdir()):
            if path.name.startswith(("_", ".")):
                continue
            if path.suffix == ".py":
                target = path
            elif (path / "__init__.py").is_file():
                target = path / "__init__.py"
            else:
                continue
            origin = f"folder {path}"
            try:
                module = _import_file(path.stem if path.suffix == ".py" else path.name, target)
            except Exception as exc:  # noqa: BLE001 - a broken plugin is a record
                self.add_failure(path.stem, origin, one_line_error(exc))
                continue
            found = _cue_classes(module)
            if not found:
                self.add_failure(path.stem, origin, "defines no floored.cues.Cue subclass")
            for cue_class in found:
                self.add(cue_class, origin)

    def disable(self, cue_id: str) -> None:
        """Keep a loaded cue listed but out of every run."""
        for r in self.records:
            if r.id == cue_id and r.loaded:
                r.status = "disabled"

    # -- using

    def loaded(self) -> list[CueRecord]:
        """The runnable cues, in pipeline order (then by id)."""
        loaded = [r for r in self.records if r.loaded and r.cue_class is not None]
        return sorted(loaded, key=lambda r: (r.cue_class.order, r.id))  # type: ignore[union-attr]

    def get(self, cue_id: str) -> type[Cue]:
        """The class of a loaded cue (KeyError naming the loaded ones otherwise)."""
        for r in self.loaded():
            if r.id == cue_id:
                assert r.cue_class is not None
                return r.cue_class
        raise KeyError(cue_id)


def _import_file(name: str, path: Path) -> ModuleType:
    """Import a plugin file under a private module name."""
    module_name = f"floored_plugin_{name}"
    spec = importlib.util.spec_from_file_location(
        module_name, path, submodule_search_locations=None
    )
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot import {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(module_name, None)
        raise
    return module


def _cue_classes(module: ModuleType) -> list[type]:
    """Cue subclasses defined in ``module`` itself (not imported into it)."""
    return [
        obj
        for obj in vars(module).values()
        if inspect.isclass(obj)
        and issubclass(obj, Cue)
        and obj is not Cue
        and obj.__module__ == module.__name__
        and not obj.__name__.startswith("_")
    ]
