"""What happened this step, as data: collisions, stop-line violations, off-road / off-lane.

:class:`EventDetector` holds the little state event detection needs between steps
(current contacts, the previous front-bumper position, the current surface flags) and
turns the world's state after a step into :class:`Event` records. The world calls it once
per simulation step; nothing here changes the world.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from data_engine.sim.geometry import oriented_boxes_overlap, point_in_polygon, wrap_angle
from data_engine.sim.oracle import STOP_SPEED
from data_engine.sim.pedestrians import PEDESTRIAN_RADIUS
from data_engine.sim.props import PropKind
from data_engine.sim.road_network import LaneKind, RoadNetwork, Signal
from data_engine.sim.traffic import VEHICLE_TYPES

if TYPE_CHECKING:
    from data_engine.sim.pedestrians import Pedestrian
    from data_engine.sim.vehicle import EgoVehicle
    from data_engine.sim.world import RouteFrame as RouteFrameLike
    from data_engine.sim.world import World

ONCOMING_ANGLE = math.radians(120.0)  # a lane this far off the car's heading runs against it
WITH_ANGLE = math.radians(60.0)  # ... and one closer than this runs with it
# Off-lane probe points in the car's frame, as fractions of (length, width) from its centre: near
# the four corners, 0.2 W from the axis, so a probe crosses a lane edge once 30 % of the car's
# width is past it (a car parallel to the lane), at the front or the rear of the body.
OFF_LANE_PROBES: tuple[tuple[float, float], ...] = ((0.4, 0.2), (0.4, -0.2), (-0.4, 0.2), (-0.4, -0.2))
# Inside a junction (the route lane under the car is a connector) the probes sit on the car's axis: half
# the car's width must be past its own connector's edge. A junction has no lane markings, a turning car's
# body sweeps wider than its connector's nominal width, and the reverse movement's connector lies right
# beside the own one, so the lane probes fired at 0.5-0.6 m off-centre with a 25 deg heading error (red
# team R7); CARLA's leaderboard does not count lane invasion inside junctions at all.
JUNCTION_OFF_LANE_PROBES: tuple[tuple[float, float], ...] = ((0.4, 0.0), (-0.4, 0.0))
PROBE_CURVE_MARGIN = 0.25  # m: the shortcut's allowance for the route bending under the body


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
class StopLines:
    """Stop lines at the end of every incoming lane with a light or a stop sign (struct of arrays)."""

    lane: np.ndarray  # (L,) int64 incoming lane
    xy: np.ndarray  # (L, 2) line centre (the lane's end)
    direction: np.ndarray  # (L, 2) unit travel direction at the line
    half_width: np.ndarray  # (L,) half the lane width
    light: np.ndarray  # (L,) bool: a connector out of the lane is signalised
    stop: np.ndarray  # (L,) bool: the lane has a stop sign

    def __len__(self) -> int:
        return len(self.lane)

    @classmethod
    def build(cls, net: RoadNetwork) -> StopLines:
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
        direction = np.stack([np.cos(arr[:, 3]), np.sin(arr[:, 3])], axis=1) if rows else np.zeros((0, 2))
        return cls(arr[:, 0].astype(np.int64), arr[:, 1:3], direction, arr[:, 4], arr[:, 5].astype(bool),
                   arr[:, 6].astype(bool))


STOP_SIGN_WINDOW = 10.0  # m: a stop counts for a stop line when the car stood with its front at most this far before it
STOP_LINE_PAST = 0.5  # m: ... or at most this far past it (a front that just touched the line)
STOP_LATERAL_MARGIN = 1.0  # m beyond the lane's half width: the stand point must be on the line's approach
PENDING_DECIDE_DISTANCE = 6.0  # m past a stop line by which the movement entered is decided
PENDING_TIMEOUT = 200  # simulation steps (10 s) after which a pending crossing off its route is decided anyway
# Half the diagonal of the largest background vehicle type, with a margin: the centre-distance pre-filter of the
# collision test (a hard-coded 4.0 m cleared the 7.5 m truck by 6 cm).
BACKGROUND_REACH = float(np.hypot(VEHICLE_TYPES[:, 0], VEHICLE_TYPES[:, 1]).max()) / 2.0 + 0.25
ENTRY_JUDGED_DISTANCE = 15.0  # m: a stop line judged within this much driving covers the movement the route enters


@dataclass
class _PendingLight:
    """A signalised stop line crossed off the route where only some movements were red."""

    line: int  # index into StopLines
    codes: dict[int, int]  # candidate connector -> Signal code at the crossing
    speed: float  # m/s at the crossing
    odometer: float  # world odometer at the crossing
    step: int
    route: int | None = None  # the route's (not red) movement out of the lane, if it has one


def _pedestrian_closing_speed(ego: EgoVehicle, ped: Pedestrian, lx: float, ly: float) -> float:
    """m/s at which the car body and the walker approach along the contact normal (>= 0).

    The normal is the car side the walker is at (``lx``, ``ly``: its position in the car frame,
    the side it is furthest out of): a walker touching a standing car's flank has closing speed
    = its own walking speed toward it (0 if it stood), a car driving along a walker 0 (a graze).
    """
    cfg = ego.cfg
    if abs(lx) - cfg.length / 2 > abs(ly) - cfg.width / 2:
        nx, ny = math.copysign(1.0, lx), 0.0  # front / rear
    else:
        nx, ny = 0.0, math.copysign(1.0, ly)  # left / right side
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    moving = ped.walking and ped.blocked == 0.0
    pvx = ped.speed * math.cos(ped.heading) if moving else 0.0
    pvy = ped.speed * math.sin(ped.heading) if moving else 0.0
    rel_x = ego.speed - (c * pvx + s * pvy)  # car velocity relative to the walker, car frame
    rel_y = -(-s * pvx + c * pvy)
    return max(0.0, rel_x * nx + rel_y * ny)


class EventDetector:
    """Per-step event detection over a :class:`World` (collisions, stop lines, surface)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.lines = StopLines.build(world.network)
        self._line_of_lane = {int(lane): k for k, lane in enumerate(self.lines.lane)}
        self._pair_index: tuple[np.ndarray, np.ndarray] | None = None
        self.reset()

    def reset(self) -> None:
        self.contacts: set[tuple[str, int]] = set()
        self._bg_contacts: set[tuple[int, int]] = set()
        self.bg_collision_count = 0
        self.prev_front = np.array(self.world.ego.front)
        self._line_near_key: tuple[float, float] | None = None
        self.off_road = False
        self.off_lane = False
        self._pending: _PendingLight | None = None
        self._stop_front: tuple[float, float] | None = None
        self._stop_used_by: int | None = None
        self._route_lane: int | None = None  # the route lane under the car at the last step (None: not known yet)
        self._judged_odometer = -math.inf  # odometer at the last stop line judged (crossed from its own lane)

    def teleported(self) -> None:
        """The ego was placed somewhere else: forget contacts, the previous bumper position, the last
        stand point and a crossing still being judged."""
        self.prev_front = np.array(self.world.ego.front)
        self._line_near_key = None
        self.contacts = set()
        self._pending = None
        self._stop_front = None
        self._stop_used_by = None
        self._route_lane = None

    def route_changed(self) -> None:
        """The world's route was replaced: the route lane under the car is read afresh (no movement entered)."""
        self._route_lane = None

    def stop_counts(self, lane: int) -> bool:
        """Whether the ego's last stand-still is the stop ``lane``'s stop sign asks for: the one rule
        for both the violation (:meth:`stop_lines`) and the observation (the oracle's ``stop_sign`` flag
        and STOP_SIGN constraint).

        It counts when the car stood (speed < STOP_SPEED) with its front between STOP_SIGN_WINDOW
        before the line and STOP_LINE_PAST past it, measured along the line's travel direction, on
        its approach (within the lane's half width + STOP_LATERAL_MARGIN of the line's centre), and
        that stand has not been spent on crossing another stop-sign line since. A place, not a
        distance driven: the old event measured the odometer since the stop (> 10 m fired) while
        the observation measured route s, so a stop 9.8 m short followed by a slight weave (10.02 m
        driven) was "done" in the observation and a violation in the event (red team R8).
        """
        k = self._line_of_lane.get(int(lane))
        if k is None or self._stop_front is None or self._stop_used_by not in (None, k):
            return False
        lx, ly = self.lines.xy[k]
        dx, dy = self.lines.direction[k]
        ox, oy = self._stop_front[0] - lx, self._stop_front[1] - ly
        along = ox * dx + oy * dy
        across = -ox * dy + oy * dx
        return -STOP_SIGN_WINDOW <= along <= STOP_LINE_PAST and abs(across) <= self.lines.half_width[k] + \
            STOP_LATERAL_MARGIN

    # ------------------------------------------------------------------ collisions
    def collisions(self, events: list[Event], prev_speed: float) -> None:
        world = self.world
        ego = world.ego
        step = world.step_count
        contacts: set[tuple[str, int]] = set()
        # Plain floats (math.hypot): no BLAS call on the step's float path (R3: nothing here may depend on
        # memory alignment or thread settings; np.dot of 1-D arrays, for one, does on this CPU).
        ego_vx, ego_vy = math.cos(ego.yaw) * ego.speed, math.sin(ego.yaw) * ego.speed
        tr = world.traffic
        for i in self._vehicle_hits():
            contacts.add(("vehicle", int(i)))
            if ("vehicle", int(i)) not in self.contacts:
                yaw_i, speed_i = float(tr.yaw[i]), float(tr.speed[i])
                relative = math.hypot(ego_vx - math.cos(yaw_i) * speed_i, ego_vy - math.sin(yaw_i) * speed_i)
                events.append(Event(EventKind.COLLISION_VEHICLE, step, relative, f"vehicle:{int(i)}"))
        for ped, lx, ly in self._pedestrian_hits():
            key = ("pedestrian", ped.ped_id)
            contacts.add(key)
            if key not in self.contacts:
                closing = _pedestrian_closing_speed(ego, ped, lx, ly)
                events.append(Event(EventKind.COLLISION_PEDESTRIAN, step, closing, f"pedestrian:{ped.ped_id}"))
        static = world.all_static()
        for k in self._static_hits():
            kind = PropKind(int(static.kind[k]))
            key = ("static", int(k))
            contacts.add(key)
            if key not in self.contacts:
                event_kind = EventKind.COLLISION_VEHICLE if kind == PropKind.PARKED_CAR else \
                    EventKind.COLLISION_OTHER
                events.append(Event(event_kind, step, max(ego.speed, prev_speed), f"{kind.name.lower()}:{int(k)}"))
        self.contacts = contacts

    def ego_overlaps_anything(self) -> bool:
        """Whether the ego's box overlaps a background vehicle, a walker or a prop where it stands now, without
        recording a contact (a harness placing the ego checks a pose with it before driving from it)."""
        return bool(len(self._vehicle_hits()) or self._pedestrian_hits() or len(self._static_hits()))

    def _ego_reach(self) -> float:
        cfg = self.world.ego.cfg
        return math.hypot(cfg.length, cfg.width) / 2.0

    def _vehicle_hits(self) -> np.ndarray:
        """Indices of the background vehicles whose box overlaps the ego's."""
        world = self.world
        ego, tr = world.ego, world.traffic
        if not tr.n:
            return np.zeros(0, dtype=np.int64)
        near = np.nonzero((tr.x - ego.x) ** 2 + (tr.y - ego.y) ** 2 < (BACKGROUND_REACH + self._ego_reach()) ** 2)[0]
        if not len(near):
            return near
        hit = oriented_boxes_overlap(ego.x, ego.y, ego.yaw, ego.cfg.length, ego.cfg.width, tr.x[near], tr.y[near],
                                     tr.yaw[near], tr.length[near], tr.width[near])
        return near[hit]

    def _pedestrian_hits(self) -> list[tuple[Pedestrian, float, float]]:
        """The active walkers inside the ego's box (grown by their radius), with their (forward, left) offset in
        the ego's frame."""
        ego = self.world.ego
        cfg = ego.cfg
        hits = []
        for ped in self.world.pedestrians.active:
            dx, dy = ped.x - ego.x, ped.y - ego.y
            lx = math.cos(ego.yaw) * dx + math.sin(ego.yaw) * dy
            ly = -math.sin(ego.yaw) * dx + math.cos(ego.yaw) * dy
            if abs(lx) <= cfg.length / 2 + PEDESTRIAN_RADIUS and abs(ly) <= cfg.width / 2 + PEDESTRIAN_RADIUS:
                hits.append((ped, lx, ly))
        return hits

    def _static_hits(self) -> np.ndarray:
        """Indices (into ``world.all_static()``) of the props whose box overlaps the ego's."""
        world = self.world
        ego = world.ego
        static = world.all_static()
        if not len(static):
            return np.zeros(0, dtype=np.int64)
        near, radius = world.static_near_ego()
        near = near[np.hypot(static.x[near] - ego.x, static.y[near] - ego.y) < radius[near] + self._ego_reach()]
        if not len(near):
            return near
        hit = oriented_boxes_overlap(ego.x, ego.y, ego.yaw, ego.cfg.length, ego.cfg.width, static.x[near],
                                     static.y[near], static.yaw[near], static.length[near], static.width[near])
        return near[hit]

    def background_collisions(self) -> None:
        """Count new contacts between background vehicles (should stay zero)."""
        tr = self.world.traffic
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

    # ------------------------------------------------------------------ stop lines
    def stop_lines(self, events: list[Event]) -> None:
        world = self.world
        lines = self.lines
        front = world.ego.front
        prev = self.prev_front
        self.prev_front = front
        if world.ego.speed < STOP_SPEED:  # the stand point stop_counts judges (world.step moved the car already)
            self._stop_front = (float(front[0]), float(front[1]))
            self._stop_used_by = None
        if len(lines) == 0:
            return
        key = self._line_near_key
        if key is None or abs(key[0] - front[0]) + abs(key[1] - front[1]) > 20.0:
            d2 = ((lines.xy - front) ** 2).sum(axis=1)
            self._line_near = np.nonzero(d2 < 50.0 ** 2)[0].tolist()
            self._line_near_key = (float(front[0]), float(front[1]))
        crossed = []
        for k in self._line_near:  # a handful of lines: plain floats beat numpy here
            lx, ly = lines.xy[k]
            dx, dy = lines.direction[k]
            now = (front[0] - lx) * dx + (front[1] - ly) * dy
            before = (prev[0] - lx) * dx + (prev[1] - ly) * dy
            if before < 0 <= now and abs(-(front[0] - lx) * dy + (front[1] - ly) * dx) <= lines.half_width[k] + 0.5:
                crossed.append(k)
        for k in crossed:
            lane = int(lines.lane[k])
            # Only a crossing *from* that lane counts (not drifting past the end of a parallel lane).
            came_from = world.network.locate(float(prev[0]), float(prev[1]), yaw=world.ego.yaw,
                                             kinds=(LaneKind.DRIVING,))
            if came_from is None or came_from.lane != lane:
                continue
            self._judged_odometer = world.odometer
            if lines.light[k]:
                self._judge_light(events, k, lane)
            if lines.stop[k]:
                if not self.stop_counts(lane):
                    events.append(Event(EventKind.STOP_SIGN, world.step_count, world.ego.speed,
                                        f"stop:{world.network.lanes[lane].lane_id}"))
                elif self._stop_front is not None:
                    self._stop_used_by = k  # spent: the next stop sign needs a stop of its own
        self._route_entry(events)
        if self._pending is not None:
            self._resolve_pending(events)

    def _route_entry(self, events: list[Event]) -> None:
        """The car's tracked route lane moved from a lane with a stop line onto the route's movement out of it
        without that crossing having been judged: judged now, by the movement's signal and the stop rule.

        The line test needs the front to cross a lane's stop line coming *from that lane*. A car that reaches the
        junction from town03's bidirectional centre lanes (3.5 m beside a signalised approach; not a lane that
        has a stop line, and neither off-lane nor off-road) crossed none, so it drove a red movement with full
        route progress and no event (red team, 2026-12-25: 6 of 6 such runs silent). The same holds for a lane
        change over the line. Entering the route's movement is what earns the progress, so it is where the
        crossing is judged when no line was (a line judged within ENTRY_JUDGED_DISTANCE covers it: the normal
        crossing, its pending decision included).
        """
        world = self.world
        lane_now = int(world.extended_route.lane[world.track_index])
        prev, self._route_lane = self._route_lane, lane_now
        if prev is None or prev == lane_now:
            return
        k = self._line_of_lane.get(prev)
        net = world.network
        if k is None or not net.lanes[lane_now].is_connector or lane_now not in net.lanes[prev].successors:
            return
        if world.odometer - self._judged_odometer <= ENTRY_JUDGED_DISTANCE:
            return
        self._judged_odometer = world.odometer
        if self.lines.light[k] and int(world.signals.state[lane_now]) == Signal.RED:
            events.append(Event(EventKind.RED_LIGHT, world.step_count, world.ego.speed,
                                f"light:{net.lanes[lane_now].tl_id} (entered without crossing its stop line)"))
        if self.lines.stop[k] and not self.stop_counts(prev):
            events.append(Event(EventKind.STOP_SIGN, world.step_count, world.ego.speed,
                                f"stop:{net.lanes[prev].lane_id} (entered without crossing its stop line)"))

    def _judge_light(self, events: list[Event], line: int, lane: int) -> None:
        """The front crossed ``lane``'s signalised stop line: red if the movement entered is red.

        Judged by the signal states at the moment of crossing. The route's movement out of ``lane``
        red (what the affordance shows): fires now. Otherwise every connector out of ``lane`` is a
        candidate (the car may not take its route's movement, or the route does not leave this
        lane: the car is not where its route is): all red fires now, none red never fires, and a
        mix waits until the car is on one of them (:meth:`_resolve_pending`; red if it is red;
        with a green route movement, only once the car has left the route's corridor).
        """
        world = self.world
        net = world.network
        route_conn = self.movement_connector(lane)
        candidates = [c for c in net.lanes[lane].successors if net.lanes[c].is_connector]
        codes = {c: int(world.signals.state[c]) for c in candidates}
        red = [c for c in candidates if codes[c] == Signal.RED]
        if route_conn is not None and codes.get(route_conn) == Signal.RED:
            red = [route_conn]  # the route's movement is red: what the affordance showed; fire now
        elif not red:
            return
        elif len(red) < len(candidates):
            self._pending = _PendingLight(line, codes, world.ego.speed, world.odometer, world.step_count,
                                          route_conn if route_conn in codes else None)
            return
        events.append(Event(EventKind.RED_LIGHT, world.step_count, world.ego.speed,
                            f"light:{net.lanes[red[0]].tl_id}"))

    def _resolve_pending(self, events: list[Event]) -> None:
        """Decide a pending crossing.

        With a (not red) route movement: the car drives it -- no violation -- as long as its centre
        stays within half the connector's width of the route's incoming lane + connector, until
        the centre reaches the connector's end (however long it stands in the corridor first). Connectors sharing
        their first metres are within a few decimetres of each other there, so which one is
        nearest to the bumper says nothing about the movement while the car tracks its route
        with an ordinary error (red team R2: 0.5 m off the centre of a green right turn, a fast
        car's bumper was nearer the red straight connector 6 m past the line). Once the centre
        has left that corridor, the nearest candidate by the front bumper decides.

        Without one (the route does not leave this lane): once the front is PENDING_DECIDE_DISTANCE
        past the line (or on one candidate connector only, or after PENDING_TIMEOUT steps), the
        nearest candidate wins. Behind the line again: dropped if the car is back in its own lane (it never
        entered), else decided now by the nearest candidate (it turned round inside the junction).
        """
        world = self.world
        net = world.network
        pending = self._pending
        front = world.ego.front
        lx, ly = self.lines.xy[pending.line]
        dx, dy = self.lines.direction[pending.line]
        ex, ey = world.ego.x, world.ego.y
        line_lane = int(self.lines.lane[pending.line])
        on_approach = net.project_to_lane(line_lane, ex, ey).distance
        behind = (front[0] - lx) * dx + (front[1] - ly) * dy < 0.0
        if behind and on_approach <= net.lanes[line_lane].width / 2.0:
            self._pending = None  # back behind the line in its own lane: never entered
            return
        # Behind the line anywhere else, the car turned round inside the junction (the ego cannot reverse): it
        # entered it, so the nearest movement decides below (it used to be dropped as "backed out").
        timeout = world.step_count - pending.step >= PENDING_TIMEOUT
        if pending.route is not None and not behind:
            route = net.lanes[pending.route]
            on_conn = net.project_to_lane(pending.route, ex, ey)
            if min(on_conn.distance, on_approach) <= route.width / 2.0:  # still in the route's corridor
                # Only the connector's end clears it: a timeout here used to, and a car that crossed the line
                # by a metre, stood 10 s and then drove the red movement beside its green one was never judged.
                if on_conn.s >= route.length - 0.5:
                    self._pending = None  # drove the route's movement, which was not red
                return
        dist = sorted((net.project_to_lane(c, float(front[0]), float(front[1])).distance, c) for c in pending.codes)
        if pending.route is None and not behind:
            travelled = world.odometer - pending.odometer
            separated = len(dist) > 1 and dist[0][0] < 0.5 and dist[1][0] > 1.5
            if not (separated or travelled >= PENDING_DECIDE_DISTANCE or timeout):
                return
        self._pending = None
        conn = dist[0][1]
        if pending.codes[conn] == Signal.RED:
            events.append(Event(EventKind.RED_LIGHT, world.step_count, pending.speed,
                                f"light:{net.lanes[conn].tl_id}"))

    def movement_connector(self, lane: int) -> int | None:
        """The connector the ego takes out of ``lane``: the (extended) route's, else None."""
        route_lanes = self.world.extended_route.lanes
        net = self.world.network
        for a, b in itertools.pairwise(route_lanes):
            if a == lane and net.lanes[b].is_connector:
                return b
        return None

    def movement_signal(self, lane: int) -> Signal:
        """Signal of the route's movement out of ``lane``; without one, RED only if every movement
        out of ``lane`` is red (the violation itself is judged by the movement entered: _judge_light)."""
        conn = self.movement_connector(lane)
        state = self.world.signals.state
        if conn is not None:
            return Signal(int(state[conn]))
        net = self.world.network
        conns = [c for c in net.lanes[lane].successors if net.lanes[c].is_connector]
        codes = [int(state[c]) for c in conns]
        return Signal.RED if codes and all(c == Signal.RED for c in codes) else Signal.GREEN

    # ------------------------------------------------------------------ surface
    def surface(self, events: list[Event]) -> None:
        """Off-road: no lane surface under the car's centre (0.25 m margin) outside junction areas.
        Parking lanes and shoulders (``LaneKind.PARKING``) do not count as surface: a car whose
        centre is on one is off-road (driving along town03's parking lanes used to fire nothing).

        Off-lane (wrong way or in the oncoming lane, DESIGN.md): a probe point of the car's body
        lies on a driving lane or connector that runs against the car's heading (more than 120 deg
        off) and on none that runs with it (less than 60 deg off); parking and bidirectional
        surfaces count for neither. See ``OFF_LANE_PROBES`` for where the probes sit. Inside a
        junction (the route lane under the car is a connector) only the movement's own connector
        counts as running with the car (unless driven the wrong way), so cutting across the
        oncoming movements is seen although crossing connectors of other movements overlap
        everywhere there, and the probes sit on the car's axis (``JUNCTION_OFF_LANE_PROBES``: half
        the car's width past the own connector's edge).
        Nothing here depends on the route except a shortcut: when the probes all lie on the
        (extended) route's lane and the car heads within 60 deg of it, neither can fire.
        """
        world = self.world
        ego = world.ego
        off_road, off_lane = self.footprint_status()
        if off_road and not self.off_road:
            events.append(Event(EventKind.OFF_ROAD, world.step_count, ego.speed))
        if off_lane and not self.off_lane:
            events.append(Event(EventKind.OFF_LANE, world.step_count, ego.speed))
        self.off_road, self.off_lane = off_road, off_lane

    def footprint_status(self) -> tuple[bool, bool]:
        """(off_road, off_lane) of the ego where it stands now, by :meth:`surface`'s rules, without recording
        anything (a harness placing the ego checks a pose with it before driving from it)."""
        world = self.world
        ego = world.ego
        net = world.network
        frame = world.route_frame()
        route_lane = net.lanes[int(world.extended_route.lane[world.track_index])]
        probes = JUNCTION_OFF_LANE_PROBES if route_lane.is_connector else OFF_LANE_PROBES
        if self._footprint_on_route_lane(frame, route_lane.width / 2.0, probes):
            return False, False
        under = net.surface_lanes_at(ego.x, ego.y, margin=0.25)
        if not np.any(net.lane_kind[under] != LaneKind.PARKING):  # parking lanes / shoulders are not road
            return not self.in_junction_area(ego.x, ego.y), False
        return False, self._in_oncoming_lane(route_lane.index if route_lane.is_connector else None, probes)

    def _probe_points(self, probes: tuple[tuple[float, float], ...] = OFF_LANE_PROBES) -> np.ndarray:
        ego = self.world.ego
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        length, width = ego.cfg.length, ego.cfg.width
        return np.array([(ego.x + c * a * length - s * b * width, ego.y + s * a * length + c * b * width)
                         for a, b in probes])

    def _footprint_on_route_lane(self, frame: RouteFrameLike, half_width: float,
                                 probes: tuple[tuple[float, float], ...] = OFF_LANE_PROBES) -> bool:
        ego = self.world.ego
        rel = math.remainder(ego.yaw - frame.heading, 2.0 * math.pi)
        if frame.distance > half_width or abs(rel) >= WITH_ANGLE:
            return False
        sin_rel, cos_rel = math.sin(rel), math.cos(rel)
        limit = half_width - PROBE_CURVE_MARGIN
        length, width = ego.cfg.length, ego.cfg.width
        return all(abs(frame.lateral + a * length * sin_rel + b * width * cos_rel) <= limit for a, b in probes)

    def _in_oncoming_lane(self, own_connector: int | None,
                          probes: tuple[tuple[float, float], ...] = OFF_LANE_PROBES) -> bool:
        net = self.world.network
        points = self._probe_points(probes)
        owner, lanes, headings = net.surface_segments_at(points)
        if len(lanes) == 0:
            return False
        kinds = net.lane_kind[lanes]
        lanes_ok = (kinds == LaneKind.DRIVING) | (kinds == LaneKind.CONNECTOR)
        diff = np.abs(wrap_angle(headings - self.world.ego.yaw))
        against = lanes_ok & (diff > ONCOMING_ANGLE)
        along = lanes_ok & (diff < WITH_ANGLE)
        if own_connector is not None:
            # The own connector counts as "with" unless the car drives it the wrong way.
            along = (along & (kinds != LaneKind.CONNECTOR)) | ((lanes == own_connector) & (diff <= ONCOMING_ANGLE))
        n = len(points)
        against_at = np.bincount(owner, weights=against, minlength=n) > 0
        along_at = np.bincount(owner, weights=along, minlength=n) > 0
        return bool(np.any(against_at & ~along_at))

    def in_junction_area(self, x: float, y: float) -> bool:
        for junction in self.world.network.junctions.values():
            if len(junction.shape) >= 3 and abs(junction.center[0] - x) < 60 and abs(junction.center[1] - y) < 60:
                if point_in_polygon(np.array([[x, y]]), junction.shape)[0]:
                    return True
        return False
