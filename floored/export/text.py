"""Text in exports is data, never syntax: what each format gets for an id or a name.

Ids and names may hold any Unicode text (FORMAT.md puts no limit on them), but DXF
group values cannot hold a line break, XML 1.0 (SVG) cannot hold most control
characters, and a name of megabytes makes a PNG text chunk that readers refuse. So:

- Shown text (room labels, the plan's title, the PNG ``Title`` chunk, the SVG
  ``<title>``): control characters become their Unicode control pictures (a newline
  shows as U+240A), and text longer than :data:`LABEL_LIMIT` characters is cut to it,
  ending in an ellipsis.
- DXF group values that name a map element (the XDATA id of every entity): control
  characters in AutoCAD's caret notation (``^J`` for a newline, ``^@`` for NUL, ``^ ``
  for a caret itself), and an id longer than :data:`DXF_STRING_LIMIT` characters cut
  and ended with ``~`` and 8 hex digits of its SHA-1, so that distinct ids stay
  distinct. Layer and block names are floored's own constants, never user text.
"""

from __future__ import annotations

import hashlib

LABEL_LIMIT = 200
"""Characters of an id or name shown in a drawing (labels, titles, PNG text chunks)."""
DXF_STRING_LIMIT = 255
"""Characters of a DXF XDATA string (group 1000), as the DXF reference allows."""


def _is_control(code: int) -> bool:
    return code < 0x20 or 0x7F <= code < 0xA0


def display_text(text: str, limit: int = LABEL_LIMIT) -> str:
    """``text`` as it is shown: control characters as control pictures, lone surrogates
    as U+FFFD, at most ``limit`` characters."""
    out = []
    for c in text[: limit + 1]:  # one picture per character: cutting first is the same
        code = ord(c)
        if code < 0x20:
            out.append(chr(0x2400 + code))
        elif code == 0x7F:
            out.append("\u2421")
        elif 0x80 <= code < 0xA0 or 0xD800 <= code < 0xE000:
            out.append("\ufffd")
        else:
            out.append(c)
    shown = "".join(out)
    return shown if len(shown) <= limit else shown[: limit - 1] + "\u2026"


def dxf_string(text: str, limit: int = DXF_STRING_LIMIT) -> str:
    """``text`` as one DXF group value (see the module docstring)."""
    out = []
    for c in text[: limit + 1]:  # an escape is never shorter than its character
        code = ord(c)
        if c == "^":
            out.append("^ ")
        elif code < 0x20:
            out.append("^" + chr(code + 64))
        elif code == 0x7F:
            out.append("^?")
        elif _is_control(code) or 0xD800 <= code < 0xE000:
            out.append("\ufffd")
        else:
            out.append(c)
    value = "".join(out)
    if len(value) <= limit:
        return value
    digest = hashlib.sha1(text.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return value[: limit - 9] + "~" + digest
