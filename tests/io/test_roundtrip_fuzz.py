"""Mutation test of the round trip (issue 12): a mutated valid document is refused at
load with InputError, or every command either exits 2 with one line or writes output
that reads back: native by floored's own reader, DXF by ezdxf, SVG by xml.etree, PNG by
Pillow, GeoJSON by json and shapely. Commands run in process (floored.cli.main)."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import tempfile
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import ezdxf
import pytest
import shapely.geometry
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from PIL import Image
from sample_docs import make_doc_dict

from floored.cli import main
from floored.errors import InputError
from floored.io.native import document_to_dict, load_document, parse_document, save_document
from floored.mapping import build_uncorrected_map

RAW = make_doc_dict(n_samples=6)


def _with_map() -> dict[str, Any]:
    doc = parse_document(copy.deepcopy(RAW))
    doc.map = build_uncorrected_map(doc)
    return document_to_dict(doc)


BASES = [RAW, _with_map()]


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _get(doc: Any, path: tuple) -> Any:
    for step in path:
        doc = doc[step]
    return doc


def _set(doc: Any, path: tuple, value: Any) -> None:
    _get(doc, path[:-1])[path[-1]] = value


def _of_type(base: dict, kind: type) -> list[tuple]:
    return [
        p
        for p in _paths(base)[1:]
        if isinstance(_get(base, p), kind) and not isinstance(_get(base, p), bool)
    ]


NUMBERS = {i: _of_type(b, float) + _of_type(b, int) for i, b in enumerate(BASES)}
STRINGS = {i: _of_type(b, str) for i, b in enumerate(BASES)}
EXPORTED_TEXT = {
    i: [p for p in STRINGS[i] if p[-1] in ("id", "name", "room")] for i in range(len(BASES))
}
"""The strings that reach a drawing: ids, names, rooms (most others are choices)."""

huge_numbers = st.sampled_from(
    [1e308, -1e308, 1.7976931348623157e308, 1e300, 1e15, -1e6, 5e-324, 0.0, -0.0, 10**400]
)
nasty_text = st.one_of(
    st.sampled_from(["\n", "\x00", "\ud800", "a\udfffb", "\r\n", "^J", "<&>", "", "\x7f"]),
    st.text(alphabet=st.characters(codec="utf-8") | st.sampled_from("\x00\n\x1b"), max_size=8),
    st.integers(300, 3000).map(lambda n: "\u00e9" * n),
)


@st.composite
def mutation(draw: st.DrawFn, base_index: int) -> tuple:
    kind = draw(
        st.sampled_from(
            [
                "number",
                "text",
                "text",
                "unknown",
                "duplicate",
                "trace",
                "samples",
                "scale",
                "weights",
            ]
        )
    )
    if kind == "number":
        return kind, draw(st.sampled_from(NUMBERS[base_index])), draw(huge_numbers)
    if kind == "text":
        paths = EXPORTED_TEXT[base_index] if draw(st.booleans()) else STRINGS[base_index]
        return kind, draw(st.sampled_from(paths)), draw(nasty_text)
    if kind == "unknown":
        where = draw(st.sampled_from([(), ("landmarks", 0), ("traces", 1), ("truth",)]))
        return kind, where, (draw(nasty_text), draw(nasty_text | huge_numbers))
    if kind == "duplicate":
        return kind, draw(st.sampled_from(["landmarks", "traces", "hallways", "rooms"])), None
    if kind == "trace":
        return (
            kind,
            draw(st.sampled_from([0, 1])),
            draw(st.sampled_from(["same", "collinear", "backtrack", "two", "far"])),
        )
    if kind == "samples":
        return kind, None, draw(st.sampled_from(["identical", "one", "huge_wl"]))
    if kind == "weights":
        return kind, draw(st.sampled_from([0, 1])), draw(st.sampled_from([1e308, 5e-324, 0.0]))
    return kind, None, draw(st.sampled_from([1e6, 1e-9, -1.0]))


def apply(doc: dict, mut: tuple) -> None:
    kind, where, value = mut
    if kind in ("number", "text"):
        _set(doc, where, value)
    elif kind == "unknown":
        key, item = value
        _get(doc, where)[key or "k"] = item
    elif kind == "duplicate":
        items = doc["map"][where] if where in ("hallways", "rooms") else doc[where]
        if len(items) >= 2:
            items[1]["id"] = items[0]["id"]
        elif items:
            items.append(copy.deepcopy(items[0]))
    elif kind == "trace":
        t = doc["traces"][where]
        p = t["points"]
        if value == "same":
            t["points"] = [p[0]] * len(p)
        elif value == "collinear":
            t["points"] = [[p[0][0] + i, p[0][1]] for i in range(len(p))]
        elif value == "backtrack":
            t["points"] = p[:2] + p[:2][::-1]
        elif value == "two":
            t["points"] = [p[0], p[0]]
        else:
            t["points"].append([9e9, 0.0])
    elif kind == "samples":
        for lm in doc["landmarks"]:
            s = lm["samples"]
            if value == "identical":
                for k in s:
                    s[k] = [s[k][0]] * len(s[k])
            elif value == "one":
                for k in s:
                    s[k] = s[k][:1]
            else:
                s["wl"] = [1e12] * len(s["wl"])
    elif kind == "weights":
        s = doc["landmarks"][where]["samples"]
        s["weight"] = [value] * len(s["weight"])
    else:
        for lm in doc["landmarks"]:
            for k in ("x", "y"):
                lm["samples"][k] = [_scaled(v, value) for v in lm["samples"][k]]
        for t in doc["traces"]:
            t["points"] = [[_scaled(x, value), _scaled(y, value)] for x, y in t["points"]]


def _scaled(v, factor: float):  # noqa: ANN001, ANN202
    """``v`` times ``factor``; a value an earlier mutation made too large for a float
    (10**400 is a legal JSON number) stays as it is, for the loader to refuse."""
    try:
        return v * factor
    except (OverflowError, TypeError):
        return v


def _check_geojson(path: Path) -> None:
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data["type"] == "FeatureCollection"
    for f in data["features"]:
        if f["geometry"] is not None:
            assert not shapely.geometry.shape(f["geometry"]).is_empty or f["geometry"]["type"]


def _check_png(path: Path) -> None:
    with Image.open(path) as image:
        image.load()


READERS = {
    "geojson": _check_geojson,
    "dxf": lambda p: ezdxf.readfile(p),
    "svg": lambda p: ElementTree.parse(p),
    "png": _check_png,
}


def run(args: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        rc = main(args)
    return rc, err.getvalue()


@settings(
    max_examples=70,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(st.data())
def test_mutated_documents_are_refused_or_every_output_reads_back(data):
    base_index = data.draw(st.sampled_from([0, 1]))
    doc = copy.deepcopy(BASES[base_index])
    for mut in data.draw(st.lists(mutation(base_index), min_size=1, max_size=3)):
        try:
            apply(doc, mut)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier mutation removed the place
    raw = json.dumps(doc, allow_nan=True).encode("ascii")
    with tempfile.TemporaryDirectory() as folder:
        src = Path(folder) / "in.floored.json"
        src.write_bytes(raw)
        try:
            loaded = load_document(src)  # with the default limits, as every command
        except InputError as exc:
            assert "\n" not in str(exc) and str(src) in str(exc)
            event("refused at load")
            return
        event("loaded: every command run")
        _run_every_command(Path(folder), src, loaded)


def _run_every_command(folder: Path, src: Path, loaded: Any) -> None:
    """Save natively, export to every format and evaluate; check each output."""
    save_document(loaded, folder / "out.floored.json")  # the editor's save
    load_document(folder / "out.floored.json")
    exports = {
        "geojson": [],
        "dxf": [],
        "svg": ["--resolution", "0.25"],
        "png": ["--resolution", "0.25"],
    }
    for fmt, extra in exports.items():
        out = folder / f"out.{fmt}"
        rc, err = run(["export", str(src), "--to", fmt, "-o", str(out), *extra])
        assert rc in (0, 2), f"{fmt}: exit {rc}: {err}"
        if rc == 2:
            assert err.count("\n") == 1 and not out.exists()
            event(f"{fmt}: exit 2")
        else:
            READERS[fmt](out)
    rc, err = run(["evaluate", str(src), "--json"])
    assert rc in (0, 2), f"evaluate: exit {rc}: {err}"


KNOWN = {  # finding: (base: 0 raw, 1 with a plan; mutation)
    "weights of 1e308": (0, ("weights", 1, 1e308)),
    "a lone surrogate in an id": (0, ("text", ("landmarks", 1, "id"), "\ud800")),
    "a lone surrogate in an unknown key": (1, ("unknown", (), ("note", "\ud800"))),
    "a newline id": (0, ("text", ("landmarks", 1, "id"), "\n")),
    "a newline room id in the plan": (1, ("text", ("map", "rooms", 0, "id"), "\n")),
    "a NUL trace id": (0, ("text", ("traces", 0, "id"), "\x00")),
    "a 3 MB name": (1, ("text", ("name",), "n" * 3_000_000)),
    "a room trace that backtracks": (0, ("trace", 1, "backtrack")),
    "identical samples": (0, ("samples", None, "identical")),
}


@pytest.mark.parametrize("finding", list(KNOWN))
def test_the_findings_of_issue_12(finding):
    """Each of the fuzzer's findings in the issue, as a fixed case of the same check."""
    base, mutation_ = KNOWN[finding]
    doc = copy.deepcopy(BASES[base])
    apply(doc, mutation_)
    with tempfile.TemporaryDirectory() as folder:
        src = Path(folder) / "in.floored.json"
        src.write_bytes(json.dumps(doc).encode("ascii"))
        try:
            loaded = load_document(src)
        except InputError as exc:
            assert "surrogate" in finding and "not valid Unicode" in str(exc)
            return
        assert "surrogate" not in finding
        _run_every_command(Path(folder), src, loaded)
