"""A cue returning a proposal with a string confidence and no fix."""

from floored.cues import Cue, Proposal


class ReturnsBadProposal(Cue):
    id = "bad-proposal"
    name = "Returns an ill-typed proposal"

    def run(self, doc, params, feedback):
        return [
            Proposal(
                cue=self.id,
                code="x",
                kind="wall",
                objects=(doc.landmarks[0].id,),
                message="ill-typed",
                confidence="high",
                fix=None,
            )
        ]
