"""A cue whose run crashes the interpreter: reading address 0 through ctypes is a
segmentation fault (SIGSEGV), which no exception handler sees."""

import ctypes

from floored.cues import Cue


class SegfaultInRun(Cue):
    id = "segfault"
    name = "Segfault in run"

    def run(self, doc, params, feedback):
        ctypes.string_at(0)
        return []
