"""``python -m floored``: the command line."""

import sys

from floored.cli import main

sys.exit(main())
