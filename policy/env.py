"""``DrivingEnv``: the World as a gymnasium env at 10 Hz, observing (predicted / noisy / true) affordances.

Observation ``Box(12,)`` float32, in this order (DESIGN.md "Policy"):

- the 9 affordances in the paper's order (= the spec's order, ``data_engine.affordances``), in the
  spec's normalised units: lateral distance / 2 m and relative angle / (pi/4) clipped to [-1, 1],
  the four distances min(d, 30 m) / 30 m, the three flags 0/1;
- the ego speed / ``SPEED_SCALE`` clipped to [0, 1], ``SPEED_SCALE`` = the ego's top speed
  (``EgoVehicleConfig.max_speed``, 25 m/s), so the observation never saturates: the agent always sees
  its speed, also far above every lane limit of Town01-03 (13.89 m/s). (Was 15 m/s, which the car
  exceeds: at 15-25 m/s the agent saw 1.0 whatever its speed.)
- the previous *executed* steering and longitudinal commands (after the optional safety shield).

Action ``Box(-1, 1, (2,))`` float32 = (steer, long): steer > 0 turns left, long > 0 throttle,
< 0 brake. One env step holds the action for ``world.config.control_interval`` sim steps (0.1 s);
events of those sim steps are accumulated; the env step stops early at a terminal event or a destination.

Observation sources: ``ground_truth`` (the world's oracle), ``noisy`` (ground truth through a
perception error model fitted from a benchmark, :mod:`policy.error_model`), ``predicted`` (the
sensor rig renders the cameras and LiDAR every control step and the frozen perception
``Predictor`` in eval mode, no gradients, predicts the affordances: the paper's setting; the rig
uses the sensors the checkpoint's training data was recorded with, see :func:`sensors_of_checkpoint`).

Episodes: a random route between two drivable lanes (the world's planner), or ``options["route"]``.
Reaching the destination gives +100 and plans a new route from there (not terminal) unless
``replan_at_destination=False``, which ends the episode with ``ROUTE_COMPLETED`` (evaluation). A
destination with no route onwards (a dead end) ends a replanning episode with ``ROUTE_COMPLETED`` as a
truncation (``truncated=True``: the car could have gone on, so the value bootstraps).
Collisions, red-light / stop-sign violations, off-road / off-lane and ``no_progress_steps``
control steps without progress (the world's counter, which does not count while a stopping
constraint legitimately holds the car) terminate; ``max_episode_steps`` truncates (``TIME_CAP``).
The reward is computed from ground truth (:mod:`policy.reward`). A harness that moves the ego or the
route between steps (``world.place_ego``, ``world.set_route``) needs nothing more: :meth:`DrivingEnv.step`
re-syncs its progress / heading / stop bookkeeping when the world's state version changed since the
last step (:meth:`DrivingEnv.sync` does it explicitly and returns the moved state's observation).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any, Literal

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from data_engine.affordances import AFFORDANCE_NAMES, LOOKAHEAD_DISTANCE, Affordances
from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.sim.planner import Route, RouteError
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl, EgoVehicleConfig
from data_engine.sim.world import EventKind, World, WorldConfig
from policy.reward import (
    TERM_NAMES,
    RewardConfig,
    RewardInputs,
    StopBonusLedger,
    compute_reward,
    full_stop,
)

logger = logging.getLogger(__name__)

OBSERVATION_SOURCES = ("ground_truth", "noisy", "predicted")
SPEED_SCALE = EgoVehicleConfig().max_speed  # m/s (25): observation speed = clip(v / SPEED_SCALE, 0, 1)
OBS_DIM = 12
N_AFF = len(AFFORDANCE_NAMES)


# Why an episode ended: every terminal world event under its EventKind name and value (one
# vocabulary for world events and terminations), then the env's own reasons.
Termination = StrEnum("Termination", [
    *((kind.name, kind.value) for kind in EventKind if kind is not EventKind.DESTINATION),
    ("NO_PROGRESS", "no_progress"),
    ("ROUTE_COMPLETED", "route_completed"),  # only with replan_at_destination=False
    ("TIME_CAP", "time_cap"),  # truncation (truncated=True)
], module=__name__)

# Terminal world events, most severe first: when several happen in one control step the first one
# is the termination reason (and its one-time reward is the step's event reward).
TERMINAL_EVENTS: tuple[tuple[EventKind, Termination], ...] = tuple((kind, Termination(kind.value)) for kind in (
    EventKind.COLLISION_PEDESTRIAN, EventKind.COLLISION_VEHICLE, EventKind.RED_LIGHT, EventKind.STOP_SIGN,
    EventKind.COLLISION_OTHER, EventKind.OFF_ROAD, EventKind.OFF_LANE))
_TERMINAL_KINDS = frozenset(kind for kind, _ in TERMINAL_EVENTS)
_TERM_KEYS = tuple(f"reward_{name}" for name in TERM_NAMES)
_ZERO_TERMS = dict.fromkeys(_TERM_KEYS, 0.0)

# info["route_curvature"]: the planned route's curvature (1/m, + left) over CURVATURE_WINDOW m starting at
# each of these distances ahead of the ego's projection on it. Navigation (the route on the map, like
# info["command"]), not perception and not in the observation: CAL's controller gets the planner's command;
# ours also reads where the route bends outside junctions (Town01/02's 9 m-radius corner curves are
# lane-follow roads, RuleBasedAgent).
CURVATURE_OFFSETS = tuple(3.0 * k for k in range(11))  # m: 0, 3, ..., 30 (the affordance horizon D)
CURVATURE_WINDOW = 5.0  # m of route each sample is measured over (two 2.5 m chords)


def route_curvature(world: World) -> list[float]:
    """Signed curvature (1/m, + left) of the extended route over ``CURVATURE_WINDOW`` m from each of
    ``CURVATURE_OFFSETS`` m ahead of the ego's projection: the turn between two consecutive chords of half
    the window / the chord length. Chords of the interpolated route (not its waypoint headings), so a
    single flipped waypoint (a 0.5 m kink of the net) does not read as a hairpin; 0 where the route ends."""
    route = world.extended_route
    half = CURVATURE_WINDOW / 2.0
    s = world.route_frame().s + np.asarray(CURVATURE_OFFSETS)[:, None] + np.array([0.0, half, CURVATURE_WINDOW])
    x = np.interp(s, route.s, route.xy[:, 0])
    y = np.interp(s, route.s, route.xy[:, 1])
    dx, dy = np.diff(x, axis=1), np.diff(y, axis=1)
    h = np.arctan2(dy, dx)
    turn = np.remainder(h[:, 1] - h[:, 0] + math.pi, 2.0 * math.pi) - math.pi
    ok = np.hypot(dx, dy).min(axis=1) > 0.5 * half
    return np.where(ok, turn / half, 0.0).tolist()


@dataclass(frozen=True)
class EnvConfig(DictConfig):  # to_dict (asdict) / from_dict (config_io.config_from_dict)
    """Everything that defines a DrivingEnv; saved as JSON next to every training run."""

    # help / cli: the mtarl-policy options (data_engine.config_cli derives them from these fields)
    town: str = option("town03", "town01|town02|town03|procedural[:seed]|path to a .net.xml")
    num_vehicles: int = option(60, "background vehicles", cli="--vehicles")
    pedestrians: bool = option(True, "random pedestrian crossings ahead of the ego (and ambient ones)")
    observation: Literal["ground_truth", "noisy", "predicted"] = option("ground_truth", "what the agent observes")
    perception_checkpoint: str | None = option(None, "perception checkpoint (.pt), required for --observation "
                                                     "predicted")
    error_model: str | None = option(None, "error-model JSON (policy.error_model, fit-error-model), required for "
                                           "--observation noisy")
    seed: int = option(0, "EnvConfig.seed (episode seeds are drawn from it)", cli="--env-seed")
    max_episode_steps: int = option(2000, "control steps (10 Hz) before truncation")
    replan_at_destination: bool = option(True, "plan a new route at the destination; --no-replan: end there "
                                               "(ROUTE_COMPLETED)", cli="--replan")
    no_progress_steps: int = option(50, "control steps without progress before NO_PROGRESS")
    # The world's no-progress hold windows (WorldConfig.no_progress_light_hold_distance / _queue_): standing
    # this close to a red light's / a stopped lead's stand point is waiting, not "no progress", for the
    # counter and the reward's I_free alike. None: the world's general 6 m window (runs before 2026-12-24).
    no_progress_light_hold: float | None = option(
        WorldConfig.no_progress_light_hold_distance,
        "m before a red light's stand point within which standing is waiting, not 'no progress' "
        "(none: the 6 m window of pedestrians and junction yields)")
    no_progress_queue_hold: float | None = option(
        WorldConfig.no_progress_queue_hold_distance,
        "m behind a stopped lead vehicle within which standing is waiting, not 'no progress' (none: 6 m)")
    # the CLI's --reward sets reward.shaping (nested configs have no options of their own)
    reward: RewardConfig = field(default_factory=RewardConfig)
    safety_wrapper: bool = option(False, "brake for observed red lights / stops / hazards")
    route_min_length: float = option(300.0, "m, random start-goal routes")
    replan_min_length: float = option(250.0, "m, routes planned at the destination; not given: "
                                             "min(250, --route-min-length)")
    map_seed: int = option(0, "props (buildings, parked cars) of the town")
    # Start-pose augmentation (training only; evaluation grids start centred): sac-v4 stopped 0.8-1.8 m right of
    # its route, 0.2-0.4 rad off heading, behind a creeping lead and kept braking there once the road cleared
    # (42 of its 57 ground-truth no_progress, benchmarks/no_progress_causes.py). A standing car off-centre is a
    # state random routes almost never start in, so the critic never learned that driving out of it pays.
    start_pose_probability: float = option(0.0, "share of episodes that start standing off the route's centre "
                                                "(a uniform lateral offset and heading error; random "
                                                "routes only, a given route starts as given; training "
                                                "augmentation)")
    start_lateral_max: float = option(1.8, "m, the largest start offset (--start-pose-probability); halved "
                                           "until the pose is neither off-road nor off-lane")
    start_heading_max: float = option(0.45, "rad, the largest start heading error (--start-pose-probability)")
    perception_device: str = option("cpu", "torch device of the perception model (--observation predicted)")
    # SensorConfig.to_dict() of the rig for "predicted"; None: the sensors the checkpoint's training data
    # was recorded with (its shards' meta/mtarl.json), else the rig's defaults (with a warning).
    sensors: dict[str, Any] | None = field(default=None, metadata={"cli": None})  # no command-line form

    def __post_init__(self) -> None:
        if not isinstance(self.town, str) or not self.town:
            raise ValueError(f"EnvConfig.town must be a town name or net path, got {self.town!r}")
        if self.observation not in OBSERVATION_SOURCES:
            raise ValueError(f"EnvConfig.observation must be one of {OBSERVATION_SOURCES}, got {self.observation!r}")
        if self.observation == "predicted" and not self.perception_checkpoint:
            raise ValueError("EnvConfig.perception_checkpoint is required for observation='predicted'")
        if self.observation == "noisy" and not self.error_model:
            raise ValueError("EnvConfig.error_model (a fitted error-model JSON) is required for observation='noisy'")
        for name in ("num_vehicles", "seed", "map_seed"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 0:
                raise ValueError(f"EnvConfig.{name} must be an integer >= 0, got {getattr(self, name)!r}")
        for name in ("max_episode_steps", "no_progress_steps"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise ValueError(f"EnvConfig.{name} must be an integer >= 1, got {getattr(self, name)!r}")
        for name in ("route_min_length", "replan_min_length"):
            if not getattr(self, name) > 0:
                raise ValueError(f"EnvConfig.{name} must be > 0 m, got {getattr(self, name)!r}")
        if not 0.0 <= self.start_pose_probability <= 1.0:
            raise ValueError(f"EnvConfig.start_pose_probability must lie in [0, 1], got "
                             f"{self.start_pose_probability!r}")
        for name in ("start_lateral_max", "start_heading_max"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"EnvConfig.{name} must be >= 0, got {getattr(self, name)!r}")
        if self.start_heading_max >= math.pi / 3:
            raise ValueError(f"EnvConfig.start_heading_max must be < pi/3 rad (beyond it the lane runs against the "
                             f"car: off-lane), got {self.start_heading_max!r}")
        if self.sensors is not None and not isinstance(self.sensors, dict):
            raise ValueError(f"EnvConfig.sensors must be a SensorConfig dict or None, got "
                             f"{type(self.sensors).__name__}")
        if not isinstance(self.reward, RewardConfig):
            raise ValueError(f"EnvConfig.reward must be a RewardConfig, got {type(self.reward).__name__}")


    def world_config(self) -> WorldConfig:
        peds = {} if self.pedestrians else {"pedestrian_crossings_per_minute": 0.0,
                                            "ambient_pedestrians_per_minute": 0.0}
        return WorldConfig(town=self.town, map_seed=self.map_seed,
                           traffic=TrafficConfig(num_vehicles=self.num_vehicles),
                           route_min_length=self.route_min_length,
                           no_progress_light_hold_distance=self.no_progress_light_hold,
                           no_progress_queue_hold_distance=self.no_progress_queue_hold, **peds)


def observation_space() -> spaces.Box:
    low = np.array([-1.0, -1.0] + [0.0] * (N_AFF - 2) + [0.0, -1.0, -1.0], dtype=np.float32)
    high = np.ones(OBS_DIM, dtype=np.float32)
    return spaces.Box(low=low, high=high, dtype=np.float32)


def _normalisation() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(scale, low, high) per affordance, so the observation is one vectorised clip (== normalise_vector)."""
    from data_engine.affordances import AFFORDANCES

    scale = np.array([f.scale if f.kind == "regression" else 1.0 for f in AFFORDANCES])
    low = np.array([-1.0 if f.kind == "regression" and f.symmetric else 0.0 for f in AFFORDANCES])
    high = np.ones(len(AFFORDANCES))
    low[[f.kind == "categorical" for f in AFFORDANCES]] = -np.inf  # flags pass through unchanged
    high[[f.kind == "categorical" for f in AFFORDANCES]] = np.inf
    return scale, low, high


_SCALE, _LOW, _HIGH = _normalisation()


def build_observation(affordances: np.ndarray, speed: float, prev_action: np.ndarray) -> np.ndarray:
    """(9 physical affordances, m/s, previous (steer, long)) -> the (12,) float32 observation."""
    obs = np.empty(OBS_DIM, dtype=np.float32)
    obs[:N_AFF] = np.clip(np.asarray(affordances, dtype=np.float64) / _SCALE, _LOW, _HIGH)
    obs[N_AFF] = min(max(speed / SPEED_SCALE, 0.0), 1.0)
    obs[N_AFF + 1:] = prev_action
    return obs


def decode_observation(obs: np.ndarray) -> dict[str, float]:
    """The observation in physical units: the 9 affordance names, ``speed`` (m/s), ``prev_steer``, ``prev_long``."""
    from data_engine.affordances import AFFORDANCES

    obs = np.asarray(obs, dtype=np.float64)
    out = {f.name: float(f.denormalise(obs[k])) for k, f in enumerate(AFFORDANCES)}
    out.update(speed=float(obs[N_AFF] * SPEED_SCALE), prev_steer=float(obs[N_AFF + 1]),
               prev_long=float(obs[N_AFF + 2]))
    return out


def constraint_observable(kind: str | None, distance: float | None, aff: Affordances) -> bool:
    """Whether the observation's true affordances show the active stopping constraint (red team R4).

    Red lights, stop signs and slow leads are in the affordances (``red_light`` / ``traffic_light_distance``,
    ``stop_sign`` / ``stop_sign_distance``, ``vehicle_distance``); a pedestrian only when it is the walker in
    the path corridor (``pedestrian_distance``), not one beside the route; a JUNCTION_YIELD never. The reward
    shapes v_des and R_rule only toward observable constraints (``policy.reward`` docstring).
    """
    if kind is None or distance is None:
        return True
    if kind == "junction_yield":
        return False
    if kind == "pedestrian":
        return aff.pedestrian_distance <= distance + 0.05
    return True


class DrivingEnv(gym.Env):
    """See the module docstring. ``env.world`` is the World (privileged agents, trajectory logging)."""

    metadata = {"render_modes": []}  # noqa: RUF012 (gymnasium's convention)

    def __init__(self, config: EnvConfig | None = None) -> None:
        super().__init__()
        self.config = config = config or EnvConfig()
        self.world = World.from_config(config.world_config())
        if self.world.ego.cfg.max_speed > SPEED_SCALE:
            raise ValueError(f"the ego's max_speed {self.world.ego.cfg.max_speed} m/s exceeds the observation's "
                             f"speed scale {SPEED_SCALE} m/s (policy.env.SPEED_SCALE)")
        self.observation_space = observation_space()
        self._obs_low, self._obs_high = self.observation_space.low, self.observation_space.high
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._interval = self.world.config.control_interval
        self._control_dt = self._interval * self.world.dt
        self._noise = None
        self._rig = None
        self._predictor = None
        if config.observation == "noisy":
            from policy.error_model import ErrorModel

            self._noise_model = ErrorModel.load(Path(config.error_model))  # type: ignore[arg-type]
        if config.observation == "predicted":
            self._predictor, self._rig, self.sensor_source = _load_perception(
                self.world, Path(config.perception_checkpoint), config.perception_device, config.sensors)
        self._shield = None
        if config.safety_wrapper:
            from policy.safety import SafetyShield

            self._shield = SafetyShield()
        self._np_random, _ = gym.utils.seeding.np_random(config.seed)
        self._ledger = StopBonusLedger(config.reward.stop_match_distance)
        self._progress_total = 0.0  # m of route progress over the episode's routes: the ledger's coordinate
        self._synced_version = -1
        self._ready = False

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        episode_seed = int(seed) if seed is not None else int(self.np_random.integers(0, 2**31 - 1))
        route: Route | None = (options or {}).get("route")
        self.episode_seed = episode_seed
        try:
            self.world.reset(episode_seed, route=route)
        except RouteError as exc:
            raise RouteError(f"{self.config.town}: {exc}") from exc
        self.start_pose = self._perturb_start(episode_seed) if route is None else (0.0, 0.0)
        self._rng = np.random.default_rng([episode_seed, 0x5EED])
        if self.config.observation == "noisy":
            self._noise = self._noise_model.sampler(np.random.default_rng([episode_seed, 0x401]))
        if self._rig is not None:
            self._rig.reset(episode_seed)
        if self._shield is not None:
            self._shield.reset()
        self._steps = 0
        self._routes_completed = 0
        self._prev_action = np.zeros(2, dtype=np.float32)
        self._start_odometer = self.world.odometer
        self._progress_total = 0.0
        # The world counts no-progress steps only once the counter has been read (data_engine.sim.world):
        # reading it here starts the count with the episode, not one control step into it.
        _ = self.world.no_progress_steps
        self._resync()
        self._ready = True
        aff = self.world.affordances()
        obs, observed, truth = self._observe(aff)
        self._last_obs = obs
        info = self._info(aff, truth, observed, events=[], termination=None, terms=None, shield=False)
        return obs, info

    def _perturb_start(self, episode_seed: int) -> tuple[float, float]:
        """With ``start_pose_probability``, put the standing ego off the route's start: (lateral m, heading rad).

        Its own generator (the episode seed's ``0x57A7`` stream), so every other draw of the episode is the same
        with and without the augmentation. An offset that leaves the car off-road or off-lane (a kerb, the
        oncoming lane) or overlapping anything (a parked car beside the lane: 7 of 200 town03 starts ended at their
        first step before this check) is halved, three times at most, then dropped: the episode must not end at its
        first step.
        """
        cfg = self.config
        if cfg.start_pose_probability <= 0.0:
            return 0.0, 0.0
        rng = np.random.default_rng([episode_seed, 0x57A7])
        draw = rng.random(3)
        if draw[0] >= cfg.start_pose_probability:
            return 0.0, 0.0
        lateral = float((2.0 * draw[1] - 1.0) * cfg.start_lateral_max)
        heading = float((2.0 * draw[2] - 1.0) * cfg.start_heading_max)
        world = self.world
        for _ in range(4):
            world.place_ego(0.0, lateral, heading)
            if not any(world.events.footprint_status()) and not world.events.ego_overlaps_anything():
                return lateral, heading
            lateral, heading = lateral / 2.0, heading / 2.0
        world.place_ego(0.0)
        return 0.0, 0.0

    def sync(self) -> np.ndarray:
        """Re-read the world after a harness moved the ego or the route outside :meth:`step`; the new observation.

        ``world.place_ego``, ``world.set_route`` (or anything else that changes ``world.state_version``
        between steps) would otherwise count the jump as driven progress (``R_prog``), as a heading change
        (``R_smooth``) and carry stale full-stop bonus bookkeeping. :meth:`step` also does this by itself
        when it sees the world's state version changed since the last step, so calling it is optional;
        it returns the observation of the moved state (the one the next action should be based on).
        """
        if not self._ready:
            raise RuntimeError("DrivingEnv.sync() called before reset() (or after the episode ended)")
        self._resync()
        obs, _, _ = self._observe(self.world.affordances())
        self._last_obs = obs
        return obs

    def _resync(self, moved: bool = True) -> None:
        """Progress and heading (and, if the ego ``moved``, the stops made) restart from the world's state."""
        world = self.world
        self._prev_progress = world.route_progress
        self._prev_angle = world.affordances().relative_angle
        if moved:
            self._ledger.clear()
        self._synced_version = world.state_version

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._ready:
            raise RuntimeError("DrivingEnv.step() called before reset() (or after the episode ended)")
        world, cfg = self.world, self.config
        act = np.clip(np.asarray(action, dtype=np.float64).reshape(2), -1.0, 1.0)
        if not np.all(np.isfinite(act)):
            raise ValueError(f"DrivingEnv.step: action must be finite, got {action!r}")
        if world.state_version != self._synced_version:
            self.sync()  # the ego / route was moved since the last step (a harness's place_ego / set_route)
        shielded = False
        if self._shield is not None:
            act, shielded = self._shield.filter(act, self._last_obs)
        control = EgoControl(float(act[0]), float(act[1]))
        events = []
        for _ in range(self._interval):
            result = world.step(control)
            if result.events:
                events.extend(result.events)
                if any(e.kind in _TERMINAL_KINDS or e.kind == EventKind.DESTINATION for e in result.events):
                    # A terminal event ends the episode (later sim steps would only prolong the crash); at a
                    # destination the route must be replaced before the next sim step: routes end at a lane's
                    # end, i.e. often at a stop line the old route cannot see past.
                    break
        self._steps += 1
        termination: Termination | None = None
        destinations = 0
        if events:
            kinds = {e.kind for e in events}
            termination = next((t for kind, t in TERMINAL_EVENTS if kind in kinds), None)
            destinations = sum(1 for e in events if e.kind == EventKind.DESTINATION)
        if termination is None and world.no_progress_steps >= cfg.no_progress_steps:
            termination = Termination.NO_PROGRESS
        if termination is not None:
            destinations = 0  # a crash at the goal earns the crash: no +100 to cancel the -100 (red team 2026-12-25)
        aff = world.affordances()
        terms = self._reward(aff, act, termination, destinations)
        self._prev_angle = aff.relative_angle
        self._prev_action = act.astype(np.float32)
        truncated = False
        if destinations and termination is None:
            self._routes_completed += destinations
            if cfg.replan_at_destination and self._replan():
                aff = world.affordances()
            else:
                termination = Termination.ROUTE_COMPLETED
                # A dead end while replanning (no route onwards) ends the episode but is no MDP terminal: the
                # car could have driven on, so SAC bootstraps (red team R9: terminated, the +100 was worth
                # less than staying alive, ~140-180 at gamma 0.99, and 4 % of town03 routes end so).
                truncated = cfg.replan_at_destination
        if termination is None and self._steps >= cfg.max_episode_steps:
            termination = Termination.TIME_CAP
            truncated = True
        terminated = termination is not None and not truncated
        if termination is not None:
            self._ready = False
        self._synced_version = world.state_version
        obs, observed, truth = self._observe(aff)
        self._last_obs = obs
        info = self._info(aff, truth, observed, [e.as_dict() for e in events] if events else [], termination, terms,
                          shielded)
        return obs, float(terms.total), terminated, truncated, info

    def _reward(self, aff: Affordances, act: np.ndarray, termination: Termination | None, destinations: int):
        """The step's reward terms from ground truth; charges the full-stop bonus to the stop being made."""
        world, rcfg = self.world, self.config.reward
        constraint = world.stopping_constraint()
        kind = None if constraint is None else str(constraint.kind)
        distance = None if constraint is None else float(constraint.distance)
        observable = constraint_observable(kind, distance, aff)
        stop_sign = aff.stop_sign_distance if aff.stop_sign_distance < LOOKAHEAD_DISTANCE else None
        speed = world.ego.speed
        stop = full_stop(rcfg, kind if observable else None, distance if observable else None, stop_sign, speed)
        used = 0
        if stop is not None:
            # Where the car must stand, in metres of route progress summed over the episode's routes: independent
            # of one route's coordinates (a replan at a destination's stop line keeps the stop), constant for a fixed
            # line while the car creeps to it, and not moved by weaving (the odometer was: driving 2 m of odometer
            # sideways inside the stop zone made the same line a new stop and paid its bonus again).
            here = self._progress_total + max(world.route_progress - self._prev_progress, 0.0)
            stand = here + stop.distance
            used = self._ledger.used(stop.kind, stand, here)
            if used < rcfg.stop_bonus_steps:
                self._ledger.charge(stop.kind, stand, here)
        progress = world.route_progress
        inputs = RewardInputs(
            lateral_distance=aff.lateral_distance, relative_angle=aff.relative_angle,
            prev_relative_angle=self._prev_angle, speed=speed, free_speed=world.desired_speed(),
            speed_limit=aff.speed_limit, steer=float(act[0]), prev_steer=float(self._prev_action[0]),
            progress_delta=max(progress - self._prev_progress, 0.0), constraint_distance=distance,
            constraint_kind=kind, hold_window=None if kind is None else world.hold_distance(kind),
            stop_sign_distance=stop_sign, constraint_observable=observable, bonus_steps_used=used,
            termination=None if termination is None else str(termination), destinations=destinations)
        self._progress_total += inputs.progress_delta
        self._prev_progress = progress
        return compute_reward(rcfg, inputs, stop)

    def close(self) -> None:
        if self._rig is not None:
            self._rig.close()
            self._rig = None

    # ------------------------------------------------------------------ internals
    def _replan(self) -> bool:
        """A new route from the end of the finished one; False if none exists (dead end)."""
        world = self.world
        lane = int(world.route.lanes[-1])
        pos = world.network.project_to_lane(lane, world.ego.x, world.ego.y)
        try:
            route = world.planner.random_route_from(lane, self._rng, self.config.replan_min_length,
                                                    start_s=max(pos.s - 2.0, 0.0))
        except RouteError:
            logger.info("no route onwards from lane %s: the episode ends at the destination",
                        world.network.lanes[lane].lane_id)
            return False
        world.set_route(route)
        self._resync(moved=False)  # progress restarts at the ego's projection on the new route; the car did not move
        return True

    def _observe(self, aff: Affordances) -> tuple[np.ndarray, np.ndarray, list[float]]:
        """(observation, observed affordances in physical units, true affordances as floats)."""
        truth_list = [float(getattr(aff, name)) for name in AFFORDANCE_NAMES]
        truth = np.array(truth_list)
        source = self.config.observation
        if source == "ground_truth":
            observed = truth
        elif source == "noisy":
            observed = self._noise.apply(truth, self.world.ego.speed)
        else:
            observed = self._predict(aff)
        obs = build_observation(observed, self.world.ego.speed, self._prev_action)
        np.clip(obs, self._obs_low, self._obs_high, out=obs)  # flags (noisy / predicted) into [0, 1]
        return obs, observed, truth_list

    def _predict(self, aff: Affordances) -> np.ndarray:
        return predict_affordances(self._predictor, self._rig, self._rig.read(), aff.target_point)

    def _info(self, aff: Affordances, truth: list[float], observed: np.ndarray, events: list[dict],
              termination: Termination | None, terms: Any, shield: bool) -> dict[str, Any]:
        world = self.world
        ego = world.ego
        info: dict[str, Any] = {
            "distance_m": float(world.odometer - self._start_odometer),
            "route_completion": float(world.route_completion),
            "routes_completed": int(self._routes_completed),
            "termination": None if termination is None else str(termination),
            "events": events,
            "affordances": dict(zip(AFFORDANCE_NAMES, truth, strict=True)),
            "observed_affordances": dict(zip(AFFORDANCE_NAMES, observed.tolist(), strict=True)),
            "command": int(aff.command),
            "speed_limit": float(aff.speed_limit),
            "route_curvature": route_curvature(world),
            "speed_mps": float(ego.speed),
            "position": (float(ego.x), float(ego.y)),
            "yaw": float(ego.yaw),
            "step": int(self._steps),
            "episode_seed": int(self.episode_seed),
            "safety_override": bool(shield),
        }
        if terms is None:
            info.update(_ZERO_TERMS)
        else:
            info.update(zip(_TERM_KEYS, (terms.lane, terms.speed, terms.smooth, terms.prog, terms.rule, terms.event),
                            strict=True))
        return info


def predict_affordances(predictor: Any, rig: Any, frame: Any, target_point: Sequence[float]) -> np.ndarray:
    """The 9 affordances (spec order, physical units) ``predictor`` reads from the rig's ``frame``."""
    lidar = rig.lidar
    names = rig.config.camera.names
    if frame.lidar is not None:
        range_image = frame.lidar.range_image
        elevations, azimuths = lidar.elevations, lidar.azimuths
    else:  # image-only perception: no LiDAR rendered; the BEV input is empty
        lc = rig.config.lidar_config
        range_image = np.zeros((lc.channels, lc.azimuth_steps), dtype=np.float32)
        elevations = np.linspace(-0.5, 0.17, lc.channels)
        azimuths = np.linspace(-math.pi, math.pi, lc.azimuth_steps, endpoint=False)
    pred = predictor.predict([frame.images[n] for n in names], range_image, elevations, azimuths,
                             tuple(rig.config.lidar_config.mount), target_point,
                             composite_width=rig.config.camera.composite_width)
    return np.array([pred[name] for name in AFFORDANCE_NAMES], dtype=np.float64)


def sensors_of_checkpoint(state: dict[str, Any]) -> tuple[dict[str, Any] | None, str]:
    """(SensorConfig dict, sidecar path) the checkpoint's training data was recorded with, or (None, reason)."""
    import json

    data = (state.get("train_config") or {}).get("data") or ()
    for root in data:
        root = Path(root)
        candidates = [root / "meta" / "mtarl.json"] if (root / "meta" / "mtarl.json").is_file() else []
        if not candidates and root.is_dir():
            candidates = sorted(root.glob("**/meta/mtarl.json"))[:1]
        for sidecar in candidates:
            try:
                sensors = json.loads(sidecar.read_text())["sensors"]["config"]
            except (OSError, KeyError, TypeError, json.JSONDecodeError):
                continue
            return sensors, str(sidecar)
    return None, f"no readable training-data sidecar under {list(data)}"


def load_predictor(checkpoint: Path, device: str = "cpu") -> tuple[Any, dict[str, Any]]:
    """(Predictor in eval mode without gradients, the checkpoint's state); the checkpoint must carry this code's
    affordance spec."""
    import json

    from data_engine.affordances import spec_as_dict
    from perception.models import build_model
    from perception.predictor import Predictor
    from perception.train import load_checkpoint

    if not checkpoint.is_file():
        raise FileNotFoundError(f"{checkpoint}: perception checkpoint not found")
    state = load_checkpoint(checkpoint)
    spec = state.get("affordance_spec")
    if json.loads(json.dumps(spec)) != json.loads(json.dumps(spec_as_dict())):
        raise ValueError(f"{checkpoint}: the checkpoint's affordance spec does not match data_engine.affordances "
                         "(retrain or use a checkpoint of this code version)")
    model = build_model(state["model_config"])
    model.load_state_dict(state["model"])
    model.requires_grad_(False)
    return Predictor(model, state["model_config"], device), state


def _load_perception(world: World, checkpoint: Path, device: str, sensors: dict[str, Any] | None):
    """(Predictor, SensorRig, where the sensor config came from) for ``predicted`` observations.

    The checkpoint must carry this code's affordance spec; the rig renders what the network was
    trained on (``sensors``, else the training data's sidecar, else the rig's defaults).
    """
    import dataclasses

    from data_engine.sensors.rig import SensorConfig, SensorRig

    predictor, state = load_predictor(checkpoint, device)
    if sensors is not None:
        source = "EnvConfig.sensors"
    else:
        sensors, source = sensors_of_checkpoint(state)
        if sensors is None:
            logger.warning("%s: %s; rendering with the default sensors, which may not be what the network "
                           "was trained on (set EnvConfig.sensors)", checkpoint, source)
            source = "SensorConfig defaults"
    config = SensorConfig.from_dict(sensors, where=source) if sensors is not None else SensorConfig()
    if state["model_config"].variant == "image_only":
        config = dataclasses.replace(config, lidar=False)  # the image-only ablation needs no LiDAR
    logger.info("predicted observations: sensors from %s", source)
    return predictor, SensorRig(world, config), source
