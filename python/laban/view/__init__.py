"""`laban view`: a local web page that shows a board (live, simulated or replayed from a
log) as a 3-D model, an attitude indicator, a compass rose, scrolling traces, a
magnetic-disturbance warning and a MotionCal-style magnetometer calibration with upload.

The page (web/ in the repository, bundled with three.js into static/ at build time,
so it works offline) talks to the server over one WebSocket; messages.py is the
format both sides speak (docs/view.md).
"""

from .messages import MESSAGE_TYPES
from .server import ViewServer, static_dir

__all__ = ["MESSAGE_TYPES", "ViewServer", "static_dir"]
