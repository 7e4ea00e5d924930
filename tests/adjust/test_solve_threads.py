"""The solve runs its BLAS single-threaded (solver.BLAS_THREADS), and the process's
setting is back afterwards."""

from __future__ import annotations

from pathlib import Path

from threadpoolctl import threadpool_info

from floored.adjust import solver
from floored.io.native import load_document
from floored.pipeline import optimize
from floored.registry import Registry

LAB = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"


def _blas_threads() -> list[int]:
    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def test_the_solve_uses_one_blas_thread(monkeypatch) -> None:
    seen: list[list[int]] = []
    real = solver.least_squares

    def watched(*args, **kwargs):
        seen.append(_blas_threads())
        return real(*args, **kwargs)

    monkeypatch.setattr(solver, "least_squares", watched)
    before = _blas_threads()
    optimize(load_document(LAB), Registry.discover(), cue_ids=["walls", "corners"])
    assert seen and all(threads == [solver.BLAS_THREADS] * len(threads) for threads in seen)
    assert all(seen), "numpy's BLAS was not found: the test would prove nothing"
    after = _blas_threads()  # scipy's own BLAS may have loaded meanwhile: same default
    assert before and after == [before[0]] * len(after)
