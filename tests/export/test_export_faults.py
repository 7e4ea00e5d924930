"""Export faults: all or none, an input never overwritten, every file read back."""

from __future__ import annotations

import json
import os

import pytest

from floored.cli import main
from floored.errors import InputError, OutputError
from floored.export import export_document
from floored.io.native import save_document


def _names(folder) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _old_occupancy(tmp_path):
    for suffix in (".png", ".pgw", ".yaml"):
        (tmp_path / f"occ{suffix}").write_bytes(b"old" + suffix.encode())


def _assert_old_occupancy(tmp_path):
    assert _names(tmp_path) == ["occ.pgw", "occ.png", "occ.yaml"]
    for suffix in (".png", ".pgw", ".yaml"):
        assert (tmp_path / f"occ{suffix}").read_bytes() == b"old" + suffix.encode()


def test_occupancy_on_a_full_disk_leaves_the_old_three_files(floor, tmp_path, monkeypatch):
    _old_occupancy(tmp_path)
    real_write = os.write
    calls = []

    def fsync_fails_on_the_third(fd: int) -> None:
        calls.append(fd)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", fsync_fails_on_the_third)
    monkeypatch.setattr(os, "write", real_write)
    with pytest.raises(InputError, match="No space left on device") as err:
        export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    assert err.value.file == str(tmp_path / "occ.yaml")
    _assert_old_occupancy(tmp_path)


def test_occupancy_rolls_back_when_a_rename_fails(floor, tmp_path, monkeypatch):
    _old_occupancy(tmp_path)
    real_replace = os.replace
    calls = []

    def third_rename_fails(src, dst) -> None:
        calls.append(dst)
        if len(calls) == 3:
            raise OSError(5, "Input/output error")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", third_rename_fails)
    with pytest.raises(InputError, match="Input/output error"):
        export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    monkeypatch.setattr(os, "replace", real_replace)
    _assert_old_occupancy(tmp_path)


def test_occupancy_rolls_back_new_files_too(floor, tmp_path, monkeypatch):
    real_replace = os.replace
    calls = []

    def second_rename_fails(src, dst) -> None:
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(5, "Input/output error")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", second_rename_fails)
    with pytest.raises(InputError):
        export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    assert _names(tmp_path) == []


def test_occupancy_writes_all_three(floor, tmp_path):
    _old_occupancy(tmp_path)
    written = export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    assert [p.name for p in written] == ["occ.png", "occ.pgw", "occ.yaml"]
    assert _names(tmp_path) == ["occ.pgw", "occ.png", "occ.yaml"]
    assert (tmp_path / "occ.yaml").read_text().startswith('image: "occ.png"')


@pytest.fixture
def doc_file(floor, tmp_path):
    path = tmp_path / "floor.floored.json"
    save_document(floor, path)
    return path


@pytest.mark.parametrize("to", ["geojson", "dxf", "svg", "png"])
def test_an_export_over_its_input_is_refused_unless_forced(doc_file, capsys, to):
    before = doc_file.read_bytes()
    assert main(["export", str(doc_file), "--to", to, "-o", str(doc_file)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "the output is the input document" in err
    assert "--force" in err and doc_file.read_bytes() == before
    assert _names(doc_file.parent) == [doc_file.name]


def test_an_export_over_another_floored_document_is_refused(doc_file, tmp_path, capsys):
    other = tmp_path / "other.json"  # a floored document, whatever its name
    other.write_bytes(doc_file.read_bytes())
    assert main(["export", str(doc_file), "--to", "geojson", "-o", str(other)]) == 2
    assert "is a floored document" in capsys.readouterr().err
    assert other.read_bytes() == doc_file.read_bytes()
    assert main(["export", str(doc_file), "--to", "geojson", "-o", str(other), "--force"]) == 0
    assert json.loads(other.read_text())["type"] == "FeatureCollection"


def test_the_occupancy_sidecars_are_guarded_too(doc_file, tmp_path, capsys):
    yaml = tmp_path / "occ.yaml"
    yaml.write_bytes(doc_file.read_bytes())
    png = tmp_path / "occ.png"
    args = ["export", str(doc_file), "--to", "png", "--style", "occupancy", "-o", str(png)]
    assert main(args) == 2
    assert f"{yaml}: is a floored document" in capsys.readouterr().err
    assert not png.exists()


def test_an_export_may_replace_an_earlier_export(doc_file, tmp_path):
    out = tmp_path / "floor.geojson"
    for _ in range(2):
        assert main(["export", str(doc_file), "--to", "geojson", "-o", str(out)]) == 0


def test_an_output_that_is_a_folder_is_exit_2(doc_file, tmp_path, capsys):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "keep").write_text("kept")
    for to in ("geojson", "dxf"):
        assert main(["export", str(doc_file), "--to", to, "-o", str(folder)]) == 2
        assert "is a folder" in capsys.readouterr().err
    assert (folder / "keep").read_text() == "kept"
    assert _names(tmp_path) == ["floor.floored.json", "out"]


def test_an_export_that_does_not_read_back_is_exit_1_and_writes_nothing(
    doc_file, tmp_path, monkeypatch, capsys
):
    import floored.export as export

    monkeypatch.setattr(export, "_dxf_bytes", lambda scene: b"0\nSECTION\n2\nHEADER\nnot dxf\n")
    out = tmp_path / "floor.dxf"
    out.write_text("old")
    assert main(["export", str(doc_file), "--to", "dxf", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error" in err and "the DXF would not read back" in err
    assert "an existing file is kept" in err and out.read_text() == "old"
    assert _names(tmp_path) == ["floor.dxf", "floor.floored.json"]


@pytest.mark.parametrize(
    ("check", "data", "message"),
    [
        ("check_svg", b"<svg><title>\x00</title></svg>", "not well-formed XML"),
        ("check_svg", b"<html/>", "not svg"),
        ("check_png", b"GIF89a", "no PNG signature"),
        ("check_png", b"\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR", "cut short"),
        ("check_ascii_lines", b"res\x00\n", "control character"),
    ],
)
def test_the_read_back_checks_catch_broken_files(check, data, message):
    from floored.export import verify

    fn = getattr(verify, check)
    with pytest.raises(OutputError, match=message):
        fn(data, "YAML") if check == "check_ascii_lines" else fn(data)


def test_a_png_text_chunk_beyond_pillows_limit_is_caught():
    import struct
    import zlib

    from floored.export import verify

    def chunk(kind: bytes, body: bytes) -> bytes:
        return (
            struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
        )

    ihdr = chunk(b"IHDR", struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0))
    idat = chunk(b"IDAT", zlib.compress(b"\x00\x00"))
    ok = verify.PNG_SIGNATURE + ihdr + chunk(b"tEXt", b"Title\x00x") + idat + chunk(b"IEND", b"")
    verify.check_png(ok)
    big = chunk(b"tEXt", b"Title\x00" + b"x" * (verify.MAX_TEXT_CHUNK + 1))
    with pytest.raises(OutputError, match="too large"):
        verify.check_png(verify.PNG_SIGNATURE + ihdr + big + idat + chunk(b"IEND", b""))
