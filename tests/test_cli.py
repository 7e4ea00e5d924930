"""The command line: exit codes, one-line errors, and no partial output (FORMAT.md sec. 3)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from floored import __version__
from floored.cli import main


@pytest.fixture
def doc_file(doc_dict, tmp_path):
    path = tmp_path / "tiny.floored.json"
    path.write_text(json.dumps(doc_dict))
    return path


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"floored {__version__}"
    for command in ("simulate", "evaluate", "export"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        assert "example:" in capsys.readouterr().out


def test_evaluate_prints_the_metrics_and_json(doc_file, capsys):
    assert main(["evaluate", str(doc_file)]) == 0
    out = capsys.readouterr().out
    assert "hallway area" in out and "landmark location error" in out
    assert main(["evaluate", str(doc_file), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert 0 <= data["hallway"]["f_score"] <= 1


def test_evaluate_with_a_separate_truth_and_a_plot(doc_dict, tmp_path, capsys):
    truth_doc = {
        "format": "floored",
        "version": 1,
        "units": "m",
        "landmarks": [],
        "traces": [],
        "truth": doc_dict.pop("truth"),
    }
    (tmp_path / "truth.json").write_text(json.dumps(truth_doc))
    (tmp_path / "raw.json").write_text(json.dumps(doc_dict))
    assert main(["evaluate", str(tmp_path / "raw.json")]) == 2
    assert "no ground truth" in capsys.readouterr().err
    plot = tmp_path / "cdf.png"
    assert (
        main(
            [
                "evaluate",
                str(tmp_path / "raw.json"),
                "--truth",
                str(tmp_path / "truth.json"),
                "--plot",
                str(plot),
            ]
        )
        == 0
    )
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_exit_2_with_one_line_naming_file_and_place(doc_dict, tmp_path, capsys):
    doc_dict["landmarks"][1]["samples"]["phi"][3] = "north"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc_dict))
    out = tmp_path / "out.geojson"
    assert main(["export", str(bad), "--to", "geojson", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"floored: {bad}: landmarks[1].samples.phi[3]: expected a number, got a string\n"
    assert not out.exists()


def test_usage_errors_are_exit_2_on_one_line(capsys):
    assert main(["export", "x.json", "--to", "bmp", "-o", "y"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid choice: 'bmp'" in err
    assert main(["frobnicate"]) == 2


def test_unwritable_output_is_exit_2_and_leaves_nothing(doc_file, tmp_path, capsys):
    target = tmp_path / "missing-dir" / "out.geojson"
    assert main(["export", str(doc_file), "--to", "geojson", "-o", str(target)]) == 2
    assert "cannot write" in capsys.readouterr().err
    assert not target.parent.exists()


def test_no_traceback_from_the_real_process(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    proc = subprocess.run(
        [sys.executable, "-m", "floored", "evaluate", str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0
    assert "Traceback" not in proc.stderr and "bad.json: line 1 column 2" in proc.stderr


def test_optimize_writes_an_optimized_document_and_reports_each_cue(tmp_path, capsys):
    sys.path.insert(0, str(Path(__file__).parent))
    from golden_floors import l_floor

    src, out = tmp_path / "l.json", tmp_path / "l-opt.json"
    src.write_text(json.dumps(l_floor(92.0)))
    assert main(["optimize", str(src), "-o", str(out), "--set", "corners.tolerance_deg=4"]) == 0
    report = capsys.readouterr().out
    assert "walls" in report and "corners" in report and "total" in report
    saved = json.loads(out.read_text())
    assert saved["map"]["source"] == "optimized"
    assert [c["status"] for c in saved["map"]["corners"]] == ["accepted"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--cues", "walls,nope"], "--cues: unknown cue 'nope'"),
        (["--set", "corners.tolerance_deg=99"], "corners.tolerance_deg: must be <= 45"),
        (["--set", "corners.colour=red"], "corners.colour: unknown parameter"),
        (["--set", "tolerance"], "expected CUE.PARAM=VALUE"),
    ],
)
def test_optimize_refuses_bad_options_with_exit_2(doc_file, tmp_path, capsys, args, message):
    out = tmp_path / "out.json"
    assert main(["optimize", str(doc_file), "-o", str(out), *args]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_plugins_lists_builtin_and_broken_plugins(tmp_path, capsys):
    (tmp_path / "broken.py").write_text("import not_a_module_anywhere\n")
    assert main(["plugins", "--plugins", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for cue in ("walls", "corners", "rooms"):
        assert cue in out
    assert "broken" in out and "failed" in out and "not_a_module_anywhere" in out


def test_plugins_params_lists_every_parameter_as_set_takes_it(capsys):
    assert main(["plugins", "--params"]) == 0
    out = capsys.readouterr().out
    assert "--set corners.tolerance_deg=10.0 deg (0.0 .. 45.0)" in out
    assert "--set rooms.inset_m=0.4 m" in out
    assert "--set walls.offset_eps_m=1.2 m" in out


def test_a_closed_pipe_is_not_an_internal_error():
    proc = subprocess.run(
        f"{sys.executable} -m floored plugins --params | head -1",
        shell=True,
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.stdout.startswith("id") and "internal error" not in proc.stderr


def test_simulate_help_names_every_built_in_building(capsys):
    from floored.sim.buildings import BUILDINGS

    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    for name in BUILDINGS:
        assert name in out


def test_optimize_output_that_would_not_read_back_is_exit_1_and_keeps_the_old_file(
    doc_file, tmp_path, monkeypatch, capsys
):
    """The write-time check: a plan with an empty room polygon (as the adjustment once
    produced from a backtracking room trace) is never saved."""
    import numpy as np

    import floored.pipeline
    from floored.mapping import build_uncorrected_map
    from floored.model import Room

    real = floored.pipeline.optimize

    def broken(doc, *args, **kwargs):
        report = real(doc, *args, **kwargs)
        if doc.map is None:
            doc.map = build_uncorrected_map(doc)
        doc.map.rooms.append(Room(id="R9", polygon=np.zeros((0, 2)), shape="polygon"))
        return report

    monkeypatch.setattr(floored.pipeline, "optimize", broken)
    out = tmp_path / "out.floored.json"
    out.write_text("previous")
    assert main(["optimize", str(doc_file), "-o", str(out), "--cues", "walls"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("floored: internal error: ")
    assert "would not read back: map.rooms[" in err and "needs at least 3 points, got 0" in err
    assert out.read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.floored.json", "tiny.floored.json"]


def test_limit_options_are_in_every_command_that_reads_a_document(capsys):
    for command in ("optimize", "export", "evaluate", "simulate", "gui"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        out = capsys.readouterr().out
        assert "--max-extent" in out and "--max-samples" in out and "--max-trace-points" in out


def test_the_format_list_is_light_and_the_parser_loads_no_exporter():
    """``floored.formats`` imports nothing, and building the parser (whose ``--to`` is
    that list) and checking a batch's ``--to`` load none of the exporters."""
    code = (
        "import sys, floored\n"
        "before = set(sys.modules)\n"
        "import floored.formats\n"
        "assert set(sys.modules) - before == {'floored.formats'}, set(sys.modules) - before\n"
        "import floored.cli, floored.batch\n"
        "floored.cli.build_parser()\n"
        "floored.batch.parse_formats('dxf,geojson')\n"
        "heavy = [m for m in sys.modules if m.startswith(('floored.export', 'ezdxf'))]\n"
        "assert not heavy, heavy\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_optimize_holds_the_collector_for_its_imports_only_and_leaves_it_as_it_was(
    tmp_path, monkeypatch, capsys
):
    """floored's imports and the load run without collections; the pipeline (plugins'
    imports, cues, fixes) with the collector on and the start-up's objects frozen; and
    after the command the collector is on and unfrozen again, even when it fails."""
    import gc

    import floored.pipeline

    seen = {}

    def optimize(doc, registry, **kwargs):
        seen["during"] = (gc.isenabled(), gc.get_freeze_count() > 0)
        raise RuntimeError("stop here")

    monkeypatch.setattr(floored.pipeline, "optimize", optimize)
    lab = Path(__file__).resolve().parents[1] / "resources" / "lab.floored.json"
    assert gc.isenabled() and gc.get_freeze_count() == 0
    assert main(["optimize", str(lab), "-o", str(tmp_path / "out.json")]) == 1
    assert "stop here" in capsys.readouterr().err
    assert seen["during"] == (True, True)
    assert gc.isenabled() and gc.get_freeze_count() == 0

    from floored.cli import _startup_without_collector

    with _startup_without_collector() as started:
        assert not gc.isenabled()
        started()
        assert gc.isenabled() and gc.get_freeze_count() > 0
    assert gc.isenabled() and gc.get_freeze_count() == 0
    gc.disable()
    try:
        with _startup_without_collector() as started:
            started()
            assert not gc.isenabled()  # off before: off throughout
    finally:
        gc.enable()


def test_optimize_never_executes_the_numpy_modules_it_defers_and_they_still_work(tmp_path):
    """scipy's import reads every attribute of numpy; numpy.f2py and numpy.testing (with
    charset_normalizer and unittest) stay unexecuted through a whole optimize, and run
    the moment something uses them."""
    lab = Path(__file__).resolve().parents[1] / "resources" / "lab.floored.json"
    code = (
        "import io, contextlib, sys, floored.cli\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert floored.cli.main(['optimize', {str(lab)!r}, '-o', {str(tmp_path / 'o.json')!r}]) == 0\n"
        "assert 'scipy.optimize' in sys.modules\n"
        "lazy = {n: type(sys.modules[n]).__name__ for n in floored.cli.DEFERRED_MODULES}\n"
        "assert set(lazy.values()) == {'_LazyModule'}, lazy\n"
        "assert not {'charset_normalizer', 'unittest'} & set(sys.modules)\n"
        "import numpy, numpy.testing\n"
        "numpy.testing.assert_allclose(1.0, 1.0)\n"
        "assert numpy.f2py.get_include() and 'unittest' in sys.modules\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
