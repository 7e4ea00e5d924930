"""The golden floors are floored's own (``tests/golden_floors.py`` of the floored
checkout this plugin ships in): put that folder on the import path."""

from __future__ import annotations

import sys
from pathlib import Path

FLOORED_TESTS = Path(__file__).resolve().parents[3] / "tests"

if (FLOORED_TESTS / "golden_floors.py").is_file() and str(FLOORED_TESTS) not in sys.path:
    sys.path.append(str(FLOORED_TESTS))
