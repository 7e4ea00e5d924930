"""Finding cues: the ``floored.cues`` entry points and plugin folders. Never raises.

As npe2's discover() and QGIS's plugin loader do, every broken plugin becomes a record
with its error (failed to import, declared wrongly, needs another API version) instead
of an exception; ``floored plugins`` lists them all.

Importing a plugin is contained (:func:`floored.cues.contain.contained`): it runs in a
worker thread with a time limit, so a module that calls ``sys.exit`` or sleeps forever
at import becomes a failed record, and what it prints is kept in the record instead of
mixing into the listing.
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
from floored.cues.contain import contained

ENTRY_POINT_GROUP = "floored.cues"

IMPORT_TIMEOUT = 120.0
"""Seconds a plugin's import may take before it is recorded as failed."""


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
    output: str = ""
    """What importing its module wrote to standard output or error (captured)."""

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

    def __init__(self, import_timeout: float | None = IMPORT_TIMEOUT) -> None:
        self.records: list[CueRecord] = []
        self.import_timeout = import_timeout
        """Seconds each plugin module's import may take (None: no limit)."""

    # -- building

    @classmethod
    def discover(
        cls,
        plugin_dirs: Iterable[str | Path] = (),
        entry_points_too: bool = True,
        disabled: Iterable[str] = (),
        import_timeout: float | None = IMPORT_TIMEOUT,
    ) -> Registry:
        """Every cue from the entry points and the given folders."""
        registry = cls(import_timeout)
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

    def add_failure(self, ident: str, origin: str, error: str, output: str = "") -> CueRecord:
        """Record a plugin that could not even be imported."""
        record = CueRecord(ident, ident, "?", origin, "failed", error, output=output)
        self.records.append(record)
        return record

    def load_entry_points(self) -> None:
        """Load every cue registered under the ``floored.cues`` entry-point group."""
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            dist = ep.dist.name if ep.dist is not None else "?"
            origin = "built-in" if dist == "floored" else f"package {dist}"
            # floored's own cues are imported directly: trusted, and their first import
            # (shapely, scikit-learn) may well take longer than a short time limit
            timeout = None if dist == "floored" else self.import_timeout
            loaded = contained(ep.load, timeout, f"import {ep.name}")
            if not loaded.ok:
                self.add_failure(ep.name, origin, _at_import(loaded.error), loaded.output)
                continue
            self.add(loaded.value, origin).output = loaded.output

    def load_folder(self, folder: str | Path) -> None:
        """Load the cues defined in every ``*.py`` file and package of a plugin folder,
        each import in a worker with :attr:`import_timeout`."""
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
            name = path.stem if path.suffix == ".py" else path.name
            imported = contained(
                lambda name=name, target=target: _import_file(name, target),
                self.import_timeout,
                f"import {name}",
            )
            if not imported.ok:
                if imported.timed_out:  # still running: let no one else find it half-made
                    sys.modules.pop(_module_name(name), None)
                self.add_failure(path.stem, origin, _at_import(imported.error), imported.output)
                continue
            assert imported.value is not None
            found = _cue_classes(imported.value)
            if not found:
                self.add_failure(
                    path.stem, origin, "defines no floored.cues.Cue subclass", imported.output
                )
            for cue_class in found:
                self.add(cue_class, origin).output = imported.output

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


def _at_import(error: str) -> str:
    """An import's failure, saying that it happened at import where the error does not."""
    if error.startswith("did not finish"):
        return f"import {error}"
    if error.startswith(("called sys.exit", "raised KeyboardInterrupt")):
        return f"{error} at import"
    return error


def _module_name(name: str) -> str:
    """The private module name a plugin file is imported under."""
    return f"floored_plugin_{name}"


def _import_file(name: str, path: Path) -> ModuleType:
    """Import a plugin file under a private module name."""
    module_name = _module_name(name)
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
