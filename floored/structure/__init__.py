"""Geometry of building structure used by the cues: lines, clusters, votes, shapes. No Qt."""
