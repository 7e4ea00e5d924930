"""Pytest fixtures for plugin authors, registered through the ``pytest11`` entry point
(as npe2 does), so a cue package's tests can write::

    def test_my_cue(cue_registry, sample_document):
        registry = cue_registry(MyCue)
        report = optimize(sample_document, registry)
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from floored.cues.api import Cue
from floored.model import Document
from floored.registry import Registry


@pytest.fixture
def cue_registry() -> Callable[..., Registry]:
    """Make a registry holding only the given cue classes (no entry points, no folders)."""

    def make(*cue_classes: type[Cue]) -> Registry:
        registry = Registry()
        for cls in cue_classes:
            record = registry.add(cls, "test")
            if not record.loaded:
                raise AssertionError(f"{cls.__name__} did not load: {record.error}")
        return registry

    return make


@pytest.fixture
def sample_document() -> Document:
    """A small simulated lab floor (24 landmarks x 60 particles, seed 1), with its truth."""
    from floored.io.native import parse_document
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    return parse_document(simulate(BUILDINGS["lab"](), seed=1, n_particles=60))
