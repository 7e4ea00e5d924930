"""Typed cue options: one frozen dataclass per cue, each field declared with :func:`option`.

A cue's options are written once, in its ``Options`` dataclass. From it come the
editor's form (one widget kind per field type), ``floored optimize --set``, ``floored
plugins --params``, the README's tables and the static manifest that lets floored list
a plugin without importing it (:mod:`floored.cues.manifest`). :class:`OptionSpec` is
the plain description all of those share; the manifest stores it as JSON, so a cue's
options can be listed and checked before its code is imported.

Kinds, dispatched on the field's type: ``float`` (with a unit), ``int``, ``bool``,
:class:`Degrees` (an angle) and ``typing.Literal[...]`` (a choice of strings).

This module imports nothing heavy (no numpy, no shapely): discovery uses it.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from floored.errors import InputError

KINDS = ("float", "int", "bool", "angle", "choice")
"""The option kinds, one widget kind each in the editor."""

_META = "floored.option"
"""The field-metadata key under which :func:`option` keeps help, unit and range."""


class Degrees(float):
    """An angle in degrees: an option of this type is shown as an angle."""


def option(
    default: Any,
    help: str,
    *,
    unit: str = "",
    min: float | None = None,
    max: float | None = None,
    choices: tuple[str, ...] = (),
) -> Any:
    """A cue option field: its default, help text, unit and range, as field metadata.

    ``choices`` is for a ``str`` field; a ``Literal[...]`` field takes its choices from
    its type. ``unit`` for a :class:`Degrees` field is always ``deg``.
    """
    meta = {"help": help, "unit": unit, "min": min, "max": max, "choices": tuple(choices)}
    return dataclasses.field(default=default, metadata={_META: meta})


@dataclass(frozen=True)
class CueOptions:
    """The options every cue has; a cue's ``Options`` subclasses this (frozen too).

    Creating an instance checks every value against its declaration, so a filled
    options instance is always valid.
    """

    min_confidence: float = option(
        0.5, "the default policy accepts proposals at least this sure", min=0.0, max=1.0
    )

    def __post_init__(self) -> None:
        for spec in specs_of(type(self)):
            value = spec.coerce(getattr(self, spec.name), where=spec.name)
            object.__setattr__(self, spec.name, value)


COMMON = ("min_confidence",)
"""Options of :class:`CueOptions` itself, listed after a cue's own."""


@dataclass(frozen=True)
class OptionSpec:
    """One option as the form, ``--set``, ``--params`` and the manifest see it."""

    name: str
    kind: str
    default: Any
    help: str
    unit: str = ""
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] = ()

    def coerce(self, value: Any, where: str = "") -> Any:
        """``value`` (a string from the command line, or a Python value) checked and
        typed; :class:`InputError` naming ``where`` otherwise."""
        where = where or self.name
        out = _typed(self, value, where)
        if self.kind in ("float", "int", "angle"):
            if isinstance(out, float) and not math.isfinite(out):
                raise InputError("not a finite number", where=where)
            if self.minimum is not None and out < self.minimum:
                raise InputError(f"must be >= {self.minimum:g}", where=where)
            if self.maximum is not None and out > self.maximum:
                raise InputError(f"must be <= {self.maximum:g}", where=where)
        if self.kind == "choice" and out not in self.choices:
            raise InputError(f"expected one of {', '.join(self.choices)}, got {out!r}", where=where)
        return out

    def describe(self) -> str:
        """``NAME=DEFAULT UNIT (RANGE): HELP``, as ``floored plugins --params`` lists it."""
        rng = ""
        if self.choices:
            rng = " (" + " | ".join(self.choices) + ")"
        elif self.minimum is not None and self.maximum is not None:
            rng = f" ({self.minimum} .. {self.maximum})"
        elif self.minimum is not None:
            rng = f" (>= {self.minimum})"
        elif self.maximum is not None:
            rng = f" (<= {self.maximum})"
        unit = f" {self.unit}" if self.unit else ""
        return f"{self.name}={self.default}{unit}{rng}: {self.help}"

    def to_json(self) -> dict[str, Any]:
        """The manifest's form of this option."""
        out = dataclasses.asdict(self)
        out["choices"] = list(self.choices)
        return out

    @classmethod
    def from_json(cls, data: Any, where: str) -> OptionSpec:
        """An option from the manifest, checked (:class:`InputError` with its path)."""
        if not isinstance(data, dict):
            raise InputError("expected an object", where=where)
        unknown = set(data) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise InputError(f"unknown keys {sorted(unknown)}", where=where)
        for key in ("name", "kind", "help"):
            if not isinstance(data.get(key), str):
                raise InputError("expected a string", where=f"{where}.{key}")
        if data["kind"] not in KINDS:
            raise InputError(f"expected one of {', '.join(KINDS)}", where=f"{where}.kind")
        for key in ("minimum", "maximum"):
            v = data.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, int | float)):
                raise InputError("expected a number or null", where=f"{where}.{key}")
        choices = data.get("choices", [])
        if not isinstance(choices, list) or not all(isinstance(c, str) for c in choices):
            raise InputError("expected a list of strings", where=f"{where}.choices")
        spec = cls(
            name=data["name"],
            kind=data["kind"],
            default=data.get("default"),
            help=data["help"],
            unit=str(data.get("unit", "")),
            minimum=data.get("minimum"),
            maximum=data.get("maximum"),
            choices=tuple(choices),
        )
        strict = spec.default
        if (
            spec.kind in ("float", "angle")
            and isinstance(strict, int)
            and not isinstance(strict, bool)
        ):
            strict = float(strict)
        if not _is_kind(spec.kind, strict):
            raise InputError(
                f"default {spec.default!r} is not a {spec.kind}", where=f"{where}.default"
            )
        spec.coerce(strict, where=f"{where}.default")
        return dataclasses.replace(spec, default=strict)


def _is_kind(kind: str, value: Any) -> bool:
    """Whether ``value`` is already of ``kind`` (no conversion)."""
    if kind == "bool":
        return isinstance(value, bool)
    if kind == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if kind in ("float", "angle"):
        return isinstance(value, float)
    return isinstance(value, str)


_TRUE = ("1", "true", "yes", "on")
_FALSE = ("0", "false", "no", "off")


def _typed(spec: OptionSpec, value: Any, where: str) -> Any:
    """``value`` converted to the spec's kind: strings parsed, ints widened to floats,
    nothing else guessed (a float for an int option or a number for a bool is refused)."""
    kind = spec.kind
    bad = InputError(f"expected {_article(kind)}, got {value!r}", where=where)
    if kind == "bool":
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.strip().lower() in _TRUE + _FALSE:
            return value.strip().lower() in _TRUE
        raise bad
    if kind == "int":
        if isinstance(value, bool):
            raise bad
        if isinstance(value, int):
            return int(value)
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, str):
            try:
                return int(value.strip())
            except ValueError:
                raise bad from None
        raise bad
    if kind in ("float", "angle"):
        if isinstance(value, bool) or not isinstance(value, int | float | str):
            raise bad
        try:
            out = float(value)
        except ValueError:
            raise bad from None
        return Degrees(out) if kind == "angle" else out
    if not isinstance(value, str):
        raise bad
    return value


def _article(kind: str) -> str:
    return {"int": "an integer", "angle": "an angle in degrees", "choice": "a choice"}.get(
        kind, f"a {kind}"
    )


def specs_of(options_class: type) -> tuple[OptionSpec, ...]:
    """The options of a dataclass of cue options, its own first, the common ones last.

    Raises :class:`TypeError` for a field whose type has no option kind, or that was not
    declared with :func:`option` (a declaration error, recorded by the registry)."""
    cached = options_class.__dict__.get("_floored_specs")
    if cached is not None:
        return cached
    if not (isinstance(options_class, type) and dataclasses.is_dataclass(options_class)):
        raise TypeError(f"{options_class!r} is not a dataclass")
    hints = typing.get_type_hints(options_class)
    own, common = [], []
    for f in dataclasses.fields(options_class):
        meta = f.metadata.get(_META)
        if meta is None:
            raise TypeError(f"option {f.name} is not declared with floored.cues.option()")
        kind, choices = _kind_of(hints[f.name], meta["choices"], f.name)
        unit = "deg" if kind == "angle" else meta["unit"]
        spec = OptionSpec(
            f.name, kind, f.default, meta["help"], unit, meta["min"], meta["max"], choices
        )
        (common if f.name in COMMON else own).append(spec)
    specs = (*own, *common)
    setattr(options_class, "_floored_specs", specs)  # noqa: B010 - a frozen dataclass
    return specs


def _kind_of(hint: Any, choices: tuple[str, ...], name: str) -> tuple[str, tuple[str, ...]]:
    """The option kind of a field type (and its choices)."""
    if typing.get_origin(hint) is Literal:
        values = typing.get_args(hint)
        if not values or not all(isinstance(v, str) for v in values):
            raise TypeError(f"option {name}: a Literal of strings, got {hint!r}")
        return "choice", tuple(values)
    if hint is bool:
        return "bool", ()
    if hint is int:
        return "int", ()
    if hint is Degrees:
        return "angle", ()
    if hint is float:
        return "float", ()
    if hint is str and choices:
        return "choice", tuple(choices)
    raise TypeError(
        f"option {name}: type {getattr(hint, '__name__', hint)!r} is not one of float, "
        "int, bool, Degrees, Literal[...] (or str with choices)"
    )


def declaration_problem(options_class: type) -> str | None:
    """Why ``options_class`` is not a usable options dataclass, or None."""
    if not (isinstance(options_class, type) and issubclass(options_class, CueOptions)):
        return "Options must be a dataclass subclassing floored.cues.CueOptions"
    if not options_class.__dataclass_params__.frozen:  # type: ignore[attr-defined]
        return "Options must be a frozen dataclass (@dataclass(frozen=True))"
    try:
        specs = specs_of(options_class)
        for spec in specs:
            spec.coerce(spec.default)
    except TypeError as exc:
        return str(exc)
    except InputError as exc:
        return f"option {exc}"
    return None


def fill(
    options_class: type[CueOptions],
    values: CueOptions | Mapping[str, Any] | None = None,
    cue_id: str = "",
) -> CueOptions:
    """An instance of ``options_class``: the defaults overlaid with ``values`` (strings
    from ``--set`` or Python values), each checked. An unknown name lists the known."""
    if isinstance(values, options_class):
        return values
    if isinstance(values, CueOptions):
        values = dataclasses.asdict(values)
    return options_class(**check_values(specs_of(options_class), values or {}, cue_id))


def check_values(
    specs: tuple[OptionSpec, ...], values: Mapping[str, Any], cue_id: str = ""
) -> dict[str, Any]:
    """``values`` checked against ``specs`` and typed; :class:`InputError` for an
    unknown name (listing the known ones) or a bad value, naming ``CUE.NAME``."""
    declared = {s.name: s for s in specs}
    out = {}
    for name, value in values.items():
        where = f"{cue_id}.{name}" if cue_id else name
        if name not in declared:
            raise InputError(f"unknown parameter (known: {', '.join(declared)})", where=where)
        out[name] = declared[name].coerce(value, where=where)
    return out


def markdown_table(specs: tuple[OptionSpec, ...]) -> str:
    """The README's table of a cue's options (``README.md``, "The structure cues"),
    generated so that it cannot drift from the dataclass."""
    lines = ["| option | kind | default | range | help |", "| --- | --- | --- | --- | --- |"]
    for s in specs:
        if s.choices:
            rng = " \\| ".join(f"`{c}`" for c in s.choices)
        elif s.minimum is not None or s.maximum is not None:
            lo = "" if s.minimum is None else f"{s.minimum:g}"
            hi = "" if s.maximum is None else f"{s.maximum:g}"
            rng = f"{lo} .. {hi}"
        else:
            rng = ""
        unit = f" {s.unit}" if s.unit else ""
        lines.append(f"| `{s.name}` | {s.kind} | {s.default}{unit} | {rng} | {s.help} |")
    return "\n".join(lines)
