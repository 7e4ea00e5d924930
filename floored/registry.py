"""Finding cues: the ``floored.cues`` entry points and plugin folders. Never raises.

As npe2's discover() and QGIS's plugin loader do, every broken plugin becomes a record
with its error (a broken manifest, a missing module, an option of the wrong type,
failed to import, declared wrongly, needs another API version) instead of an
exception; ``floored plugins`` lists them all.

Discovery does not import installed cues. An entry point's cue is read from the static
manifest beside its module (:mod:`floored.cues.manifest`): its id, name, version, API
version, order and options. Its code is imported when it first runs
(:meth:`CueRecord.load`), and then checked against the manifest. A package without a
manifest (an API-1 plugin) is imported at discovery, as before. The ``.py`` files and
packages of a plugin folder (``--plugins DIR``) have no manifest and are imported at
discovery.

Importing a plugin is contained (:func:`floored.cues.contain.contained`): it runs in a
worker thread with a time limit, so a module that calls ``sys.exit`` or sleeps forever
at import becomes a failed record, and what it prints is kept in the record instead of
mixing into the listing.
"""

from __future__ import annotations

import importlib.util
import inspect
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from pathlib import Path
from types import ModuleType
from typing import Any

from floored.cues.api import SUPPORTED_API_VERSIONS, Cue
from floored.cues.contain import contained
from floored.cues.manifest import (
    ENTRY_POINT_GROUP,
    CueManifest,
    import_entry,
    manifest_of,
    manifest_path,
    mismatch,
    read_manifest,
)
from floored.cues.options import OptionSpec
from floored.cues.options import declaration_problem as options_problem
from floored.cues.v1 import as_v2, is_v1, params_problem
from floored.errors import InputError

__all__ = ["ENTRY_POINT_GROUP", "CueRecord", "Registry", "declaration_problem"]

IMPORT_TIMEOUT = 120.0
"""Seconds a plugin's import may take before it is recorded as failed."""


@dataclass
class CueRecord:
    """What the registry knows of one cue, imported or not."""

    id: str
    name: str
    version: str
    origin: str
    status: str  # "loaded", "failed", "incompatible" or "disabled"
    error: str = ""
    cls: type[Cue] | None = None
    """The cue class once imported (version-1 classes through their adapter)."""
    output: str = ""
    """What importing its module wrote to standard output or error (captured)."""
    order: int = 100
    description: str = ""
    options: tuple[OptionSpec, ...] = ()
    """The cue's options, from its manifest or its class: the form, --set, --params."""
    api_version: int = 2
    note: str = ""
    """Something worth knowing that is no error (no manifest, imported at discovery)."""
    manifest: CueManifest | None = field(default=None, repr=False)
    loader: Callable[[], Any] | None = field(default=None, repr=False)
    """Imports the cue class, for a cue known from its manifest only."""
    import_timeout: float | None = None

    @property
    def loaded(self) -> bool:
        """Whether the cue can run ("loaded": declared well; its code may still be
        imported only when it first runs)."""
        return self.status == "loaded"

    @property
    def imported(self) -> bool:
        """Whether the cue's code has been imported."""
        return self.cls is not None

    @property
    def cue_class(self) -> type[Cue] | None:
        """The cue class, imported now if need be (None when that failed: the record
        then says why)."""
        return self.load()

    def load(self) -> type[Cue] | None:
        """Import the cue's code (contained, once) and check it against its manifest."""
        if self.cls is not None or self.loader is None or self.status == "failed":
            return self.cls
        loader, self.loader = self.loader, None
        outcome = contained(loader, self.import_timeout, f"import {self.id}")
        self.output += outcome.output
        if not outcome.ok:
            self.status, self.error = "failed", _at_import(outcome.error)
            return None
        problem = declaration_problem(outcome.value)
        if problem is None and self.manifest is not None:
            actual = manifest_of(outcome.value, self.manifest.entry)  # type: ignore[arg-type]
            differs = mismatch(self.manifest, actual)
            if differs is not None:
                problem = (
                    f"the code does not match its manifest: {differs} "
                    "(python -m floored.cues.manifest writes it again)"
                )
        if problem is not None:
            self.status, self.error = "failed", problem
            return None
        self.cls = as_v2(outcome.value)  # type: ignore[arg-type]
        return self.cls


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
    if is_v1(cls):
        problem = params_problem(cls)
        if problem is not None:
            return problem
    else:
        problem = options_problem(cls.Options)
        if problem is not None:
            return f"{cls.__name__}.{problem}"
    try:
        as_v2(cls).options()
    except Exception as exc:  # noqa: BLE001 - a bad declaration, reported
        return f"{cls.__name__}: its option defaults are invalid ({exc})"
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
        """Register one imported cue class after checking its declaration and API
        version (a version-1 class is registered through its adapter)."""
        ident = str(getattr(cue_class, "id", "") or getattr(cue_class, "__name__", "?"))
        name = str(getattr(cue_class, "name", ident))
        version = str(getattr(cue_class, "version", "?"))
        record = CueRecord(ident, name, version, origin, "loaded")
        needed = getattr(cue_class, "api_version", None)
        problem = declaration_problem(cue_class)
        if needed not in SUPPORTED_API_VERSIONS and not (
            inspect.isclass(cue_class) and is_v1(cue_class)
        ):
            record.status = "incompatible"
            record.error = f"needs cue API {needed}, this floored has {_supported()}"
        elif problem is not None:
            record.status, record.error = "failed", problem
        elif self._taken(ident):
            record.status, record.error = "failed", f"a cue with id {ident!r} is already loaded"
        else:
            adapted = as_v2(cue_class)  # type: ignore[arg-type]
            record.cls = adapted
            record.order = adapted.order
            record.description = adapted.description
            record.options = adapted.option_specs()
            record.api_version = 1 if is_v1(cue_class) else 2  # type: ignore[arg-type]
        self.records.append(record)
        return record

    def add_manifest(
        self, m: CueManifest, origin: str, loader: Callable[[], Any], timeout: float | None
    ) -> CueRecord:
        """Register a cue known from its manifest; its code is imported when it first runs."""
        record = CueRecord(m.id, m.name, m.version, origin, "loaded", manifest=m)
        record.order, record.description, record.options = m.order, m.description, m.options
        record.api_version = m.api_version
        if m.api_version not in SUPPORTED_API_VERSIONS:
            record.status = "incompatible"
            record.error = f"needs cue API {m.api_version}, this floored has {_supported()}"
        elif self._taken(m.id):
            record.status, record.error = "failed", f"a cue with id {m.id!r} is already loaded"
        else:
            record.loader, record.import_timeout = loader, timeout
        self.records.append(record)
        return record

    def _taken(self, ident: str) -> bool:
        return any(r.id == ident and r.loaded for r in self.records)

    def add_failure(self, ident: str, origin: str, error: str, output: str = "") -> CueRecord:
        """Record a plugin that could not even be read or imported."""
        record = CueRecord(ident, ident, "?", origin, "failed", error, output=output)
        self.records.append(record)
        return record

    def load_entry_points(self) -> None:
        """Register every cue of the ``floored.cues`` entry-point group, from the
        manifests beside their modules (imported only when a package has none)."""
        manifests: dict[Path, list[CueManifest] | str] = {}
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            dist = ep.dist.name if ep.dist is not None else "?"
            origin = "built-in" if dist == "floored" else f"package {dist}"
            # floored's own cues are imported directly: trusted, and their first import
            # (shapely, scikit-learn) may well take longer than a short time limit
            timeout = None if dist == "floored" else self.import_timeout
            self.add_entry_point(ep.name, ep.value, origin, timeout, manifests)

    def add_entry_point(
        self,
        name: str,
        entry: str,
        origin: str,
        timeout: float | None = IMPORT_TIMEOUT,
        manifests: dict[Path, list[CueManifest] | str] | None = None,
    ) -> None:
        """Register the cue of one entry point (``name = "module:Class"``) from the
        manifest beside its module, without importing it; a package without a manifest
        is imported (contained) to be read. ``manifests`` caches the files read."""
        manifests = {} if manifests is None else manifests
        module = entry.partition(":")[0]
        path = manifest_path(module)
        if path is None:
            self.add_failure(name, origin, f"module {module} not found (entry point {entry})")
            return
        if not path.is_file():  # no manifest: an API-1 package, imported to be read
            loaded = contained(lambda: import_entry(entry), timeout, f"import {name}")
            if not loaded.ok:
                self.add_failure(name, origin, _at_import(loaded.error), loaded.output)
                return
            record = self.add(loaded.value, origin)
            record.output = loaded.output
            record.note = f"no {path.name}: imported at discovery"
            return
        if path not in manifests:
            try:
                manifests[path] = read_manifest(path)
            except InputError as exc:
                manifests[path] = f"broken manifest {path}: {exc}"
        found = manifests[path]
        if isinstance(found, str):
            self.add_failure(name, origin, found)
            return
        mine = [m for m in found if m.entry == entry]
        if not mine:
            self.add_failure(name, origin, f"manifest {path} does not list {entry}")
            return
        self.add_manifest(mine[0], origin, lambda: import_entry(entry), timeout)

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
        """The runnable cues, in pipeline order (then by id). Imports nothing."""
        return sorted((r for r in self.records if r.loaded), key=lambda r: (r.order, r.id))

    def get(self, cue_id: str) -> type[Cue]:
        """The class of a loaded cue, imported now if need be (KeyError otherwise)."""
        for r in self.loaded():
            if r.id == cue_id:
                cls = r.load()
                if cls is not None:
                    return cls
        raise KeyError(cue_id)


def _supported() -> str:
    return " and ".join(str(v) for v in SUPPORTED_API_VERSIONS)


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
