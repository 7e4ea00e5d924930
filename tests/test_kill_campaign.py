"""The kill campaign of ``bench/kill_campaign.py``, small: a real ``floored export`` killed
(kill -9 or SIGTERM) at random moments over existing outputs, the occupancy map's three
files included. No output may be corrupt and no temporary may outlive the next start;
the occupancy map's three files may be left each whole but mixed only by a kill -9
between their renames, and the next start must make them all new (a trial that met
that instant in session 12's CI counted as corrupt before).
The 1,000-trial run and its figures are in the README (Limits and guarantees)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench" / "kill_campaign.py"


@pytest.fixture(scope="module")
def campaign():  # noqa: ANN201 - the bench module
    spec = importlib.util.spec_from_file_location("kill_campaign", BENCH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["kill_campaign"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_the_checker_tells_old_new_and_corrupt_apart(campaign, tmp_path):
    geojson = tmp_path / "a.geojson"
    whole = b'{"type": "FeatureCollection", "features": []}'
    geojson.write_bytes(whole)
    assert campaign.classify(geojson, whole) == "old"
    assert campaign.classify(geojson, b"other") == "new"
    geojson.write_bytes(whole[:20])
    assert campaign.classify(geojson, whole) == "corrupt"
    png = tmp_path / "a.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    assert campaign.classify(png, None) == "corrupt"
    assert campaign.classify(tmp_path / "gone.svg", b"x") == "missing"


def test_kills_during_exports_leave_no_corrupt_file_and_no_temporary(campaign):
    result = campaign.run_campaign(
        10,
        ["export geojson", "export png occupancy"],
        sigterm=0.3,
        seed=3,
        timing_runs=1,
        quick=True,
    )
    tallies = [t for by_signal in result.values() for t in by_signal.values()]
    assert sum(t.trials for t in tallies) == 10
    assert sum(t.corrupt for t in tallies) == 0, [t.corrupt_examples for t in tallies]
    assert sum(t.left_after_next_start for t in tallies) == 0
    # SIGTERM removes the temporary itself: nothing is left for the next start (the
    # occupancy map's write left the old files' links kept aside for its roll-back in 5
    # of 66 SIGTERM kills before SIGTERM was held back in Python too, session 12).
    assert result["export geojson"]["SIGTERM"].left_by_kill == 0
    assert result["export png occupancy"]["SIGTERM"].left_by_kill == 0
