"""Checking the solver's analytic Jacobian against central differences, shared by the
adjustment tests."""

from __future__ import annotations

import numpy as np


def spy_on_solves(monkeypatch) -> dict:  # noqa: ANN001 - pytest's monkeypatch
    """Record the residual function, Jacobian and start of the solver's last solve."""
    import floored.adjust.solver as solver

    seen: dict = {}
    real = solver.least_squares

    def spy(fun, x0, jac=None, **kw):  # noqa: ANN001, ANN202
        seen.update(fun=fun, jac=jac, x0=x0)
        return real(fun, x0, jac=jac, **kw)

    monkeypatch.setattr(solver, "least_squares", spy)
    return seen


def assert_jacobian_matches(seen: dict, seed: int) -> None:
    """The analytic Jacobian equals central differences at the start and near it."""
    from scipy.optimize._numdiff import approx_derivative

    rng = np.random.default_rng(seed)
    for x in (seen["x0"], seen["x0"] + rng.normal(0, 0.02, len(seen["x0"]))):
        analytic = seen["jac"](x).toarray()
        numeric = approx_derivative(seen["fun"], x, method="3-point")
        assert np.abs(analytic - numeric).max() < 1e-6 * max(1.0, np.abs(numeric).max())
