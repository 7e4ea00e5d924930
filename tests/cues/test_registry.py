"""The registry never raises: broken plugins become records with their errors."""

from __future__ import annotations

import textwrap

import pytest

from floored.cues import API_VERSION, Cue, Param
from floored.errors import InputError
from floored.registry import Registry

GOOD = """
from floored.cues import Cue, Param

class TidyCue(Cue):
    id = "tidy"
    name = "Tidy"
    version = "2.1"
    params = (Param("strength", "float", 0.5, "how hard", minimum=0, maximum=1),)

    def run(self, doc, params, feedback):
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
    assert reg.get("tidy").resolve_params({"strength": "0.25"})["strength"] == 0.25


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


def test_missing_run_and_bad_param_default(tmp_path):
    no_run = GOOD.replace("def run(self, doc, params, feedback):\n        return []", "pass")
    bad_default = GOOD.replace('"float", 0.5', '"float", 7.0')
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    r1 = Registry.discover([plugin_folder(tmp_path / "a", x=no_run)], entry_points_too=False)
    assert "does not implement run()" in r1.records[0].error
    r2 = Registry.discover([plugin_folder(tmp_path / "b", y=bad_default)], entry_points_too=False)
    assert "default 7.0 is invalid" in r2.records[0].error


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


def test_param_coercion_names_the_parameter():
    p = Param("tolerance_deg", "float", 5.0, "how far from 90", minimum=0, maximum=45)
    assert p.coerce("7.5") == 7.5
    with pytest.raises(InputError, match="corners.tolerance_deg: must be <= 45"):
        p.coerce("50", where="corners.tolerance_deg")
    with pytest.raises(InputError, match="expected a float"):
        p.coerce("abc")
    b = Param("flag", "bool", True, "")
    assert b.coerce("off") is False
    with pytest.raises(InputError):
        b.coerce("maybe")

    class C(Cue):
        id, name = "c", "C"
        params = (p,)

        def run(self, doc, params, feedback):
            return []

    with pytest.raises(InputError, match=r"c\.nope: unknown parameter"):
        C.resolve_params({"nope": 1})
    assert C.resolve_params({})["min_confidence"] == 0.5
