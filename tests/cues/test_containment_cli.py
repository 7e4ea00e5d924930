"""The command line with bad plugins: exit 3 ("done with errors") with the output and the
report written, plugin output kept off the report's lines, and ``floored plugins``
listing every row whatever a plugin does at import."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from floored.cli import main
from floored.io.native import load_document, parse_document, save_document

BAD = Path(__file__).parents[1] / "bad_plugins"


@pytest.fixture(scope="module")
def lab_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    path = tmp_path_factory.mktemp("lab") / "lab.floored.json"
    save_document(parse_document(simulate(BUILDINGS["lab"](), seed=1, n_particles=60)), path)
    return path


def test_optimize_with_every_bad_plugin_exits_3_and_writes_everything(
    lab_file: Path, tmp_path: Path
):
    out = tmp_path / "out.floored.json"
    cmd = [sys.executable, "-m", "floored", "optimize", str(lab_file), "-o", str(out)]
    cmd += ["--plugins", str(BAD), "--cue-timeout", "0.5"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert done.returncode == 3, done.stderr
    assert done.stderr.strip().splitlines() == [
        "floored: done with errors (see the report); exit status 3"
    ]
    saved = load_document(out)  # written, and floored reads it back
    assert saved.name == "lab" and len(saved.landmarks) == 24
    assert saved.map is not None and len(saved.map.walls) > 0
    lines = done.stdout.splitlines()
    plugin_lines = [line for line in lines if "hello from chatty" in line or "warning" in line]
    assert plugin_lines and all(line.startswith("  | ") for line in plugin_lines)
    table = {line.split()[0]: line for line in lines if line and not line.startswith(" ")}
    assert "run called sys.exit(0)" in table["exit-in-run"]
    assert "run did not finish within 0.5 s" in table["sleeper"]
    assert "rolled back" in table["half-fix"] and "HIJACKED" in table["hijack"]
    assert "not run: exit_at_import (failed: called sys.exit(3) at import)" in lines
    assert lines[-1] == f"wrote {out}"


def test_optimize_exits_0_when_every_cue_ran(lab_file: Path, tmp_path: Path, capsys):
    out = tmp_path / "out.floored.json"
    assert main(["optimize", str(lab_file), "-o", str(out), "--cues", "walls,corners"]) == 0
    assert out.exists() and capsys.readouterr().err == ""


def test_optimize_exits_3_for_one_raising_plugin(lab_file: Path, tmp_path: Path, capsys):
    folder = tmp_path / "plugins"
    folder.mkdir()
    shutil.copy(BAD / "raises_in_run.py", folder)
    out = tmp_path / "out.floored.json"
    args = ["optimize", str(lab_file), "-o", str(out), "--plugins", str(folder)]
    assert main([*args, "--cues", "walls,raises"]) == 3
    captured = capsys.readouterr()
    assert "run raised ValueError: the cue fell over" in captured.out
    assert load_document(out).map is not None  # the walls' work is saved


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_a_bad_cue_timeout_is_a_usage_error(lab_file: Path, tmp_path: Path, capsys, value: str):
    out = tmp_path / "out.floored.json"
    assert main(["optimize", str(lab_file), "-o", str(out), "--cue-timeout", value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--cue-timeout" in err[0]
    assert not out.exists()


def test_plugins_lists_every_row_despite_exits_and_hangs_at_import(capsys):
    assert main(["plugins", "--plugins", str(BAD), "--cue-timeout", "1"]) == 0
    out = capsys.readouterr().out
    rows = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert "called sys.exit(3) at import" in rows["exit_at_import"]
    assert "import did not finish within 1 s" in rows["sleeps_at_import"]
    assert "loaded" in rows["walls"] and "loaded" in rows["hijack"]
