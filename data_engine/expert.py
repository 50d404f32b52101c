"""Privileged rule-based expert driver (the CARLA autopilot's role in data collection).

It reads ground truth from the world's public oracle queries (affordances, lead-vehicle
speed, desired speed, junction reservations), follows its route with pure pursuit, keeps speed limits and slows for
curves, car-follows with IDM, stops for red/yellow lights, makes full stops at stop
signs, yields to pedestrians and to background vehicles holding a conflicting junction
movement, and replans a new route at the destination (``replan=False``: keeps its route and
stops at its end, for fixed evaluation routes).

Noise injection (short, temporally correlated steering/throttle perturbations with natural
recovery, as in CIL/TransFuser data collection) makes lateral offsets and heading errors
non-trivial. The *clean* expert action is what gets recorded; the perturbed one is executed.

Lane-offset excursions (``offset_rate`` > 0, off by default) widen the lateral-distance label's
range, which the short perturbations leave narrow (88 % of the main perception run's frames had
|offset| < 0.2 m, and its lateral head learned "about 0"): now and then the executed steering
tracks the route centre shifted sideways by a drawn offset, slewed in and out at ``offset_slew``
(so heading errors come with it), held for ``offset_hold`` seconds and clamped so the car's body
stays inside its lane (no off-lane events); it returns to the centre before junctions. The
recorded action is still the clean one, toward the centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from data_engine.affordances import LOOKAHEAD_DISTANCE
from data_engine.config_io import DictConfig
from data_engine.sim.oracle import STOP_SPEED
from data_engine.sim.planner import RoadOption, RouteError
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World


@dataclass(frozen=True)
class ExpertConfig(DictConfig):
    speed_factor: float = 0.9  # fraction of the lane speed limit
    max_speed: float = 12.0  # m/s
    lateral_accel: float = 2.0  # m/s^2 allowed in curves
    max_accel: float = 2.0
    comfort_decel: float = 3.5
    time_headway: float = 1.4
    min_gap: float = 3.0
    stop_margin: float = 1.0  # stop this far before a stop line
    stop_sign_wait: float = 1.0  # s standing still at a stop sign before going
    lookahead_time: float = 0.6  # pure-pursuit look-ahead = max(4, 2 + t * v)
    noise_rate: float = 0.08  # perturbations started per second (never within noise_junction_margin of a junction)
    noise_duration: tuple[float, float] = (0.3, 0.9)
    noise_steer: tuple[float, float] = (0.06, 0.2)  # at <= 5 m/s; scaled by 5 / v above (same lateral effect)
    noise_long: float = 0.3
    noise_junction_margin: float = 20.0
    # Steering-only perturbations started per second while on a junction connector (0: none, no draw). The rule
    # agent on predicted observations left its lane in turns, states the centred expert never shows the perception;
    # the longitudinal part stays clean so stop-line behaviour is unchanged.
    junction_noise_rate: float = 0.0
    # Late turn-in (0: none, no draw): the probability, per turning junction connector entered (command LEFT /
    # RIGHT), that the executed steering is held at 0 for a duration drawn from late_turn_hold, after which the
    # expert recovers. The rule agent on predicted observations entered turns straight and drifted 0.5-1.4 m wide
    # with a 0.2-0.4 rad heading error, where the lateral head (trained on an expert that turns on time) read
    # -0.2 m for +1.3 m (benchmarks/inloop_errors.py, 2026-12-25): states the data never showed it.
    late_turn_probability: float = 0.0
    late_turn_hold: tuple[float, float] = (0.4, 1.2)  # s of straight steering after entering the turn
    offset_rate: float = 0.0  # lane-offset excursions started per second (0: none)
    offset_junction_margin: float = 8.0  # m: none starts, and a running one ends, this close to a junction
    offset_range: tuple[float, float] = (0.3, 1.0)  # m, |target offset| drawn in it, then clamped to the lane
    offset_hold: tuple[float, float] = (2.0, 6.0)  # s at the offset before returning to the centre
    offset_slew: float = 0.4  # m/s: how fast the tracked offset moves toward its target
    offset_lane_margin: float = 0.1  # m kept between the car's side and its lane's edge
    # Reaction time at a light that turns green, drawn per wait (s; (0, 0): none, no draw). Without it every frame
    # of a car standing at a light is a red one, and the perception learned "standing at the line -> red" (49 %
    # of held-out green frames with the car still were called red), which then held the agents at green lights.
    green_start_delay: tuple[float, float] = (0.0, 0.0)
    pedestrian_caution: float = 4.5  # m from the route centre: walkers this close ahead are yielded to
    replan_min_length: float = 250.0
    replan: bool = True  # False: never replace the route (fixed evaluation routes) ...
    stop_at_route_end: bool = True  # ... and (with replan=False) brake to a stop at its end; False: drive on
    # Scenario mix: probability that a (re)planned route is forced through a stop-sign approach
    # or a signalised approach, so the rare categorical affordances get enough positives.
    via_stop_sign_probability: float = 0.5
    via_traffic_light_probability: float = 0.2

    def __post_init__(self) -> None:
        if not 0 < self.speed_factor <= 1.2:
            raise ValueError(f"ExpertConfig.speed_factor must be in (0, 1.2], got {self.speed_factor}")
        if self.noise_rate < 0:
            raise ValueError(f"ExpertConfig.noise_rate must be >= 0, got {self.noise_rate}")
        if self.junction_noise_rate < 0:
            raise ValueError(f"ExpertConfig.junction_noise_rate must be >= 0, got {self.junction_noise_rate}")
        lo, hi = self.noise_duration
        if not 0 < lo <= hi:
            raise ValueError(f"ExpertConfig.noise_duration must be (low, high) with 0 < low <= high, got {lo, hi}")
        if self.offset_rate < 0:
            raise ValueError(f"ExpertConfig.offset_rate must be >= 0, got {self.offset_rate}")
        if not 0.0 <= self.late_turn_probability <= 1.0:
            raise ValueError(f"ExpertConfig.late_turn_probability must be in [0, 1], got {self.late_turn_probability}")
        lo, hi = self.late_turn_hold
        if not 0 < lo <= hi <= 3.0:
            raise ValueError(f"ExpertConfig.late_turn_hold must be (low, high) with 0 < low <= high <= 3 s, got "
                             f"{self.late_turn_hold}")
        lo, hi = self.green_start_delay
        if not 0.0 <= lo <= hi <= 4.0:
            raise ValueError(f"ExpertConfig.green_start_delay must be 0 <= low <= high <= 4 s (the env's no-progress "
                             f"limit is 5 s), got {self.green_start_delay}")
        for name in ("offset_range", "offset_hold"):
            lo, hi = getattr(self, name)
            if not 0 <= lo <= hi:
                raise ValueError(f"ExpertConfig.{name} must be (low, high) with 0 <= low <= high, got {lo, hi}")
        if self.offset_slew <= 0:
            raise ValueError(f"ExpertConfig.offset_slew must be > 0 m/s, got {self.offset_slew}")


class ExpertDriver:
    def __init__(self, world: World, config: ExpertConfig | None = None) -> None:
        self.world = world
        self.config = config or ExpertConfig()
        self.reset(np.random.default_rng(0))

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._noise_left = 0.0
        self._noise = (0.0, 0.0)
        self._stopped_for = 0.0
        self._yellow: tuple[int, bool] | None = None  # (connector, go) latched at the first yellow seen
        self.replans = 0
        self.noise_events = 0
        self.junction_noise_events = 0
        self._late_turn_left = 0.0  # s of straight steering left (late turn-in)
        self._was_in_junction = False
        self.late_turns = 0
        self._offset = 0.0  # m, + left: the lateral offset the executed steering tracks now
        self._offset_target = 0.0
        self._offset_left = 0.0  # s the target is held
        self.offset_events = 0
        self._held_at_light: int | None = None  # connector of the light the car stands at (red)
        self._green_wait: float | None = None  # s of reaction time left once that light turned green
        self.green_waits = 0

    # ------------------------------------------------------------------ control
    def act(self, dt: float) -> tuple[EgoControl, EgoControl]:
        """(clean expert control, executed control with noise) for the next ``dt`` seconds."""
        self._maybe_replan()
        clean = EgoControl(self._steer(), self._longitudinal(dt))
        executed = self._perturb(clean, dt)
        if self.config.offset_rate > 0:
            self._update_offset(dt)
            if self._offset != 0.0:
                # Executed steering toward the shifted centre, the short perturbation on top of it.
                executed = EgoControl(executed.steer - clean.steer + self._steer(self._offset), executed.long).clipped()
        return clean, executed

    def _update_offset(self, dt: float) -> None:
        """Start, hold and end lane-offset excursions; slew the tracked offset toward its target."""
        cfg, world = self.config, self.world
        near_junction = (world.next_connector_distance(cfg.offset_junction_margin) is not None
                         or world.affordances().in_junction)
        if self._offset_left > 0.0:
            self._offset_left -= dt
            if self._offset_left <= 0.0 or near_junction:
                self._offset_left, self._offset_target = 0.0, 0.0
        elif self._offset == 0.0 and not near_junction and self.rng.random() < cfg.offset_rate * dt:
            sign = 1.0 if self.rng.random() < 0.5 else -1.0
            self._offset_target = sign * float(self.rng.uniform(*cfg.offset_range))
            self._offset_left = float(self.rng.uniform(*cfg.offset_hold))
            self.offset_events += 1
        lane = world.network.lanes[int(world.extended_route.lane[world.track_index])]
        fit = max(0.0, (lane.width - world.ego.cfg.width) / 2.0 - cfg.offset_lane_margin)
        target = max(-fit, min(fit, self._offset_target))
        step = cfg.offset_slew * dt
        self._offset += max(-step, min(step, target - self._offset))
        if abs(self._offset) < 1e-6:
            self._offset = 0.0

    @property
    def lane_offset(self) -> float:
        """The lateral offset (m, + left) the executed steering tracks now (0 outside excursions)."""
        return self._offset

    def _steer(self, offset: float = 0.0) -> float:
        world, cfg = self.world, self.config
        ego = world.ego
        route = world.route
        s_centre = world.route_frame().s
        lookahead = max(4.0, 2.0 + cfg.lookahead_time * ego.speed)
        # Pure pursuit from the rear axle toward the route point ``lookahead`` ahead.
        rear = ego.cfg.wheelbase / 2.0
        tx, ty, heading = route.point_at(min(s_centre + lookahead, route.length))
        if offset:  # the target point shifted to the left (+) or right (-) of the centre line
            tx, ty = tx - offset * math.sin(heading), ty + offset * math.cos(heading)
        rx, ry = ego.x - rear * math.cos(ego.yaw), ego.y - rear * math.sin(ego.yaw)
        dx, dy = tx - rx, ty - ry
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        dist2 = max(lx * lx + ly * ly, 1e-6)
        curvature = 2.0 * ly / dist2
        angle = math.atan(ego.cfg.wheelbase * curvature)
        return max(-1.0, min(1.0, angle / ego.cfg.max_steer))

    def _longitudinal(self, dt: float) -> float:
        world, cfg = self.world, self.config
        ego = world.ego
        aff = world.affordances()
        v = ego.speed
        v0 = world.desired_speed(speed_factor=cfg.speed_factor, max_speed=cfg.max_speed,
                                 lateral_accel=cfg.lateral_accel, comfort_decel=cfg.comfort_decel)
        D = LOOKAHEAD_DISTANCE
        obstacles: list[tuple[float, float]] = []  # (gap from the front bumper, obstacle speed)
        if aff.vehicle_distance < D:
            obstacles.append((aff.vehicle_distance, world.lead_vehicle_speed()))
        if aff.pedestrian_distance < D:
            obstacles.append((aff.pedestrian_distance, 0.0))
        wide = world.pedestrian_near_path(cfg.pedestrian_caution)
        if wide < D:  # walkers at the curb or stepping in: slow down and let them cross
            obstacles.append((wide, 0.0))
        stop_line = aff.traffic_light_distance - cfg.stop_margin
        if aff.red_light and aff.traffic_light_distance < D:
            connector = world.next_connector()
            if world.next_light_is_yellow():
                if self._yellow is None or self._yellow[0] != connector:
                    # Dilemma zone: decide once, at the first yellow, and stick to it.
                    go = v * v / (2.0 * cfg.comfort_decel) > aff.traffic_light_distance + 0.5
                    self._yellow = (connector, go)
            committed = self._yellow is not None and self._yellow == (connector, True)
            if not committed:
                obstacles.append((max(stop_line, 0.0), 0.0))
                if v < STOP_SPEED and cfg.green_start_delay[1] > 0:
                    self._held_at_light, self._green_wait = connector, None
        elif self._held_at_light is not None:
            # The light the car stood at turned green: stay a drawn reaction time, then go.
            if self._green_wait is None:
                self._green_wait = float(self.rng.uniform(*cfg.green_start_delay))
                self.green_waits += 1
            if self._green_wait > 0.0 and world.next_connector() == self._held_at_light:
                obstacles.append((0.0, 0.0))
                self._green_wait -= dt
            else:
                self._held_at_light = self._green_wait = None
        if aff.stop_sign and aff.stop_sign_distance < D:
            obstacles.append((max(aff.stop_sign_distance - cfg.stop_margin, 0.0), 0.0))
            self._stopped_for = 0.0
        elif aff.stop_sign_distance < 10.0 and self._stopped_for < cfg.stop_sign_wait and v < STOP_SPEED:
            # The stop is complete: wait a moment at the line before going.
            obstacles.append((0.0, 0.0))
            self._stopped_for += dt
        dist = world.oracle.junction_conflict_distance(world.oracle.junction_yield_distance())
        if dist is not None and dist > 0.5:
            obstacles.append((max(dist - cfg.stop_margin, 0.0), 0.0))
        if not cfg.replan and cfg.stop_at_route_end:
            # Fixed route: a virtual standing obstacle placed so the car's centre stops ~1 m before the end.
            half = ego.cfg.length / 2.0
            to_end = world.route.length - world.route_frame().s - half
            if to_end < D:
                obstacles.append((max(to_end + half + cfg.min_gap - 1.0, 0.0), 0.0))
        accel = cfg.max_accel * (1.0 - (v / v0) ** 4)
        for gap, speed in obstacles:
            s_star = cfg.min_gap + max(0.0, v * cfg.time_headway + v * (v - speed) / (
                2.0 * math.sqrt(cfg.max_accel * cfg.comfort_decel)))
            accel = min(accel, cfg.max_accel * (1.0 - (v / v0) ** 4 - (s_star / max(gap, 0.1)) ** 2))
            if gap < 0.5 and v < 0.5:
                accel = min(accel, -3.0)
        if accel >= 0:
            return min(1.0, (accel + ego.cfg.drag * v) / ego.cfg.max_accel)
        return max(-1.0, accel / ego.cfg.max_brake)

    def _perturb(self, clean: EgoControl, dt: float) -> EgoControl:
        cfg = self.config
        clean = self._late_turn(clean, dt)
        if self._noise_left <= 0.0 and cfg.noise_rate > 0 and self.rng.random() < cfg.noise_rate * dt:
            junction = self.world.next_connector_distance(cfg.noise_junction_margin)
            if junction is None and not self.world.affordances().in_junction:
                self._start_perturbation(longitudinal=True)
                self.noise_events += 1
        if (self._noise_left <= 0.0 and cfg.junction_noise_rate > 0 and self.world.affordances().in_junction
                and self.rng.random() < cfg.junction_noise_rate * dt):
            self._start_perturbation(longitudinal=False)
            self.junction_noise_events += 1
        if self._noise_left <= 0.0:
            return clean
        self._noise_left -= dt
        return EgoControl(clean.steer + self._noise[0], clean.long + self._noise[1]).clipped()

    def _late_turn(self, control: EgoControl, dt: float) -> EgoControl:
        """Hold the steering at 0 for a while after entering a turning connector (ExpertConfig.late_turn_*)."""
        cfg = self.config
        if cfg.late_turn_probability <= 0.0:
            return control
        aff = self.world.affordances()
        entered = aff.in_junction and not self._was_in_junction
        self._was_in_junction = aff.in_junction
        if entered and aff.command in (RoadOption.LEFT, RoadOption.RIGHT) and \
                self.rng.random() < cfg.late_turn_probability:
            self._late_turn_left = float(self.rng.uniform(*cfg.late_turn_hold))
            self.late_turns += 1
        if self._late_turn_left <= 0.0:
            return control
        self._late_turn_left -= dt
        return EgoControl(0.0, control.long)

    def _start_perturbation(self, longitudinal: bool) -> None:
        """Draw a perturbation's duration, steering (scaled by 5 / v) and, if ``longitudinal``, its long offset."""
        cfg = self.config
        self._noise_left = float(self.rng.uniform(*cfg.noise_duration))
        sign = 1.0 if self.rng.random() < 0.5 else -1.0
        scale = min(1.0, 5.0 / max(self.world.ego.speed, 1.0))
        steer = sign * scale * float(self.rng.uniform(*cfg.noise_steer))
        self._noise = (steer, float(self.rng.uniform(-cfg.noise_long, cfg.noise_long)) if longitudinal else 0.0)

    @property
    def perturbing(self) -> bool:
        return self._noise_left > 0.0

    def plan_route(self, start_lane: int | None = None, start_s: float = 0.0):
        """A route following the scenario mix, with explicit probability bands per town.

        One uniform draw ``u`` picks the scenario from fixed bands: ``[0, p_stop)`` a stop-sign
        approach, ``[p_stop, p_stop + p_light)`` a signalised approach, the rest a random route. A band
        whose feature the town lacks gives a random route; it does not shift the other band, so a town
        without stop signs (CARLA Town01/02) gets p_light (20 %) light routes, not p_stop + p_light.
        What happened is recorded for the episode metadata: ``last_scenario`` = ``{"scenario"
        (drawn: stop_sign / traffic_light / random), "route" (what was built), "fallback" (None or why
        the forced route could not be built), "u"}``, and since the last plan without ``start_lane``
        (an episode's first route) ``scenario_log`` (every plan) and ``scenario_fallbacks`` (count).
        """
        world, cfg = self.world, self.config
        net = world.network
        stop_lanes = sorted(net.stop_sign_lanes)
        light_lanes = sorted({ln.from_lane for ln in net.lanes if ln.is_connector and ln.tl_id is not None})
        if start_lane is None or not hasattr(self, "scenario_log"):  # an episode's first route
            self.scenario_log: list[dict] = []
            self.scenario_fallbacks = 0
        u = float(self.rng.random())
        p_stop, p_light = cfg.via_stop_sign_probability, cfg.via_traffic_light_probability
        scenario, via = "random", None
        if u < p_stop:
            if stop_lanes:
                scenario, via = "stop_sign", stop_lanes
        elif u < p_stop + p_light:
            if light_lanes:
                scenario, via = "traffic_light", light_lanes
        record = {"scenario": scenario, "route": "random", "fallback": None, "u": round(u, 6)}
        self.last_scenario = record
        self.scenario_log.append(record)
        if via is not None:
            try:
                route = world.planner.route_via(self.rng, via, cfg.replan_min_length, start_lane=start_lane,
                                                start_s=start_s)
                record["route"] = scenario
                return route
            except RouteError as exc:  # counted and recorded, then a random route as before
                record["fallback"] = f"RouteError: {exc}"
                self.scenario_fallbacks += 1
        if start_lane is None:
            return world.planner.random_route(self.rng, cfg.replan_min_length)
        return world.planner.random_route_from(start_lane, self.rng, cfg.replan_min_length, start_s=start_s)

    def _maybe_replan(self) -> None:
        if not self.config.replan:
            return
        world = self.world
        route = world.route
        if route.length - world.route_frame().s > 15.0:
            return
        lane = int(route.lanes[-1])
        pos = world.network.project_to_lane(lane, world.ego.x, world.ego.y)
        try:
            new_route = self.plan_route(start_lane=lane, start_s=max(pos.s - 2.0, 0.0))
        except RouteError:
            return
        world.set_route(new_route)
        self.replans += 1
