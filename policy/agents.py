"""Agents sharing one protocol with the evaluation package: SAC, CAL's rule-based controller, the expert, random.

``act(observation, info)`` gets the env's (12,) observation and its ``info`` dict and returns the
(2,) float32 action (steer, long). Only :class:`ExpertAgent` reads the world (privileged upper
bound); :class:`RuleBasedAgent` and :class:`SACAgent` act on the observation vector, so they drive on
whichever affordances the env observes (predicted, noisy or true). The rule agent also reads
``info["command"]``, the route planner's next manoeuvre (navigation, not perception; CAL's
controller gets the same high-level command), and ``info["route_curvature"]``, where that route bends
ahead (navigation too: the planned route on the map; see ``CALConfig``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from data_engine.config_io import DictConfig
from data_engine.sim.planner import RoadOption
from policy.env import CURVATURE_OFFSETS, decode_observation

if TYPE_CHECKING:
    from policy.env import DrivingEnv


@runtime_checkable
class Agent(Protocol):
    def reset(self, seed: int) -> None: ...

    def act(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray: ...


def _action(steer: float, long: float) -> np.ndarray:
    return np.array([min(max(steer, -1.0), 1.0), min(max(long, -1.0), 1.0)], dtype=np.float32)


# ---------------------------------------------------------------------- random
class RandomAgent:
    """Uniform random actions in [-1, 1]^2 from a seeded generator."""

    def __init__(self, seed: int = 0) -> None:
        self.reset(seed)

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng([seed, 0xA6E7])

    def act(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return self.rng.uniform(-1.0, 1.0, size=2).astype(np.float32)


# ---------------------------------------------------------------------- expert
class ExpertAgent:
    """The privileged rule-based expert of data collection, noise off, no replanning (the env replans)."""

    def __init__(self, env: DrivingEnv) -> None:
        from data_engine.expert import ExpertConfig, ExpertDriver

        self.env = env
        self.driver = ExpertDriver(env.world, ExpertConfig(noise_rate=0.0, replan=False))
        self.dt = env.world.config.control_interval * env.world.dt

    def reset(self, seed: int) -> None:
        self.driver.reset(np.random.default_rng([seed, 0xE4]))

    def act(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        clean, _executed = self.driver.act(self.dt)
        return _action(clean.steer, clean.long)


# ---------------------------------------------------------------------- CAL rule-based controller
@dataclass(frozen=True)
class CALConfig(DictConfig):  # to_dict (asdict) / from_dict (config_io.config_from_dict)
    """CAL's rule-based affordance controller (xl-sr/CAL ``CAL_agent.py``, ``controller/params``), adapted.

    CAL works in km/h at CARLA's 20 fps with a wall-clock PID; we keep its km/h laws and gains and
    run the PIDs on the 0.1 s control step. Adaptations, each because our setting differs:

    - ``speed_limit_kmh`` 43.2 (= 12 m/s, the world's free-road cap; CAL hard-codes 30 km/h for
      CARLA 0.8's towns, our lanes are 50 km/h); on a turn command the limit is CAL's 16 km/h.
    - red light: CAL brakes as soon as its (short-range) light classifier fires; our flag covers the
      whole 30 m horizon, so the red state starts where CAL's braking law (brake 0.8 v / 30 km/h, full
      brake below 5 km/h) stops the car ``stop_margin`` m before the line.
    - stop sign (CARLA 0.8 had none): the same stopping law toward the stop line while the flag
      says the stop is not yet done; the flag clears once the car has stood still.
    - the flags are 0/1 (argmax of the perception heads), so CAL's probability thresholds
      (hazard 0.9, red 0.98) become ``> 0.5``.
    - over the limit: CAL brakes above limit + 10 km/h; on a turn command we use limit + 2 km/h, because
      from our 43 km/h cruise the car otherwise coasts into a 10 m-radius junction turn at 25 km/h.
    - Stanley: CAL's damping (D 0.1 / 0.05 / 0.075 straight / left / right, lambda 0.1) and the ratios of
      its gains (k 1 / 0.5 / 1), scaled by 3 with the speed in m/s (``atan2(k e, v)``, the standard
      Stanley law): k = 3 / 1.5 / 3. CAL's own gains divide by km/h, i.e. k = 0.28 / 0.14 / 0.28 in m/s;
      with them (and with k = 1) the car drifted 0.9-1.3 m outward in our 10 m-radius junction turns,
      where the world's off-lane check uses the car's footprint against the movement's connector
      (5 of 8 procedural-town episodes ended off-lane; with k = 3: none, peak offset 0.4-0.8 m).
      Our steer sign is + left, CAL/CARLA's + right, and our lateral distance is + left, so
      steer = -(theta + atan2(k e, v)) / 35 deg.
    - curves outside junctions (CARLA 0.8's CAL drove its 30 km/h everywhere; our cruise is 43 km/h): the
      limit is also the speed that keeps the lateral acceleration at ``curve_lateral_accel`` on the route
      curvature ahead (``info["route_curvature"]``, navigation like the command: samples 0-30 m ahead),
      reachable by braking at ``curve_decel`` from where the car is: ``min_i sqrt(a_lat / |kappa_i| +
      2 b d_i)``; while it limits, the turn margin (+2 km/h) applies, so the over-limit brake acts. Town01
      and Town02's corner curves (9.2 m radius, lane-follow roads) were entered at 44-46 km/h (17 m/s^2 of
      lateral acceleration): the car drifted 0.9-1.1 m outward and its outer front corner crossed into the
      oncoming lane (off_lane on town01_02 9/9, town01_03 7/9, town02_00 8/9, town02_01 4/9 episodes).
      3 m/s^2 is 19 km/h on those curves, about CAL's 16 km/h turn limit on our ~10 m-radius junction turns.
    """

    speed_limit_kmh: float = 43.2
    turn_limit_kmh: float = 16.0
    over_limit_margin_kmh: float = 10.0
    over_limit_margin_turn_kmh: float = 2.0
    follow_c: float = 3.0
    follow_d0: float = -0.5
    follow_max_distance: float = 30.0  # m: clip(limit, 30, 50) in CAL, i.e. 30 m at these limits
    cruise_pid: tuple[float, float, float] = (0.06, 0.0258, 0.014)
    follow_pid: tuple[float, float, float] = (0.16, 0.08, 0.01)
    windup_guard: float = 20.0
    max_throttle: float = 0.8
    red_brake_gain: float = 0.8  # brake = gain * v / 30 km/h
    red_full_brake_below_kmh: float = 5.0
    over_limit_brake_gain: float = 0.3
    stop_margin: float = 2.0  # m before the line where the stopping law should end
    max_brake_decel: float = 8.0  # m/s^2 of the ego at brake 1 (EgoVehicleConfig.max_brake)
    stanley_k: tuple[float, float, float] = (3.0, 1.5, 3.0)  # straight, left, right
    stanley_damping: tuple[float, float, float] = (0.1, 0.05, 0.075)
    stanley_lambda: float = 0.1
    max_steer_deg: float = 35.0
    curve_lateral_accel: float = 3.0  # m/s^2 on the route's curves ahead (info["route_curvature"])
    curve_decel: float = 2.0  # m/s^2 assumed to reach a curve's speed (the over-limit brake gives 2-3.4)
    # 1/m: the ego's tightest turn (wheelbase 2.9 m at 35 deg: radius 4.1 m); a route kink sharper than this is
    # an artifact of the net (town03's 7.7 m double-back at node 38.12 reads 1.1-1.3), read as this tight
    curve_max_curvature: float = 0.24
    dt: float = 0.1

    def __post_init__(self) -> None:
        for name in ("speed_limit_kmh", "turn_limit_kmh", "follow_c", "follow_max_distance", "max_throttle",
                     "max_brake_decel", "max_steer_deg", "dt", "red_brake_gain", "curve_lateral_accel",
                     "curve_decel", "curve_max_curvature"):
            if not getattr(self, name) > 0:
                raise ValueError(f"CALConfig.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("cruise_pid", "follow_pid", "stanley_k", "stanley_damping"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"CALConfig.{name} must have 3 values, got {getattr(self, name)!r}")


class PID:
    """IvPID-style PID on the control step (CAL's ``PID_Controller.py`` with sim time)."""

    def __init__(self, gains: tuple[float, float, float], windup: float, dt: float) -> None:
        self.kp, self.ki, self.kd = gains
        self.windup = windup
        self.dt = dt
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self.last_error: float | None = None

    def __call__(self, error: float) -> float:
        self.integral = min(max(self.integral + error * self.dt, -self.windup), self.windup)
        derivative = 0.0 if self.last_error is None else (error - self.last_error) / self.dt
        self.last_error = error
        return self.kp * error + self.ki * self.integral + self.kd * derivative


class RuleBasedAgent:
    """CAL's controller on the observed affordances; ``state`` names the longitudinal state of the last act."""

    STATES = ("hazard_stop", "red_light", "stop_sign", "over_limit", "following", "cruising", "standing")

    def __init__(self, config: CALConfig | None = None) -> None:
        self.config = config or CALConfig()
        cfg = self.config
        self.cruise = PID(cfg.cruise_pid, cfg.windup_guard, cfg.dt)
        self.follow = PID(cfg.follow_pid, cfg.windup_guard, cfg.dt)
        self.state = "cruising"

    def reset(self, seed: int) -> None:
        self.cruise.reset()
        self.follow.reset()
        self.state = "cruising"

    # ------------------------------------------------------------------ longitudinal
    def _stopping_law_distance(self, v_kmh: float) -> float:
        """Metres CAL's red-light braking law needs to stop from ``v_kmh`` (brake ~ v, full below 5 km/h)."""
        cfg = self.config
        k = cfg.red_brake_gain * cfg.max_brake_decel / 30.0 * 3.6  # 1/s: a = k v under the law
        v, v_full = v_kmh / 3.6, cfg.red_full_brake_below_kmh / 3.6
        return max(v - v_full, 0.0) / k + min(v, v_full) ** 2 / (2.0 * cfg.max_brake_decel)

    def _stop_brake(self, v_kmh: float) -> float:
        cfg = self.config
        return 1.0 if v_kmh <= cfg.red_full_brake_below_kmh else min(cfg.red_brake_gain * v_kmh / 30.0, 1.0)

    def curve_limit_kmh(self, curvature: Sequence[float] | None) -> float:
        """km/h that keeps ``curve_lateral_accel`` on every route curve ahead, braking at ``curve_decel`` to
        it (``curvature``: info["route_curvature"], 1/m at env.CURVATURE_OFFSETS m ahead); inf without one."""
        if not curvature:
            return math.inf
        cfg = self.config
        v2 = math.inf
        for d, kappa in zip(CURVATURE_OFFSETS, curvature, strict=False):
            if abs(kappa) > 1e-3:
                kappa = min(abs(kappa), cfg.curve_max_curvature)
                v2 = min(v2, cfg.curve_lateral_accel / kappa + 2.0 * cfg.curve_decel * d)
        return math.sqrt(v2) * 3.6

    def longitudinal(self, obs: dict[str, float], command: int,
                     curvature: Sequence[float] | None = None) -> tuple[float, float, str]:
        """(throttle, brake, state) from decoded observations (physical units) and the route curvature ahead."""
        cfg = self.config
        v_kmh = obs["speed"] * 3.6
        turn_command = command in (int(RoadOption.LEFT), int(RoadOption.RIGHT))
        limit = cfg.turn_limit_kmh if turn_command else cfg.speed_limit_kmh
        curve = self.curve_limit_kmh(curvature)
        turning = turn_command or curve < limit  # a limiting curve ahead is driven like a turn (its margin)
        limit = min(limit, curve)
        reach = self._stopping_law_distance(v_kmh) + cfg.stop_margin + obs["speed"] * cfg.dt
        if obs["hazard_stop"] > 0.5:
            self.cruise.reset()
            self.follow.reset()
            return 0.0, 1.0, "hazard_stop"
        if obs["red_light"] > 0.5 and obs["traffic_light_distance"] <= reach:
            self.cruise.reset()
            self.follow.reset()
            return 0.0, self._stop_brake(v_kmh), "red_light"
        if obs["stop_sign"] > 0.5 and obs["stop_sign_distance"] <= reach:
            self.cruise.reset()
            self.follow.reset()
            return 0.0, self._stop_brake(v_kmh), "stop_sign"
        margin = cfg.over_limit_margin_turn_kmh if turning else cfg.over_limit_margin_kmh
        if v_kmh > limit + margin:
            self.cruise.reset()  # the wound-up integral would otherwise fight the brake
            return 0.0, min(cfg.over_limit_brake_gain * v_kmh / 30.0, 1.0), "over_limit"
        d = obs["vehicle_distance"]
        if d < cfg.follow_max_distance:
            target = limit * (1.0 - math.exp(-(cfg.follow_c / limit) * d - cfg.follow_d0))
            self.cruise.reset()
            throttle = self.follow(max(target, 0.0) - v_kmh)
            # CAL's follower never brakes by itself: a negative output is zero throttle.
            return min(max(throttle, 0.0), cfg.max_throttle), 0.0, "following"
        self.follow.reset()
        throttle = self.cruise(limit - v_kmh)
        return min(max(throttle, 0.0), cfg.max_throttle), 0.0, "cruising"

    # ------------------------------------------------------------------ lateral
    def lateral(self, obs: dict[str, float], command: int) -> float:
        """Stanley steering on lateral distance + relative angle, CAL's damping, normalised by 35 deg."""
        cfg = self.config
        v_kmh = obs["speed"] * 3.6
        if abs(v_kmh) <= 0.1:
            return 0.0
        k_index = 1 if command == int(RoadOption.LEFT) else 2 if command == int(RoadOption.RIGHT) else 0
        k = cfg.stanley_k[k_index]
        delta = obs["relative_angle"] + math.atan2(k * obs["lateral_distance"], obs["speed"])
        steer = -delta / math.radians(cfg.max_steer_deg)
        magnitude = abs(steer) - cfg.stanley_damping[k_index] * math.exp(-cfg.stanley_lambda * abs(steer))
        return math.copysign(min(max(magnitude, 0.0), 1.0), steer)

    def act(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        obs = decode_observation(observation)
        command = int(info.get("command", int(RoadOption.LANEFOLLOW)))
        throttle, brake, self.state = self.longitudinal(obs, command, info.get("route_curvature"))
        steer = self.lateral(obs, command)
        return _action(steer, throttle if brake <= 0.0 else -brake)


# ---------------------------------------------------------------------- SAC
class SACAgent:
    """A trained SAC policy (deterministic actions): stable-baselines3's, or SBX's when the file is one."""

    def __init__(self, path: str | Path, device: str = "cpu") -> None:
        from stable_baselines3 import SAC

        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: SAC checkpoint not found")
        self.path = path
        if _is_sbx_checkpoint(path):
            try:
                from sbx import SAC as SBXSAC
            except ImportError as exc:
                raise ValueError(f"{path}: an SBX (JAX) SAC checkpoint; install sbx-rl to load it") from exc
            self.model = SBXSAC.load(path)
        else:
            self.model = SAC.load(path, device=device)
        shape = self.model.observation_space.shape
        if shape != (12,):
            raise ValueError(f"{path}: SAC policy observes shape {shape}, the DrivingEnv observation is (12,)")

    def reset(self, seed: int) -> None:
        pass  # deterministic policy, no state

    def act(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        action, _ = self.model.predict(np.asarray(observation, dtype=np.float32), deterministic=True)
        return np.asarray(action, dtype=np.float32).reshape(2)


def _is_sbx_checkpoint(path: Path) -> bool:
    """SB3's zip names the policy class in its ``data`` JSON; SBX's lives in the ``sbx`` package."""
    import json
    import zipfile

    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (zipfile.BadZipFile, KeyError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a stable-baselines3 model zip ({exc})") from exc
    return "sbx" in str(data.get("policy_class", {}).get("__module__", ""))


def load_agent(spec: str, env: DrivingEnv | None = None) -> Agent:
    """``"expert" | "rule" | "random" | "sac:PATH"`` -> an agent (for ``env``, where given).

    Only the expert needs ``env`` (it drives on the world's privileged state); without one the rule
    agent assumes the env's default 10 Hz control step and the random agent seed 0 (``reset`` reseeds it).
    """
    if spec == "expert":
        if env is None:
            raise ValueError("load_agent('expert') needs the DrivingEnv it drives (privileged world state)")
        return ExpertAgent(env)
    if spec == "rule":
        dt = CALConfig().dt if env is None else env.world.config.control_interval * env.world.dt
        return RuleBasedAgent(CALConfig(dt=dt))
    if spec == "random":
        return RandomAgent(0 if env is None else env.config.seed)
    if spec.startswith("sac:"):
        return SACAgent(spec.removeprefix("sac:"))
    raise ValueError(f"unknown agent {spec!r}: expected 'expert', 'rule', 'random' or 'sac:PATH'")
