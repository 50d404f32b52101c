"""The MTA-RL reward (paper Sec. III-C): R = R_lane + R_speed + R_smooth + R_prog + R_rule + R_event.

Every term is a pure function of a small :class:`RewardInputs` record built by the env from
*ground truth* (the paper's reward is simulator-side, privileged), so each can be unit tested on
hand-built states. The coefficients the paper prints are the defaults of :class:`RewardConfig`.

Values the paper leaves open, and what we chose (also in the README):

- ``v_des`` (desired speed): ``world.desired_speed()`` (the free-road target: min(0.9 x speed limit,
  curve speed, 12 m/s)), capped by the stopping profile of the active stopping constraint,
  ``sqrt(2 a_stop d)`` with ``a_stop = 2.0`` m/s^2 and ``d`` the distance to where the car must stand,
  so the desired speed falls smoothly to 0 at a red light, stop line, pedestrian or stopped queue.
- ``v_max`` (maximum allowable speed): the legal speed limit of the current route lane
  (``Affordances.speed_limit``, 13.89 m/s on most lanes of Town01-03), floored at 1 m/s.
- ``D_stop`` = 15 m: about the comfortable stopping distance from 50 km/h at 3.5 m/s^2 (~14 m);
  beyond it R_rule's speed penalty is zero.
- ``v_stop`` = 1.0 m/s: below it the car counts as stopping and earns the full-stop bonus, scaled
  by ``1 - v / v_stop`` -- at red lights and for pedestrians. **Deviation (stop signs):** there the
  bonus needs ``v < v_stop_sign`` = ``data_engine.sim.oracle.STOP_SPEED`` (0.1 m/s, the world's
  completed-stop threshold), scaled by ``1 - v / v_stop_sign``, and is measured to the stop line of the
  stop sign ahead whether or not its stop is already done (``Affordances.stop_sign_distance``; the
  world releases the sign, and the STOP_SIGN constraint disappears, on the very step the car stands
  below 0.1 m/s). With ``v_stop`` = 1 m/s a car rolling through the last 2 m at 0.12 m/s kept the sign
  active *and* earned the bonus every step (~+200 per stop sign, red team); now the bonus is the stop
  that completes the sign.
- ``Delta k``: the waypoint-index increment for waypoints ``waypoint_spacing = 1.0`` m apart (the
  planner's spacing), taken as the *continuous* index (metres of route progress / spacing). An
  integer index at 10 Hz would read 0 on most steps below 10 m/s and the "not moving" penalty
  would then fire while the car is in fact rolling. ``I_move = Delta k >= move_threshold`` (0.02,
  i.e. 0.2 m/s).
- ``I_free``: 1 when no stopping constraint is active (``world.stopping_constraint() is None``),
  so standing still at a red light, a stop line, behind a stopped queue or for a pedestrian is not
  punished as "not moving". **Deviation: a constraint farther than its hold window does not
  excuse standing** (``I_free`` = 1 there too, :func:`is_free`; the window is the world's no-progress one,
  ``World.hold_distance``: 6 m, a stop sign's 10 m stop window, 15 m behind a stopped lead and D = 30 m before
  a red light, which move on by themselves; ``hold_distance`` = 6 m for inputs without one): the paper's "free"
  would let a car park anywhere before a light, stop sign or queue within D = 30 m without the "not moving"
  penalty, and SAC did (red team R1: standing 14-28 m before a stop sign until the time cap, ~1.4 per step, no risk).
  The expert stands 3-4 m before its stand point (town03, 60 vehicles, 4 seeds: p95 4.0 m at red lights and
  junction yields, 3.0 m behind a stopped lead), CAL's rule agent 2.0 m before red lights and 5.0 m behind a
  stopped lead (p95); 6 m leaves room for both. At red lights and in queues SAC on noisy observations stood
  8-13 m short (the light distance it sees has a 4.5 m std), a legal wait that 6 m turned into "no progress"
  (benchmarks/no_progress_causes.py), hence 15 m behind a lead; a red light holds over the whole lookahead D
  (30 m: it turns green by itself, so no window can hide a car that never moves; the retrained SAC stood 15-24 m
  short). The no-progress *counter* is the world's
  (``World.no_progress_steps``), suspended within the same windows, so I_free and the counter agree.
- ``R_rule``'s ``d(t)``: the distance of that same active stopping constraint. **Deviation:** R_rule
  (penalty and bonus) applies only to the paper's rule constraints -- red light, stop sign, pedestrian
  (``RULE_KINDS``) -- not to ``VEHICLE`` (a stopped / slow lead, a queue) or ``JUNCTION_YIELD``, which
  still make ``I_free`` 0 and cap ``v_des``; without a rule constraint R_rule is 0. (Standing behind a
  queue or at a busy junction entry earned the bonus on every step.)
- **Deviation: v_des and R_rule follow only constraints the observation can show** (red team R4). The
  oracle's JUNCTION_YIELD (a background car holding a conflicting movement) and a PEDESTRIAN constraint
  from a walker beside the route (within 4.5 m of it but outside the 1.5 m path corridor the
  ``pedestrian_distance`` affordance covers) are in none of the 12 observation entries, so capping
  ``v_des`` or charging R_rule for them shaped the policy toward targets it cannot perceive (in practice:
  slow down near every junction). For such a constraint (``RewardInputs.constraint_observable`` False, set
  by ``policy.env.constraint_observable``) ``v_des`` is the free-road target and R_rule is 0; it still
  holds the car for ``I_free`` (standing while a crossing car passes is not "not moving"), and the
  collision it warns of still ends the episode.
- **Deviation: the full-stop bonus is paid for at most ``stop_bonus_steps`` (10 control steps = 1 s)
  per stop.** The paper pays ``w_r2 (1 - v / v_stop)`` on every step with ``d < 2`` m, so standing at a
  red light earned lane 1.2 + speed 0.65 (``v_des`` ~ 0 there) + 1.5 = 3.35 per step against ~1.8 for
  driving: a red phase (~450 control steps) was worth ~675, far more than a destination (+100), and a
  policy that dawdled to catch reds out-earned the expert by 59 % (red team). A stop is one constraint
  instance: its kind and where the car must stand (route progress + distance, matched within
  ``stop_match_distance`` = 2 m so a walker drifting along the route stays the same stop); the progress is
  summed over the episode's routes, so a replan keeps the stop, and it is progress, not the odometer, so
  weaving inside the stop zone (odometer without progress) does not make the same line a new stop.
  :class:`StopBonusLedger` keeps the steps paid per stop and forgets a stop once the car has advanced
  ``stop_match_distance`` since it was last paid there (it moved off; pulsing to 1 m/s and stopping
  again inside the 2 m zone does not start a new stop). Stricter than
  "reset when it disappears": a light that turns green and red again while the car stands is the same
  stop (standing through a green is not rewarded again).
- ``R_event``: one value per control step: the penalty of the episode's termination reason (the
  most severe event of the step), plus ``+100`` for each destination reached in the step.

``RewardConfig(shaping="sparse")`` drops R_rule (the paper's Table VII / Fig. 4 ablation); the other
terms stay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Literal

from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.sim.oracle import STOP_SPEED

TERM_NAMES: tuple[str, ...] = ("lane", "speed", "smooth", "prog", "rule", "event")
"""Reward terms in the paper's order; the env reports each as ``info["reward_<term>"]``."""

RULE_KINDS: frozenset[str] = frozenset({"red_light", "stop_sign", "pedestrian"})
"""``ConstraintKind`` values R_rule applies to (the paper's rules); VEHICLE / JUNCTION_YIELD only hold the car."""


@dataclass(frozen=True)
class RewardConfig(DictConfig):  # to_dict (asdict) / from_dict (config_io.config_from_dict)
    """Coefficients of the paper's reward (defaults as printed) and our documented choices."""

    # the one field on the command line (mtarl-policy --reward); the coefficients stay the paper's unless set in code
    shaping: Literal["dense", "sparse"] = option("dense", "reward shaping: sparse drops R_rule (Table VII)",
                                                 cli="--reward")
    # R_lane
    w_l1: float = 1.0
    w_l2: float = 0.2
    # R_speed
    w_s1: float = 0.65
    w_s2: float = -0.7
    # R_smooth
    w_sm1: float = -0.7
    w_sm2: float = -0.5
    # R_prog
    w_pr1: float = 0.4
    waypoint_spacing: float = 1.0  # m between route waypoints for Delta k
    move_threshold: float = 0.02  # Delta k at or above this counts as moving (I_move)
    # R_rule
    w_r1: float = -1.8
    w_r2: float = 1.5
    d_stop: float = 15.0  # D_stop, m
    v_stop: float = 1.0  # m/s
    stop_zone: float = 2.0  # the paper's "d(t) < 2" of the full-stop bonus, m
    v_stop_sign: float = STOP_SPEED  # m/s: the bonus speed at stop signs (the world's completed stop), deviation
    stop_bonus_steps: int = 10  # control steps of full-stop bonus per stop (1 s at 10 Hz), deviation
    stop_match_distance: float = 2.0  # m: same kind and stand point within this = the same stop
    # v_des / v_max
    stop_decel: float = 2.0  # m/s^2 of the stopping profile that caps v_des near a constraint
    # m: a stopping constraint farther than this does not make I_free 0 (deviation); the env passes the world's
    # window per constraint instead (RewardInputs.hold_window), so this applies to inputs without one
    hold_distance: float = 6.0
    min_v_max: float = 1.0  # floor of v_max (the lane speed limit), m/s
    # R_event (one-time rewards, Table III)
    red_light_violation: float = -100.0
    stop_sign_violation: float = -100.0
    collision_vehicle: float = -100.0
    collision_pedestrian: float = -100.0
    collision_other: float = -50.0
    off_lane: float = -50.0
    off_road: float = -50.0
    no_progress: float = -50.0
    destination: float = 100.0

    def __post_init__(self) -> None:
        if self.shaping not in ("dense", "sparse"):
            raise ValueError(f"RewardConfig.shaping must be 'dense' or 'sparse', got {self.shaping!r}")
        for name in ("waypoint_spacing", "d_stop", "v_stop", "stop_zone", "stop_decel", "min_v_max", "v_stop_sign",
                     "stop_match_distance", "hold_distance"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"RewardConfig.{name} must be a finite number > 0, got {value!r}")
        for f in fields(self):
            if f.name != "shaping" and not math.isfinite(float(getattr(self, f.name))):
                raise ValueError(f"RewardConfig.{f.name} must be finite, got {getattr(self, f.name)!r}")
        if isinstance(self.stop_bonus_steps, bool) or not isinstance(self.stop_bonus_steps, int) \
                or self.stop_bonus_steps < 0:
            raise ValueError(f"RewardConfig.stop_bonus_steps must be an integer >= 0, got {self.stop_bonus_steps!r}")
        if self.move_threshold < 0:
            raise ValueError(f"RewardConfig.move_threshold must be >= 0, got {self.move_threshold}")


    def event_value(self, reason: str) -> float:
        """One-time reward of a termination reason / event kind (``Termination`` / ``EventKind`` values)."""
        table = {
            "red_light_violation": self.red_light_violation, "stop_sign_violation": self.stop_sign_violation,
            "collision_vehicle": self.collision_vehicle, "collision_pedestrian": self.collision_pedestrian,
            "collision_other": self.collision_other, "off_lane": self.off_lane, "off_road": self.off_road,
            "no_progress": self.no_progress, "destination_reached": self.destination,
        }
        return table.get(reason, 0.0)


@dataclass(frozen=True)
class RewardInputs:
    """Ground-truth quantities of one control step (physical units)."""

    lateral_distance: float  # m, + left of the route lane centre
    relative_angle: float  # rad, now
    prev_relative_angle: float  # rad, one control step ago
    speed: float  # m/s
    free_speed: float  # m/s, world.desired_speed() (free-road target)
    speed_limit: float  # m/s of the current route lane (v_max)
    steer: float  # executed steering command now, [-1, 1]
    prev_steer: float  # executed steering command one control step ago
    progress_delta: float  # m of route progress during this control step (>= 0)
    constraint_distance: float | None  # m to where the car must stand for the active stopping constraint
    constraint_kind: str | None = None  # its ConstraintKind value (required with a distance)
    # m: the world's no-progress hold window for that constraint (World.hold_distance: D = 30 m at red lights, 15 m
    # behind a lead, a stop sign's 10 m, else 6 m), so I_free and the no-progress counter agree; None:
    # RewardConfig.hold_distance (hand-built inputs)
    hold_window: float | None = None
    stop_sign_distance: float | None = None  # m to the stop line of the next stop sign within D (done or not)
    constraint_observable: bool = True  # the observation shows that constraint (False: only I_free uses it)
    bonus_steps_used: int = 0  # full-stop bonus steps already paid for the stop being made (StopBonusLedger)
    termination: str | None = None  # Termination value that ends the episode this step (None: goes on)
    destinations: int = 0  # destinations reached this step

    def __post_init__(self) -> None:
        if (self.constraint_distance is None) != (self.constraint_kind is None):
            raise ValueError("RewardInputs: constraint_distance and constraint_kind go together (both or neither), "
                             f"got {self.constraint_distance!r} / {self.constraint_kind!r}")


@dataclass(frozen=True)
class RewardTerms:
    lane: float
    speed: float
    smooth: float
    prog: float
    rule: float
    event: float

    @property
    def total(self) -> float:
        return self.lane + self.speed + self.smooth + self.prog + self.rule + self.event

    def as_dict(self) -> dict[str, float]:
        return {name: getattr(self, name) for name in TERM_NAMES}


# ---------------------------------------------------------------------- helpers
def v_max(cfg: RewardConfig, speed_limit: float) -> float:
    """The maximum allowable speed: the lane's legal limit (floored)."""
    return max(float(speed_limit), cfg.min_v_max)


def desired_speed(cfg: RewardConfig, free_speed: float, constraint_distance: float | None) -> float:
    """v_des: the free-road target capped by the stopping profile ``sqrt(2 a d)`` of the active constraint."""
    v = max(float(free_speed), 0.0)
    if constraint_distance is None:
        return v
    return min(v, math.sqrt(2.0 * cfg.stop_decel * max(float(constraint_distance), 0.0)))


def waypoint_increment(cfg: RewardConfig, progress_delta: float) -> float:
    """Delta k: waypoints passed this step (continuous index, ``waypoint_spacing`` m apart)."""
    return max(float(progress_delta), 0.0) / cfg.waypoint_spacing


def eta(cfg: RewardConfig, distance: float) -> float:
    """Distance decay ``1 - min(d, D_stop) / D_stop``: 1 at the constraint, 0 beyond D_stop."""
    return 1.0 - min(max(float(distance), 0.0), cfg.d_stop) / cfg.d_stop


# ---------------------------------------------------------------------- the six terms
def lane_reward(cfg: RewardConfig, lateral_distance: float, relative_angle: float) -> float:
    return cfg.w_l1 * math.exp(-2.5 * abs(lateral_distance)) + cfg.w_l2 / (1.0 + 3.0 * abs(relative_angle))


def speed_reward(cfg: RewardConfig, speed: float, v_des: float, vmax: float) -> float:
    tracking = 1.0 - min(1.0, abs(speed - v_des) / vmax)
    overspeed = max(0.0, speed - vmax) / vmax
    return cfg.w_s1 * tracking + cfg.w_s2 * overspeed


def smooth_reward(cfg: RewardConfig, steer: float, prev_steer: float, relative_angle: float,
                  prev_relative_angle: float) -> float:
    dtheta = abs(math.remainder(relative_angle - prev_relative_angle, 2.0 * math.pi))
    return cfg.w_sm1 * abs(steer - prev_steer) + cfg.w_sm2 * dtheta


def is_free(cfg: RewardConfig, constraint_distance: float | None, hold_window: float | None = None) -> bool:
    """I_free: nothing holds the car here -- no active stopping constraint, or one farther than its hold window
    (``hold_window``, the world's for that constraint; ``cfg.hold_distance`` when None)."""
    hold = cfg.hold_distance if hold_window is None else float(hold_window)
    return constraint_distance is None or float(constraint_distance) > hold


def progress_reward(cfg: RewardConfig, delta_k: float, free: bool) -> float:
    moving = delta_k >= cfg.move_threshold and delta_k > 0.0
    return cfg.w_pr1 * (delta_k - (1.0 if free and not moving else 0.0))


@dataclass(frozen=True)
class FullStop:
    """The stop the car is making now: what holds it, how far ahead it must stand, the bonus scale."""

    kind: str  # ConstraintKind value
    distance: float  # m from the front bumper to the stand point
    scale: float  # 1 - v / (v_stop or v_stop_sign), in (0, 1]


def full_stop(cfg: RewardConfig, constraint_kind: str | None, constraint_distance: float | None,
              stop_sign_distance: float | None, speed: float) -> FullStop | None:
    """The stop that earns the full-stop bonus now (before the per-stop budget), or None.

    Red light / pedestrian: the active constraint within ``stop_zone`` and ``v < v_stop``. Stop sign: its
    line within ``stop_zone`` and ``v < v_stop_sign`` (the world's completed stop; see the module docstring).
    """
    if cfg.shaping == "sparse":
        return None
    v = max(float(speed), 0.0)
    if (constraint_kind in RULE_KINDS and constraint_kind != "stop_sign" and constraint_distance is not None
            and constraint_distance < cfg.stop_zone and v < cfg.v_stop):
        return FullStop(constraint_kind, max(float(constraint_distance), 0.0), 1.0 - v / cfg.v_stop)
    if stop_sign_distance is not None and stop_sign_distance < cfg.stop_zone and v < cfg.v_stop_sign:
        return FullStop("stop_sign", max(float(stop_sign_distance), 0.0), 1.0 - v / cfg.v_stop_sign)
    return None


def rule_reward(cfg: RewardConfig, constraint_kind: str | None, constraint_distance: float | None, speed: float,
                vmax: float, stop: FullStop | None = None, bonus_steps_used: int = 0) -> float:
    """Late-braking penalty near an active rule constraint plus the (budgeted) full-stop bonus; 0 when sparse."""
    if cfg.shaping == "sparse":
        return 0.0
    penalty = 0.0
    if constraint_kind in RULE_KINDS and constraint_distance is not None:
        penalty = cfg.w_r1 * eta(cfg, constraint_distance) * speed / vmax
    bonus = cfg.w_r2 * stop.scale if stop is not None and bonus_steps_used < cfg.stop_bonus_steps else 0.0
    return penalty + bonus


@dataclass
class _Stop:
    kind: str
    stand_s: float
    progress: float  # route progress (m, summed over the episode's routes) when it was last paid
    steps: int = 0


@dataclass
class StopBonusLedger:
    """Full-stop bonus steps paid per stop, so each stop earns at most ``RewardConfig.stop_bonus_steps``.

    A stop is identified by its kind and its stand point (where the car must stand, as a progress reading:
    progress + distance, with progress the route metres advanced, summed over the episode's routes, so it
    does not depend on one route's coordinates), matched within ``match_distance``; it is forgotten once the
    car has advanced ``match_distance`` since it was last paid there (the car moved off), or by :meth:`clear`
    (new episode, a teleported ego).
    """

    match_distance: float = 2.0
    _stops: list[_Stop] = field(default_factory=list)

    def clear(self) -> None:
        self._stops.clear()

    def _find(self, kind: str, stand_s: float, progress: float) -> _Stop | None:
        if self._stops:
            self._stops[:] = [s for s in self._stops if progress - s.progress <= self.match_distance]
        for stop in self._stops:
            if stop.kind == kind and abs(stop.stand_s - stand_s) <= self.match_distance:
                return stop
        return None

    def used(self, kind: str, stand_s: float, progress: float) -> int:
        """Bonus steps already paid for this stop."""
        stop = self._find(kind, stand_s, progress)
        return 0 if stop is None else stop.steps

    def charge(self, kind: str, stand_s: float, progress: float) -> None:
        """One more bonus step paid for this stop."""
        stop = self._find(kind, stand_s, progress)
        if stop is None:
            stop = _Stop(kind, stand_s, progress)
            self._stops.append(stop)
        stop.stand_s, stop.progress, stop.steps = stand_s, progress, stop.steps + 1


def event_reward(cfg: RewardConfig, termination: str | None, destinations: int) -> float:
    value = cfg.destination * destinations
    if termination is not None:
        value += cfg.event_value(termination)
    return value


def shaping_constraint(x: RewardInputs) -> tuple[str | None, float | None]:
    """(kind, distance) of the constraint v_des and R_rule follow: the active one if the observation shows it."""
    if x.constraint_kind is None or not x.constraint_observable:
        return None, None
    return x.constraint_kind, x.constraint_distance


def compute_reward(cfg: RewardConfig, x: RewardInputs, stop: FullStop | None = None) -> RewardTerms:
    """The six terms; ``stop``: :func:`full_stop` of ``x`` if the caller already has it."""
    vmax = v_max(cfg, x.speed_limit)
    kind, distance = shaping_constraint(x)
    if stop is None:
        stop = full_stop(cfg, kind, distance, x.stop_sign_distance, x.speed)
    v_des = desired_speed(cfg, x.free_speed, distance)
    return RewardTerms(
        lane=lane_reward(cfg, x.lateral_distance, x.relative_angle),
        speed=speed_reward(cfg, x.speed, v_des, vmax),
        smooth=smooth_reward(cfg, x.steer, x.prev_steer, x.relative_angle, x.prev_relative_angle),
        prog=progress_reward(cfg, waypoint_increment(cfg, x.progress_delta),
                             is_free(cfg, x.constraint_distance, x.hold_window)),
        rule=rule_reward(cfg, kind, distance, x.speed, vmax, stop, x.bonus_steps_used),
        event=event_reward(cfg, x.termination, x.destinations),
    )
