"""The world: ego + background traffic + pedestrians + signals on a road network, at a fixed dt.

No wall clock anywhere: time is ``step * dt``; every random choice comes from one
``np.random.SeedSequence`` tree (route, traffic, signals, pedestrians), so the same seed
and config give bit-identical trajectories.
"""

from __future__ import annotations

import hashlib
import itertools
import logging
import math
from dataclasses import asdict, dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any

import numpy as np

from data_engine.affordances import LOOKAHEAD_DISTANCE, Affordances, braking_distance
from data_engine.sim.geometry import box_corners, oriented_boxes_overlap, point_in_polygon, wrap_angle
from data_engine.sim.pedestrians import PEDESTRIAN_RADIUS, Pedestrians, plan_crossing
from data_engine.sim.planner import RoadOption, Route, RoutePlanner
from data_engine.sim.props import PropKind, PropsConfig, StaticProps, generate_props
from data_engine.sim.road_network import LaneKind, RoadNetwork, Signal
from data_engine.sim.signals import SignalController
from data_engine.sim.towns import load_town
from data_engine.sim.traffic import Traffic, TrafficConfig
from data_engine.sim.vehicle import EgoControl, EgoVehicle, EgoVehicleConfig

logger = logging.getLogger(__name__)

_NO_MARKS = np.zeros(0, dtype=np.int64)
VEHICLE_CORRIDOR = 1.5  # half-width of the path corridor for vehicles (m from the route centre)
PEDESTRIAN_CORRIDOR = 1.8  # half-width for pedestrians (ego half-width + margin)


class EventKind(StrEnum):
    COLLISION_VEHICLE = "collision_vehicle"
    COLLISION_PEDESTRIAN = "collision_pedestrian"
    COLLISION_OTHER = "collision_other"
    RED_LIGHT = "red_light_violation"
    STOP_SIGN = "stop_sign_violation"
    OFF_ROAD = "off_road"
    OFF_LANE = "off_lane"
    DESTINATION = "destination_reached"


@dataclass(frozen=True)
class Event:
    kind: EventKind
    step: int
    impact_speed: float = 0.0  # m/s relative speed at first contact (collisions)
    other: str = ""  # what was hit / which light or sign

    def as_dict(self) -> dict:
        return {"kind": str(self.kind), "step": self.step, "impact_speed": self.impact_speed, "other": self.other}


@dataclass(frozen=True)
class StepResult:
    step: int
    time: float
    events: tuple[Event, ...]
    route_index: int  # nearest route waypoint (progress)
    route_progress: float  # metres along the route
    route_length: float
    off_road: bool
    off_lane: bool
    distance: float  # metres driven this step


@dataclass(frozen=True)
class WorldConfig:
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
    ego_traffic_claim_distance: float = 6.0  # ego within this of a junction entry claims its movement

    def __post_init__(self) -> None:
        if not 0.0 < self.dt <= 0.2:
            raise ValueError(f"WorldConfig.dt must be in (0, 0.2] s, got {self.dt}")
        ratio = 1.0 / (self.dt * self.control_hz)
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ValueError(f"WorldConfig.control_hz must divide 1/dt: dt={self.dt}, control_hz={self.control_hz}")
        for name in ("pedestrian_crossings_per_minute", "ambient_pedestrians_per_minute", "route_min_length"):
            if getattr(self, name) < 0:
                raise ValueError(f"WorldConfig.{name} must be >= 0, got {getattr(self, name)}")
        if self.max_pedestrians < 0:
            raise ValueError(f"WorldConfig.max_pedestrians must be >= 0, got {self.max_pedestrians}")

    @property
    def control_interval(self) -> int:
        return round(1.0 / (self.dt * self.control_hz))

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> WorldConfig:
        data = dict(data)
        for key, sub in (("traffic", TrafficConfig), ("ego", EgoVehicleConfig), ("props", PropsConfig)):
            if isinstance(data.get(key), dict):
                values = {k: tuple(v) if isinstance(v, list) else v for k, v in data[key].items()}
                data[key] = sub(**values)
        return cls(**data)


@dataclass(frozen=True)
class Snapshot:
    """All actor poses at one step (what a renderer needs)."""

    step: int
    time: float
    ego: np.ndarray  # x, y, yaw, speed, length, width, height
    vehicles: np.ndarray  # (N, 8): x, y, yaw, speed, length, width, height, color
    pedestrians: np.ndarray  # (P, 4): x, y, heading, speed
    light_states: dict[str, str]


class World:
    """Ego + background traffic + pedestrians + signals; see DESIGN.md "The world"."""

    def __init__(self, config: WorldConfig, network: RoadNetwork) -> None:
        self.config = config
        self.network = network
        self.dt = config.dt
        self.planner = RoutePlanner(network)
        self.signals = SignalController(network)
        self.traffic = Traffic(network, config.traffic, config.dt)
        self.traffic.bind_signals(self.signals.state)
        self.ego = EgoVehicle(config.ego)
        self.pedestrians = Pedestrians(network, config.max_pedestrians)
        self.props: StaticProps = generate_props(network, config.props, config.map_seed)
        self.extra_static = StaticProps()  # placed by scenarios / tests (parked cars in lanes, ...)
        self._build_stop_lines()
        self._prop_grid_dirty = True
        self._static_near_key: tuple[float, float] | None = None
        self.route: Route | None = None
        self.lead_vehicle_speed = 0.0
        self._frame_cache: tuple[float, float, float, int] | None = None
        self._pair_index: tuple[np.ndarray, np.ndarray] | None = None
        self.step_count = 0
        self.time = 0.0

    @classmethod
    def from_config(cls, config: WorldConfig) -> World:
        return cls(config, load_town(config.town))

    # ------------------------------------------------------------------ setup
    def _build_stop_lines(self) -> None:
        """Stop lines at the end of every incoming lane with a light or a stop sign."""
        net = self.network
        rows = []
        for lane in net.lanes:
            if lane.kind != LaneKind.DRIVING:
                continue
            conns = [net.lanes[c] for c in lane.successors if net.lanes[c].is_connector]
            has_light = any(c.tl_id is not None for c in conns)
            has_stop = lane.index in net.stop_sign_lanes
            if not (has_light or has_stop):
                continue
            end = net.wp_xy[lane.wp_start + lane.wp_count]
            heading = net.wp_heading[lane.wp_start + lane.wp_count - 1]
            rows.append((lane.index, end[0], end[1], heading, lane.width / 2.0, has_light, has_stop))
        arr = np.array(rows, dtype=np.float64) if rows else np.zeros((0, 7))
        self._line_lane = arr[:, 0].astype(np.int64)
        self._line_xy = arr[:, 1:3]
        self._line_dir = np.stack([np.cos(arr[:, 3]), np.sin(arr[:, 3])], axis=1) if rows else np.zeros((0, 2))
        self._line_half = arr[:, 4]
        self._line_light = arr[:, 5].astype(bool)
        self._line_stop = arr[:, 6].astype(bool)

    def _all_static(self) -> StaticProps:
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

    def _static_near_ego(self) -> np.ndarray:
        """Static props within ~60 m of the ego, refreshed every 2 s of sim time or 40 m driven."""
        ego = self.ego
        key = self._static_near_key
        if key is None or abs(key[0] - ego.x) + abs(key[1] - ego.y) > 40.0 or self._prop_grid_dirty:
            static = self._all_static()
            d2 = (static.x - ego.x) ** 2 + (static.y - ego.y) ** 2
            self._static_near = np.nonzero(d2 < (60.0 + self._static_radius) ** 2)[0]
            self._static_near_key = (ego.x, ego.y)
        return self._static_near

    def add_parked_vehicle(self, x: float, y: float, yaw: float, length: float = 4.6, width: float = 1.85,
                           height: float = 1.5) -> int:
        """Place a parked car (static obstacle), also blocking background traffic."""
        k = self.extra_static.append(PropKind.PARKED_CAR, x, y, yaw, length, width, height, 3)
        self._prop_grid_dirty = True
        self._static_near_key = None
        self._all_static()
        self._refresh_static_marks()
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

    # ------------------------------------------------------------------ reset
    def reset(self, seed: int, route: Route | None = None) -> StepResult:
        seeds = np.random.SeedSequence(seed).spawn(4)
        self.rng_route, self.rng_traffic, rng_signals, self.rng_peds = (np.random.default_rng(s) for s in seeds)
        self.signals.reset(rng_signals)
        self.step_count = 0
        self.time = 0.0
        self.route = route if route is not None else self.planner.random_route(self.rng_route,
                                                                               self.config.route_min_length)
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
        self._last_stop_route_s = -1e9
        self._contacts: set[tuple[str, int]] = set()
        self._bg_contacts: set[tuple[int, int]] = set()
        self.bg_collision_count = 0
        self._prev_front = np.array(self.ego.front)
        self._line_near_key: tuple[float, float] | None = None
        self._off_road = False
        self._off_lane = False
        self._destination_done = False
        self._affordance_cache: tuple[int, Affordances] | None = None
        self._update_route_index()
        return StepResult(0, 0.0, (), self._route_index, self.route_progress, self.route.length, False, False, 0.0)

    def place_ego(self, route_s: float, lateral: float = 0.0, heading_offset: float = 0.0, speed: float = 0.0) -> None:
        """Put the ego at route arc length ``route_s`` (centre), offset left by ``lateral`` metres."""
        route = self.route
        x, y, heading = route.point_at(route_s)
        x, y = x - math.sin(heading) * lateral, y + math.cos(heading) * lateral
        self.ego.reset(x, y, heading + heading_offset, speed)
        self._route_index = min(route.index_at(route_s), len(route.xy) - 2)
        self._frame_cache = None
        self._update_route_index()
        self._prev_front = np.array(self.ego.front)
        self._line_near_key = None
        self._contacts = set()
        self._affordance_cache = None

    def set_route(self, route: Route) -> None:
        """Replace the ego's route (expert replanning, fixed evaluation routes)."""
        self.route = route
        self._route_index = 0
        self._frame_cache = None
        self._last_stop_route_s = -1e9  # route coordinates changed
        self._update_route_index(window=len(route.xy))
        self._affordance_cache = None

    # ------------------------------------------------------------------ step
    def step(self, control: EgoControl) -> StepResult:
        ego = self.ego
        prev_speed = ego.speed
        distance = ego.step(control, self.dt)
        self._odometer += distance
        self.step_count += 1
        self.time = self.step_count * self.dt
        self.signals.step(self.time)
        self._maybe_spawn_pedestrians()
        self.pedestrians.step(self.dt)
        self._frame_cache = None
        self._update_route_index()
        deciding = self.traffic.decides_this_step
        if deciding:  # occupancy marks are only read on traffic decision steps
            ego_marks, claim = self._ego_marks()
            self.traffic.ego_claim = claim
            ped_marks = self.pedestrians.occupancy_marks(self.traffic.n + 1)
        else:
            ego_marks, ped_marks = _NO_MARKS, []
        self.traffic.ego_state = (ego.x, ego.y, ego.yaw, ego.speed)
        self.traffic.step(self.rng_traffic, ped_marks, ego_marks, ego.speed)
        if ego.speed < 0.1:
            self._last_stop_odometer = self._odometer
            self._last_stop_route_s = self.route_progress + ego.cfg.length / 2.0
        events: list[Event] = []
        self._collision_events(events, prev_speed)
        if deciding:
            # Background contacts are a diagnostic (must stay 0); they last several steps, 10 Hz sees them.
            self._background_collisions()
        self._stop_line_events(events)
        self._surface_events(events)
        if not self._destination_done and self.route_progress >= self.route.length - 3.0 and math.hypot(
                ego.x - self.route.xy[-1, 0], ego.y - self.route.xy[-1, 1]) < 5.0:
            self._destination_done = True
            events.append(Event(EventKind.DESTINATION, self.step_count))
        self._affordance_cache = None
        return StepResult(self.step_count, self.time, tuple(events), self._route_index, self.route_progress,
                          self.route.length, self._off_road, self._off_lane, distance)

    # ------------------------------------------------------------------ ego helpers
    def _ego_marks(self) -> tuple[np.ndarray, int]:
        """Waypoints the ego body covers (for background traffic) and the connector it claims."""
        ego = self.ego
        net = self.network
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        half = ego.cfg.length / 2.0
        # One hash lookup around the centre, then keep waypoints within 1.8 m of the body's axis.
        gids = net.nearby_waypoints(ego.x, ego.y, min(half + 1.8, 4.0))
        rel = net.wp_xy[gids] - (ego.x, ego.y)
        along = np.clip(rel[:, 0] * c + rel[:, 1] * s, -half, half)
        off = rel - along[:, None] * (c, s)
        marks = gids[(off * off).sum(axis=1) <= 1.8 * 1.8]
        # Only lanes roughly aligned with the ego, or crossing it inside junctions.
        claim = -1
        route = self.route
        if route is not None:
            idx = self._route_index
            lane_now = int(route.lane[idx])
            if net.lanes[lane_now].is_connector:
                claim = lane_now
            else:
                ahead = route.lane[idx: idx + int(self.config.ego_traffic_claim_distance + half) + 1]
                conns = [int(ln) for ln in ahead if net.lanes[int(ln)].is_connector]
                if conns and ego.speed > 0.5:
                    claim = conns[0]
        return marks, claim

    def _update_route_index(self, window: int = 25) -> None:
        route = self.route
        lo = max(self._route_index - 3, 0)
        hi = min(self._route_index + window, len(route.xy))
        d2 = ((route.xy[lo:hi] - (self.ego.x, self.ego.y)) ** 2).sum(axis=1)
        self._route_index = lo + int(np.argmin(d2))
        self._frame_cache = None

    def _route_frame(self) -> tuple[float, float, float, int]:
        """(route s, lateral offset + left, route heading, segment index) of the ego centre."""
        if self._frame_cache is not None:
            return self._frame_cache
        self._frame_cache = self._compute_route_frame()
        return self._frame_cache

    def _compute_route_frame(self) -> tuple[float, float, float, int]:
        route = self.route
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
            return float(route.s[-1]), 0.0, float(route.heading[-1]), n - 1
        return best[1], best[2], best[3], best[4]

    @property
    def route_progress(self) -> float:
        return self._route_frame()[0]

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
        s_target = self.route_progress + self.ego.cfg.length / 2.0 + distance_ahead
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

    # ------------------------------------------------------------------ events
    def _collision_events(self, events: list[Event], prev_speed: float) -> None:
        ego = self.ego
        cfg = ego.cfg
        ego_r = math.hypot(cfg.length, cfg.width) / 2.0
        contacts: set[tuple[str, int]] = set()
        ego_vel = np.array([math.cos(ego.yaw), math.sin(ego.yaw)]) * ego.speed
        tr = self.traffic
        if tr.n:
            near = np.nonzero((tr.x - ego.x) ** 2 + (tr.y - ego.y) ** 2 < (4.0 + ego_r) ** 2)[0]
            if len(near):
                hit = oriented_boxes_overlap(ego.x, ego.y, ego.yaw, cfg.length, cfg.width, tr.x[near], tr.y[near],
                                             tr.yaw[near], tr.length[near], tr.width[near])
                for i in near[hit]:
                    contacts.add(("vehicle", int(i)))
                    if ("vehicle", int(i)) not in self._contacts:
                        other_vel = np.array([math.cos(tr.yaw[i]), math.sin(tr.yaw[i])]) * tr.speed[i]
                        events.append(Event(EventKind.COLLISION_VEHICLE, self.step_count,
                                            float(np.linalg.norm(ego_vel - other_vel)), f"vehicle:{int(i)}"))
        for ped in self.pedestrians.active:
            dx, dy = ped.x - ego.x, ped.y - ego.y
            lx = math.cos(ego.yaw) * dx + math.sin(ego.yaw) * dy
            ly = -math.sin(ego.yaw) * dx + math.cos(ego.yaw) * dy
            if abs(lx) <= cfg.length / 2 + PEDESTRIAN_RADIUS and abs(ly) <= cfg.width / 2 + PEDESTRIAN_RADIUS:
                key = ("pedestrian", ped.ped_id)
                contacts.add(key)
                if key not in self._contacts:
                    events.append(Event(EventKind.COLLISION_PEDESTRIAN, self.step_count, ego.speed,
                                        f"pedestrian:{ped.ped_id}"))
        static = self._all_static()
        if len(static):
            near = self._static_near_ego()
            near = near[np.hypot(static.x[near] - ego.x, static.y[near] - ego.y) < self._static_radius[near] + ego_r]
            if len(near):
                hit = oriented_boxes_overlap(ego.x, ego.y, ego.yaw, cfg.length, cfg.width, static.x[near],
                                             static.y[near], static.yaw[near], static.length[near], static.width[near])
                for k in near[hit]:
                    kind = PropKind(int(static.kind[k]))
                    key = ("static", int(k))
                    contacts.add(key)
                    if key not in self._contacts:
                        event_kind = EventKind.COLLISION_VEHICLE if kind == PropKind.PARKED_CAR else \
                            EventKind.COLLISION_OTHER
                        events.append(Event(event_kind, self.step_count, max(ego.speed, prev_speed),
                                            f"{kind.name.lower()}:{int(k)}"))
        self._contacts = contacts

    def _background_collisions(self) -> None:
        """Count new contacts between background vehicles (should stay zero)."""
        tr = self.traffic
        if tr.n < 2:
            return
        if self._pair_index is None or len(self._pair_index[0]) != tr.n * (tr.n - 1) // 2:
            self._pair_index = np.triu_indices(tr.n, k=1)
        ia, ib = self._pair_index
        r = np.hypot(tr.length, tr.width) / 2.0
        reach = r[ia] + r[ib]
        close = np.nonzero((tr.x[ia] - tr.x[ib]) ** 2 + (tr.y[ia] - tr.y[ib]) ** 2 < reach * reach)[0]
        current: set[tuple[int, int]] = set()
        if len(close):
            a, b = ia[close], ib[close]
            hit = oriented_boxes_overlap(tr.x[a], tr.y[a], tr.yaw[a], tr.length[a], tr.width[a],
                                         tr.x[b], tr.y[b], tr.yaw[b], tr.length[b], tr.width[b])
            current = {(int(i), int(j)) for i, j in zip(a[hit], b[hit], strict=True)}
        self.bg_collision_count += len(current - self._bg_contacts)
        self._bg_contacts = current

    def _stop_line_events(self, events: list[Event]) -> None:
        front = self.ego.front
        prev = self._prev_front
        self._prev_front = front
        if len(self._line_xy) == 0:
            return
        key = self._line_near_key
        if key is None or abs(key[0] - front[0]) + abs(key[1] - front[1]) > 20.0:
            d2 = ((self._line_xy - front) ** 2).sum(axis=1)
            self._line_near = np.nonzero(d2 < 50.0 ** 2)[0].tolist()
            self._line_near_key = (float(front[0]), float(front[1]))
        crossed = []
        for k in self._line_near:  # a handful of lines: plain floats beat numpy here
            lx, ly = self._line_xy[k]
            dx, dy = self._line_dir[k]
            now = (front[0] - lx) * dx + (front[1] - ly) * dy
            before = (prev[0] - lx) * dx + (prev[1] - ly) * dy
            if before < 0 <= now and abs(-(front[0] - lx) * dy + (front[1] - ly) * dx) <= self._line_half[k] + 0.5:
                crossed.append(k)
        for k in crossed:
            lane = int(self._line_lane[k])
            # Only a crossing *from* that lane counts (not drifting past the end of a parallel lane).
            came_from = self.network.locate(float(prev[0]), float(prev[1]), yaw=self.ego.yaw,
                                            kinds=(LaneKind.DRIVING,))
            if came_from is None or came_from.lane != lane:
                continue
            if self._line_light[k] and self._movement_signal(lane) == Signal.RED:
                conn = self._movement_connector(lane)
                tl = self.network.lanes[conn].tl_id if conn is not None else ""
                events.append(Event(EventKind.RED_LIGHT, self.step_count, self.ego.speed, f"light:{tl}"))
            if self._line_stop[k] and self._odometer - self._last_stop_odometer > 10.0:
                events.append(Event(EventKind.STOP_SIGN, self.step_count, self.ego.speed,
                                    f"stop:{self.network.lanes[lane].lane_id}"))

    def _movement_connector(self, lane: int) -> int | None:
        """The connector the ego takes out of ``lane``: the route's, else None."""
        route_lanes = self.route.lanes
        for a, b in itertools.pairwise(route_lanes):
            if a == lane and self.network.lanes[b].is_connector:
                return b
        return None

    def _movement_signal(self, lane: int) -> Signal:
        conn = self._movement_connector(lane)
        state = self.signals.state
        if conn is not None:
            return Signal(int(state[conn]))
        conns = [c for c in self.network.lanes[lane].successors if self.network.lanes[c].is_connector]
        codes = [int(state[c]) for c in conns]
        return Signal.RED if codes and all(c == Signal.RED for c in codes) else Signal.GREEN

    def _surface_events(self, events: list[Event]) -> None:
        ego = self.ego
        net = self.network
        _s, lateral, heading, _ = self._route_frame()
        route_lane = net.lanes[int(self.route.lane[self._route_index])]
        on_route_lane = abs(lateral) <= route_lane.width / 2.0
        off_road = False
        off_lane = False
        if not on_route_lane:
            lanes = net.surface_lanes_at(ego.x, ego.y, margin=0.25)
            if len(lanes) == 0:
                off_road = not self._in_junction_area(ego.x, ego.y)
            else:
                aligned = False
                opposite = False
                for ln in lanes:
                    lane = net.lanes[int(ln)]
                    if lane.kind == LaneKind.CONNECTOR:
                        aligned = True
                        continue
                    loc = net.project_to_lane(int(ln), ego.x, ego.y)
                    if abs(wrap_angle(loc.heading - heading)) > math.radians(120):
                        opposite = True
                    else:
                        aligned = True
                off_lane = opposite and not aligned
        if off_road and not self._off_road:
            events.append(Event(EventKind.OFF_ROAD, self.step_count, ego.speed))
        if off_lane and not self._off_lane:
            events.append(Event(EventKind.OFF_LANE, self.step_count, ego.speed))
        self._off_road, self._off_lane = off_road, off_lane

    def _in_junction_area(self, x: float, y: float) -> bool:
        for junction in self.network.junctions.values():
            if len(junction.shape) >= 3 and abs(junction.center[0] - x) < 60 and abs(junction.center[1] - y) < 60:
                if point_in_polygon(np.array([[x, y]]), junction.shape)[0]:
                    return True
        return False

    # ------------------------------------------------------------------ affordances
    def affordances(self) -> Affordances:
        """Ground-truth affordances of the current state (physical units, DESIGN.md table)."""
        if self._affordance_cache is not None and self._affordance_cache[0] == self.step_count:
            return self._affordance_cache[1]
        value = self._compute_affordances()
        self._affordance_cache = (self.step_count, value)
        return value

    def _compute_affordances(self) -> Affordances:
        ego = self.ego
        net = self.network
        route = self.route
        D = LOOKAHEAD_DISTANCE
        s_centre, lateral, heading, seg = self._route_frame()
        half = ego.cfg.length / 2.0
        s_front = s_centre + half
        relative_angle = float(wrap_angle(ego.yaw - heading))
        # Route window ahead: waypoints from the ego rear to front + D (+ margin for boxes).
        lo = max(seg - 8, 0)
        hi = route.index_at(s_front + D + 6.0) + 2
        win_xy = route.xy[lo:hi]
        win_s = route.s[lo:hi]
        win_dir = np.stack([np.cos(route.heading[lo:hi]), np.sin(route.heading[lo:hi])], axis=1)

        def along_route(points: np.ndarray, corridor: float) -> np.ndarray:
            """Along-route s of each point inside the corridor (inf outside)."""
            if len(points) == 0:
                return np.zeros(0)
            diff = points[:, None, :] - win_xy[None, :, :]
            dist2 = (diff ** 2).sum(axis=2)
            k = np.argmin(dist2, axis=1)
            dk = diff[np.arange(len(points)), k]
            dirk = win_dir[k]
            along = (dk * dirk).sum(axis=1)
            lat = np.abs(dk[:, 0] * -dirk[:, 1] + dk[:, 1] * dirk[:, 0])
            s_pts = win_s[k] + along
            inside = (lat <= corridor) & (np.sqrt(dist2[np.arange(len(points)), k]) <= corridor + 1.5)
            return np.where(inside, s_pts, np.inf)

        # Vehicles (background + parked cars): nearest corner/centre inside the corridor ahead.
        tr = self.traffic
        static = self._all_static()
        cars = static.kind == PropKind.PARKED_CAR
        xs = np.concatenate([tr.x, static.x[cars]])
        ys = np.concatenate([tr.y, static.y[cars]])
        yaws = np.concatenate([tr.yaw, static.yaw[cars]])
        lengths = np.concatenate([tr.length, static.length[cars]])
        widths = np.concatenate([tr.width, static.width[cars]])
        vehicle_distance = D
        self.lead_vehicle_speed = 0.0
        if len(xs):
            near = np.nonzero(np.hypot(xs - ego.x, ys - ego.y) < D + half + 8.0)[0]
            if len(near):
                corners = box_corners(xs[near], ys[near], yaws[near], lengths[near], widths[near])
                # Points on the box outline: corners and edge midpoints (rear/front/side faces).
                mids = 0.5 * (corners + np.roll(corners, -1, axis=1))
                pts = np.concatenate([corners, mids], axis=1).reshape(-1, 2)
                s_pts = along_route(pts, VEHICLE_CORRIDOR).reshape(len(near), -1)
                gap = s_pts.min(axis=1) - s_front
                ok = (gap > -half) & np.isfinite(gap)
                if ok.any():
                    k = int(np.argmin(np.where(ok, gap, np.inf)))
                    vehicle_distance = float(min(max(gap[k], 0.0), D))
                    lead = int(near[k])
                    self.lead_vehicle_speed = float(tr.speed[lead]) if lead < tr.n else 0.0
        pedestrian_distance = D
        peds = self.pedestrians.positions()
        if len(peds):
            s_p = along_route(peds, PEDESTRIAN_CORRIDOR + PEDESTRIAN_RADIUS) - PEDESTRIAN_RADIUS - s_front
            s_p = s_p[(s_p > -half) & np.isfinite(s_p)]
            if len(s_p):
                pedestrian_distance = float(min(max(s_p.min(), 0.0), D))
        # Lights and stop signs along the route (connector entries).
        light_distance, red_light = D, 0
        stop_distance, stop_sign = D, 0
        for lane_index, entry in zip(route.lanes, route.lane_entry_s, strict=True):
            if entry < s_front - 0.5:
                continue
            if entry - s_front > D:
                break
            lane = net.lanes[lane_index]
            if not lane.is_connector:
                continue
            dist = max(float(entry - s_front), 0.0)
            if lane.tl_id is not None and light_distance >= D:
                light_distance = dist
                red_light = int(self.signals.state[lane_index] in (Signal.RED, Signal.YELLOW))
            if lane.stop_sign and stop_distance >= D:
                stop_distance = dist
                completed = entry - 10.0 <= self._last_stop_route_s <= entry + 0.5
                stop_sign = int(not completed)
        hazard_range = braking_distance(ego.speed)
        hazard_stop = int(min(vehicle_distance, pedestrian_distance) <= hazard_range and
                          min(vehicle_distance, pedestrian_distance) < D)
        idx = self._route_index
        lane_now = net.lanes[int(route.lane[idx])]
        target_k = route.index_at(s_centre + max(8.0, 2.0 * ego.speed))
        tx, ty = route.xy[target_k] - (ego.x, ego.y)
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        target = (float(c * tx + s * ty), float(-s * tx + c * ty))
        return Affordances(
            lateral_distance=float(lateral), relative_angle=relative_angle, vehicle_distance=vehicle_distance,
            traffic_light_distance=light_distance, stop_sign_distance=stop_distance,
            pedestrian_distance=pedestrian_distance, red_light=red_light, stop_sign=stop_sign,
            hazard_stop=hazard_stop, command=int(route.command[idx]) if len(route.command) else int(
                RoadOption.LANEFOLLOW),
            speed_limit=float(lane_now.speed_limit), in_junction=bool(lane_now.is_connector), target_point=target)

    # ------------------------------------------------------------------ privileged queries (expert driver)
    def _next_connector(self, max_distance: float) -> tuple[int, float] | None:
        """(connector lane, distance from the ego front to its entry) of the next junction movement."""
        route = self.route
        s_front = self.route_progress + self.ego.cfg.length / 2.0
        for lane_index, entry in zip(route.lanes, route.lane_entry_s, strict=True):
            if entry < s_front - 0.3:
                continue
            if entry - s_front > max_distance:
                return None
            if self.network.lanes[lane_index].is_connector:
                return lane_index, float(entry - s_front)
        return None

    def next_connector_distance(self, max_distance: float = LOOKAHEAD_DISTANCE) -> float | None:
        nxt = self._next_connector(max_distance)
        return None if nxt is None else nxt[1]

    def pedestrian_near_path(self, corridor: float, max_distance: float = LOOKAHEAD_DISTANCE) -> float:
        """Along-route distance to the nearest pedestrian within ``corridor`` m of the route (inf if none)."""
        peds = self.pedestrians.positions()
        if len(peds) == 0:
            return math.inf
        route = self.route
        s_front = self.route_progress + self.ego.cfg.length / 2.0
        lo = self._route_index
        hi = route.index_at(s_front + max_distance) + 2
        pts = route.xy[lo:hi]
        d = np.sqrt(((peds[:, None, :] - pts[None, :, :]) ** 2).sum(axis=2))
        k = d.argmin(axis=1)
        near = d[np.arange(len(peds)), k] <= corridor
        if not near.any():
            return math.inf
        return float(max((route.s[lo + k[near]] - s_front).min(), 0.0))

    def next_light_is_yellow(self) -> bool:
        nxt = self._next_connector(LOOKAHEAD_DISTANCE)
        return nxt is not None and self.signals.state[nxt[0]] == Signal.YELLOW

    def next_connector(self, max_distance: float = LOOKAHEAD_DISTANCE) -> int | None:
        nxt = self._next_connector(max_distance)
        return None if nxt is None else nxt[0]

    def junction_conflict_ahead(self, max_distance: float) -> bool:
        """A background vehicle holds a movement that crosses or merges with the ego's next one."""
        nxt = self._next_connector(max_distance)
        if nxt is None:
            return False
        conflicts = self.network.conflicts.get(nxt[0])
        return conflicts is not None and bool(self.traffic._held_count[conflicts].any())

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
        from data_engine.sim.render import render_topdown

        return render_topdown(self, Path(path), **kwargs)
