"""A cue written for cue API 1, as the README's guide showed it before API 2: ``params``
of ``Param``, a ``dict`` in ``run``, ``Proposal`` spelt out in full. floored 2 loads it
through the adapter in ``floored.cues.v1`` (tests/cues/test_v1_adapter.py)."""

from floored.commands import MapCommand
from floored.cues import Cue, Feedback, Param, Proposal


class WideDoors(Cue):
    id = "wide-doors"
    name = "Wide doors"
    version = "1.0"
    api_version = 1
    order = 100
    params = (
        Param("min_width_m", "float", 1.2, "doors at least this wide", minimum=0.0, unit="m"),
        Param("limit", "int", 3, "how many at most", minimum=0, maximum=10),
        Param("mark", "bool", True, "mark them"),
        Param("style", "choice", "double", "how", choices=("double", "wide")),
    )

    def run(self, doc, params, feedback: Feedback) -> list[Proposal]:
        doors = [lm for lm in doc.landmarks if lm.kind == "door"][: params["limit"]]
        proposals = []
        for i, lm in enumerate(doors):
            feedback.check()
            feedback.progress(i / len(doors))
            proposals.append(
                Proposal(
                    cue=self.id,
                    code="wide",
                    kind="landmark",
                    objects=(lm.id,),
                    message=f"{lm.id} looks like a {params['style']} door "
                    f"(at least {params['min_width_m']} m)",
                    confidence=0.8,
                    fix=lambda: MapCommand("mark double door", lambda plan: None),
                )
            )
        return proposals
