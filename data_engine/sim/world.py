"""The world: ego + background traffic + pedestrians + signals on a road network, at a fixed dt.

No wall clock anywhere: time is ``step * dt``; every random choice comes from one
``np.random.SeedSequence`` tree (route, traffic, signals, pedestrians), so the same seed
and config give bit-identical trajectories.
"""

from __future__ import annotations

import hashlib
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from data_engine.affordances import LOOKAHEAD_DISTANCE, Affordances
from data_engine.config_io import DictConfig
from data_engine.sim.events import STOP_SIGN_WINDOW, Event, EventDetector, EventKind, StepResult, StopLines
from data_engine.sim.geometry import box_corners
from data_engine.sim.oracle import (
    COMFORT_DECEL,
    PEDESTRIAN_CORRIDOR,
    STOP_SPEED,
    VEHICLE_CORRIDOR,
    ConstraintKind,
    Oracle,
    StoppingConstraint,
)
from data_engine.sim.pedestrians import CarPath, Pedestrians, plan_crossing
from data_engine.sim.planner import Route, RoutePlanner
from data_engine.sim.props import PropKind, PropsConfig, StaticProps, generate_props
from data_engine.sim.road_network import LaneKind, RoadNetwork, Signal
from data_engine.sim.signals import SignalController
from data_engine.sim.snapshot import Snapshot
from data_engine.sim.towns import load_town
from data_engine.sim.traffic import Traffic, TrafficConfig
from data_engine.sim.vehicle import EgoControl, EgoVehicle, EgoVehicleConfig

logger = logging.getLogger(__name__)

_NO_MARKS = np.zeros(0, dtype=np.int64)
PROGRESS_RATE_LIMIT = 1.25  # route progress gained per step <= this x the distance driven + PROGRESS_SLACK (at most)
PROGRESS_SLACK = 0.02  # m per step (the route bends under a car on the inside of a curve)
EGO_CLAIM_MARGIN = 2.0  # m beyond its comfortable braking distance the ego claims its next junction movement
DESTINATION_DISTANCE = 5.0  # m from the front bumper to the route's end: destination reached
ROUTE_CONTINUATION = 2.0 * LOOKAHEAD_DISTANCE  # m of lane graph followed past the route end (see extended_route)

# Re-exported: event records and the corridor widths used to live here.
__all__ = ["PEDESTRIAN_CORRIDOR", "VEHICLE_CORRIDOR", "Event", "EventKind", "Snapshot", "StepResult", "World",
           "WorldConfig"]


@dataclass(frozen=True)
class WorldConfig(DictConfig):
    """Everything that defines a world; saved as JSON next to every output."""

    town: str = "town03"
    dt: float = 0.05
    control_hz: float = 10.0
    map_seed: int = 0
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    ego: EgoVehicleConfig = field(default_factory=EgoVehicleConfig)
    props: PropsConfig = field(default_factory=PropsConfig)
    pedestrian_crossings_per_minute: float = 1.0  # triggered ahead of the ego
    ambient_pedestrians_per_minute: float = 3.0  # elsewhere near the ego
    max_pedestrians: int = 8
    route_min_length: float = 300.0
    # The ego within this of a junction entry claims its movement (farther when fast: its comfortable
    # braking distance + 2 m), so background cars are not granted conflicting movements then.
    ego_traffic_claim_distance: float = 6.0
    # m of route progress that reset the no-progress counter: with the env's 50-step limit a car must
    # average >= 0.5 m/s whenever nothing holds it (creeping at 0.1 m/s for ever is "no progress").
    no_progress_min_advance: float = 2.5
    # m: a stopping constraint suspends the no-progress counter only while the car stands within this of
    # where it must stand (pedestrians, junction yields; red lights and queues have their own windows below).
    # Farther back nothing holds it: SAC learnt to park 14-28 m before a stop sign until the time cap (red team
    # R1). The expert stands 3-4 m short (p95), CAL's rule agent 2-5 m. The reward's I_free uses the same
    # windows (World.hold_distance, passed as policy.reward.RewardInputs.hold_window).
    no_progress_hold_distance: float = 6.0
    # m: the window for a red light (None: no_progress_hold_distance): the whole affordance lookahead D, i.e. a
    # red light the observation shows holds the counter wherever the car waits for it. A red light turns green by
    # itself, and then the constraint goes and the counter runs again, so no window can hide a car that never
    # moves (a stop sign's could: red team R1); the leaderboard's "blocked" (90-180 s standing) never fires
    # during a red phase either. Each narrower window ended legal waits as no_progress: at 6 m 98 of SAC's 104
    # no_progress endings on noisy observations were waits 7.6-13.5 m short (benchmarks/no_progress_causes.py),
    # at 15 m 40 of the retrained SAC's 44 on ground truth were waits 15-24 m short. 6 m until 2026-12-24
    # (grids record None), 15 m on 2026-12-24, D since 2026-12-24 evening.
    no_progress_light_hold_distance: float | None = LOOKAHEAD_DISTANCE
    # m: the window behind a stopped or slow lead vehicle (a queue; None: no_progress_hold_distance). A lead
    # moves on by itself too; when it does the constraint goes and the counter runs again. 50 of the 140
    # no_progress endings of SAC on ground truth were waits a median 11 m behind a stopped lead. 15 m since
    # 2026-12-24 (6 m before).
    no_progress_queue_hold_distance: float | None = 15.0

    def __post_init__(self) -> None:
        if not 0.0 < self.dt <= 0.2:
            raise ValueError(f"WorldConfig.dt must be in (0, 0.2] s, got {self.dt}")
        ratio = 1.0 / (self.dt * self.control_hz)
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ValueError(f"WorldConfig.control_hz must divide 1/dt: dt={self.dt}, control_hz={self.control_hz}")
        for name in ("pedestrian_crossings_per_minute", "ambient_pedestrians_per_minute", "route_min_length"):
            if getattr(self, name) < 0:
                raise ValueError(f"WorldConfig.{name} must be >= 0, got {getattr(self, name)}")
        if not self.no_progress_min_advance > 0:
            raise ValueError(f"WorldConfig.no_progress_min_advance must be > 0 m, got {self.no_progress_min_advance}")
        if not self.no_progress_hold_distance >= 0:
            raise ValueError("WorldConfig.no_progress_hold_distance must be >= 0 m, "
                             f"got {self.no_progress_hold_distance}")
        for name in ("no_progress_light_hold_distance", "no_progress_queue_hold_distance"):
            value = getattr(self, name)
            if value is not None and not value >= 0:
                raise ValueError(f"WorldConfig.{name} must be >= 0 m or None, got {value}")
        if self.max_pedestrians < 0:
            raise ValueError(f"WorldConfig.max_pedestrians must be >= 0, got {self.max_pedestrians}")

    @property
    def control_interval(self) -> int:
        return round(1.0 / (self.dt * self.control_hz))


PATH_AHEAD = 40.0  # m of the ego's route walkers look at (beyond a 50 km/h stopping distance + margin)
EGO_SWEEP_TIME = 1.0  # s of the ego's route ahead marked for background traffic near junctions
EGO_SWEEP_STRIDE = 2  # route waypoints (1 m apart) between the points of the sweep
EGO_MARK_REACH = 1.35  # m beyond the ego's sides a waypoint counts as covered (half a 2.4 m truck + margin)
# A route waypoint whose heading is this far from the tracked waypoint's belongs to another pass of a route
# that doubles back on itself (see World._update_route_index), not to where the car is.
TRACK_PASS_ANGLE = math.radians(120.0)


class RouteFrame(NamedTuple):
    """The ego centre in the frame of the extended route (see ``World.extended_route``)."""

    s: float  # arc length of the projection (may exceed the route length: the continuation)
    lateral: float  # signed offset from the route centre line, + left
    heading: float  # route heading at the projection
    segment: int  # index of the route segment projected on
    distance: float  # Euclidean distance to the route polyline (> |lateral| only past its ends)


class World:
    """Ego + background traffic + pedestrians + signals; see DESIGN.md "The world".

    The world orchestrates: it advances the actors, keeps the ego's route bookkeeping (nearest
    waypoint, route frame, odometer, progress), and delegates event detection to
    :class:`~data_engine.sim.events.EventDetector` and every ground-truth query to
    :class:`~data_engine.sim.oracle.Oracle`. Queries are pure and cached per world state
    (:attr:`state_version` changes on every step, reset, new route or teleport).
    """

    def __init__(self, config: WorldConfig, network: RoadNetwork) -> None:
        self.config = config
        self.network = network
        self.dt = config.dt
        self.planner = RoutePlanner(network)
        self.signals = SignalController(network)
        self.traffic = Traffic(network, config.traffic, config.dt)
        self.traffic.bind_signals(self.signals.state, self.signals.time_to_red)
        self.ego = EgoVehicle(config.ego)
        self.pedestrians = Pedestrians(network, config.max_pedestrians)
        self.props: StaticProps = generate_props(network, config.props, config.map_seed)
        self.extra_static = StaticProps()  # placed by scenarios / tests (parked cars in lanes, ...)
        self.events = EventDetector(self)
        self.oracle = Oracle(self)
        self._prop_grid_dirty = True
        self._static_near_key: tuple[float, float] | None = None
        self.route: Route | None = None
        self._track: Route | None = None  # the route plus its continuation
        self._frame_cache: RouteFrame | None = None
        self._version = 0
        self._track_progress = False  # switched on by the first read of no_progress_steps
        self.step_count = 0
        self.time = 0.0

    @classmethod
    def from_config(cls, config: WorldConfig) -> World:
        return cls(config, load_town(config.town))

    # ------------------------------------------------------------------ setup
    def all_static(self) -> StaticProps:
        """Generated props followed by the ones placed by scenarios (parked cars), merged."""
        if self._prop_grid_dirty:
            merged = StaticProps(signal_heads=dict(self.props.signal_heads))  # generated props come first
            for source in (self.props, self.extra_static):
                merged.extend(list(zip(source.kind, source.x, source.y, source.yaw, source.length, source.width,
                                       source.height, source.color, strict=True)))
            self._static = merged
            radius = np.hypot(merged.length, merged.width) / 2.0
            self._static_radius = radius
            self._prop_grid_dirty = False
        return self._static

    @property
    def stop_lines(self) -> StopLines:
        """Every stop line (lights and stop signs) of the network: position, direction, half width."""
        return self.events.lines

    def static_near_ego(self) -> tuple[np.ndarray, np.ndarray]:
        """(indices of static props within ~60 m of the ego, every prop's bounding radius).

        The index set is refreshed after 40 m driven (or when props change).
        """
        ego = self.ego
        key = self._static_near_key
        if key is None or abs(key[0] - ego.x) + abs(key[1] - ego.y) > 40.0 or self._prop_grid_dirty:
            static = self.all_static()
            d2 = (static.x - ego.x) ** 2 + (static.y - ego.y) ** 2
            self._static_near = np.nonzero(d2 < (60.0 + self._static_radius) ** 2)[0]
            self._static_near_key = (ego.x, ego.y)
        return self._static_near, self._static_radius

    def add_parked_vehicle(self, x: float, y: float, yaw: float, length: float = 4.6, width: float = 1.85,
                           height: float = 1.5) -> int:
        """Place a parked car (static obstacle), also blocking background traffic."""
        k = self.extra_static.append(PropKind.PARKED_CAR, x, y, yaw, length, width, height, 3)
        self._prop_grid_dirty = True
        self._static_near_key = None
        self.all_static()
        self._refresh_static_marks()
        self._version += 1
        return k

    def _refresh_static_marks(self) -> None:
        marks = []
        base = self.traffic.n + 1 + self.config.max_pedestrians
        es = self.extra_static
        for k in range(len(es)):
            if es.kind[k] != PropKind.PARKED_CAR:
                continue
            pts = box_corners(es.x[k], es.y[k], es.yaw[k], es.length[k], es.width[k])[0]
            gids = np.unique(np.concatenate([self.network.nearby_waypoints(px, py, 1.6) for px, py in
                                             [*pts.tolist(), [es.x[k], es.y[k]]]]))
            if len(gids):
                marks.append((base + k, gids))
        self.traffic.set_static_obstacles(marks)

    def invalidate(self) -> None:
        """Drop cached query results after changing state by hand (e.g. ``signals.set_phase`` in a test)."""
        self._version += 1
        self._frame_cache = None

    @property
    def state_version(self) -> int:
        """Changes whenever the state the oracle reads changes (cache key of every query)."""
        return self._version

    # ------------------------------------------------------------------ reset
    def reset(self, seed: int, route: Route | None = None) -> StepResult:
        seeds = np.random.SeedSequence(seed).spawn(4)
        self.rng_route, self.rng_traffic, rng_signals, self.rng_peds = (np.random.default_rng(s) for s in seeds)
        self.signals.reset(rng_signals)
        self.step_count = 0
        self.time = 0.0
        self.route = route if route is not None else self.planner.random_route(self.rng_route,
                                                                               self.config.route_min_length)
        self._track = self.planner.extend_route(self.route, ROUTE_CONTINUATION)
        x, y = self.route.xy[0]
        yaw = float(self.route.heading[0])
        self.ego.reset(x, y, yaw, 0.0)
        self.pedestrians.reset()
        self.traffic.ego_state = (x, y, yaw, 0.0)
        self.traffic.reset(self.rng_traffic, (x, y))
        self._refresh_static_marks()
        self._static_near_key = None
        self._route_index = 0
        self._frame_cache = None
        self._odometer = 0.0
        self._last_stop_odometer = -1e9
        self.events.reset()
        self._destination_done = False
        self._version += 1
        self._update_route_index()
        self._reset_progress()
        return StepResult(0, 0.0, (), self.route_index, self.route_progress, self.route.length, False, False, 0.0)

    def place_ego(self, route_s: float, lateral: float = 0.0, heading_offset: float = 0.0, speed: float = 0.0) -> None:
        """Put the ego at route arc length ``route_s`` (centre), offset left by ``lateral`` metres.

        ``route_s`` beyond the route's end places the ego on the route's continuation.
        """
        route = self._track
        x, y, heading = route.point_at(route_s)
        x, y = x - math.sin(heading) * lateral, y + math.cos(heading) * lateral
        self.ego.reset(x, y, heading + heading_offset, speed)
        self._route_index = min(route.index_at(route_s), len(route.xy) - 2)
        self._frame_cache = None
        self._update_route_index()
        self.events.teleported()
        self._version += 1
        self._reset_progress()

    def set_route(self, route: Route) -> None:
        """Replace the ego's route (expert replanning, fixed evaluation routes).

        The destination flag and the no-progress bookkeeping restart on the new route, so every
        route reached fires its own ``destination_reached``.
        """
        self.route = route
        self._track = self.planner.extend_route(route, ROUTE_CONTINUATION)
        self._destination_done = False
        self._route_index = 0
        self._frame_cache = None
        self._update_route_index(window=len(self._track.xy))
        self.events.route_changed()
        self._version += 1
        self._reset_progress()

    def _reset_progress(self) -> None:
        """Progress restarts at the ego's projection on the (new) route: a position, not driving."""
        self._progress = min(max(self.route_frame().s, 0.0), self.route.length)
        self._progress_anchor = self._progress
        self._no_progress = 0

    # ------------------------------------------------------------------ step
    def step(self, control: EgoControl) -> StepResult:
        ego = self.ego
        prev_speed = ego.speed
        self._version += 1
        distance = ego.step(control, self.dt)
        self._odometer += distance
        self.step_count += 1
        self.time = self.step_count * self.dt
        self.signals.step(self.time)
        self._maybe_spawn_pedestrians()
        self.pedestrians.step(self.dt, blocker=(ego.x, ego.y, ego.yaw, ego.cfg.length, ego.cfg.width),
                              path=self._path_ahead())
        self._frame_cache = None
        # Where the car is: the nearest waypoint within -3..+25 (a local search: SUMO connector shapes
        # can kink back, which a tighter window gets stuck on). What it earned: _advance_progress.
        self._update_route_index()
        self._advance_progress(distance)
        deciding = self.traffic.decides_this_step
        if deciding:  # occupancy marks are only read on traffic decision steps
            ego_marks, claim = self._ego_marks()
            self.traffic.ego_claim = claim
            ped_marks = self.pedestrians.occupancy_marks(self.traffic.n + 1)
        else:
            ego_marks, ped_marks = _NO_MARKS, []
        self.traffic.ego_state = (ego.x, ego.y, ego.yaw, ego.speed)
        self.traffic.step(self.rng_traffic, ped_marks, ego_marks, ego.speed)
        if ego.speed < STOP_SPEED:
            self._last_stop_odometer = self._odometer
        events: list[Event] = []
        detector = self.events
        detector.collisions(events, prev_speed)
        if deciding:
            # Background contacts are a diagnostic (must stay 0); they last several steps, 10 Hz sees them.
            detector.background_collisions()
        detector.stop_lines(events)
        detector.surface(events)
        if not self._destination_done and self._at_destination():
            self._destination_done = True
            events.append(Event(EventKind.DESTINATION, self.step_count))
        if self._track_progress and self.step_count % self.config.control_interval == 0:
            self._count_progress()
        return StepResult(self.step_count, self.time, tuple(events), self.route_index, self.route_progress,
                          self.route.length, detector.off_road, detector.off_lane, distance)

    def _at_destination(self) -> bool:
        """The front bumper is within DESTINATION_DISTANCE of the route's end, along the route and as the
        crow flies (a route ending at a stop line is done standing at its red light, front ~4 m short)."""
        front_progress = self._progress + self.ego.cfg.length / 2.0
        if front_progress < self.route.length - DESTINATION_DISTANCE:
            return False
        fx, fy = self.ego.front
        end = self.route.xy[-1]
        return math.hypot(fx - end[0], fy - end[1]) < DESTINATION_DISTANCE

    def _advance_progress(self, distance: float) -> None:
        s = min(self.route_frame().s, self.route.length)
        if s > self._progress:
            # The slack is for the route bending under a moving car; a car standing still earns none (it used to
            # creep its progress up at 0.4 m/s while standing, which read as moving: red team 2026-12-25).
            self._progress = min(s, self._progress + PROGRESS_RATE_LIMIT * distance + min(PROGRESS_SLACK, distance))

    def _count_progress(self) -> None:
        """No-progress bookkeeping, once per control step (the oracle is only asked when the car stalls)."""
        progress = self.route_progress
        if progress >= self._progress_anchor + self.config.no_progress_min_advance:
            self._progress_anchor = progress
            self._no_progress = 0
        else:
            constraint = self.stopping_constraint()
            if constraint is None or constraint.distance > self.hold_distance(constraint.kind):
                self._no_progress += 1

    def hold_distance(self, kind: str) -> float:
        """How far before a constraint of this kind a stalled car still counts as held by it (m).

        ``no_progress_light_hold_distance`` for a red light, ``no_progress_queue_hold_distance`` behind a lead
        vehicle (each ``no_progress_hold_distance`` when None), for a stop sign at least the window in which
        its stop counts (events.STOP_SIGN_WINDOW, 10 m: a car creeping up to a stop sign 7-10 m out, where the
        world accepts its stop, is approaching it, not stalling; SAC crept in from 10 m and stood ~7.9 m out,
        the counter had run since 10 m, so the episode ended 0-5 s after a stop the world counted), else
        ``no_progress_hold_distance``. The no-progress counter and the reward's I_free both use it.
        """
        cfg = self.config
        hold = cfg.no_progress_hold_distance
        if kind == ConstraintKind.RED_LIGHT:
            return hold if cfg.no_progress_light_hold_distance is None else cfg.no_progress_light_hold_distance
        if kind == ConstraintKind.VEHICLE:
            return hold if cfg.no_progress_queue_hold_distance is None else cfg.no_progress_queue_hold_distance
        return max(hold, STOP_SIGN_WINDOW) if kind == ConstraintKind.STOP_SIGN else hold

    # ------------------------------------------------------------------ ego bookkeeping
    @property
    def odometer(self) -> float:
        """Metres driven by the ego since the last reset."""
        return self._odometer

    @property
    def last_stop_odometer(self) -> float:
        """Odometer reading when the ego last stood still (speed < ``oracle.STOP_SPEED`` = 0.1 m/s); -1e9 if never."""
        return self._last_stop_odometer

    @property
    def extended_route(self) -> Route:
        """The current route followed by its continuation on the lane graph for ``ROUTE_CONTINUATION`` m.

        The continuation (:meth:`RoutePlanner.continuation_lanes`: the only successor, at junctions
        the straightest movement) is where a car that drives on past the route's end goes: the
        affordances (lights, stop signs, vehicles, walkers, lane offsets), the stop-line events and the
        surface checks look along it, so none of them depends on where the current route ends.
        Its first ``len(route.xy)`` waypoints are exactly the route's.
        """
        return self._track

    @property
    def track_index(self) -> int:
        """Index of the extended-route waypoint nearest the ego (may lie past the route's end)."""
        return self._route_index

    @property
    def route_index(self) -> int:
        """Index of the route waypoint nearest the ego (the last one once past the route's end)."""
        return min(self._route_index, len(self.route.xy) - 1)

    @property
    def route_progress(self) -> float:
        """Metres along the current route that the ego actually drove, in [0, route.length].

        Follows the ego centre's projection on the route, but never decreases and gains at most
        ``PROGRESS_RATE_LIMIT x distance driven + min(PROGRESS_SLACK, distance driven)`` per step (a car that cuts a
        corner or rejoins the route further on earns only what it drove). Starts at the projection
        on ``reset`` / ``set_route`` / ``place_ego``. Where the car *is* on the route:
        ``route_frame().s``.
        """
        return self._progress

    @property
    def route_completion(self) -> float:
        """``route_progress / route.length`` clipped to [0, 1]; 1.0 once the destination is reached."""
        if self._destination_done:
            return 1.0
        length = self.route.length
        return min(max(self.route_progress / length, 0.0), 1.0) if length > 0 else 1.0

    @property
    def no_progress_steps(self) -> int:
        """Control steps (10 Hz) since route progress last advanced by >= ``no_progress_min_advance``.

        ``WorldConfig.no_progress_min_advance`` defaults to 2.5 m: with the env's limit of 50 steps
        a car that nothing holds must average 0.5 m/s, so creeping (0.1-0.4 m/s) ends the episode
        like standing does. Not counted while :meth:`stopping_constraint` holds the car (red light, stop sign,
        pedestrian, a queue, a junction yield) *and* the car stands within :meth:`hold_distance` of where it
        must stand (6 m; D = 30 m at red lights, 15 m behind a lead vehicle; a stop sign's 10 m stop window): parking
        farther back counts; reset by ``reset``, ``set_route`` and ``place_ego``.

        Counting needs the oracle at every stalled control step, so a world only counts once this
        property has been read (it then counts for the rest of its life): users that never ask
        (data generation, the speed benchmark) pay nothing. Read it once right after ``reset``.
        """
        if not self._track_progress:
            self._track_progress = True
            self._progress_anchor = self._progress
            self._no_progress = 0
        return self._no_progress

    @property
    def destination_reached(self) -> bool:
        """Whether ``destination_reached`` fired on the current route."""
        return self._destination_done

    @property
    def bg_collision_count(self) -> int:
        """Contacts between background vehicles so far (a diagnostic; must stay 0)."""
        return self.events.bg_collision_count

    @property
    def off_road(self) -> bool:
        return self.events.off_road

    @property
    def off_lane(self) -> bool:
        return self.events.off_lane

    def _ego_marks(self) -> tuple[np.ndarray, int]:
        """Waypoints the ego body covers (for background traffic) and the connector it claims."""
        ego = self.ego
        net = self.network
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        half = ego.cfg.length / 2.0
        # One hash lookup around the centre, then keep the waypoints a background car's centre line could not
        # pass without touching the body: within EGO_MARK_REACH of its sides (half the width of a wide
        # background car). 1.8 m from the axis missed a lane the ego straddled mid lane change (its axis
        # 2.2 m from the lane's centre line, its body well into it): a car coming off junction 576 drove into
        # its side unseen (red team R6, town03 seed 3).
        reach = ego.cfg.width / 2.0 + EGO_MARK_REACH
        gids = net.nearby_waypoints(ego.x, ego.y, min(half + reach, 4.0))
        rel = net.wp_xy[gids] - (ego.x, ego.y)
        along = np.clip(rel[:, 0] * c + rel[:, 1] * s, -half, half)
        off = rel - along[:, None] * (c, s)
        marks = gids[(off * off).sum(axis=1) <= reach * reach]
        # Only lanes roughly aligned with the ego, or crossing it inside junctions.
        claim = -1
        route = self._track
        if route is not None:
            idx = self._route_index
            marks = self._swept_marks(marks, route, idx, half, reach)
            lane_now = int(route.lane[idx])
            if net.lanes[lane_now].is_connector:
                claim = lane_now
            else:
                # Within the claim distance, or once the ego can no longer stop comfortably before the
                # entry (it is committed: a background car granted the crossing movement then would
                # meet it inside the junction).
                reach = max(self.config.ego_traffic_claim_distance,
                            ego.speed ** 2 / (2.0 * COMFORT_DECEL) + EGO_CLAIM_MARGIN)
                s_front = self.route_frame().s + half
                ahead = route.lane[idx: route.index_at(s_front + reach) + 1]
                conns = [int(ln) for ln in ahead if net.lanes[int(ln)].is_connector]
                if conns and ego.speed > 0.5:
                    claim = conns[0]
                    entry = next((e for ln, e in zip(route.lanes, route.lane_entry_s, strict=True)
                                  if ln == claim and e >= s_front - 1.0), s_front)
                    gap = entry - s_front
                    if gap > self.config.ego_traffic_claim_distance and self._will_stop_at(claim, gap):
                        # It is going to stop at a red light, a yellow it can stop for or a stop sign:
                        # the far claim would only hold up cross traffic (the near one stays as before).
                        claim = -1
        return marks, claim

    def _swept_marks(self, marks: np.ndarray, route: Route, idx: int, half: float, reach: float) -> np.ndarray:
        """Inside and near junctions, also the waypoints of the ego's next EGO_SWEEP_TIME s along its route.

        Background cars see the ego's marks on their own path only; a car crossing the junction saw an ego
        that did not yield only once its body was on that path, ~0.3 s before they met (red team R4, rule
        agent, town03 seed 3: :1820_2_0 vs the ego on :1820_7_0 at 13 m/s relative). Like CARLA's traffic
        manager they now brake for where the ego is about to be. An ego stopping before the junction sweeps
        little (its speed falls), so a yielding ego holds up nobody.
        """
        ego = self.ego
        sweep = ego.speed * EGO_SWEEP_TIME
        if sweep < 1.0:
            return marks
        net = self.network
        s_front = self.route_frame().s + half
        lo, hi = route.index_at(s_front), route.index_at(s_front + sweep) + 1
        if not any(net.lanes[int(ln)].is_connector for ln in route.lane[lo:hi]):
            return marks
        extra = [marks]
        for k in range(lo, hi, EGO_SWEEP_STRIDE):
            x, y = route.xy[k]
            gids = net.nearby_waypoints(float(x), float(y), reach)
            extra.append(gids[((net.wp_xy[gids] - (x, y)) ** 2).sum(axis=1) <= reach * reach])
        return np.concatenate(extra)

    def _path_ahead(self) -> CarPath | None:
        """The ego's route from 5 waypoints behind its tracked waypoint to PATH_AHEAD m ahead, for walkers
        deciding whether to step into its path (the observation's corridor follows the route, not the axis).
        Distances ahead count from the front, estimated from the tracked waypoint (one step old here)."""
        route = self._track
        if route is None or not self.pedestrians.active:
            return None
        i = self._route_index
        lo = max(i - 5, 0)
        hi = min(route.index_at(float(route.s[i]) + PATH_AHEAD) + 1, len(route.xy))
        front_s = float(route.s[i]) + self.ego.cfg.length / 2.0
        return CarPath(route.xy[lo:hi], route.heading[lo:hi], route.s[lo:hi] - front_s)

    def _will_stop_at(self, connector: int, gap: float) -> bool:
        """Whether the ego, ``gap`` m before ``connector``, is to stop there: a red light, a yellow
        it can still stop for comfortably, or a stop sign."""
        state = int(self.signals.state[connector])
        can_stop = self.ego.speed ** 2 / (2.0 * COMFORT_DECEL) <= gap + 0.5
        return self.network.lanes[connector].stop_sign or state == Signal.RED or (state == Signal.YELLOW and can_stop)

    def _update_route_index(self, window: int = 25) -> None:
        """Track the nearest route waypoint in ``-3 .. +window`` of the current one, on the same pass.

        Waypoints whose heading turns more than ``TRACK_PASS_ANGLE`` from the tracked waypoint's are
        skipped: they belong to a stretch where the route doubles back. Town03's net does that at the
        split node 38.12: ``:1469_1_1`` south-west, then 7.7 m *north* on ``-38_1`` + ``:38.12_0_1``,
        then south again on ``-12_1`` + ``:1469_6_1``, the passes within a metre of each other. The
        plain nearest waypoint snapped a car 0.4-1.0 m right of ``:1469_1_1`` onto the northbound pass
        (relative angle 163 deg, its connector driven "the wrong way": a false off-lane, town03_00).
        The filter reads the route alone (not the car's yaw), and the tracked waypoint itself is always
        a candidate, so a car driving the route the wrong way is still tracked where it is.
        """
        route = self._track
        i = self._route_index
        lo = max(i - 3, 0)
        hi = min(i + window, len(route.xy))
        d2 = ((route.xy[lo:hi] - (self.ego.x, self.ego.y)) ** 2).sum(axis=1)
        k = int(np.argmin(d2))
        # The nearest waypoint is almost always on the same pass, and then it is also the nearest of that
        # pass (same index, ties included): the per-waypoint heading filter runs only when it is not.
        turn_k = abs((float(route.heading[lo + k]) - float(route.heading[i]) + math.pi) % (2.0 * math.pi) - math.pi)
        if turn_k > TRACK_PASS_ANGLE:
            turn = np.abs(np.remainder(route.heading[lo:hi] - route.heading[i] + math.pi, 2.0 * math.pi) - math.pi)
            k = int(np.argmin(np.where(turn > TRACK_PASS_ANGLE, np.inf, d2)))
        self._route_index = lo + k
        self._frame_cache = None

    def route_frame(self) -> RouteFrame:
        """The ego centre in the extended route's frame (s, lateral + left, heading, segment, distance)."""
        if self._frame_cache is not None:
            return self._frame_cache
        self._frame_cache = self._compute_route_frame()
        return self._frame_cache

    _route_frame = route_frame

    def _compute_route_frame(self) -> RouteFrame:
        route = self._track
        i = self._route_index
        x, y = self.ego.x, self.ego.y
        best = None
        n = len(route.xy)
        for k in (i - 1, i):  # two segments around the nearest waypoint; plain floats beat numpy here
            if k < 0 or k + 1 >= n:
                continue
            ax, ay = route.xy[k].tolist()
            bx, by = route.xy[k + 1].tolist()
            abx, aby = bx - ax, by - ay
            ab2 = max(abx * abx + aby * aby, 1e-12)
            t = min(max(((x - ax) * abx + (y - ay) * aby) / ab2, 0.0), 1.0)
            px, py = ax + abx * t, ay + aby * t
            dist = math.hypot(x - px, y - py)
            if best is None or dist < best[0]:
                heading = math.atan2(aby, abx)
                lateral = -math.sin(heading) * (x - px) + math.cos(heading) * (y - py)
                best = (dist, float(route.s[k]) + t * math.sqrt(ab2), lateral, heading, k)
        if best is None:
            return RouteFrame(float(route.s[-1]), 0.0, float(route.heading[-1]), n - 1, 0.0)
        return RouteFrame(best[1], best[2], best[3], best[4], best[0])

    # ------------------------------------------------------------------ pedestrians
    def _maybe_spawn_pedestrians(self) -> None:
        cfg = self.config
        p_ego = cfg.pedestrian_crossings_per_minute * self.dt / 60.0
        p_amb = cfg.ambient_pedestrians_per_minute * self.dt / 60.0
        u = self.rng_peds.random(2)
        if u[0] < p_ego:
            ahead = float(self.rng_peds.uniform(18.0, 45.0))
            self.spawn_crossing_ahead(ahead, from_right=bool(self.rng_peds.random() < 0.5),
                                      speed=float(self.rng_peds.uniform(1.0, 1.6)),
                                      wait=float(self.rng_peds.uniform(0.0, 2.0)), ego_triggered=True)
        if u[1] < p_amb:
            # Somewhere on a random driving lane within ~120 m of the ego.
            net = self.network
            angle = float(self.rng_peds.uniform(-math.pi, math.pi))
            dist = float(self.rng_peds.uniform(30.0, 120.0))
            px, py = self.ego.x + dist * math.cos(angle), self.ego.y + dist * math.sin(angle)
            loc = net.locate(px, py, radius=4.0, kinds=(LaneKind.DRIVING,))
            if loc is not None and loc.distance < 1.0:
                crossing = plan_crossing(net, *net.lane_point(loc.lane, loc.s)[:2], loc.heading,
                                         bool(self.rng_peds.random() < 0.5))
                if crossing is not None and self._clear_of_traffic(crossing[0], crossing[1], 20.0):
                    self.pedestrians.spawn(crossing[0], crossing[1], crossing[2],
                                           float(self.rng_peds.uniform(1.0, 1.6)), crossing[3], wait=0.0)

    def _clear_of_traffic(self, x: float, y: float, radius: float) -> bool:
        tr = self.traffic
        if tr.n == 0:
            return True
        return bool(np.all(np.hypot(tr.x - x, tr.y - y) > radius))

    def spawn_crossing_ahead(self, distance_ahead: float, from_right: bool = True, speed: float = 1.3,
                             wait: float = 0.0, ego_triggered: bool = True) -> bool:
        """Start a pedestrian crossing the ego's route ``distance_ahead`` metres ahead of the ego front."""
        route = self.route
        s_target = self.route_frame().s + self.ego.cfg.length / 2.0 + distance_ahead
        if s_target >= route.length:
            return False
        if self.network.lanes[int(route.lane[route.index_at(s_target)])].is_connector:
            return False
        x, y, heading = route.point_at(s_target)
        crossing = plan_crossing(self.network, x, y, heading, from_right)
        if crossing is None:
            return False
        return self.pedestrians.spawn(crossing[0], crossing[1], crossing[2], speed, crossing[3], wait,
                                      ego_triggered) is not None

    # ------------------------------------------------------------------ oracle queries (pure, cached per state)
    def affordances(self) -> Affordances:
        """Ground-truth affordances of the current state (physical units, DESIGN.md table)."""
        return self.oracle.affordances()

    def lead_vehicle_speed(self) -> float:
        """m/s of the lead vehicle inside the path corridor within D; 0.0 if none (or a parked car)."""
        return self.oracle.lead_vehicle_speed()

    def stopping_constraint(self) -> StoppingConstraint | None:
        """The nearest active reason to stand within D (see :meth:`Oracle.stopping_constraint`)."""
        return self.oracle.stopping_constraint()

    def desired_speed(self, **overrides: float) -> float:
        """Free-road target speed in m/s (see :meth:`Oracle.desired_speed`; keyword overrides for the expert)."""
        return self.oracle.desired_speed(**overrides)

    def next_connector(self, max_distance: float = LOOKAHEAD_DISTANCE) -> int | None:
        """The next junction connector on the route within ``max_distance`` of the ego front."""
        return self.oracle.next_connector(max_distance)

    def next_connector_distance(self, max_distance: float = LOOKAHEAD_DISTANCE) -> float | None:
        """Distance from the ego front to the entry of the next junction connector (None beyond)."""
        return self.oracle.next_connector_distance(max_distance)

    def next_light_is_yellow(self) -> bool:
        return self.oracle.next_light_is_yellow()

    def pedestrian_near_path(self, corridor: float, max_distance: float = LOOKAHEAD_DISTANCE) -> float:
        """Along-route distance to the nearest pedestrian within ``corridor`` m of the route (inf if none)."""
        return self.oracle.pedestrian_near_path(corridor, max_distance)

    def junction_conflict_ahead(self, max_distance: float) -> bool:
        """A background vehicle holds a movement that crosses or merges with the ego's next one."""
        return self.oracle.junction_conflict_ahead(max_distance)

    # ------------------------------------------------------------------ views
    def snapshot(self) -> Snapshot:
        ego = self.ego
        tr = self.traffic
        vehicles = np.stack([tr.x, tr.y, tr.yaw, tr.speed, tr.length, tr.width, tr.height,
                             tr.color.astype(np.float64)], axis=1) if tr.n else np.zeros((0, 8))
        peds = np.array([[p.x, p.y, p.heading, p.speed if p.walking else 0.0] for p in self.pedestrians.active]) \
            if self.pedestrians.active else np.zeros((0, 4))
        ego_arr = np.array([ego.x, ego.y, ego.yaw, ego.speed, ego.cfg.length, ego.cfg.width, ego.cfg.height])
        return Snapshot(self.step_count, self.time, ego_arr, vehicles, peds, self.signals.light_states())

    def state_hash(self) -> str:
        """Hash of all actor poses and signal phases (determinism checks)."""
        snap = self.snapshot()
        h = hashlib.sha256()
        for arr in (snap.ego, snap.vehicles, snap.pedestrians, self.signals.phase.astype(np.int64)):
            h.update(np.ascontiguousarray(arr).tobytes())
        return h.hexdigest()

    def render_topdown(self, path: str | Path, **kwargs: Any) -> Path:
        """Top-down PNG of the current state (see :func:`data_engine.sim.render.render_topdown`)."""
        from data_engine.sim.render import render_topdown  # matplotlib only when asked for

        return render_topdown(Path(path), self.network, self.all_static(), self.snapshot(), self.route, **kwargs)
