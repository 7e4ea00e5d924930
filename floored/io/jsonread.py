"""Typed access to parsed JSON that names the JSON path of anything wrong.

Every function takes the value and its path (``landmarks[3].samples.phi``) and raises
:class:`~floored.errors.InputError` with that path; nothing else escapes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floored.errors import InputError


def child(path: str, key: str | int) -> str:
    """The JSON path of ``key`` below ``path``; a key that is not printable text (a
    newline, a lone surrogate) is shown escaped, so that an error stays one line."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    if not key.isprintable() or not key:
        key = printable(key)
    return f"{path}.{key}" if path else key


def printable(text: str) -> str:
    """``text`` quoted, with every control character and lone surrogate escaped."""
    return repr(text)


def unicode_text(value: str, path: str) -> str:
    """Require text that is valid Unicode: JSON's ``\\ud800`` escape gives a lone
    surrogate, which no UTF-8 file (ours included) can hold."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:
        code = ord(value[exc.start])
        raise InputError(
            f"not valid Unicode: a lone surrogate U+{code:04X} at character {exc.start}",
            where=path,
        ) from None
    return value


def obj(value: Any, path: str) -> dict[str, Any]:
    """Require a JSON object."""
    if not isinstance(value, dict):
        raise InputError(f"expected an object, got {type_name(value)}", where=path or "top level")
    return value


def required(mapping: dict[str, Any], key: str, path: str) -> Any:
    """The value at ``key``, which must be present."""
    if key not in mapping:
        raise InputError(f"missing required key {key!r}", where=path or "top level")
    return mapping[key]


def array(value: Any, path: str) -> list[Any]:
    """Require a JSON array."""
    if not isinstance(value, list):
        raise InputError(f"expected a list, got {type_name(value)}", where=path)
    return value


def string(value: Any, path: str) -> str:
    """Require a non-empty string."""
    if not isinstance(value, str) or not value:
        raise InputError(f"expected a non-empty string, got {type_name(value)}", where=path)
    return unicode_text(value, path)


def optional_string(mapping: dict[str, Any], key: str, path: str) -> str | None:
    """A string at ``key`` if present (null counts as absent)."""
    value = mapping.get(key)
    return None if value is None else string(value, child(path, key))


def choice(value: Any, options: tuple[str, ...], path: str) -> str:
    """Require one of the given strings."""
    if value not in options:
        allowed = ", ".join(repr(o) for o in options)
        raise InputError(f"expected one of {allowed}, got {value!r}", where=path)
    return str(value)


def number(value: Any, path: str) -> float:
    """Require a finite JSON number (booleans are not numbers)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"expected a number, got {type_name(value)}", where=path)
    try:
        result = float(value)
    except OverflowError:
        raise InputError("number out of range", where=path) from None
    if not math.isfinite(result):
        raise InputError("not a finite number", where=path)
    return result


def integer(value: Any, path: str) -> int:
    """Require a JSON integer."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"expected an integer, got {type_name(value)}", where=path)
    return value


def numbers(value: Any, path: str, *, nonnegative: bool = False) -> np.ndarray:
    """Require a list of finite numbers and return it as a float64 array.

    Vectorised for the common case (a clean list of floats): the slow per-element
    checks only run to find and name the bad element.
    """
    items = array(value, path)
    arr = _as_array(items, (0,))
    clean = arr is not None and arr.ndim == 1 and arr.dtype.kind in "if"
    if clean:
        clean = bool not in set(map(type, items))  # numpy would read true as 1.0
    if not clean:
        for i, item in enumerate(items):
            number(item, child(path, i))
        arr = np.asarray([float(v) for v in items])
    arr = arr.astype(np.float64, copy=False)
    bad = ~np.isfinite(arr)
    if bad.any():
        raise InputError("not a finite number", where=child(path, int(np.argmax(bad))))
    if nonnegative and (arr < 0).any():
        raise InputError("must be >= 0", where=child(path, int(np.argmax(arr < 0))))
    return arr


def _as_array(items: list[Any], empty_shape: tuple[int, ...]) -> np.ndarray | None:
    """``items`` as a numpy array, or None when it is ragged or otherwise not numeric."""
    if not items:
        return np.zeros(empty_shape)
    try:
        return np.asarray(items)
    except (ValueError, TypeError, OverflowError):
        return None


def point(value: Any, path: str) -> tuple[float, float]:
    """Require ``[x, y]``."""
    items = array(value, path)
    if len(items) != 2:
        raise InputError(f"expected [x, y], got a list of {len(items)}", where=path)
    return number(items[0], child(path, 0)), number(items[1], child(path, 1))


def points(value: Any, path: str, *, minimum: int) -> np.ndarray:
    """Require a list of at least ``minimum`` ``[x, y]`` pairs; returns an (N, 2) array."""
    items = array(value, path)
    arr = _as_array(items, (0, 2))
    if not (
        arr is not None
        and arr.ndim == 2
        and arr.shape[1] == 2
        and arr.dtype.kind in "if"
        and bool not in {type(v) for row in items for v in row}
    ):
        arr = np.array([point(p, child(path, i)) for i, p in enumerate(items)]).reshape(-1, 2)
    arr = arr.astype(np.float64, copy=False)
    bad = ~np.isfinite(arr)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        raise InputError("not a finite number", where=child(child(path, int(row)), int(col)))
    if len(arr) < minimum:
        raise InputError(f"needs at least {minimum} points, got {len(arr)}", where=path)
    return arr


def ring(value: Any, path: str) -> np.ndarray:
    """Require a polygon exterior ring; the closing vertex is optional and dropped."""
    arr = points(value, path, minimum=3)
    if len(arr) > 3 and np.array_equal(arr[0], arr[-1]):
        arr = arr[:-1]
    if len(np.unique(arr, axis=0)) < 3:
        raise InputError("a polygon needs at least 3 distinct vertices", where=path)
    return arr


def string_list(value: Any, path: str) -> list[str]:
    """Require a list of non-empty strings."""
    return [string(v, child(path, i)) for i, v in enumerate(array(value, path))]


def unique_ids(items: list[Any], path: str) -> None:
    """Require that the ``id`` of every element of ``items`` is distinct."""
    seen: dict[str, int] = {}
    for i, item in enumerate(items):
        if item.id in seen:
            raise InputError(
                f"duplicate id {item.id!r} (also at {child(path, seen[item.id])})",
                where=child(child(path, i), "id"),
            )
        seen[item.id] = i


def extra(mapping: dict[str, Any], known: tuple[str, ...]) -> dict[str, Any]:
    """The keys of ``mapping`` that floored does not read, kept for saving."""
    return {k: v for k, v in mapping.items() if k not in known}


def type_name(value: Any) -> str:
    """A JSON name for the type of ``value``, for messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__
