"""The one place that imports warp and newton for clothlab, configured to keep quiet.

Warp prints a greeting and a line per compiled module at its INFO log level; clothlab's outputs
(JSON on stdout among them) must not be interleaved with that, so warp is set to warnings only.
Set ``CLOTHLAB_WARP_VERBOSE=1`` to see warp's messages.
"""

from __future__ import annotations

import os


def import_warp():
    """Import warp, set its log level (before it initialises), and return the module."""
    import warp as wp

    if not os.environ.get("CLOTHLAB_WARP_VERBOSE"):
        wp.config.log_level = wp.LOG_WARNING
    return wp


def import_newton():
    """Import newton (and a quiet warp); returns ``(wp, newton)``."""
    wp = import_warp()
    import newton

    return wp, newton
