"""The safety shield on hand-built observations and in a real env (it brakes for what it observes)."""

from __future__ import annotations

import numpy as np
import pytest

from policy.env import DrivingEnv, EnvConfig
from policy.safety import SafetyShield, SafetyWrapper
from tests.policy.helpers import TINY, free_start, obs_of

GO = np.array([0.1, 1.0])


def test_free_road_passes_the_action_through() -> None:
    action, overridden = SafetyShield().filter(GO, obs_of(8.0))
    assert not overridden and np.array_equal(action, GO)


def test_hazard_gives_full_brake_and_keeps_the_steering() -> None:
    action, overridden = SafetyShield().filter(GO, obs_of(8.0, hazard_stop=1, vehicle_distance=12.0))
    assert overridden and action[1] == -1.0 and action[0] == pytest.approx(0.1)


def test_red_light_within_braking_distance_only() -> None:
    shield = SafetyShield()
    assert shield.braking_distance(8.0) == pytest.approx(64 / 8 + 4)
    action, overridden = shield.filter(GO, obs_of(8.0, red_light=1, traffic_light_distance=11.0))
    # Stop 1 m before the line: a = v^2 / (2 * 10) = 3.2 m/s^2 -> brake 0.4 of the 8 m/s^2 maximum.
    assert overridden and action[1] == pytest.approx(-0.4)
    _, overridden = shield.filter(GO, obs_of(8.0, red_light=1, traffic_light_distance=20.0))
    assert not overridden
    action, _ = shield.filter(GO, obs_of(0.5, red_light=1, traffic_light_distance=1.0))
    assert action[1] == -1.0  # at the line: hold
    # A stronger brake of the agent is never weakened.
    action, overridden = shield.filter(np.array([0.0, -1.0]), obs_of(8.0, red_light=1, traffic_light_distance=11.0))
    assert not overridden and action[1] == -1.0


def test_stop_sign_holds_then_releases_after_a_full_stop() -> None:
    shield = SafetyShield()
    action, overridden = shield.filter(GO, obs_of(5.0, stop_sign=1, stop_sign_distance=6.0))
    assert overridden and action[1] < 0
    held = [shield.filter(GO, obs_of(0.0, stop_sign=1, stop_sign_distance=1.0))[1] for _ in range(12)]
    assert held[:9] == [True] * 9 and held[-1] is False  # released after 1 s standing still
    shield.filter(GO, obs_of(3.0))  # the flag clears: the next stop sign is enforced again
    assert shield.filter(GO, obs_of(5.0, stop_sign=1, stop_sign_distance=6.0))[1]


def _drive_into_parked_car(env) -> tuple[list[str], bool]:
    base = env.unwrapped if hasattr(env, "unwrapped") else env
    free_start(base)
    world = base.world
    x, y, heading = world.route.point_at(world.route_progress + 25.0)
    world.add_parked_vehicle(x, y, heading)
    kinds, overridden = [], False
    for _ in range(120):
        _, _, terminated, truncated, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        kinds += [e["kind"] for e in info["events"]]
        overridden |= info["safety_override"]
        if terminated or truncated:
            break
    return kinds, overridden


def test_env_flag_prevents_a_rear_end_collision() -> None:
    cfg = dict(TINY, num_vehicles=0, pedestrians=False)
    kinds, overridden = _drive_into_parked_car(DrivingEnv(EnvConfig(**cfg)))
    assert "collision_vehicle" in kinds and not overridden
    kinds, overridden = _drive_into_parked_car(DrivingEnv(EnvConfig(**cfg, safety_wrapper=True)))
    assert "collision_vehicle" not in kinds and overridden


def test_gymnasium_wrapper_does_the_same() -> None:
    env = SafetyWrapper(DrivingEnv(EnvConfig(**TINY, num_vehicles=0, pedestrians=False)))
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, dtype=np.float32))
    env.reset(seed=0)
    kinds, overridden = _drive_into_parked_car(env)
    assert "collision_vehicle" not in kinds and overridden
