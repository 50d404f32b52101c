"""Helpers shared by the policy tests (and benchmarks/policy_speed.py): tiny town settings, hand-built inputs."""

from __future__ import annotations

import numpy as np

from data_engine.affordances import AFFORDANCE_NAMES, CATEGORICAL_NAMES, LOOKAHEAD_DISTANCE
from tests.scenes import find_connector as find_connector
from tests.scenes import route_through as route_through

TINY_TOWN = "procedural"
TINY = dict(town=TINY_TOWN, route_min_length=150.0, replan_min_length=100.0)

FREE = dict(lateral_distance=0.0, relative_angle=0.0, vehicle_distance=30.0, traffic_light_distance=30.0,
            stop_sign_distance=30.0, pedestrian_distance=30.0, red_light=0, stop_sign=0, hazard_stop=0)


def obs_of(speed: float, **aff: float) -> np.ndarray:
    """An observation vector of a free road at ``speed`` m/s with the given affordances (physical units)."""
    from policy.env import build_observation

    values = FREE | aff
    return build_observation(np.array([values[n] for n in AFFORDANCE_NAMES], dtype=np.float64), speed,
                             np.zeros(2, dtype=np.float32))


def free_start(env) -> int:
    """Reset ``env`` to the first seed whose start has no stopping constraint and no light within D."""
    for seed in range(50):
        env.reset(seed=seed)
        if env.world.stopping_constraint() is None and env.world.affordances().traffic_light_distance >= 30:
            return seed
    raise AssertionError("no free start found")


def predictions_table(n_episodes: int = 6, frames: int = 120, seed: int = 0):
    """A predictions.parquet-shaped table with known error structure: persistent red-light false negatives,
    rare stop-sign false positives, a +1 m vehicle-distance bias with std 0.5 and AR(1) rho 0.8."""
    import pandas as pd

    rng = np.random.default_rng(seed)
    rows = []
    for e in range(n_episodes):
        wrong_red = False
        z = 0.0
        for t in range(frames):
            true = {name: 0.0 for name in AFFORDANCE_NAMES}
            true["lateral_distance"] = float(rng.normal(0, 0.3))
            true["relative_angle"] = float(rng.normal(0, 0.05))
            true["vehicle_distance"] = float(rng.uniform(2, 28))
            for name in ("traffic_light_distance", "stop_sign_distance", "pedestrian_distance"):
                true[name] = LOOKAHEAD_DISTANCE
            true["red_light"] = float(t % 60 < 30)
            pred = dict(true)
            if true["red_light"] == 1:
                wrong_red = rng.random() < (0.8 if wrong_red else 0.05)
                pred["red_light"] = 0.0 if wrong_red else 1.0
            else:
                wrong_red = False
            if rng.random() < 0.02:
                pred["stop_sign"] = 1.0
            z = 0.8 * z + 0.6 * rng.standard_normal()
            pred["vehicle_distance"] = true["vehicle_distance"] + 1.0 + 0.5 * z
            pred["lateral_distance"] = true["lateral_distance"] + 0.1 * rng.standard_normal()
            row = {"episode_id": f"ep{e}", "frame_index": t, "town": "procedural", "speed": 5.0}
            row.update({f"true.{k}": v for k, v in true.items()})
            row.update({f"pred.{k}": v for k, v in pred.items()})
            row.update({f"prob.{k}": pred[k] for k in CATEGORICAL_NAMES})
            rows.append(row)
    return pd.DataFrame(rows)
