"""Discovery without importing: cues are listed from their packages' manifests, and a
broken manifest, a missing module and an option of the wrong type each give their
recorded error without importing the others (issue 11, item 4)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from floored.cues import manifest as mf
from floored.errors import InputError
from floored.registry import Registry

PACKAGES = Path(__file__).parent / "manifest_packages"
ROOT = Path(__file__).parents[2]


@pytest.fixture
def on_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(PACKAGES))
    for name in list(sys.modules):
        if name.split(".")[0] in {"lazy_cues", "broken_manifest", "wrong_type", "missing_module"}:
            monkeypatch.delitem(sys.modules, name)


def registry_of_packages() -> Registry:
    reg = Registry()
    cache: dict = {}
    for name, entry in [
        ("lazy", "lazy_cues.cue:LazyCue"),
        ("broken", "broken_manifest.cue:X"),
        ("wrong-type", "wrong_type.cue:LazyCue"),
        ("missing", "missing_module.nowhere:LazyCue"),
    ]:
        reg.add_entry_point(name, entry, f"package {name}", 5.0, cache)
    return reg


def test_each_broken_package_has_its_error_and_none_is_imported(on_path):
    reg = registry_of_packages()
    recs = {r.id: r for r in reg.records}
    assert recs["lazy"].loaded and not recs["lazy"].imported
    assert [o.name for o in recs["lazy"].options] == ["reach_m", "turn_deg", "min_confidence"]
    assert recs["lazy"].order == 50 and recs["lazy"].description.startswith("Listed")
    broken = recs["broken"]
    assert broken.status == "failed" and "broken manifest" in broken.error
    assert "floored-cues.json" in broken.error and "Expecting" in broken.error
    wrong = recs["wrong-type"]
    assert wrong.status == "failed"
    assert "cues[0].options[0].default: default 'two' is not a float" in wrong.error
    missing = recs["missing"]
    assert missing.status == "failed"
    assert missing.error.startswith("module missing_module.nowhere not found")
    imported = {m.split(".")[0] for m in sys.modules}
    assert not imported & {"lazy_cues", "broken_manifest", "wrong_type", "missing_module"}


def test_a_cue_is_imported_when_it_first_runs(on_path, sample_document):
    from floored.pipeline import optimize

    reg = registry_of_packages()
    report = optimize(sample_document, reg, cue_ids=["lazy"])
    assert [r.cue_id for r in report.runs] == ["lazy"] and not report.runs[0].error
    assert "lazy_cues.cue" in sys.modules
    assert reg.get("lazy").options().reach_m == 2.0


def test_code_that_no_longer_matches_its_manifest_fails_at_its_first_run(
    on_path, tmp_path, sample_document
):
    from floored.pipeline import optimize

    pkg = tmp_path / "drifted"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    code = (PACKAGES / "lazy_cues" / "cue.py").read_text()
    (pkg / "cue.py").write_text(code)
    manifest = json.loads((PACKAGES / "lazy_cues" / "floored-cues.json").read_text())
    manifest["cues"][0]["entry"] = "drifted.cue:LazyCue"
    manifest["cues"][0]["options"][0]["default"] = 3.0  # the code says 2.0
    (pkg / "floored-cues.json").write_text(json.dumps(manifest))
    sys.path.insert(0, str(tmp_path))
    try:
        reg = Registry()
        reg.add_entry_point("lazy", "drifted.cue:LazyCue", "package drifted")
        assert reg.records[0].loaded
        report = optimize(sample_document, reg)
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("drifted.cue", None)
        sys.modules.pop("drifted", None)
    (run,) = report.runs
    assert run.error.startswith("failed to load: the code does not match its manifest")
    assert "options differ (reach_m)" in run.error and not report.ok


def test_plugins_export_and_evaluate_import_no_cue_code(tmp_path):
    """Whole processes: `floored plugins`, `floored export` and `floored evaluate` never
    import a cue module; the first two not scikit-learn, OpenCV, scipy or matplotlib
    either."""
    probe = (
        "import sys, runpy\n"
        "sys.argv = ['floored'] + sys.argv[1:]\n"
        "try:\n"
        "    runpy.run_module('floored', run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        "cues = ('floored.builtin_cues.', 'floored_diagonals.', 'floored.cues.toolkit')\n"
        "heavy = ('sklearn', 'cv2', 'scipy', 'matplotlib', 'floored.adjust', 'floored.structure')\n"
        "print('CUES', sorted(m for m in sys.modules if m.startswith(cues)))\n"
        "print('HEAVY', sorted(m for m in sys.modules if m.startswith(heavy)))\n"
    )
    out = tmp_path / "lab.geojson"
    lab = ROOT / "resources" / "lab.floored.json"
    for args, light in [
        (["plugins", "--params"], True),
        (["export", str(lab), "--to", "geojson", "-o", str(out)], True),
        (["evaluate", str(lab)], False),  # the alignment needs scipy and OpenCV
    ]:
        done = subprocess.run(
            [sys.executable, "-c", probe, *args], capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, done.stderr
        cues, heavy = done.stdout.strip().splitlines()[-2:]
        assert cues == "CUES []", (args, cues)
        assert heavy == "HEAVY []" or not light, (args, heavy)


def test_the_shipped_manifests_match_the_code():
    """`python -m floored.cues.manifest --check`: the built-in cues' and the diagonal
    plugin's manifests are what their classes generate (every default written once)."""
    assert mf.main(["--dist", "floored", "--dist", "floored-diagonals", "--check"]) == 0


def test_the_manifest_reader_names_the_place():
    good = json.loads((PACKAGES / "lazy_cues" / "floored-cues.json").read_text())
    assert mf.parse_manifest(good)[0].id == "lazy"
    bad = json.loads(json.dumps(good))
    bad["cues"][0]["options"][1]["kind"] = "angel"
    with pytest.raises(InputError, match=r"cues\[0\]\.options\[1\]\.kind: expected one of"):
        mf.parse_manifest(bad)
    bad = json.loads(json.dumps(good))
    bad["cues"][0]["order"] = "10"
    with pytest.raises(InputError, match=r"cues\[0\]\.order: expected an integer"):
        mf.parse_manifest(bad)
    with pytest.raises(InputError, match="manifest_version"):
        mf.parse_manifest({"cues": []})


def test_a_package_without_a_manifest_is_imported_at_discovery(tmp_path):
    pkg = tmp_path / "old_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "cue.py").write_text(
        (Path(__file__).parent / "v1_plugins" / "wide_doors.py").read_text()
    )
    sys.path.insert(0, str(tmp_path))
    try:
        reg = Registry()
        reg.add_entry_point("wide-doors", "old_pkg.cue:WideDoors", "package old-pkg")
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("old_pkg.cue", None)
        sys.modules.pop("old_pkg", None)
    (rec,) = reg.records
    assert rec.loaded and rec.imported and rec.api_version == 1
    assert rec.note == "no floored-cues.json: imported at discovery"
