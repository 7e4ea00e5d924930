"""Every export is read back before it is renamed into place.

Each check reads the bytes with a reader independent of the writer and raises
:class:`~floored.errors.OutputError` when they do not parse, so that a bug in an export
is an internal error (exit 1) and the old file stays: DXF by :func:`check_dxf`'s tag
parser, SVG by ``xml.etree``, PNG by walking its chunks (signature, lengths, CRCs, the
IEND chunk and text chunks within Pillow's limit), the world file and the ROS YAML as
ASCII lines.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Callable, Sequence
from operator import itemgetter
from xml.etree import ElementTree

import numpy as np

from floored.errors import OutputError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MAX_TEXT_CHUNK = 1 << 20
"""Bytes of a PNG text chunk that Pillow still reads (its ``ImageFile.MAX_TEXT_CHUNK``)."""


def _dxf_value_types() -> np.ndarray:
    """Group code -> value type (the DXF reference's "Group code value types")."""
    kinds = np.full(1072, _STR, dtype=np.int8)
    for lo, hi, kind in (
        (10, 59, _FLOAT), (60, 79, _INT16), (90, 99, _INT32), (105, 105, _HANDLE),
        (110, 149, _FLOAT), (160, 169, _INT64), (170, 179, _INT16), (210, 239, _FLOAT),
        (270, 289, _INT16), (290, 299, _BOOL), (310, 319, _HEX), (320, 369, _HANDLE),
        (370, 389, _INT16), (390, 399, _HANDLE), (400, 409, _INT16), (420, 429, _INT32),
        (440, 459, _INT32), (460, 469, _FLOAT), (480, 481, _HANDLE), (1004, 1004, _HEX),
        (1005, 1005, _HANDLE), (1010, 1059, _FLOAT), (1060, 1070, _INT16), (1071, 1071, _INT32),
    ):  # fmt: skip
        kinds[lo : hi + 1] = kind
    kinds[5] = _HANDLE
    return kinds


_STR, _FLOAT, _INT16, _INT32, _INT64, _BOOL, _HEX, _HANDLE = range(8)
_KINDS = _dxf_value_types()
_PARSE: dict[int, tuple[Callable[[str], object], str]] = {
    _FLOAT: (float, "a number"),
    _INT16: (int, "a 16-bit integer"),
    _INT32: (int, "a 32-bit integer"),
    _INT64: (int, "an integer"),
    _BOOL: (int, "0 or 1"),
    _HEX: (bytes.fromhex, "hex data"),
    _HANDLE: (lambda v: int(v, 16), "a hex handle"),
}
_RANGE = {_INT16: (-(2**15), 2**15 - 1), _INT32: (-(2**31), 2**31 - 1), _BOOL: (0, 1)}
MAX_DXF_STRING = 2049
"""Characters in a DXF value line, the limit since AutoCAD 2000 (DXF reference)."""
SECTIONS = ("HEADER", "CLASSES", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS", "THUMBNAILIMAGE")
"""The sections of a DXF file, in the order they must come."""
POINTERS = (330, 369)
"""Group codes of owner, soft and hard pointers: each names an entity's handle."""


class _Broken(Exception):
    """Why a DXF does not read back; :func:`check_dxf` makes it an OutputError."""


def check_dxf(data: bytes) -> None:
    """The DXF parses as a CAD program reads it, else OutputError saying where not.

    A streaming, vectorised parse of every tag, independent of the writer (and of
    ezdxf, whose reader builds an object per entity and took 0.8 s for a 500-room
    plan): UTF-8, code/value line pairs, every group code a known one and every value
    of the type its code requires (finite numbers, 16/32-bit integers in range, hex
    handles), no value beyond :data:`MAX_DXF_STRING` characters; the sections in
    order and closed, tables and blocks closed, EOF last; a handle on every table
    entry, block, entity and object, unique and below ``$HANDSEED``; every owner and
    pointer naming a handle in the file; every layer, line type, text style and XDATA
    application an entity names defined in its table, every INSERT's block defined;
    ATTRIBs only after an INSERT that announces them, closed by a SEQEND it owns.
    These are what AutoCAD refuses a DXF for ("invalid or incomplete DXF input") and
    what ezdxf's strict reader raises on; the tests read the same files with ezdxf
    and audit them as well.
    """
    try:
        _check_dxf(data)
    except _Broken as exc:
        raise OutputError(f"the DXF would not read back: {exc}") from None


def _check_dxf(data: bytes) -> None:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _Broken(f"not UTF-8 ({exc.reason} at byte {exc.start})") from None
    lines = text.replace("\r\n", "\n").split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) % 2:
        raise _Broken(f"line {len(lines)} is a group code without a value")
    values = lines[1::2]
    codes = _codes(lines[0::2])
    _check_values(codes, values)
    zeros = np.flatnonzero(codes == 0)
    if not len(zeros) or zeros[0] != 0:
        raise _Broken("it does not start with a 0 group")
    names = list(itemgetter(*zeros)(values)) if len(zeros) > 1 else [values[0]]
    spans = _sections(codes, values, zeros, names)
    _check_handles(codes, values, zeros, names, spans)
    _check_names(codes, values, zeros, names, spans)


def _where(i: int) -> str:
    return f"line {2 * i + 1}"


def _codes(raw: Sequence[str]) -> np.ndarray:
    try:
        codes = np.fromiter(map(int, raw), dtype=np.int64, count=len(raw))
    except ValueError:
        i = next(i for i, c in enumerate(raw) if not c.strip().lstrip("-").isdigit())
        raise _Broken(f"{_where(i)}: {raw[i][:40]!r} is not a group code") from None
    bad = np.flatnonzero((codes < 0) | (codes > 1071))
    if len(bad) and not (codes[bad] == 999).all():
        i = int(bad[codes[bad] != 999][0])
        raise _Broken(f"{_where(i)}: {int(codes[i])} is not a group code")
    return codes


def _check_values(codes: np.ndarray, values: list[str]) -> None:
    """Every value of the type its group code requires (numbers parsed in bulk)."""
    longest = max(map(len, values), default=0)
    if longest > MAX_DXF_STRING:
        i = next(i for i, v in enumerate(values) if len(v) > MAX_DXF_STRING)
        raise _Broken(f"{_where(i)}: a value of {longest} characters (at most {MAX_DXF_STRING})")
    kinds = _KINDS[np.where(codes == 999, 0, codes)]
    for kind, (parse, what) in _PARSE.items():
        idx = np.flatnonzero(kinds == kind)
        if not len(idx):
            continue
        raw = itemgetter(*idx)(values) if len(idx) > 1 else (values[idx[0]],)
        try:
            if kind == _FLOAT:
                parsed = np.fromiter(map(float, raw), dtype=np.float64, count=len(raw))
            elif kind in _RANGE:
                parsed = np.fromiter(map(int, raw), dtype=np.int64, count=len(raw))
            else:
                parsed = np.asarray(list(map(parse, raw)), dtype=object)
        except (ValueError, OverflowError):
            k = next(k for k, v in enumerate(raw) if not _parses(parse, v))
            i = int(idx[k])
            raise _Broken(
                f"{_where(i)}: group {int(codes[i])} needs {what}, not {raw[k][:40]!r}"
            ) from None
        if kind == _FLOAT:
            bad = np.flatnonzero(~np.isfinite(parsed))
        elif kind in _RANGE:
            lo, hi = _RANGE[kind]
            bad = np.flatnonzero((parsed < lo) | (parsed > hi))
        else:
            continue
        if len(bad):
            i = int(idx[bad[0]])
            raise _Broken(f"{_where(i)}: group {int(codes[i])} needs {what}, not {values[i]!r}")


def _parses(parse: Callable[[str], object], value: str) -> bool:
    """Whether ``parse`` takes ``value`` (an integer also within 64 bits, as bulk parsing
    needs)."""
    try:
        out = parse(value)
    except ValueError:
        return False
    return not isinstance(out, int) or -(2**63) <= out < 2**63


Spans = dict[str, tuple[int, int]]


def _sections(codes: np.ndarray, values: list[str], zeros: np.ndarray, names: list[str]) -> Spans:
    """Section name -> (first, last) index into ``zeros`` of its records; checks the
    sections' order and closing, tables' and blocks' nesting, and EOF last."""
    spans: Spans = {}
    section, start, nest = None, 0, None
    for k, name in enumerate(names):
        i = int(zeros[k])
        if name == "SECTION":
            if section is not None:
                raise _Broken(f"{_where(i)}: a SECTION inside section {section}")
            if i + 1 >= len(codes) or codes[i + 1] != 2:
                raise _Broken(f"{_where(i)}: a SECTION without a name")
            section, start = values[i + 1], k
            if section not in SECTIONS or section in spans:
                raise _Broken(f"{_where(i)}: section {section[:40]!r} unknown or repeated")
            if any(SECTIONS.index(s) > SECTIONS.index(section) for s in spans):
                raise _Broken(f"{_where(i)}: section {section} out of order")
        elif name == "ENDSEC":
            if section is None or nest is not None:
                raise _Broken(f"{_where(i)}: ENDSEC with {nest or 'no section'} open")
            spans[section] = (start, k)
            section = None
        elif name == "EOF":
            if section is not None or k != len(names) - 1 or i != len(codes) - 1:
                raise _Broken(f"{_where(i)}: EOF inside a section or before the end")
        elif section is None:
            raise _Broken(f"{_where(i)}: {name[:40]!r} outside any section")
        elif name in ("TABLE", "BLOCK"):
            if nest is not None or section != name + "S":
                raise _Broken(f"{_where(i)}: {name} inside {nest or section}")
            nest = name
        elif name in ("ENDTAB", "ENDBLK"):
            if nest != ("TABLE" if name == "ENDTAB" else "BLOCK"):
                raise _Broken(f"{_where(i)}: {name} without its {name[3:]}")
            nest = None
        elif section in ("TABLES", "BLOCKS") and nest is None:
            raise _Broken(f"{_where(i)}: {name[:40]!r} outside a {section[:-1]}")
    if names[-1] != "EOF":
        raise _Broken("it does not end with EOF")
    if "ENTITIES" not in spans:
        raise _Broken("it has no ENTITIES section")
    return spans


def _handles_of(codes: np.ndarray, values: list[str], idx: np.ndarray) -> list[str]:
    """The handle (group 5, or 105 for a DIMSTYLE) of each record starting at ``idx``:
    its first group, or its second after a TABLE's name (group 2)."""
    n = len(codes)
    at = np.minimum(idx + 1, n - 1)
    at = np.where(codes[at] == 2, np.minimum(at + 1, n - 1), at)
    bad = np.flatnonzero(~np.isin(codes[at], (5, 105)))
    if len(bad):
        i = int(idx[bad[0]])
        raise _Broken(f"{_where(i)}: {values[i][:40]!r} has no handle")
    return list(itemgetter(*at)(values)) if len(at) > 1 else [values[int(a)] for a in at]


def _check_handles(
    codes: np.ndarray, values: list[str], zeros: np.ndarray, names: list[str], spans: Spans
) -> None:
    """Unique handles on every record (but classes), below $HANDSEED; pointers resolve."""
    keep = np.ones(len(zeros), dtype=bool)
    keep[[k for k, n in enumerate(names) if n in ("SECTION", "ENDSEC", "ENDTAB", "EOF")]] = False
    for skip in ("HEADER", "CLASSES", "THUMBNAILIMAGE"):
        if skip in spans:
            keep[spans[skip][0] : spans[skip][1] + 1] = False
    handles = _handles_of(codes, values, zeros[keep])
    known = {h.upper() for h in handles}
    if len(known) != len(handles):
        seen: set[str] = set()
        dup = next(h for h in handles if h.upper() in seen or seen.add(h.upper()))  # type: ignore[func-returns-value]
        raise _Broken(f"handle {dup} is used twice")
    body = int(zeros[spans["HEADER"][1]]) if "HEADER" in spans else 0
    if "HEADER" in spans:
        hv = np.flatnonzero(codes[:body] == 9)
        seed = [int(i) for i in hv if values[int(i)] == "$HANDSEED"]
        if seed and handles and int(values[seed[0] + 1], 16) <= max(int(h, 16) for h in handles):
            raise _Broken(f"$HANDSEED {values[seed[0] + 1]} is not above every handle")
    ptr = np.flatnonzero((codes >= POINTERS[0]) & (codes <= POINTERS[1]))
    ptr = ptr[ptr > body]
    if len(ptr):
        refs = itemgetter(*ptr)(values) if len(ptr) > 1 else (values[ptr[0]],)
        missing = {r.upper() for r in refs} - known - {"0"}
        if missing:
            i = int(ptr[next(k for k, r in enumerate(refs) if r.upper() in missing)])
            raise _Broken(
                f"{_where(i)}: group {int(codes[i])} points to handle {values[i]}, which is not in the file"
            )


def _table_names(
    codes: np.ndarray, values: list[str], zeros: np.ndarray, names: list[str], kind: str
) -> set[str]:
    """The names (first group 2) of the ``kind`` records, upper-cased as CAD compares."""
    out = set()
    for k, n in enumerate(names):
        if n == kind:
            i, end = int(zeros[k]), int(zeros[k + 1])
            out.update(values[j].upper() for j in range(i + 1, end) if codes[j] == 2)
    return out


def _check_names(
    codes: np.ndarray, values: list[str], zeros: np.ndarray, names: list[str], spans: Spans
) -> None:
    """Layers, line types, text styles, blocks and XDATA applications named by the
    entities are defined; ATTRIB and VERTEX sequences are whole."""
    tables = {
        kind: _table_names(codes, values, zeros, names, kind)
        for kind in ("LAYER", "LTYPE", "STYLE", "APPID", "BLOCK")
    }
    tables["LTYPE"] |= {"BYLAYER", "BYBLOCK"}
    lo = int(zeros[spans["BLOCKS"][0]]) if "BLOCKS" in spans else int(zeros[spans["ENTITIES"][0]])
    hi = int(zeros[spans["ENTITIES"][1]])
    refs = ((8, "LAYER", "layer"), (6, "LTYPE", "line type"), (7, "STYLE", "text style"))
    for code, kind, what in (*refs, (1001, "APPID", "XDATA application")):
        idx = np.flatnonzero(codes == code)
        idx = idx[(idx > lo) & (idx < hi)] if code != 1001 else idx
        if not len(idx):
            continue
        used = itemgetter(*idx)(values) if len(idx) > 1 else (values[idx[0]],)
        unknown = {u.upper() for u in used} - tables[kind]
        if unknown:
            i = int(idx[next(k for k, u in enumerate(used) if u.upper() in unknown)])
            raise _Broken(f"{_where(i)}: {what} {values[i][:40]!r} is not defined")
    a, b = spans["ENTITIES"]
    if "BLOCKS" in spans:
        a = spans["BLOCKS"][0]
    follow: str | None = None  # the sequence an INSERT or POLYLINE opened
    owner = ""
    for k in range(a + 1, b):
        i, name = int(zeros[k]), names[k]
        end = int(zeros[k + 1])
        if follow is not None and name == follow:
            continue
        if follow is not None:
            if name != "SEQEND":
                raise _Broken(f"{_where(i)}: {name[:40]!r} where a {follow} or SEQEND belongs")
            if owner not in [values[j].upper() for j in range(i + 1, end) if codes[j] == 330]:
                raise _Broken(
                    f"{_where(i)}: a SEQEND its {'INSERT' if follow == 'ATTRIB' else 'POLYLINE'} does not own"
                )
            follow = None
            continue
        if name in ("ATTRIB", "VERTEX", "SEQEND"):
            raise _Broken(f"{_where(i)}: {name} without its INSERT or POLYLINE")
        if name in ("INSERT", "POLYLINE"):
            tags = {int(codes[j]): values[j] for j in range(i + 1, end)}
            if name == "POLYLINE" or tags.get(66, "0").strip() == "1":
                follow, owner = (
                    ("VERTEX" if name == "POLYLINE" else "ATTRIB"),
                    values[i + 1].upper(),
                )
            if name == "INSERT" and tags.get(2, "").upper() not in tables["BLOCK"]:
                raise _Broken(
                    f"{_where(i)}: INSERT of block {tags.get(2, '')[:40]!r}, which is not defined"
                )
    if follow is not None:
        raise _Broken(f"a {follow} sequence is not closed by a SEQEND")


def check_svg(data: bytes) -> None:
    """The SVG is well-formed XML whose root is an ``svg`` element."""
    try:
        root = ElementTree.fromstring(data)
    except ElementTree.ParseError as exc:
        raise OutputError(f"the SVG is not well-formed XML: {exc}") from None
    if not root.tag.endswith("svg"):
        raise OutputError(f"the SVG's root element is {root.tag!r}, not svg")


def check_png(data: bytes) -> None:
    """The PNG's chunks are whole, with right CRCs, an IHDR first and an IEND last, and
    no text chunk beyond :data:`MAX_TEXT_CHUNK`."""
    if not data.startswith(PNG_SIGNATURE):
        raise OutputError("the PNG has no PNG signature")
    at, first, last = len(PNG_SIGNATURE), None, None
    while at < len(data):
        if at + 12 > len(data):
            raise OutputError(f"the PNG is cut short at byte {at}")
        length, kind = struct.unpack(">I4s", data[at : at + 8])
        body = data[at + 8 : at + 8 + length]
        if len(body) != length or at + 12 + length > len(data):
            raise OutputError(f"the PNG's {kind!r} chunk is cut short")
        (crc,) = struct.unpack(">I", data[at + 8 + length : at + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise OutputError(f"the PNG's {kind!r} chunk has a wrong CRC")
        if kind in (b"tEXt", b"zTXt", b"iTXt") and length > MAX_TEXT_CHUNK:
            raise OutputError(f"the PNG's {kind!r} chunk of {length} bytes is too large")
        first = first or kind
        last = kind
        at += 12 + length
    if first != b"IHDR" or last != b"IEND":
        raise OutputError("the PNG does not start with IHDR and end with IEND")


def check_ascii_lines(data: bytes, what: str) -> None:
    """A small text sidecar (world file, YAML): printable ASCII lines."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise OutputError(f"the {what} is not ASCII") from None
    if any(not line.isprintable() for line in text.splitlines()):
        raise OutputError(f"the {what} has a control character")
