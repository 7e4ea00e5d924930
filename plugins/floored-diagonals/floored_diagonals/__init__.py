"""floored-diagonals: a floored structure cue for 45-degree diagonal corners.

Installed, it registers :class:`~floored_diagonals.cue.DiagonalCorners` under floored's
``floored.cues`` entry-point group, so ``floored optimize``, the editor and ``floored
plugins`` find it with no configuration.
"""

from floored_diagonals.cue import DiagonalCorners

__version__ = "2.0.0"

__all__ = ["DiagonalCorners", "__version__"]
