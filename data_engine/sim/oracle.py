"""Ground-truth oracle: the affordances and the privileged queries of the current world state.

Everything here is a pure query: nothing changes the world, call order does not matter,
and results are cached until the world's state changes (a step, a reset, a new route, a
teleport; see ``World.state_version``). The expert driver, the policy reward and the
evaluation read these instead of the world's private state.

Stopping constraints (:meth:`Oracle.stopping_constraint`) are what legitimately hold the
ego in place; the world suspends its no-progress counter while one holds the car.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING, Any

import numpy as np

from data_engine.affordances import LOOKAHEAD_DISTANCE, Affordances, braking_distance
from data_engine.sim.geometry import TWO_PI
from data_engine.sim.pedestrians import PEDESTRIAN_RADIUS
from data_engine.sim.planner import RoadOption
from data_engine.sim.props import PropKind
from data_engine.sim.road_network import Signal

if TYPE_CHECKING:
    from data_engine.sim.world import World

VEHICLE_CORRIDOR = 1.5  # half-width of the path corridor for vehicles (m from the route centre)
PEDESTRIAN_CORRIDOR = 1.8  # half-width for pedestrians (ego half-width + margin)

# The expert's free-road speed model (ExpertConfig uses the same defaults; desired_speed() takes overrides).
SPEED_FACTOR = 0.9  # fraction of the lane speed limit
MAX_SPEED = 12.0  # m/s
LATERAL_ACCEL = 2.0  # m/s^2 allowed in curves
COMFORT_DECEL = 3.5  # m/s^2
MIN_DESIRED_SPEED = 1.0  # m/s floor of the desired speed (a lane's limit never stalls the car)
PEDESTRIAN_CAUTION = 4.5  # m from the route centre: walkers this close ahead are yielded to
JUNCTION_YIELD_DISTANCE = 12.0  # m: a conflicting held movement within this of the entry makes the ego wait
JUNCTION_YIELD_MARGIN = 4.0  # m beyond the comfortable braking distance the yield looks (faster: farther)
SLOW_LEAD_SPEED = 1.0  # m/s: a lead vehicle slower than this (a queue, a stopped car) holds the ego
STOP_SPEED = 0.1  # m/s: the ego stands still below this (a completed stop at a stop sign; the reward uses it too)

# Corner signs of box_corners' order (front-left, rear-left, rear-right, front-right) and each corner's successor.
_CORNER_LONG = np.array([1.0, -1.0, -1.0, 1.0])
_CORNER_LAT = np.array([1.0, 1.0, -1.0, -1.0])
_NEXT_CORNER = np.array([1, 2, 3, 0])


def box_outline_points(x: np.ndarray, y: np.ndarray, yaw: np.ndarray, length: np.ndarray,
                       width: np.ndarray) -> np.ndarray:
    """(N, 8, 2): each box's 4 corners (``geometry.box_corners``) then its 4 edge midpoints (corner k to k + 1).

    Bit-identical to ``box_corners`` followed by ``0.5 * (corners + np.roll(corners, -1, axis=1))``
    (``a - b`` is ``a + (-b)`` in IEEE arithmetic, so the signs can be applied as factors), with a
    third of the numpy calls: the oracle builds these for the vehicles ahead at every step.
    """
    c, s = np.cos(yaw), np.sin(yaw)
    hl, hw = 0.5 * length, 0.5 * width
    hl_c, hl_s = (hl * c)[:, None], (hl * s)[:, None]
    hw_c, hw_s = (hw * c)[:, None], (hw * s)[:, None]
    out = np.empty((len(x), 8, 2))
    out[:, :4, 0] = (x[:, None] + hl_c * _CORNER_LONG) - hw_s * _CORNER_LAT
    out[:, :4, 1] = (y[:, None] + hl_s * _CORNER_LONG) + hw_c * _CORNER_LAT
    out[:, 4:] = 0.5 * (out[:, :4] + out[:, _NEXT_CORNER])
    return out


class ConstraintKind(StrEnum):
    RED_LIGHT = "red_light"
    STOP_SIGN = "stop_sign"
    PEDESTRIAN = "pedestrian"
    VEHICLE = "vehicle"  # a stopped / much slower lead vehicle that holds the ego (queue at a light)
    JUNCTION_YIELD = "junction_yield"  # a background vehicle holds a conflicting junction movement


@dataclass(frozen=True)
class StoppingConstraint:
    kind: ConstraintKind
    distance: float  # m along the route from the ego front bumper to where the car must stand (>= 0)

    def as_dict(self) -> dict[str, Any]:
        return {"kind": str(self.kind), "distance": self.distance}


class Oracle:
    """Privileged, side-effect-free queries over a :class:`World` (cached per world state)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._version = -1
        self._cache: dict[Any, Any] = {}
        self._parked_key: tuple[Any, ...] | None = None
        self._parked = np.zeros((5, 0))
        self._route_key: tuple[Any, ...] | None = None
        self._route_lists: tuple[list[int], list[float], list[float], list[float], bool] = ([], [], [], [], True)

    def _cached(self, key: Any, compute: Callable[[], Any]) -> Any:
        version = self.world.state_version
        if version != self._version:
            self._cache.clear()
            self._version = version
        if key not in self._cache:
            self._cache[key] = compute()
        return self._cache[key]

    # ------------------------------------------------------------------ affordances
    def affordances(self) -> Affordances:
        """Ground-truth affordances of the current state (physical units, DESIGN.md table)."""
        return self._perception()[0]

    def lead_vehicle_speed(self) -> float:
        """m/s of the lead vehicle inside the corridor within D (0.0 if none, or a parked car)."""
        return self._perception()[1]

    def lead_is_background(self) -> bool:
        """Whether the lead vehicle within D is a (moving) background vehicle, not a parked car."""
        return self._perception()[2]

    def lead_index(self) -> int | None:
        """The lead within D that ``vehicle_distance`` measures: a background vehicle's index (< ``traffic.n``),
        or ``traffic.n + k`` for the k-th parked car (``_parked_cars``); None without a lead within D."""
        return self._perception()[3]

    def _perception(self) -> tuple[Affordances, float, bool, int | None]:
        return self._cached("affordances", self._compute_affordances)

    def _compute_affordances(self) -> tuple[Affordances, float, bool, int | None]:
        world = self.world
        ego = world.ego
        net = world.network
        route = world.extended_route
        D = LOOKAHEAD_DISTANCE
        s_centre, lateral, heading, seg, _ = world.route_frame()
        half = ego.cfg.length / 2.0
        s_front = s_centre + half
        # geometry.wrap_angle in plain floats (Python's % is numpy's mod for floats: the same bits)
        relative_angle = math.pi - (math.pi - float(ego.yaw - heading)) % TWO_PI
        # Route window ahead: waypoints from the ego rear to front + D (+ margin for boxes).
        lo = max(seg - 8, 0)
        hi = route.index_at(s_front + D + 6.0) + 2
        win_xy = route.xy[lo:hi]
        win_s = route.s[lo:hi]
        win_dir_memo: list[tuple[np.ndarray, np.ndarray]] = []  # (cos, sin) of the window, built on first use

        def win_dir() -> tuple[np.ndarray, np.ndarray]:
            if not win_dir_memo:
                win_dir_memo.append((np.cos(route.heading[lo:hi]), np.sin(route.heading[lo:hi])))
            return win_dir_memo[0]

        def along_route(points: np.ndarray, corridor: float) -> np.ndarray:
            """Along-route s of each point inside the corridor (inf outside)."""
            if len(points) == 0:
                return np.zeros(0)
            # x and y apart: a sum over a length-2 axis is a + b, so these are the same bits as
            # ((p - w) ** 2).sum(axis=-1) and (dk * dir).sum(axis=-1), at half the cost.
            dx = points[:, 0, None] - win_xy[None, :, 0]
            dy = points[:, 1, None] - win_xy[None, :, 1]
            dist2 = dx * dx + dy * dy
            k = np.argmin(dist2, axis=1)
            rows = np.arange(len(points))
            dkx, dky = dx[rows, k], dy[rows, k]
            cos_h, sin_h = win_dir()
            ck, sk = cos_h[k], sin_h[k]
            along = dkx * ck + dky * sk
            lat = np.abs(dkx * -sk + dky * ck)
            s_pts = win_s[k] + along
            inside = (lat <= corridor) & (np.sqrt(dist2[rows, k]) <= corridor + 1.5)
            return np.where(inside, s_pts, np.inf)

        # Vehicles (background + parked cars): nearest corner/centre inside the corridor ahead.
        # Indices count traffic first, then parked cars (ties in the argmin below keep that order).
        tr = world.traffic
        parked = self._parked_cars()
        vehicle_distance = D
        lead_speed = 0.0
        lead_background = False
        lead_index: int | None = None
        reach = D + half + 8.0
        near_tr = np.nonzero(np.hypot(tr.x - ego.x, tr.y - ego.y) < reach)[0]
        near_pk = np.nonzero(np.hypot(parked[0] - ego.x, parked[1] - ego.y) < reach)[0]
        if len(near_tr) or len(near_pk):
            boxes = np.concatenate([np.stack([tr.x[near_tr], tr.y[near_tr], tr.yaw[near_tr], tr.length[near_tr],
                                              tr.width[near_tr]]), parked[:, near_pk]], axis=1)
            # A box whose centre is farther than its half diagonal + the corridor test's 3 m (+ 0.5 m for
            # rounding) from every window waypoint has no outline point inside the corridor (along_route
            # gives inf for all of them): dropping it before building outline points changes no result.
            d2 = ((boxes[0][:, None] - win_xy[None, :, 0]) ** 2 + (boxes[1][:, None] - win_xy[None, :, 1]) ** 2)
            r = 0.5 * np.hypot(boxes[3], boxes[4]) + (VEHICLE_CORRIDOR + 1.5 + 0.5)
            keep = np.nonzero(d2.min(axis=1) <= r * r)[0]
            near = np.concatenate([near_tr, len(tr.x) + near_pk])[keep]
            boxes = boxes[:, keep]
            if len(near):
                # Points on the box outline: corners and edge midpoints (rear/front/side faces).
                pts = box_outline_points(boxes[0], boxes[1], boxes[2], boxes[3], boxes[4]).reshape(-1, 2)
                s_pts = along_route(pts, VEHICLE_CORRIDOR).reshape(len(near), -1)
                gap = s_pts.min(axis=1) - s_front
                ok = (gap > -half) & np.isfinite(gap)
                if ok.any():
                    k = int(np.argmin(np.where(ok, gap, np.inf)))
                    vehicle_distance = float(min(max(gap[k], 0.0), D))
                    lead = int(near[k])
                    if gap[k] < D:  # the box window reaches past D; a lead beyond D is no lead
                        lead_index = lead
                        lead_background = lead < tr.n
                        lead_speed = float(tr.speed[lead]) if lead_background else 0.0
        pedestrian_distance = D
        peds = world.pedestrians.positions()
        if len(peds):
            # Only walkers whose centre is ahead of the front bumper: one beside the body cannot be
            # driven into by going forward, and holding the car for it deadlocks with a walker that
            # waits for the car (it walks on once the car has moved).
            s_c = along_route(peds, PEDESTRIAN_CORRIDOR + PEDESTRIAN_RADIUS) - s_front
            s_p = s_c[(s_c > 0.0) & np.isfinite(s_c)] - PEDESTRIAN_RADIUS
            if len(s_p):
                pedestrian_distance = float(min(max(s_p.min(), 0.0), D))
        # Lights and stop signs along the route (connector entries).
        light_distance, red_light = D, 0
        stop_distance, stop_sign = D, 0
        for lane_index, entry in self._route_connectors(s_front, 0.5, D):
            lane = net.lanes[lane_index]
            dist = max(float(entry - s_front), 0.0)
            if lane.tl_id is not None and light_distance >= D:
                light_distance = dist
                red_light = int(world.signals.state[lane_index] in (Signal.RED, Signal.YELLOW))
            if lane.stop_sign and stop_distance >= D:
                stop_distance = dist
                # The violation's rule (events.stop_counts: where the car last stood, in world
                # coordinates), not route s: the two disagreed after a weave (red team R8), and a
                # replan at a stop-line destination reset route s, so the flag asked for the stop again (R11).
                stop_sign = int(not world.events.stop_counts(lane.from_lane))
        hazard_range = braking_distance(ego.speed)
        hazard_stop = int(min(vehicle_distance, pedestrian_distance) <= hazard_range and
                          min(vehicle_distance, pedestrian_distance) < D)
        idx = world.track_index
        lane_now = net.lanes[int(route.lane[idx])]
        target_k = route.index_at(s_centre + max(8.0, 2.0 * ego.speed))
        px, py = route.xy[target_k].tolist()
        tx, ty = px - ego.x, py - ego.y
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        target = (float(c * tx + s * ty), float(-s * tx + c * ty))
        value = Affordances(
            lateral_distance=float(lateral), relative_angle=relative_angle, vehicle_distance=vehicle_distance,
            traffic_light_distance=light_distance, stop_sign_distance=stop_distance,
            pedestrian_distance=pedestrian_distance, red_light=red_light, stop_sign=stop_sign,
            hazard_stop=hazard_stop, command=int(route.command[idx]) if len(route.command) else int(
                RoadOption.LANEFOLLOW),
            speed_limit=float(lane_now.speed_limit), in_junction=bool(lane_now.is_connector), target_point=target)
        return value, lead_speed, lead_background, lead_index

    def _parked_cars(self) -> np.ndarray:
        """(5, P) x, y, yaw, length, width of the parked cars among the static props.

        Props are static: rebuilt only when ``all_static`` returns another object or new arrays
        (``StaticProps.append`` replaces them), not concatenated again every step.
        """
        static = self.world.all_static()
        key = self._parked_key
        if key is None or key[0] is not static or key[1] is not static.x or key[2] is not static.kind:
            cars = static.kind == PropKind.PARKED_CAR
            self._parked = np.stack([np.asarray(a[cars], dtype=np.float64) for a in
                                     (static.x, static.y, static.yaw, static.length, static.width)])
            self._parked_key = (static, static.x, static.kind)
        return self._parked

    def _route_as_lists(self) -> tuple[list[int], list[float], list[float], list[float], bool]:
        """(lanes, lane entry s, waypoint s, waypoint headings, entries sorted) of the extended route.

        Plain Python floats: the same values as the arrays', without a numpy scalar per element read in
        the per-step loops; rebuilt when the route (or one of its arrays) is replaced.
        """
        route = self.world.extended_route
        key = self._route_key
        if (key is None or key[0] is not route or key[1] is not route.lane_entry_s or key[2] is not route.s
                or key[3] is not route.heading or key[4] is not route.lanes):
            entries = [float(e) for e in route.lane_entry_s]
            ordered = all(a <= b for a, b in itertools.pairwise(entries))
            self._route_lists = ([int(ln) for ln in route.lanes], entries, route.s.tolist(), route.heading.tolist(),
                                 ordered)
            self._route_key = (route, route.lane_entry_s, route.s, route.heading, route.lanes)
        return self._route_lists

    def _route_connectors(self, s_front: float, behind: float, max_distance: float) -> Iterator[tuple[int, float]]:
        """(lane index, entry s) of the route's connector lanes entered from ``behind`` m behind the ego
        front to ``max_distance`` m ahead of it, in route order (the one loop of the affordances'
        lights and signs, the next connector and the junction conflict)."""
        lanes, entries, _, _, _ = self._route_as_lists()
        net_lanes = self.world.network.lanes
        start = self._first_lane_from(s_front - behind)
        for lane_index, entry in zip(lanes[start:], entries[start:], strict=True):
            if entry < s_front - behind:
                continue
            if entry - s_front > max_distance:
                return
            if net_lanes[lane_index].is_connector:
                yield lane_index, entry

    def _first_lane_from(self, s: float) -> int:
        """Index of the first route lane whose entry is >= s (0 if the entries are not sorted): every lane
        before it has ``entry < s``, which the lane loops skip anyway."""
        _, entries, _, _, ordered = self._route_as_lists()
        return bisect.bisect_left(entries, s) if ordered else 0

    # ------------------------------------------------------------------ speed model
    def curve_speed(self, lateral_accel: float = LATERAL_ACCEL, comfort_decel: float = COMFORT_DECEL,
                    max_speed: float = MAX_SPEED) -> float:
        """Highest speed (m/s) that can still brake down to every curve speed 5-20 m ahead on the route."""
        return self._cached(("curve", lateral_accel, comfort_decel, max_speed),
                            lambda: self._compute_curve_speed(lateral_accel, comfort_decel, max_speed))

    def _compute_curve_speed(self, lateral_accel: float, comfort_decel: float, max_speed: float) -> float:
        world = self.world
        route = world.extended_route
        s0 = world.route_frame().s
        speeds = [max_speed]
        aheads = (5.0, 10.0, 15.0, 20.0)
        # Route.index_at of the 8 window ends in one searchsorted (same indices, an eighth of the calls).
        ends = [v for ahead in aheads for v in (s0 + ahead, s0 + ahead + 6.0)]
        last = len(route.s) - 1
        idx = [min(max(k - 1, 0), last) for k in np.searchsorted(route.s, ends, side="right").tolist()]
        _, _, route_s, route_heading, _ = self._route_as_lists()
        for j, ahead in enumerate(aheads):
            a, b = idx[2 * j], idx[2 * j + 1]
            if b <= a:
                continue
            dh = abs(math.remainder(route_heading[b] - route_heading[a], 2 * math.pi))
            ds = route_s[b] - route_s[a]
            curvature = dh / max(ds, 1e-3)
            if curvature > 1e-3:
                # Allow braking down to the curve speed over the distance to it.
                v_curve = math.sqrt(lateral_accel / curvature)
                speeds.append(math.sqrt(v_curve ** 2 + 2 * comfort_decel * max(ahead - 5.0, 0.0)))
        return min(speeds)

    def desired_speed(self, speed_factor: float = SPEED_FACTOR, max_speed: float = MAX_SPEED,
                      lateral_accel: float = LATERAL_ACCEL, comfort_decel: float = COMFORT_DECEL) -> float:
        """Free-road target speed (m/s) the expert uses: ``max(1, min(limit * 0.9, curve speed, 12))``.

        ``limit`` is the speed limit of the route lane under the ego, the curve speed keeps the
        lateral acceleration at 2 m/s^2 on the curves 5-20 m ahead (with comfortable braking to
        them). Lead vehicles, lights and signs are not in it (see :meth:`stopping_constraint`).
        """
        limit = self.affordances().speed_limit
        return max(MIN_DESIRED_SPEED, min(limit * speed_factor, self.curve_speed(lateral_accel, comfort_decel,
                                                                                   max_speed)))

    # ------------------------------------------------------------------ junctions and walkers
    def _next_connector(self, max_distance: float) -> tuple[int, float] | None:
        """(connector lane, distance from the ego front to its entry) of the next junction movement."""
        return self._cached(("next_connector", max_distance), lambda: self._find_next_connector(max_distance))

    def _find_next_connector(self, max_distance: float) -> tuple[int, float] | None:
        world = self.world
        s_front = world.route_frame().s + world.ego.cfg.length / 2.0
        for lane_index, entry in self._route_connectors(s_front, 0.3, max_distance):
            return lane_index, float(entry - s_front)
        return None

    def next_connector(self, max_distance: float = LOOKAHEAD_DISTANCE) -> int | None:
        nxt = self._next_connector(max_distance)
        return None if nxt is None else nxt[0]

    def next_connector_distance(self, max_distance: float = LOOKAHEAD_DISTANCE) -> float | None:
        nxt = self._next_connector(max_distance)
        return None if nxt is None else nxt[1]

    def next_light_is_yellow(self) -> bool:
        nxt = self._next_connector(LOOKAHEAD_DISTANCE)
        return nxt is not None and self.world.signals.state[nxt[0]] == Signal.YELLOW

    def junction_yield_distance(self) -> float:
        """How far before a junction entry held conflicting movements make the ego wait (m):
        ``max(12, v^2 / (2 * 3.5) + 4)``, so the ego can still stop comfortably for one; at 12 m/s a
        fixed 12 m saw a conflict when it could no longer stop and ran into the junction."""
        v = self.world.ego.speed
        return max(JUNCTION_YIELD_DISTANCE, v * v / (2.0 * COMFORT_DECEL) + JUNCTION_YIELD_MARGIN)

    def junction_conflict_ahead(self, max_distance: float) -> bool:
        """A background vehicle holds a movement that crosses or merges with one of the ego's junction
        movements entered within ``max_distance`` (see :meth:`junction_conflict_distance`)."""
        return self.junction_conflict_distance(max_distance) is not None

    def junction_conflict_distance(self, max_distance: float) -> float | None:
        """Distance from the ego front to the entry of the first route connector entered within
        ``max_distance`` that a background vehicle's held movement crosses or merges with; None if none.

        Every connector in reach counts, not only the next one: town03's complex junctions chain
        connectors through lanes of 0.1-2 m, and a car granted a movement that crosses the second
        one hit the ego there (the yield looked only at the first).
        """
        return self._cached(("conflict", max_distance), lambda: self._find_conflict(max_distance))

    def _find_conflict(self, max_distance: float) -> float | None:
        world = self.world
        s_front = world.route_frame().s + world.ego.cfg.length / 2.0
        conflicts_of = world.network.conflicts
        for lane_index, entry in self._route_connectors(s_front, 0.3, max_distance):
            conflicts = conflicts_of.get(lane_index)
            if conflicts is not None and world.traffic.holds_any(conflicts):
                return max(float(entry - s_front), 0.0)
        return None

    def pedestrian_near_path(self, corridor: float, max_distance: float = LOOKAHEAD_DISTANCE) -> float:
        """Along-route distance to the nearest pedestrian within ``corridor`` m of the route (inf if none).

        Only walkers ahead of the ego's front bumper count (nearest route waypoint past it), as
        for the ``pedestrian_distance`` affordance.
        """
        return self._cached(("pedestrian_near_path", corridor, max_distance),
                            lambda: self._compute_pedestrian_near_path(corridor, max_distance))

    def _compute_pedestrian_near_path(self, corridor: float, max_distance: float) -> float:
        world = self.world
        peds = world.pedestrians.positions()
        if len(peds) == 0:
            return math.inf
        route = world.extended_route
        s_front = world.route_frame().s + world.ego.cfg.length / 2.0
        lo = world.track_index
        hi = route.index_at(s_front + max_distance) + 2
        pts = route.xy[lo:hi]
        d = np.sqrt(((peds[:, None, :] - pts[None, :, :]) ** 2).sum(axis=2))
        k = d.argmin(axis=1)
        near = d[np.arange(len(peds)), k] <= corridor
        ahead = near & (route.s[lo + k] > s_front)  # beside the body does not count (see affordances)
        if not ahead.any():
            return math.inf
        return float(max((route.s[lo + k[ahead]] - s_front).min(), 0.0))

    # ------------------------------------------------------------------ stopping constraints
    def stopping_constraint(self) -> StoppingConstraint | None:
        """The nearest active reason within D for the ego to stand still, else None.

        * ``RED_LIGHT``: the next light on the route is red, or yellow while the ego can still
          stop before the line at 3.5 m/s^2; distance to the stop line.
        * ``STOP_SIGN``: a stop sign whose full stop is not yet done; distance to its line.
        * ``PEDESTRIAN``: a walker in the path corridor (the affordance) or within 4.5 m of the
          route ahead (about to step in, the expert yields to them); distance to the walker. Only
          walkers ahead of the front bumper count: one beside the body never holds the car.
        * ``VEHICLE``: the lead background vehicle in the corridor moves slower than 1 m/s (a
          queue, a car waiting at a light); distance = the gap to its rear. Parked cars do not
          count: nothing ever releases them, so the no-progress rule must be able to end the episode.
        * ``JUNCTION_YIELD``: a background vehicle holds a movement that conflicts with the ego's
          junction movements entered within :meth:`junction_yield_distance` (12 m, more when
          fast: the comfortable braking distance + 4 m); distance to that movement's entry.
        """
        return self._cached("constraint", self._compute_stopping_constraint)

    def _compute_stopping_constraint(self) -> StoppingConstraint | None:
        world = self.world
        aff = self.affordances()
        D = LOOKAHEAD_DISTANCE
        found: list[StoppingConstraint] = []
        if aff.red_light and aff.traffic_light_distance < D:
            v = world.ego.speed
            can_stop = v * v / (2.0 * COMFORT_DECEL) <= aff.traffic_light_distance + 0.5
            if not self.next_light_is_yellow() or can_stop:
                found.append(StoppingConstraint(ConstraintKind.RED_LIGHT, aff.traffic_light_distance))
        if aff.stop_sign and aff.stop_sign_distance < D:
            found.append(StoppingConstraint(ConstraintKind.STOP_SIGN, aff.stop_sign_distance))
        walker = min(aff.pedestrian_distance, self.pedestrian_near_path(PEDESTRIAN_CAUTION))
        if walker < D:
            found.append(StoppingConstraint(ConstraintKind.PEDESTRIAN, float(walker)))
        if aff.vehicle_distance < D and self.lead_is_background() and self.lead_vehicle_speed() < SLOW_LEAD_SPEED:
            found.append(StoppingConstraint(ConstraintKind.VEHICLE, aff.vehicle_distance))
        dist = self.junction_conflict_distance(self.junction_yield_distance())
        if dist is not None:
            found.append(StoppingConstraint(ConstraintKind.JUNCTION_YIELD, dist))
        if not found:
            return None
        return min(found, key=lambda c: c.distance)  # min() keeps the first of equal distances
