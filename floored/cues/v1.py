"""Cue API version 1, kept loading through an adapter.

A version-1 cue declares ``params``, a tuple of :class:`Param`, and receives them as a
``dict`` in ``run(doc, params, feedback)`` and ``accepts(proposal, params)``. The
registry turns such a class into a version-2 cue with :func:`adapt`: its ``Options``
dataclass is made from the ``Param`` declarations, and its ``run`` and ``accepts`` get
``dataclasses.asdict(options)``, the dict they were written for. The adapted class is a
subclass, so the plugin's own class attributes and methods stay as they were.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from floored.cues.options import COMMON, CueOptions, Degrees, option

PARAM_TYPES = ("float", "int", "bool", "choice")


@dataclass(frozen=True)
class Param:
    """A version-1 cue parameter (version 2 declares an ``Options`` dataclass)."""

    name: str
    type: str
    default: Any
    help: str
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] = ()
    unit: str = ""


def is_v1(cls: type) -> bool:
    """Whether ``cls`` is written for cue API 1: it says so, or it declares ``params``."""
    return getattr(cls, "api_version", None) == 1 or bool(getattr(cls, "params", ()))


def params_problem(cls: type) -> str | None:
    """Why a version-1 class's ``params`` are not usable, or None."""
    params = getattr(cls, "params", ())
    if not isinstance(params, tuple | list) or not all(isinstance(p, Param) for p in params):
        return f"{cls.__name__}.params must be a tuple of floored.cues.Param"
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        return f"{cls.__name__}.params has duplicate names"
    for p in params:
        if p.type not in PARAM_TYPES:
            return f"{cls.__name__} parameter {p.name}: unknown type {p.type!r} (one of {', '.join(PARAM_TYPES)})"
    if "Options" in vars(cls):
        return f"{cls.__name__} declares both params (API 1) and Options (API 2)"
    return None


def options_from_params(cls: type) -> type[CueOptions]:
    """A frozen options dataclass made from a version-1 cue's ``params``."""
    fields = []
    for p in getattr(cls, "params", ()):
        if p.name in COMMON:
            kind: Any = float
        elif p.type == "choice":
            kind = Literal[tuple(p.choices)]  # type: ignore[valid-type]
        elif p.type == "float" and p.unit == "deg":
            kind = Degrees
        else:
            kind = {"float": float, "int": int, "bool": bool}[p.type]
        spec = option(p.default, p.help, unit=p.unit, min=p.minimum, max=p.maximum)
        fields.append((p.name, kind, spec))
    made = dataclasses.make_dataclass(
        f"{cls.__name__}Options", fields, bases=(CueOptions,), frozen=True
    )
    made.__module__ = __name__  # so that its field types resolve
    return made


def adapt(cls: type) -> type:
    """A version-2 cue class that runs the version-1 class ``cls``."""
    options_class = options_from_params(cls)

    def run(self, doc, options, feedback):  # noqa: ANN001, ANN202 - the v1 signature
        return cls.run(self, doc, dataclasses.asdict(options), feedback)

    from floored.cues.api import Cue

    own_policy = cls.accepts is not Cue.accepts

    def accepts(self, proposal, options):  # noqa: ANN001, ANN202
        if not own_policy:
            return Cue.accepts(self, proposal, options)
        return cls.accepts(self, proposal, dataclasses.asdict(options))

    return type(
        cls.__name__,
        (cls,),
        {
            "__module__": cls.__module__,
            "__doc__": cls.__doc__,
            "__qualname__": cls.__qualname__,
            "Options": options_class,
            "api_version": 2,
            "adapted_from": cls,
            "run": run,
            "accepts": accepts,
        },
    )


_ADAPTED: dict[type, type] = {}


def as_v2(cls: type) -> type:
    """``cls`` itself for a version-2 cue; its adapter (made once) for a version-1 cue."""
    if getattr(cls, "adapted_from", None) is not None or not is_v1(cls):
        return cls
    if cls not in _ADAPTED:
        _ADAPTED[cls] = adapt(cls)
    return _ADAPTED[cls]
