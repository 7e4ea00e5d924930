"""Property test: a mutated valid document is either accepted or refused with InputError."""

from __future__ import annotations

import copy
import json
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sample_docs import make_doc_dict

from floored.errors import InputError
from floored.io.native import document_to_dict, dumps_document, loads_document, parse_document

BASE = make_doc_dict(n_samples=4)

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**20), 10**20)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=5),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3)
    ),
    max_leaves=6,
)


def all_paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path to a value inside ``node``."""
    paths = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            paths += all_paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            paths += all_paths(v, (*prefix, i))
    return paths


PATHS = all_paths(BASE)[1:]

mutation = st.tuples(
    st.sampled_from(["replace", "delete", "add"]),
    st.sampled_from(PATHS),
    json_values,
    st.text(min_size=1, max_size=6),
)


def apply(doc: dict, op: str, path: tuple, value: Any, key: str) -> None:
    parent = doc
    for step in path[:-1]:
        parent = parent[step]
    last = path[-1]
    if op == "replace":
        parent[last] = value
    elif op == "delete":
        del parent[last]
    elif isinstance(parent[last], dict):
        parent[last][key] = value
    elif isinstance(parent[last], list):
        parent[last].append(value)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(mutation, min_size=1, max_size=3))
def test_mutated_documents_are_accepted_or_refused_cleanly(mutations):
    doc = copy.deepcopy(BASE)
    for op, path, value, key in mutations:
        try:
            apply(doc, op, path, value, key)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier mutation removed or replaced the parent
    try:
        parsed = parse_document(doc)
    except InputError as exc:
        assert "\n" not in str(exc)
        return
    # Accepted: saving works and reading the saved text gives the same document.
    again = loads_document(dumps_document(parsed))
    assert document_to_dict(again) == document_to_dict(parsed)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=40))
def test_arbitrary_text_never_escapes_as_another_error(text):
    try:
        loads_document(text)
    except InputError:
        pass


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=40))
def test_arbitrary_bytes_never_escape(data):
    try:
        loads_document(data)
    except InputError:
        pass


def test_base_document_is_valid():
    assert json.loads(dumps_document(parse_document(copy.deepcopy(BASE))))["name"] == "tiny"
