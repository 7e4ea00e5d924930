"""The built-in cues on cue API 2: typed options with every default written once, the
README's option tables generated from them, and the confidence of each proposal from
one documented function of its cue (issue 11, items 1-3)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from golden_floors import l_floor

from floored.builtin_cues import corners, rooms, walls
from floored.cues import manifest as mf
from floored.io.native import parse_document
from floored.pipeline import propose

ROOT = Path(__file__).parents[2]
CUES = (walls.CollinearWalls, corners.RightAngleCorners, rooms.RoomShapes)


@pytest.mark.parametrize("cue", CUES, ids=lambda c: c.id)
def test_each_builtin_cue_declares_frozen_typed_options(cue):
    assert cue.api_version == 2 and not getattr(cue, "params", ())
    assert cue.Options.__dataclass_params__.frozen
    assert cue.option_specs()[-1].name == "min_confidence"


def test_the_readme_option_tables_are_generated_from_the_dataclasses():
    """`python -m floored.cues.manifest --dist floored --dist floored-diagonals
    --dist floored-room-rows --readme README.md` writes them."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    from floored_diagonals.cue import DiagonalCorners
    from floored_room_rows.cue import RoomRows

    from floored.cues.options import markdown_table

    plugins = (DiagonalCorners, RoomRows)
    tables = {c.id: markdown_table(c.option_specs()) for c in (*CUES, *plugins)}
    for cue_id in tables:
        assert f"<!-- options: {cue_id} -->" in text, cue_id
    assert mf.readme_tables(text, tables) == text


def test_no_builtin_cue_or_plugin_imports_floored_internals():
    """They import floored through floored.cues (the toolkit) and floored.model only.
    (import-linter checks floored.builtin_cues; the plugin lives outside the floored
    package, so this test checks both by reading their imports.)"""
    allowed = ("floored.cues", "floored.model", "floored.commands")
    files = [*(ROOT / "floored" / "builtin_cues").glob("*.py")]
    files += [p for p in (ROOT / "plugins").glob("*/*/*.py") if p.parent.name != "tests"]
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            for name in names:
                if name == "floored" or name.startswith("floored."):
                    assert name.startswith(allowed), f"{path.relative_to(ROOT)} imports {name}"


def test_corner_confidence_comes_from_the_toolkit():
    from floored.cues import toolkit as tk

    doc = parse_document(l_floor(84.0))
    (p,) = propose(doc, corners.RightAngleCorners).proposals
    assert p.confidence == pytest.approx(
        tk.corner_confidence(abs(p.evidence["angle_deg"] - 90), 10)
    )
    assert p.key == "corners:right-angle:S1,S2"
