"""The evaluation plots write real PNGs (and nothing on a failed write)."""

from __future__ import annotations

import pytest

from floored.errors import InputError
from floored.evaluate import evaluate_map
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.plots import plot_error_cdfs, plot_map_overlay


def test_overlay_and_cdfs_are_pngs(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    plan = build_uncorrected_map(doc)
    overlay, cdf = tmp_path / "overlay.png", tmp_path / "cdf.png"
    plot_map_overlay({"input": (plan, doc.truth), "again": (plan, None)}, overlay, title="t")
    plot_error_cdfs({"input": evaluate_map(plan, doc.truth)}, cdf)
    for path in (overlay, cdf):
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_unwritable_plot_is_an_input_error(doc_dict, tmp_path):
    doc = parse_document(doc_dict)
    with pytest.raises(InputError, match="cannot write"):
        plot_error_cdfs(
            {"x": evaluate_map(build_uncorrected_map(doc), doc.truth)}, tmp_path / "no" / "cdf.png"
        )
