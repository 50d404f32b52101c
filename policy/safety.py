"""The paper's "explicit, rule-aware safety wrapper", acting on the *observed* (predicted) affordances.

It never reads the world: it sees what the agent sees (the observation vector), so with
``predicted`` observations a perception miss is a shield miss too. Rules, each overriding only
the longitudinal command and only toward braking (``long = min(long, -brake)``):

- hazard: ``hazard_stop`` observed -> full brake (as CAL's hazard state).
- red light: red observed and the stop line within the braking distance
  ``v^2 / (2 a) + margin`` (a = 4 m/s^2, margin 4 m) -> the brake that stops ``stop_margin`` before
  the line (at least ``min_brake``; full brake when already at the line).
- stop sign, not yet stopped: the stop flag observed within the braking distance -> the same;
  once the car has stood still for ``stop_release_s`` the sign is released until the flag clears,
  so a stop-sign flag stuck on (a perception false positive) cannot hold the car forever.

``SafetyShield`` is the logic (the env uses it when ``EnvConfig.safety_wrapper=True``);
``SafetyWrapper`` is the same as a gymnasium wrapper around any env with this observation layout.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from data_engine.config_io import DictConfig
from policy.env import decode_observation


@dataclass(frozen=True)
class SafetyConfig(DictConfig):  # to_dict (asdict) / from_dict (config_io.config_from_dict)
    decel: float = 4.0  # m/s^2 assumed for the braking distance
    margin: float = 4.0  # m added to the braking distance
    stop_margin: float = 1.0  # m before the line where the shield aims to stand
    min_brake: float = 0.3
    max_brake_decel: float = 8.0  # m/s^2 at brake 1 (EgoVehicleConfig.max_brake)
    stopped_speed: float = 0.1  # m/s
    stop_release_s: float = 1.0
    dt: float = 0.1

    def __post_init__(self) -> None:
        for name in ("decel", "max_brake_decel", "dt"):
            if getattr(self, name) <= 0:
                raise ValueError(f"SafetyConfig.{name} must be > 0, got {getattr(self, name)}")


class SafetyShield:
    def __init__(self, config: SafetyConfig | None = None) -> None:
        self.config = config or SafetyConfig()
        self.reset()

    def reset(self) -> None:
        self._stood = 0.0
        self._released = False
        self.interventions = 0

    def braking_distance(self, speed: float) -> float:
        return speed * speed / (2.0 * self.config.decel) + self.config.margin

    def _stop_brake(self, speed: float, distance: float) -> float:
        cfg = self.config
        room = distance - cfg.stop_margin
        if room <= 0.2:
            return 1.0
        needed = speed * speed / (2.0 * room)
        return float(min(max(needed / cfg.max_brake_decel, cfg.min_brake), 1.0))

    def filter(self, action: np.ndarray, observation: np.ndarray) -> tuple[np.ndarray, bool]:
        """(possibly overridden action, whether the shield intervened) for the last observation."""
        cfg = self.config
        obs = decode_observation(observation)
        v = obs["speed"]
        reach = self.braking_distance(v)
        brake = 0.0
        if obs["hazard_stop"] > 0.5:
            brake = 1.0
        if obs["red_light"] > 0.5 and obs["traffic_light_distance"] <= reach:
            brake = max(brake, self._stop_brake(v, obs["traffic_light_distance"]))
        if obs["stop_sign"] > 0.5 and obs["stop_sign_distance"] <= reach:
            if v < cfg.stopped_speed:
                self._stood += cfg.dt
                if self._stood >= cfg.stop_release_s:
                    self._released = True
            if not self._released:
                brake = max(brake, self._stop_brake(v, obs["stop_sign_distance"]))
        else:
            self._stood = 0.0
            self._released = False
        action = np.asarray(action, dtype=np.float64).copy()
        if brake > 0.0 and action[1] > -brake:
            action[1] = -brake
            self.interventions += 1
            return action, True
        return action, False


class SafetyWrapper(gym.Wrapper):
    """:class:`SafetyShield` around an env with the DrivingEnv observation layout; ``info["safety_override"]``."""

    def __init__(self, env: gym.Env, config: SafetyConfig | None = None) -> None:
        super().__init__(env)
        self.shield = SafetyShield(config)
        self._last_obs: np.ndarray | None = None

    def reset(self, **kwargs: Any):
        obs, info = self.env.reset(**kwargs)
        self.shield.reset()
        self._last_obs = obs
        return obs, info

    def step(self, action: np.ndarray):
        if self._last_obs is None:
            raise RuntimeError("SafetyWrapper.step() called before reset()")
        action, overridden = self.shield.filter(action, self._last_obs)
        obs, reward, terminated, truncated, info = self.env.step(action.astype(np.float32))
        self._last_obs = obs
        info = dict(info)
        info["safety_override"] = bool(info.get("safety_override", False) or overridden)
        return obs, reward, terminated, truncated, info
