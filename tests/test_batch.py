"""``floored batch``: one Dask task per floor, failures alone, reports, resume, exit status."""

from __future__ import annotations

import csv
import io
import json
import pickle
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from floored.batch import REPORT_CSV, REPORT_JSON, BatchOptions, Progress, process_floor
from floored.cli import main
from floored.io.native import load_document
from floored.sim.buildings import BUILDINGS
from floored.sim.simulate import simulate

SEEDS = (1, 2, 3)


@pytest.fixture(scope="module")
def floors_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three small simulated corridors and one corrupt document."""
    folder = tmp_path_factory.mktemp("floors")
    for seed in SEEDS:
        doc = simulate(BUILDINGS["corridor"](), seed=seed, n_particles=50)
        (folder / f"corridor-{seed}.floored.json").write_text(json.dumps(doc))
    (folder / "corrupt.floored.json").write_text('{"format": "floored", "version": 1,')
    return folder


@pytest.fixture(scope="module")
def scheduler() -> Iterator[str]:
    """The address of a one-thread Dask cluster in this process: no worker processes to
    start for each batch (``--workers 1`` below runs one real process too)."""
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0"
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture
def floors(floors_dir: Path, tmp_path: Path) -> Path:
    """A private copy of the floors, safe to change."""
    return Path(shutil.copytree(floors_dir, tmp_path / "in"))


def _report(outdir: Path) -> dict[str, dict]:
    data = json.loads((outdir / REPORT_JSON).read_text())
    return {Path(r["input"]).name: r for r in data["rows"]}


def _csv(outdir: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO((outdir / REPORT_CSV).read_text())))


def test_each_floor_is_a_task_a_bad_one_fails_alone_and_a_rerun_resumes(
    floors, tmp_path, capsys, scheduler
):
    out = tmp_path / "out"
    args = ["batch", str(floors), "-o", str(out), "--scheduler", scheduler, "--to", "geojson"]
    assert main(args) == 3
    captured = capsys.readouterr()
    assert "4 floors, 3 ok, 1 failed, 0 skipped" in captured.out
    assert "exit status 3" in captured.err
    assert f"floored: failed: {floors / 'corrupt.floored.json'}: " in captured.err

    rows = _report(out)
    assert sorted(rows) == sorted(
        [f"corridor-{s}.floored.json" for s in SEEDS] + ["corrupt.floored.json"]
    )
    bad = rows["corrupt.floored.json"]
    assert bad["status"] == "failed"
    assert bad["error"].startswith(str(floors / "corrupt.floored.json") + ": ")
    assert "malformed JSON" in bad["error"] and "\n" not in bad["error"]
    assert bad["landmark_p90_m"] is None
    for seed in SEEDS:
        row = rows[f"corridor-{seed}.floored.json"]
        assert row["status"] == "ok" and row["error"] == ""
        assert row["seconds"] > 0
        assert 0 < row["landmark_p90_m"] < 10
        assert 0 < row["hallway_f"] <= 1 and 0 < row["map_f"] <= 1
        optimized = load_document(out / f"corridor-{seed}.floored.json")
        assert optimized.map is not None and optimized.map.source == "optimized"
        geojson = json.loads((out / f"corridor-{seed}.geojson").read_text())
        assert geojson["type"] == "FeatureCollection" and geojson["features"]
    assert not (out / "corrupt.floored.json").exists()

    table = _csv(out)
    assert list(table[0]) == [
        "input",
        "status",
        "seconds",
        "error",
        "landmark_p90_m",
        "hallway_f",
        "map_f",
    ]
    by_name = {Path(r["input"]).name: r for r in table}
    assert by_name["corrupt.floored.json"]["status"] == "failed"
    assert by_name["corrupt.floored.json"]["landmark_p90_m"] == ""
    assert (
        float(by_name["corridor-1.floored.json"]["map_f"])
        == rows["corridor-1.floored.json"]["map_f"]
    )

    # Resume: the complete floors are skipped (their numbers kept), an incomplete one
    # (its export deleted) and one whose document no longer loads are done again.
    (out / "corridor-2.geojson").unlink()
    (out / "corridor-3.floored.json").write_text("{")
    written = (out / "corridor-1.floored.json").stat().st_mtime_ns
    assert main([*args, "--no-evaluate"]) == 3
    assert "4 floors, 2 ok, 1 failed, 1 skipped" in capsys.readouterr().out
    rows2 = _report(out)
    assert rows2["corridor-1.floored.json"]["status"] == "skipped"
    assert rows2["corridor-1.floored.json"]["map_f"] == rows["corridor-1.floored.json"]["map_f"]
    assert (out / "corridor-1.floored.json").stat().st_mtime_ns == written
    assert rows2["corridor-2.floored.json"]["status"] == "ok"
    assert rows2["corridor-3.floored.json"]["status"] == "ok"
    assert (out / "corridor-2.geojson").exists()
    load_document(out / "corridor-3.floored.json")
    assert rows2["corrupt.floored.json"]["status"] == "failed"

    # All good: exit 0; --force redoes a complete floor.
    (floors / "corrupt.floored.json").unlink()
    assert main(args) == 0
    assert "3 floors, 0 ok, 0 failed, 3 skipped" in capsys.readouterr().out
    assert (
        _report(out)["corridor-1.floored.json"]["map_f"] == rows["corridor-1.floored.json"]["map_f"]
    )
    assert main([*args, "--force", "--no-evaluate"]) == 0
    assert "3 floors, 3 ok, 0 failed, 0 skipped" in capsys.readouterr().out
    assert _report(out)["corridor-1.floored.json"]["map_f"] is None
    assert (out / "corridor-1.floored.json").stat().st_mtime_ns != written


def test_a_floor_done_with_errors_has_its_own_status_keeps_its_outputs_and_is_redone(
    floors, tmp_path, capsys, scheduler
):
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    bad_plugins = Path(__file__).parent / "bad_plugins"
    shutil.copy(bad_plugins / "raises_in_run.py", plugins)
    manifest = tmp_path / "one.txt"
    manifest.write_text(str(floors / "corridor-1.floored.json"))
    out = tmp_path / "out"
    args = ["batch", str(manifest), "-o", str(out), "--scheduler", scheduler, "--no-evaluate"]
    assert main([*args, "--plugins", str(plugins)]) == 3
    row = _report(out)["corridor-1.floored.json"]
    assert row["status"] == "done-with-errors"
    assert "done with errors (outputs written): raises: run raised ValueError" in row["error"]
    report = json.loads((out / REPORT_JSON).read_text())
    assert (report["ok"], report["done_with_errors"], report["failed"]) == (0, 1, 0)
    assert _csv(out)[0]["status"] == "done-with-errors"
    load_document(out / "corridor-1.floored.json")
    captured = capsys.readouterr()
    assert "1 floors, 0 ok, 1 done with errors, 0 failed" in captured.out
    assert "floored: failed:" not in captured.err
    assert "1 done with errors (outputs written) of 1 floors" in captured.err
    assert "exit status 3" in captured.err
    # Its outputs are complete, but it failed last time: done again, not skipped.
    assert main(args) == 0
    assert _report(out)["corridor-1.floored.json"]["status"] == "ok"


def test_manifests_text_and_json_relative_to_the_manifest(floors, tmp_path, capsys, scheduler):
    lists = tmp_path / "lists"
    lists.mkdir()
    text = lists / "floors.txt"
    text.write_text(
        "# two floors\n\n../in/corridor-1.floored.json\n  ../in/missing.floored.json  \n"
    )
    out = tmp_path / "out-text"
    assert main(["batch", str(text), "-o", str(out), "--workers", "1", "--no-evaluate"]) == 3
    rows = _report(out)
    assert rows["corridor-1.floored.json"]["status"] == "ok"
    assert rows["missing.floored.json"]["status"] == "failed"
    assert "cannot read" in rows["missing.floored.json"]["error"]
    capsys.readouterr()

    listed = lists / "floors.json"
    listed.write_text(
        json.dumps(["../in/corridor-2.floored.json", "../in/corridor-2.floored.json"])
    )
    out = tmp_path / "out-json"
    assert main(["batch", str(listed), "-o", str(out), "--scheduler", scheduler]) == 0
    assert list(_report(out)) == ["corridor-2.floored.json"]  # named twice, done once
    assert load_document(out / "corridor-2.floored.json").map is not None


@pytest.mark.parametrize(
    ("manifest", "extra", "message"),
    [
        (None, [], "cannot read the manifest"),
        ("", [], "names no floor"),
        ("# nothing\n", [], "names no floor"),
        ('["a.floored.json", 3]', [], "[1]: expected a path"),
        ('["a.floored.json"', [], "malformed JSON"),
        ("in/corridor-1.floored.json", ["--to", "geojson,pdf"], "--to: unknown format 'pdf'"),
        ("in/corridor-1.floored.json", ["--workers", "0"], "--workers must be at least 1"),
        ("in/corridor-1.floored.json", ["--cues", "nope"], "--cues: unknown cue 'nope'"),
        ("in/corridor-1.floored.json\nin/sub/corridor-1.floored.json", [], "would write this file"),
    ],
)
def test_bad_usage_is_exit_2_with_one_line(floors, tmp_path, capsys, manifest, extra, message):
    (floors / "sub").mkdir()
    shutil.copy(floors / "corridor-1.floored.json", floors / "sub")
    path = tmp_path / "manifest.txt"
    if manifest is not None:
        path.write_text(manifest)
    out = tmp_path / "out"
    assert main(["batch", str(path), "-o", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (out / REPORT_JSON).exists()


def test_a_folder_without_floors_an_output_that_is_a_file_or_the_inputs_is_exit_2(
    floors, tmp_path, capsys
):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["batch", str(empty), "-o", str(tmp_path / "o")]) == 2
    assert "no *.floored.json in this folder" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert main(["batch", str(floors), "-o", str(tmp_path / "file")]) == 2
    assert "-o must be a folder" in capsys.readouterr().err
    assert main(["batch", str(floors), "-o", str(floors)]) == 2
    assert "its output would replace it" in capsys.readouterr().err
    assert (
        main(
            ["batch", str(floors), "-o", str(tmp_path / "o"), "--workers", "2", "--scheduler", "x"]
        )
        == 2
    )
    assert "not allowed with argument" in capsys.readouterr().err


def test_the_task_is_a_picklable_function_returning_a_small_row(floors, tmp_path):
    options = BatchOptions(outdir=str(tmp_path), to=("dxf",), evaluate=False)
    again = pickle.loads(pickle.dumps((process_floor, options)))
    row = again[0](str(floors / "corridor-1.floored.json"), again[1])
    assert row["status"] == "ok" and row["landmark_p90_m"] is None
    assert [Path(p).name for p in row["outputs"]] == ["corridor-1.floored.json", "corridor-1.dxf"]
    assert len(json.dumps(row)) < 1000
    assert process_floor(str(floors / "corridor-1.floored.json"), again[1])["status"] == "skipped"
    bad = process_floor(str(floors / "corrupt.floored.json"), options)
    assert bad["status"] == "failed" and "malformed JSON" in bad["error"]


def test_a_local_cluster_of_threads_runs_the_floors_too(floors, tmp_path):
    from floored.batch import plan_floors, read_sources, run_batch

    options = BatchOptions(outdir=str(tmp_path / "out"), evaluate=False)
    sources = [s for s in read_sources(floors) if "corridor-1" in s or "corrupt" in s]
    result = run_batch(plan_floors(sources, options), options, workers=1, processes=False)
    assert [r["status"] for r in result.rows] == ["ok", "failed"]
    assert result.engine.endswith("1 worker thread") and (tmp_path / "out" / REPORT_CSV).exists()


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_shows_on_a_terminal_only():
    quiet, shown = io.StringIO(), _Terminal()
    for stream in (quiet, shown):
        bar = Progress(2, stream=stream, width=10)
        bar.update({"status": "ok"})
        bar.update({"status": "failed"})
        bar.close()
    assert quiet.getvalue() == ""
    assert "[#####.....] 1/2 floors" in shown.getvalue()
    assert "[##########] 2/2 floors, 1 failed" in shown.getvalue()
    with_errors = _Terminal()
    bar = Progress(1, stream=with_errors, width=10)
    bar.update({"status": "done-with-errors"})
    assert "1/1 floors, 1 with errors" in with_errors.getvalue()


def test_the_rest_of_floored_never_imports_dask():
    code = (
        "import sys, floored.cli, floored.pipeline, floored.batch, floored.io.native\n"
        "from floored.cli import build_parser; build_parser()\n"
        "assert not [m for m in sys.modules if m.split('.')[0] in ('dask', 'distributed')]"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def _export_choices() -> list[str]:
    """What ``floored export --to`` offers, read from the command line's own parser."""
    from floored.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    export_to = next(a for a in sub.choices["export"]._actions if a.dest == "to")
    return list(export_to.choices)


def test_batch_takes_and_writes_every_format_of_floored_export(tmp_path: Path):
    """Every format the export command offers, the batch's --to takes and its export step
    writes as a file its suffix names (the editor's dialog has its own test). Both lists
    come from floored.formats, so this checks what each does with it: a format one of
    them offered but could not write fails here."""
    from floored.batch import _export, parse_formats
    from floored.io.native import load_document

    choices = _export_choices()
    assert len(choices) >= 7 and {"geojson", "gpkg", "imdf"} <= set(choices)
    assert parse_formats(",".join(choices)) == tuple(choices)
    doc = load_document(Path(__file__).resolve().parents[1] / "resources" / "lab.floored.json")
    doc.georef = {"origin_lon": 13.405, "origin_lat": 52.52, "rotation_deg": 30.0}  # imdf, osm
    for fmt in choices:
        out = tmp_path / f"lab.{fmt}"
        _export(doc, fmt, str(out))
        assert out.stat().st_size > 0, fmt
    with pytest.raises(Exception, match="unknown format 'bmp'"):
        parse_formats("geojson,bmp")
