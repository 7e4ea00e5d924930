"""A plugin module whose import never finishes (it sleeps for a day)."""

import time

time.sleep(86400)
