"""Wall bands are built ring by ring and joined where they touch: the same area as
buffering every ring at once, which GEOS does in time quadratic in the rings."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from floored.export.walls import MITRE_LIMIT, _bands, _cut


def _square(x: float, y: float, w: float, h: float) -> np.ndarray:
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h], [x, y]], dtype=float)


def _whole(rings: list[np.ndarray], half: float) -> shapely.Geometry:
    """The bands as one buffer of all rings (the definition)."""
    return shapely.buffer(
        shapely.MultiLineString(rings),
        half,
        cap_style="flat",
        join_style="mitre",
        mitre_limit=MITRE_LIMIT,
    )


boxes = st.lists(
    st.tuples(st.integers(0, 12), st.integers(0, 12), st.integers(1, 4), st.integers(1, 4)),
    min_size=1,
    max_size=25,
)


@settings(max_examples=40, deadline=None)
@given(boxes)
def test_bands_are_the_buffer_of_all_rings(spec):
    # Boxes on a metre grid: many share edges or overlap (rooms beside rooms and
    # hallways), others stand alone.
    rings = [_square(x, y, w, h) for x, y, w, h in spec]
    bands = _bands(rings, 0.075)
    whole = _whole(rings, 0.075)
    joined = shapely.union_all(bands)
    assert joined.symmetric_difference(whole).area < 1e-6 * max(whole.area, 1.0)
    # Touching bands are one geometry: no two of the results overlap.
    for i, a in enumerate(bands):
        for b in bands[i + 1 :]:
            assert a.intersection(b).area < 1e-9


def test_separate_rings_stay_separate_and_touching_ones_join():
    rings = [_square(0, 0, 2, 2), _square(2, 0, 2, 2), _square(10, 10, 1, 1)]
    bands = _bands(rings, 0.1)
    assert len(bands) == 2  # the two boxes that share a side, and the lone one
    assert sorted(round(b.area, 6) for b in bands) == sorted(
        [round(_whole(rings[:2], 0.1).area, 6), round(_whole(rings[2:], 0.1).area, 6)]
    )


def test_cuts_reach_only_the_bands_they_touch():
    rings = [_square(0, 0, 2, 2), _square(10, 0, 2, 2)]
    bands = _bands(rings, 0.1)
    door = shapely.box(0.5, -0.5, 1.5, 0.5)
    cut = _cut(bands, [door])
    whole = _whole(rings, 0.1).difference(door)
    assert shapely.union_all(cut).symmetric_difference(whole).area < 1e-9
    assert cut[[b.bounds[0] > 5 for b in bands].index(True)].equals(
        bands[[b.bounds[0] > 5 for b in bands].index(True)]
    )
