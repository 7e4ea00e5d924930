"""Particle samples of one landmark: six equal-length numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SAMPLE_FIELDS = ("x", "y", "phi", "wl", "wr", "weight")


def normalise_phi(phi: np.ndarray | float) -> np.ndarray:
    """Wrap wall orientations into [0, pi): a wall at phi and at phi + pi is the same wall."""
    wrapped = np.mod(np.asarray(phi, dtype=np.float64), np.pi)
    # np.mod can round a tiny negative input up to exactly pi.
    return np.where(wrapped >= np.pi, 0.0, wrapped)


@dataclass
class Samples:
    """One sample per particle: location, wall orientation, adjacent wall lengths, weight.

    Invariants (established by :meth:`create`): all arrays are float64 of the same
    length M >= 1, ``phi`` lies in [0, pi) and ``weight`` sums to 1.
    """

    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    wl: np.ndarray
    wr: np.ndarray
    weight: np.ndarray

    @classmethod
    def create(
        cls,
        x: np.ndarray,
        y: np.ndarray,
        phi: np.ndarray,
        wl: np.ndarray,
        wr: np.ndarray,
        weight: np.ndarray,
    ) -> Samples:
        """Build samples, normalising phi modulo pi and the weights to sum 1."""
        arrays = [np.asarray(a, dtype=np.float64) for a in (x, y, phi, wl, wr, weight)]
        n = len(arrays[0])
        if n == 0 or any(a.shape != (n,) for a in arrays):
            raise ValueError("sample arrays must be 1-D, non-empty and of equal length")
        weight = arrays[5]
        top = float(weight.max())
        if not (np.isfinite(top) and top > 0):
            raise ValueError("weights must have a positive sum")
        with np.errstate(over="ignore"):
            total = float(weight.sum())
        # Wrapping phi by an odd multiple of pi turns u = (cos phi, sin phi) around, so
        # the left and right wall lengths swap to keep the segment p - wl u .. p + wr u.
        turned = np.mod(np.floor(arrays[2] / np.pi), 2) == 1
        if turned.any():
            arrays[3], arrays[4] = (
                np.where(turned, arrays[4], arrays[3]),
                np.where(turned, arrays[3], arrays[4]),
            )
        arrays[2] = normalise_phi(arrays[2])
        if not (np.isfinite(total) and abs(total - 1.0) <= 1e-12):
            # Already normalised weights stay bit-identical; others are scaled by the
            # largest first: the sum of weights near 1e308 overflows, and of weights
            # near 5e-324 loses them; after scaling the sum lies in [1, M].
            scaled = weight / top
            arrays[5] = scaled / scaled.sum()
        return cls(*arrays)

    def __len__(self) -> int:
        return len(self.x)

    @property
    def best_index(self) -> int:
        """Index of the highest-weight sample (the first one on ties)."""
        return int(np.argmax(self.weight))

    def best(self) -> tuple[float, float, float, float, float]:
        """The highest-weight sample as (x, y, phi, wl, wr)."""
        i = self.best_index
        return (
            float(self.x[i]),
            float(self.y[i]),
            float(self.phi[i]),
            float(self.wl[i]),
            float(self.wr[i]),
        )

    def xy(self) -> np.ndarray:
        """Sample locations as an (M, 2) array."""
        return np.column_stack([self.x, self.y])
