"""floored: turn rough crowdsourced indoor maps into accurate floor plans."""

__version__ = "0.1.0"
