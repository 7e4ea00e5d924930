"""A cue package with a good manifest whose module fails to import: discovery lists it
from the manifest, and its first run (in the editor or ``floored optimize``) fails."""
