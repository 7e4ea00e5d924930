"""An export never silently replaces its input or another floored document."""

from __future__ import annotations

import os
import re
from pathlib import Path

from floored.errors import InputError

HEAD_BYTES = 1 << 20
"""How much of an existing file is read to tell whether it is a floored document."""
_FLOORED = re.compile(rb'"format"\s*:\s*"floored"')


def export_targets(output: str | os.PathLike[str], to: str, style: str) -> list[Path]:
    """Every file an export writes: the occupancy map's world file and YAML included."""
    target = Path(output)
    if to == "png" and style == "occupancy":
        return [target, target.with_suffix(".pgw"), target.with_suffix(".yaml")]
    return [target]


def is_floored_document(path: Path) -> bool:
    """Whether ``path`` is an existing file that looks like a ``*.floored.json``: a JSON
    object whose first megabyte has ``"format": "floored"``."""
    try:
        with path.open("rb") as handle:
            head = handle.read(HEAD_BYTES)
    except OSError:
        return False
    return head.lstrip()[:1] == b"{" and _FLOORED.search(head) is not None


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def check_export_target(
    doc: str | os.PathLike[str],
    output: str | os.PathLike[str],
    to: str,
    style: str = "plan",
    *,
    force: bool = False,
) -> None:
    """Raise InputError (exit 2) when an export of ``doc`` to ``output`` would replace
    ``doc`` itself or any other floored document; ``force`` allows it."""
    if force:
        return
    source = Path(doc)
    for target in export_targets(output, to, style):
        if target.is_dir():
            continue  # the write refuses a folder with its own message
        if _same_file(source, target):
            raise InputError(
                f"the output is the input document; the {to} export would replace it "
                "(choose another name, or --force)",
                file=str(target),
            )
        if is_floored_document(target):
            raise InputError(
                f"is a floored document; the {to} export would replace it "
                "(choose another name, or --force)",
                file=str(target),
            )
