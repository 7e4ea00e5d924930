"""The document model: plain data classes and numpy arrays, no Qt."""

from floored.model.document import FORMAT_NAME, FORMAT_VERSION, Document
from floored.model.elements import (
    CORNER_STATUSES,
    LANDMARK_KINDS,
    ROOM_SHAPES,
    TRACE_KINDS,
    Circle,
    Corner,
    FloorMap,
    Hallway,
    Landmark,
    LandmarkEstimate,
    Room,
    Trace,
    Truth,
    TruthArea,
    TruthLandmark,
    Wall,
)
from floored.model.samples import SAMPLE_FIELDS, Samples, normalise_phi
from floored.model.transform import transform_map, turn_points

__all__ = [
    "CORNER_STATUSES",
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "LANDMARK_KINDS",
    "ROOM_SHAPES",
    "SAMPLE_FIELDS",
    "TRACE_KINDS",
    "Circle",
    "Corner",
    "Document",
    "FloorMap",
    "Hallway",
    "Landmark",
    "LandmarkEstimate",
    "Room",
    "Samples",
    "Trace",
    "Truth",
    "TruthArea",
    "TruthLandmark",
    "Wall",
    "normalise_phi",
    "transform_map",
    "turn_points",
]
