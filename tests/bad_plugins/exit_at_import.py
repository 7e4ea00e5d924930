"""A plugin module that calls sys.exit(3) as it is imported."""

import sys

sys.exit(3)
