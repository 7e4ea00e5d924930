"""The registry never raises: broken plugins become records with their errors."""

from __future__ import annotations

import textwrap

import pytest

from floored.cues import API_VERSION
from floored.registry import Registry

GOOD = """
from dataclasses import dataclass

from floored.cues import Cue, CueOptions, option


@dataclass(frozen=True)
class TidyOptions(CueOptions):
    strength: float = option(0.5, "how hard", min=0, max=1)


class TidyCue(Cue):
    id = "tidy"
    name = "Tidy"
    version = "2.1"
    Options = TidyOptions

    def run(self, doc, options, feedback):
        return []
"""


def plugin_folder(tmp_path, **files: str):
    for name, text in files.items():
        (tmp_path / f"{name}.py").write_text(textwrap.dedent(text))
    return tmp_path


def by_id(registry: Registry) -> dict:
    return {r.id: r for r in registry.records}


def test_a_good_plugin_folder_loads(tmp_path):
    reg = Registry.discover([plugin_folder(tmp_path, tidy=GOOD)], entry_points_too=False)
    rec = by_id(reg)["tidy"]
    assert (rec.status, rec.version, rec.name) == ("loaded", "2.1", "Tidy")
    assert rec.origin == f"folder {tmp_path / 'tidy.py'}"
    assert reg.get("tidy").options({"strength": "0.25"}).strength == 0.25
    assert [o.name for o in rec.options] == ["strength", "min_confidence"]


def test_import_error_is_recorded_not_raised(tmp_path):
    folder = plugin_folder(tmp_path, broken="import no_such_module_here\n", tidy=GOOD)
    reg = Registry.discover([folder], entry_points_too=False)
    rec = by_id(reg)["broken"]
    assert rec.status == "failed"
    assert "ModuleNotFoundError" in rec.error and "no_such_module_here" in rec.error
    assert by_id(reg)["tidy"].loaded  # the good neighbour still loads


def test_syntax_error_and_raising_at_import(tmp_path):
    folder = plugin_folder(tmp_path, syntax="def (:\n", boom="raise SystemError('at import')\n")
    recs = by_id(Registry.discover([folder], entry_points_too=False))
    assert recs["syntax"].status == "failed" and "SyntaxError" in recs["syntax"].error
    assert recs["boom"].status == "failed" and "at import" in recs["boom"].error


def test_wrong_api_version_is_incompatible(tmp_path):
    text = GOOD.replace('version = "2.1"', f'version = "2.1"\n    api_version = {API_VERSION + 1}')
    rec = by_id(Registry.discover([plugin_folder(tmp_path, future=text)], entry_points_too=False))[
        "tidy"
    ]
    assert rec.status == "incompatible"
    assert f"needs cue API {API_VERSION + 1}" in rec.error


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ('id = "tidy"', "id must be a non-empty string"),
        ('version = "2.1"', "version must be a string"),
    ],
)
def test_bad_declarations_fail(tmp_path, change, message):
    text = GOOD.replace(change, change.split("=")[0] + "= 3")
    rec = Registry.discover([plugin_folder(tmp_path, bad=text)], entry_points_too=False).records[0]
    assert rec.status == "failed" and message in rec.error


def test_missing_run_and_bad_option_default(tmp_path):
    no_run = GOOD.replace("def run(self, doc, options, feedback):\n        return []", "pass")
    bad_default = GOOD.replace("option(0.5,", "option(7.0,")
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    r1 = Registry.discover([plugin_folder(tmp_path / "a", x=no_run)], entry_points_too=False)
    assert "does not implement run()" in r1.records[0].error
    r2 = Registry.discover([plugin_folder(tmp_path / "b", y=bad_default)], entry_points_too=False)
    assert "strength: must be <= 1" in r2.records[0].error


def test_duplicate_ids_and_missing_folder(tmp_path):
    folder = plugin_folder(tmp_path, a=GOOD, b=GOOD)
    reg = Registry.discover([folder, tmp_path / "nowhere"], entry_points_too=False)
    statuses = sorted(r.status for r in reg.records if r.id == "tidy")
    assert statuses == ["failed", "loaded"]
    assert any(r.error == "no such folder" for r in reg.records)


def test_builtin_cues_come_from_entry_points():
    reg = Registry.discover()
    ids = [r.id for r in reg.loaded() if r.origin == "built-in"]
    assert ids == ["walls", "corners", "rooms"]  # in pipeline order
    assert all(r.origin == "built-in" for r in reg.records if r.id in ids[:3])


def test_an_option_of_a_type_without_a_widget_is_a_declaration_error(tmp_path):
    text = GOOD.replace("strength: float", "strength: list")
    rec = Registry.discover([plugin_folder(tmp_path, bad=text)], entry_points_too=False).records[0]
    assert rec.status == "failed"
    assert "option strength: type 'list' is not one of float, int, bool" in rec.error


def test_options_must_be_frozen_and_declared_with_option(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    thawed = GOOD.replace("@dataclass(frozen=True)", "@dataclass")
    bare = GOOD.replace('option(0.5, "how hard", min=0, max=1)', "0.5")
    r1 = Registry.discover([plugin_folder(tmp_path / "a", x=thawed)], entry_points_too=False)
    assert r1.records[0].status == "failed"
    assert "frozen" in r1.records[0].error
    r2 = Registry.discover([plugin_folder(tmp_path / "b", y=bare)], entry_points_too=False)
    assert "not declared with floored.cues.option()" in r2.records[0].error


V1 = """
from floored.commands import MapCommand
from floored.cues import Cue, Param, Proposal

class OldCue(Cue):
    id = "old"
    name = "Old"
    api_version = 1
    params = (
        Param("strength", "float", 0.5, "how hard", minimum=0, maximum=1),
        Param("mode", "choice", "all", "which", choices=("all", "some")),
    )
    seen = []

    def run(self, doc, params, feedback):
        OldCue.seen.append(dict(params))
        fix = lambda: MapCommand("nothing", lambda plan: None)
        return [Proposal(self.id, "x", "wall", ("L1",), "fine", params["strength"], fix)]
"""


def test_a_version_1_cue_loads_through_the_adapter(tmp_path, sample_document):
    from floored.pipeline import propose

    reg = Registry.discover([plugin_folder(tmp_path, old=V1)], entry_points_too=False)
    rec = by_id(reg)["old"]
    assert rec.loaded and rec.api_version == 1, rec.error
    assert [(o.name, o.kind) for o in rec.options] == [
        ("strength", "float"),
        ("mode", "choice"),
        ("min_confidence", "float"),
    ]
    cls = reg.get("old")
    assert cls.api_version == 2 and cls.adapted_from.__name__ == "OldCue"
    run = propose(sample_document, cls, {"strength": "0.75", "mode": "some"})
    assert not run.error and run.proposals[0].confidence == 0.75
    assert cls.adapted_from.seen[-1] == {"strength": 0.75, "mode": "some", "min_confidence": 0.5}
    assert cls().accepts(run.proposals[0], cls.options())  # the base policy, on options


def test_a_version_1_cue_with_a_misspelt_type_fails_to_load(tmp_path):
    text = V1.replace('"choice", "all"', '"choise", "all"')
    rec = by_id(Registry.discover([plugin_folder(tmp_path, old=text)], entry_points_too=False))[
        "old"
    ]
    assert rec.status == "failed" and "unknown type 'choise'" in rec.error
