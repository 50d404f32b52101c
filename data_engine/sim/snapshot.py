"""Plain-data views of a world state (what renderers and loggers need, no behaviour)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Snapshot:
    """All actor poses at one step (what a renderer needs)."""

    step: int
    time: float
    ego: np.ndarray  # x, y, yaw, speed, length, width, height
    vehicles: np.ndarray  # (N, 8): x, y, yaw, speed, length, width, height, color
    pedestrians: np.ndarray  # (P, 4): x, y, heading, speed
    light_states: dict[str, str]
