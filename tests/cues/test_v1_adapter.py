"""Version-1 cues keep loading through the adapter (issue 11, item 1): the fixture
``v1_plugins/wide_doors.py`` is written as the README's guide showed it for API 1."""

from __future__ import annotations

from pathlib import Path

from floored.cli import main
from floored.registry import Registry

V1 = Path(__file__).parent / "v1_plugins"
ROOT = Path(__file__).parents[2]


def test_a_v1_plugin_is_listed_with_its_options(capsys):
    assert main(["plugins", "--params", "--plugins", str(V1)]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("wide-doors"))
    assert "loaded" in row
    assert "--set wide-doors.min_width_m=1.2 m (>= 0.0): doors at least this wide" in out
    assert "--set wide-doors.style=double (double | wide): how" in out


def test_a_v1_plugin_runs_with_set_options(tmp_path, capsys):
    out = tmp_path / "out.floored.json"
    lab = ROOT / "resources" / "lab.floored.json"
    args = ["optimize", str(lab), "-o", str(out), "--plugins", str(V1), "--cues", "wide-doors"]
    assert main([*args, "--set", "wide-doors.limit=2", "--set", "wide-doors.style=wide"]) == 0
    table = capsys.readouterr().out
    row = next(line for line in table.splitlines() if line.startswith("wide-doors"))
    assert row.split()[1:3] == ["2", "2"]  # two proposals, both accepted


def test_a_bad_set_value_for_a_v1_plugin_is_exit_2(tmp_path, capsys):
    out = tmp_path / "out.floored.json"
    lab = ROOT / "resources" / "lab.floored.json"
    args = ["optimize", str(lab), "-o", str(out), "--plugins", str(V1)]
    assert main([*args, "--set", "wide-doors.limit=11"]) == 2
    assert "wide-doors.limit: must be <= 10" in capsys.readouterr().err
    assert main([*args, "--set", "wide-doors.width=2"]) == 2
    assert "known: min_width_m, limit, mark, style, min_confidence" in capsys.readouterr().err


def test_the_adapter_hands_the_v1_run_a_dict(sample_document):
    from floored.pipeline import propose

    reg = Registry.discover([V1], entry_points_too=False)
    run = propose(sample_document, reg.get("wide-doors"), {"limit": 1, "style": "wide"})
    (p,) = run.proposals
    assert "looks like a wide door (at least 1.2 m)" in p.message
