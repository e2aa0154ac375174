"""Cheap picklable objectives for the matching tests (importable by worker processes)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np


class Sphere:
    """Σ (x - c)², minimum 0 at c."""

    def __init__(self, centre):
        self.centre = np.asarray(centre, float)

    def __call__(self, x) -> float:
        return float(np.sum((np.asarray(x) - self.centre) ** 2))

    def components(self, x) -> dict:
        """The score and the process that computed it."""
        return {"overall": self(x), "pid": os.getpid()}


class WarmSphere(Sphere):
    """A Sphere whose ``warm_up`` leaves a file named after its process in ``directory``."""

    def __init__(self, centre, directory):
        super().__init__(centre)
        self.directory = str(directory)

    def warm_up(self) -> None:
        (Path(self.directory) / str(os.getpid())).write_text("warm")


class DiesOnce(Sphere):
    """A Sphere whose first call in any process kills that process once (a crashed worker),
    using ``marker`` to remember that it already happened."""

    def __init__(self, centre, marker):
        super().__init__(centre)
        self.marker = str(marker)

    def __call__(self, x) -> float:
        if not Path(self.marker).exists():
            Path(self.marker).write_text("died")
            os._exit(13)
        return super().__call__(x)
