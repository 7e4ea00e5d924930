"""The Jacobian's sparsity pattern, built once per solve and reused at every step."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import sparse

from floored.adjust.solver import csr_pattern


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 12),
    st.integers(1, 9),
    st.lists(st.tuples(st.integers(0, 11), st.integers(0, 8)), min_size=1, max_size=60),
    st.integers(0, 2**31),
)
def test_the_kept_pattern_sums_duplicates_as_a_coo_matrix_does(
    n_rows: int, n_cols: int, entries: list[tuple[int, int]], seed: int
) -> None:
    rows = np.array([r % n_rows for r, _ in entries])
    cols = np.array([c % n_cols for _, c in entries])
    pattern = csr_pattern(rows, cols, n_rows)
    rng = np.random.default_rng(seed)
    for _ in range(2):  # two steps' values on one pattern
        values = rng.normal(size=len(rows))
        data = np.bincount(pattern["slot"], values, len(pattern["indices"]))
        kept = sparse.csr_matrix(
            (data, pattern["indices"], pattern["indptr"]), shape=(n_rows, n_cols)
        )
        fresh = sparse.coo_matrix((values, (rows, cols)), shape=(n_rows, n_cols)).tocsr()
        assert np.allclose(kept.toarray(), fresh.toarray())
