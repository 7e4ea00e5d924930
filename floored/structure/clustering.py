"""DBSCAN clustering of landmarks by wall orientation, then by perpendicular offset
(paper section IV-A-1), using scikit-learn's DBSCAN.

Orientation wraps at pi (179 degrees lies next to 1 degree), so orientations are
clustered as points (cos 2phi, sin 2phi) on the unit circle, where an angular
distance of delta between walls is a chord of 2 sin(delta).
"""

from __future__ import annotations

import numpy as np

# scikit-learn (about 1 s to import, with scipy.stats behind it) is imported by the two
# functions below when they have something to cluster, not with this module.


def cluster_orientations(phi: np.ndarray, eps_deg: float) -> np.ndarray:
    """Labels grouping orientations within ``eps_deg`` (chained, DBSCAN min_samples=1)."""
    phi = np.asarray(phi, dtype=np.float64)
    if len(phi) == 0:
        return np.zeros(0, dtype=int)
    from sklearn.cluster import DBSCAN

    points = np.column_stack([np.cos(2 * phi), np.sin(2 * phi)])
    eps = 2 * np.sin(np.radians(eps_deg))
    return DBSCAN(eps=eps, min_samples=1).fit(points).labels_


def cluster_offsets(d: np.ndarray, eps_m: float) -> np.ndarray:
    """Labels grouping perpendicular offsets within ``eps_m`` metres of each other."""
    d = np.asarray(d, dtype=np.float64)
    if len(d) == 0:
        return np.zeros(0, dtype=int)
    from sklearn.cluster import DBSCAN

    return DBSCAN(eps=eps_m, min_samples=1).fit(d[:, None]).labels_


def split_by_gaps(s: np.ndarray, max_gap: float) -> np.ndarray:
    """Labels splitting positions along a line wherever consecutive ones are farther apart
    than ``max_gap``: collinear walls of separate wings are not one wall."""
    s = np.asarray(s, dtype=np.float64)
    order = np.argsort(s)
    labels = np.zeros(len(s), dtype=int)
    labels[order] = np.concatenate([[0], np.cumsum(np.diff(s[order]) > max_gap)])
    return labels
