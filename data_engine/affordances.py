"""The single definition of the 9 MTA-RL affordances (names, units, normalisation).

Every other module (world, datasets, perception, policy) imports this spec, so the
dataset column order and the normalisation used by the perception heads never drift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

LOOKAHEAD_DISTANCE = 30.0
"""``D``: the look-ahead horizon in metres; "nothing within D" is stored as D."""

LATERAL_SCALE = 2.0
ANGLE_SCALE = math.pi / 4.0


def braking_distance(speed: float | np.ndarray) -> float | np.ndarray:
    """Hazard-stop braking distance ``max(5, 1.5 v + 4)`` metres (DESIGN.md)."""
    if isinstance(speed, np.ndarray):
        return np.maximum(5.0, 1.5 * speed + 4.0)
    return max(5.0, 1.5 * float(speed) + 4.0)


@dataclass(frozen=True)
class AffordanceField:
    name: str
    kind: Literal["regression", "categorical"]
    unit: str
    description: str
    scale: float  # physical = normalised * scale for regression fields
    symmetric: bool  # True: clip(x / scale, -1, 1); False: min(x, D) / D

    def normalise(self, value: np.ndarray | float) -> np.ndarray:
        value = np.asarray(value, dtype=np.float64)
        if self.kind == "categorical":
            return value
        if self.symmetric:
            return np.clip(value / self.scale, -1.0, 1.0)
        return np.clip(value, 0.0, self.scale) / self.scale

    def denormalise(self, value: np.ndarray | float) -> np.ndarray:
        value = np.asarray(value, dtype=np.float64)
        if self.kind == "categorical":
            return value
        return value * self.scale


AFFORDANCES: tuple[AffordanceField, ...] = (
    AffordanceField("lateral_distance", "regression", "m",
                    "signed offset of the ego reference point from the route lane centre, + left", LATERAL_SCALE, True),
    AffordanceField("relative_angle", "regression", "rad",
                    "ego heading minus lane heading, wrapped to (-pi, pi]", ANGLE_SCALE, True),
    AffordanceField("vehicle_distance", "regression", "m",
                    "along-route gap from ego front to the rear of the leading vehicle in the ego's path",
                    LOOKAHEAD_DISTANCE, False),
    AffordanceField("traffic_light_distance", "regression", "m",
                    "along-route distance from ego front to the stop line of the next traffic light",
                    LOOKAHEAD_DISTANCE, False),
    AffordanceField("stop_sign_distance", "regression", "m",
                    "along-route distance from ego front to the stop line of the next stop sign",
                    LOOKAHEAD_DISTANCE, False),
    AffordanceField("pedestrian_distance", "regression", "m",
                    "along-route distance from ego front to the nearest pedestrian inside the ego's path corridor",
                    LOOKAHEAD_DISTANCE, False),
    AffordanceField("red_light", "categorical", "0/1",
                    "the next light within D is red or yellow for the ego's lane", 1.0, False),
    AffordanceField("stop_sign", "categorical", "0/1",
                    "a stop sign within D whose stop the ego has not yet completed", 1.0, False),
    AffordanceField("hazard_stop", "categorical", "0/1",
                    "a vehicle or pedestrian in the ego's path corridor within braking distance max(5, 1.5 v + 4) m",
                    1.0, False),
)

AFFORDANCE_NAMES: tuple[str, ...] = tuple(f.name for f in AFFORDANCES)
REGRESSION_NAMES: tuple[str, ...] = tuple(f.name for f in AFFORDANCES if f.kind == "regression")
CATEGORICAL_NAMES: tuple[str, ...] = tuple(f.name for f in AFFORDANCES if f.kind == "categorical")
AFFORDANCE_INDEX: dict[str, int] = {name: i for i, name in enumerate(AFFORDANCE_NAMES)}


def normalise_vector(values: np.ndarray) -> np.ndarray:
    """Normalise a (..., 9) array of physical affordances in spec order."""
    values = np.asarray(values, dtype=np.float64)
    out = np.empty_like(values)
    for i, field in enumerate(AFFORDANCES):
        out[..., i] = field.normalise(values[..., i])
    return out


def denormalise_vector(values: np.ndarray) -> np.ndarray:
    """Inverse of :func:`normalise_vector` (regression fields back to metres / radians)."""
    values = np.asarray(values, dtype=np.float64)
    out = np.empty_like(values)
    for i, field in enumerate(AFFORDANCES):
        out[..., i] = field.denormalise(values[..., i])
    return out


def spec_as_dict() -> dict:
    """JSON-serialisable spec, saved next to datasets and checkpoints."""
    return {
        "lookahead_distance": LOOKAHEAD_DISTANCE,
        "fields": [
            {"name": f.name, "kind": f.kind, "unit": f.unit, "description": f.description,
             "scale": f.scale, "normalisation": ("clip(x/scale,-1,1)" if f.symmetric else "min(x,D)/D")
             if f.kind == "regression" else "CE, 2 classes"}
            for f in AFFORDANCES
        ],
    }


@dataclass(frozen=True)
class Affordances:
    """Ground-truth affordances of one world state (physical units) plus dataset extras."""

    lateral_distance: float
    relative_angle: float
    vehicle_distance: float
    traffic_light_distance: float
    stop_sign_distance: float
    pedestrian_distance: float
    red_light: int
    stop_sign: int
    hazard_stop: int
    # Extras a dataset user wants next to the 9 paper affordances.
    command: int  # RoadOption code of the next manoeuvre, see data_engine.sim.planner.RoadOption
    speed_limit: float  # m/s of the current route lane
    in_junction: bool
    target_point: tuple[float, float]  # route point ahead in the ego frame (x forward, y left), metres

    def as_array(self) -> np.ndarray:
        return np.array([getattr(self, name) for name in AFFORDANCE_NAMES], dtype=np.float32)

    def as_dict(self) -> dict:
        out = {name: getattr(self, name) for name in AFFORDANCE_NAMES}
        out.update(command=self.command, speed_limit=self.speed_limit, in_junction=self.in_junction,
                   target_point=list(self.target_point))
        return out
