"""Shared fixtures."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from sample_docs import make_doc_dict


@pytest.fixture
def doc_dict() -> dict[str, Any]:
    """A fresh copy of the small valid document, safe to mutate."""
    return copy.deepcopy(make_doc_dict())
