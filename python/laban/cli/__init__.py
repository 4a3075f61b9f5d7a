"""The ``laban`` command: a thin layer over the package's functions.

One module per family of commands; importing them registers them on ``main``.
"""

from . import board, calibration, estimation, files, live, simulation, view
from .common import main

__all__ = ["board", "calibration", "estimation", "files", "live", "main", "simulation", "view"]
