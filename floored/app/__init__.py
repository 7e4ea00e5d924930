"""The Qt editor: review cue proposals, accept or reject, edit and undo.

With the exporters' Qt backend, the only code that imports PySide6 (ARCHITECTURE.md
point 1); the model, cues and pipeline run and are tested without a QApplication.
"""

from floored.app.launch import SAMPLE, load_sample, run_gui

__all__ = ["SAMPLE", "load_sample", "run_gui"]
