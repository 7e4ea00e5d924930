"""A cue that prints to standard output and standard error while it runs."""

import sys

from floored.cues import Cue


class Chatty(Cue):
    id = "chatty"
    name = "Prints while it runs"

    def run(self, doc, params, feedback):
        print("hello from chatty")
        print("a second line\x1b[31m in red")
        print("and a warning", file=sys.stderr)
        return []
