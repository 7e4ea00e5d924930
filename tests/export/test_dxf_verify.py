"""The DXF read-back check: it passes what floored and ezdxf write, and catches what a
CAD program would refuse (issue 12: whatever floored writes reads back)."""

from __future__ import annotations

import io
import re

import ezdxf
import pytest

from floored.errors import OutputError
from floored.export import verify
from floored.export.drawing import CadOptions, build_scene, render
from floored.export.dxf_backend import DxfBackend


@pytest.fixture
def dxf_text(floor) -> str:
    backend = DxfBackend()
    render(build_scene(floor, cad=CadOptions()), backend)
    data = backend.to_bytes()
    verify.check_dxf(data)
    return data.decode("utf-8")


@pytest.mark.parametrize("version", ["R2000", "R2010", "R2018"])
def test_what_ezdxf_writes_passes(version):
    doc = ezdxf.new(version, setup=True)
    msp = doc.modelspace()
    msp.add_line((0, 0), (1, 1))
    msp.add_text("text")
    msp.add_mtext("x" * 600)
    msp.add_polyline2d([(0, 0), (1, 2), (3, 3)])
    msp.add_hatch().paths.add_polyline_path([(0, 0), (1, 0), (1, 1)])
    msp.add_linear_dim(base=(0, 2), p1=(0, 0), p2=(3, 0)).render()
    stream = io.StringIO()
    doc.write(stream)
    verify.check_dxf(doc.encode(stream.getvalue()))


def _swap_handle(text: str) -> str:
    lines = text.split("\n")
    seqend = lines.index("SEQEND")
    lines[seqend + 2] = lines[lines.index("INSERT", lines.index("ENTITIES")) + 2]
    return "\n".join(lines)


def _dangling_owner(text: str) -> str:
    lines = text.split("\n")
    lines[lines.index("SEQEND") + 4] = "FFFF"
    return "\n".join(lines)


BREAKS = [
    ("a value line split", lambda t: t.replace("1000\nR1\n", "1000\nR\n1\n", 1), "without a value"),
    ("cut in half", lambda t: t[: len(t) // 2], "EOF"),
    ("no EOF", lambda t: t.replace("  0\nEOF\n", ""), "EOF"),
    ("a bad number", lambda t: t.replace(" 10\n", " 10\nx", 1), "needs a number"),
    ("nan", lambda t: re.sub(r"\n 40\n[^\n]*\n", "\n 40\nnan\n", t, count=1), "number"),
    (
        "int16 overflow",
        lambda t: re.sub(r"\n 70\n[^\n]*\n", "\n 70\n99999\n", t, count=1),
        "16-bit",
    ),
    ("a bad group code", lambda t: t.replace("100\nAcDbLine", "1x0\nAcDbLine", 1), "group code"),
    ("a handle twice", _swap_handle, "used twice"),
    ("a dangling owner", _dangling_owner, "not in the file"),
    ("an undefined layer", lambda t: t.replace("  8\nA-DOOR\n", "  8\nA-NOPE\n", 1), "layer"),
    ("an undefined block", lambda t: t.replace("  2\nDOOR\n 10", "  2\nNODOOR\n 10", 1), "block"),
    ("an unregistered appid", lambda t: t.replace("1001\nFLOORED", "1001\nOTHER", 1), "XDATA"),
    ("ATTRIBs not closed", lambda t: t.replace("  0\nSEQEND", "  0\nXSEQEND", 1), "SEQEND"),
    ("a value too long", lambda t: t.replace("1000\nR1", "1000\n" + "x" * 3000, 1), "characters"),
    (
        "a section not closed",
        lambda t: t.replace(
            "  0\nENDSEC\n  0\nSECTION\n  2\nENTITIES", "  0\nSECTION\n  2\nENTITIES"
        ),
        "SECTION inside",
    ),
    (
        "$HANDSEED too low",
        lambda t: re.sub(r"\$HANDSEED\n  5\n[^\n]*\n", "$HANDSEED\n  5\n1\n", t),
        "HANDSEED",
    ),
]


@pytest.mark.parametrize(("what", "damage", "message"), BREAKS, ids=[b[0] for b in BREAKS])
def test_a_broken_dxf_is_caught(dxf_text, what, damage, message):
    broken = damage(dxf_text)
    assert broken != dxf_text, what
    with pytest.raises(OutputError, match="the DXF would not read back") as err:
        verify.check_dxf(broken.encode("utf-8"))
    assert message in str(err.value)


def test_bytes_that_are_not_utf8_are_caught(dxf_text):
    with pytest.raises(OutputError, match="not UTF-8"):
        verify.check_dxf(dxf_text.encode("utf-8") + b"\xff")


@pytest.mark.parametrize("data", [b"", b"0\nSECTION\n2\nHEADER\nnot dxf\n", b"999\ncomment\n"])
def test_what_is_not_a_dxf_is_caught(data):
    with pytest.raises(OutputError, match="the DXF would not read back"):
        verify.check_dxf(data)
