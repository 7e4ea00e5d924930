"""The paper's three structure cues, registered through the ``floored.cues`` entry points
like any third-party plugin (see pyproject.toml)."""
