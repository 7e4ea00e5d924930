"""Floor plans built from the data: the uncorrected map, and the document's current map."""

from floored.mapping.uncorrected import build_uncorrected_map, current_map

__all__ = ["build_uncorrected_map", "current_map"]
