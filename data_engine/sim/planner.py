"""Global route planner: A* on the lane graph, dense waypoints and CARLA-style turn commands."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from data_engine.sim.geometry import forward_points, resample_polyline, smooth_polyline, wrap_angle
from data_engine.sim.road_network import LANE_CHANGE_JUNCTION_CLEARANCE, MIN_LANE_CHANGE_LENGTH, RoadNetwork


class RoadOption(IntEnum):
    """Turn commands, numbered like CARLA's ``RoadOption`` (TransFuser's command input)."""

    VOID = -1
    LEFT = 1
    RIGHT = 2
    STRAIGHT = 3
    LANEFOLLOW = 4
    CHANGELANELEFT = 5
    CHANGELANERIGHT = 6


#: Gaussian sigma (m of arc length) that rounds the route's corners (0 keeps the raw polygon).
ROUTE_SMOOTHING_SIGMA = 1.5


class RouteError(RuntimeError):
    """No connected route exists between the requested lanes."""


@dataclass
class Route:
    """A planned route: the lane sequence plus dense waypoints every <= 1 m.

    ``lanes`` may contain lane changes (consecutive lanes that are neighbours, not
    successors); the waypoints blend across the change over ``lane_change_length`` metres.
    """

    lanes: list[int]
    xy: np.ndarray  # (W, 2)
    heading: np.ndarray  # (W,)
    s: np.ndarray  # (W,) cumulative arc length
    lane: np.ndarray  # (W,) lane index at each waypoint
    command: np.ndarray  # (W,) RoadOption of the next manoeuvre at or after each waypoint
    lane_entry_s: np.ndarray  # (len(lanes),) route s where each lane starts

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def index_at(self, s: float) -> int:
        return int(min(max(np.searchsorted(self.s, s, side="right") - 1, 0), len(self.s) - 1))

    def point_at(self, s: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length s, interpolated between waypoints."""
        k = min(self.index_at(s), len(self.xy) - 2)
        seg = self.xy[k + 1] - self.xy[k]
        t = min(max((s - self.s[k]) / max(self.s[k + 1] - self.s[k], 1e-9), 0.0), 1.0)
        x, y = self.xy[k] + seg * t
        return float(x), float(y), float(np.arctan2(seg[1], seg[0]))


def is_lane_change(network: RoadNetwork, lane_from: int, lane_to: int) -> bool:
    """Whether the route step ``lane_from`` -> ``lane_to`` changes to a same-direction neighbour lane."""
    lane = network.lanes[lane_from]
    return lane_to in (lane.left, lane.right)


def lane_change_spans(network: RoadNetwork, route: Route) -> list[tuple[float, float]]:
    """Route-s intervals ``[s0, s1)`` of the route's lane-change blends (:meth:`RoutePlanner.build_route`).

    Over a blend the route's waypoints (and the route-relative ``lateral_distance`` label) move across to the
    neighbour lane while the road does not change. The blend's waypoints carry the new lane's tag before that
    lane's own slice begins at its ``lane_entry_s``, so each span runs from the first waypoint tagged with the
    new lane after the old lane's entry to the new lane's entry.
    """
    spans: list[tuple[float, float]] = []
    for j in range(len(route.lanes) - 1):
        if not is_lane_change(network, route.lanes[j], route.lanes[j + 1]):
            continue
        s_old, s_new = float(route.lane_entry_s[j]), float(route.lane_entry_s[j + 1])
        tagged = np.flatnonzero((route.lane == route.lanes[j + 1]) & (route.s >= s_old) & (route.s < s_new))
        if len(tagged):
            spans.append((float(route.s[tagged[0]]), s_new))
    return spans


def turn_option(network: RoadNetwork, connector: int) -> RoadOption:
    """LEFT / RIGHT / STRAIGHT from the heading change through a connector (35 deg threshold, as
    CARLA's GlobalRoutePlanner), falling back to SUMO's ``dir`` for very short connectors."""
    lane = network.lanes[connector]
    start = lane.wp_start
    h0 = network.wp_heading[start]
    h1 = network.wp_heading[start + lane.wp_count - 1]
    dh = float(wrap_angle(h1 - h0))
    if abs(dh) < math.radians(35):
        return RoadOption.STRAIGHT
    return RoadOption.LEFT if dh > 0 else RoadOption.RIGHT


def _turn_angle(network: RoadNetwork, lane_index: int) -> float:
    """Heading change along a lane (0 for plain lanes in practice: they are near straight)."""
    lane = network.lanes[lane_index]
    h0 = network.wp_heading[lane.wp_start]
    h1 = network.wp_heading[lane.wp_start + lane.wp_count - 1]
    return float(wrap_angle(h1 - h0))


class RoutePlanner:
    """Plans lane-level routes and turns them into dense waypoints with commands.

    The waypoints follow the lanes' centre lines without the pieces that double back
    (:func:`~data_engine.sim.geometry.forward_points`) and with their corners rounded by a Gaussian of
    ``smoothing_sigma`` m along arc length (0: the raw lane polygon); both are part of a route's hash.
    """

    def __init__(self, network: RoadNetwork, lane_change_length: float = 12.0,
                 smoothing_sigma: float = ROUTE_SMOOTHING_SIGMA) -> None:
        if smoothing_sigma < 0.0:
            raise ValueError(f"smoothing_sigma must be >= 0 m, got {smoothing_sigma}")
        self.network = network
        self.lane_change_length = lane_change_length
        self.smoothing_sigma = smoothing_sigma

    def plan(self, start_lane: int, goal_lane: int, start_s: float = 0.0, goal_s: float | None = None) -> Route:
        path = self.network.shortest_lane_path(start_lane, goal_lane)
        if path is None:
            raise RouteError(f"no route from lane {self.network.lanes[start_lane].lane_id} to "
                             f"{self.network.lanes[goal_lane].lane_id}")
        return self.build_route(path, start_s=start_s, goal_s=goal_s)

    def build_route(self, lanes: list[int], start_s: float = 0.0, goal_s: float | None = None) -> Route:
        """Dense waypoints for a lane sequence (successor steps and lane changes).

        A lane change ends ``LANE_CHANGE_JUNCTION_CLEARANCE`` (15 m) before the next junction entry
        (stop line) of the lane changed into; where even a ``MIN_LANE_CHANGE_LENGTH`` change does
        not fit (a short last lane, a start too late in it) this raises :class:`RouteError`.
        """
        net = self.network
        segments: list[np.ndarray] = []
        lane_tags: list[np.ndarray] = []
        commands_per_lane: list[RoadOption] = []
        first_point = [0] * len(lanes)  # index into the concatenated points where each lane begins
        n_points = 0
        # Lane changes: drive on the first lane up to the change point then blend to the neighbour.
        i = 0
        s_from = start_s
        while i < len(lanes):
            lane_index = lanes[i]
            lane = net.lanes[lane_index]
            nxt = lanes[i + 1] if i + 1 < len(lanes) else None
            is_change = nxt is not None and is_lane_change(net, lane_index, nxt)
            s_to = lane.length if (goal_s is None or i < len(lanes) - 1) else min(goal_s, lane.length)
            first_point[i] = n_points
            if is_change:
                # Change across the middle part of the lane, from s_from onwards, ending at least
                # LANE_CHANGE_JUNCTION_CLEARANCE m before the next stop line / junction entry
                # (squeezed down to MIN_LANE_CHANGE_LENGTH; no room: the route is refused).
                limit = min(net.lane_change_limit(lane_index, nxt), lane.length)
                change_start = min(max(s_from, 0.0) + 2.0, max(limit - self.lane_change_length - 1.0, s_from))
                change_end = min(change_start + self.lane_change_length, limit)
                if change_end - change_start < min(MIN_LANE_CHANGE_LENGTH, self.lane_change_length) - 1e-9:
                    raise RouteError(f"no room to change from lane {lane.lane_id} to {net.lanes[nxt].lane_id} "
                                     f"{LANE_CHANGE_JUNCTION_CLEARANCE:.0f} m before the junction (s={s_from:.1f})")
                part = self._lane_slice(lane_index, s_from, change_start)
                if len(part):
                    segments.append(part)
                    lane_tags.append(np.full(len(part), lane_index))
                    n_points += len(part)
                blend = self._blend(lane_index, nxt, change_start, change_end)
                segments.append(blend)
                lane_tags.append(np.full(len(blend), nxt))
                n_points += len(blend)
                commands_per_lane.append(RoadOption.CHANGELANELEFT if nxt == lane.left else RoadOption.CHANGELANERIGHT)
                s_from = change_end
                i += 1
                continue
            part = self._lane_slice(lane_index, s_from, s_to)
            segments.append(part)
            lane_tags.append(np.full(len(part), lane_index))
            n_points += len(part)
            commands_per_lane.append(turn_option(net, lane_index) if lane.is_connector else RoadOption.LANEFOLLOW)
            s_from = 0.0
            i += 1
        pts = np.concatenate(segments)
        tags = np.concatenate(lane_tags)
        # Some SUMO joint lanes run backwards (netconvert's links between overlapping OpenDRIVE
        # roads, e.g. Town03 :38.12_0_1 runs 7.7 m north between two southbound lanes): no car
        # can drive that, so the route skips every point behind its running direction.
        keep = forward_points(pts)
        # Lane entry distances along the kept polyline: a lane entered at a dropped or duplicate
        # point (zero-length SUMO joint lanes, skipped backward lanes) is entered where the route is.
        seg = np.zeros(len(pts))
        kept_idx = np.flatnonzero(keep)
        seg[kept_idx[1:]] = np.linalg.norm(np.diff(pts[kept_idx], axis=0), axis=1)
        kept_cum = np.cumsum(seg)
        entry = kept_cum[np.minimum(first_point, len(pts) - 1)]
        pts, tags = pts[keep], tags[keep]
        if len(pts) < 2:
            pts = np.vstack([pts, pts[-1:] + 1e-3])
            tags = np.concatenate([tags, tags[-1:]])
        # Resample to <= 1 m spacing while keeping lane tags (nearest original vertex).
        xy, s, _ = resample_polyline(pts, 1.0)
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        idx = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(tags) - 1)
        lane_at = tags[idx]
        # SUMO connector shapes are coarse polygons (a turn in 3-5 straight pieces), so the route's
        # heading, and with it the relative_angle label, stepped by up to 0.45 rad at their
        # vertices; CARLA's waypoints follow OpenDRIVE arcs. A Gaussian along arc length rounds the
        # corners (<= 0.3 m off the polygon at sigma 1.5 m) and keeps straight pieces and both ends.
        if self.smoothing_sigma > 0.0:
            xy = smooth_polyline(xy, self.smoothing_sigma)
            s_smooth = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
            entry = np.interp(entry, s, s_smooth)
            s = s_smooth
        d = np.diff(xy, axis=0)
        heading = np.arctan2(d[:, 1], d[:, 0])
        heading = np.concatenate([heading, heading[-1:]])
        command = self._commands(lanes, lane_at, commands_per_lane)
        return Route(lanes=list(lanes), xy=xy, heading=heading, s=s, lane=lane_at.astype(np.int64),
                     command=command, lane_entry_s=entry)

    def _commands(self, lanes: list[int], lane_at: np.ndarray, per_lane: list[RoadOption]) -> np.ndarray:
        """Each waypoint gets the next non-LANEFOLLOW manoeuvre ahead (as TransFuser's command)."""
        option_of = {}
        for ln, opt in zip(lanes, per_lane, strict=False):
            option_of.setdefault(ln, opt)
        raw = np.array([option_of.get(int(ln), RoadOption.LANEFOLLOW) for ln in lane_at], dtype=np.int64)
        out = np.full(len(raw), int(RoadOption.LANEFOLLOW), dtype=np.int64)
        upcoming = int(RoadOption.LANEFOLLOW)
        # Look ahead at most 30 m of waypoints for the next manoeuvre.
        last_seen = -10**9
        for k in range(len(raw) - 1, -1, -1):
            if raw[k] != RoadOption.LANEFOLLOW:
                upcoming = int(raw[k])
                last_seen = k
            out[k] = upcoming if last_seen - k <= 30 else int(RoadOption.LANEFOLLOW)
        return out

    def _lane_slice(self, lane_index: int, s0: float, s1: float) -> np.ndarray:
        net = self.network
        lane = net.lanes[lane_index]
        pts = net.wp_xy[lane.wp_start: lane.wp_start + lane.wp_count + 1]
        ss = net.wp_s[lane.wp_start: lane.wp_start + lane.wp_count + 1]
        s0, s1 = max(0.0, s0), min(lane.length, s1)
        if s1 <= s0:
            return np.zeros((0, 2))
        inner = (ss > s0) & (ss < s1)
        a = np.array(net.lane_point(lane_index, s0)[:2])
        b = np.array(net.lane_point(lane_index, s1)[:2])
        return np.vstack([a, pts[inner], b])

    def _blend(self, lane_a: int, lane_b: int, s0: float, s1: float) -> np.ndarray:
        net = self.network
        n = max(2, math.ceil(s1 - s0) + 1)
        ss = np.linspace(s0, s1, n)
        out = []
        length_a, length_b = net.lanes[lane_a].length, net.lanes[lane_b].length
        for k, sv in enumerate(ss):
            w = 0.5 - 0.5 * math.cos(math.pi * k / (n - 1))  # smooth blend
            pa = np.array(net.lane_point(lane_a, sv)[:2])
            pb = np.array(net.lane_point(lane_b, sv * length_b / max(length_a, 1e-6))[:2])
            out.append((1 - w) * pa + w * pb)
        return np.array(out)

    def continuation_lanes(self, lane_index: int, min_length: float) -> list[int]:
        """Lanes that follow ``lane_index`` for at least ``min_length`` m: the only successor, or
        at a junction the straightest movement (smallest heading change through the connector,
        lowest lane index on ties). Stops at dead ends and before revisiting a lane."""
        net = self.network
        lanes = [lane_index]
        total = 0.0
        seen = {lane_index}
        current = lane_index
        while total < min_length:
            options = [s for s in net.lanes[current].successors if net.lanes[s].routable and s not in seen]
            if not options:
                break
            current = min(options, key=lambda c: (abs(_turn_angle(net, c)), c))
            seen.add(current)
            lanes.append(current)
            total += net.lanes[current].length
        return lanes

    def extend_route(self, route: Route, min_length: float) -> Route:
        """``route`` followed by its continuation (:meth:`continuation_lanes`) for >= ``min_length`` m.

        The route's own arrays are kept as they are (same waypoints, s, commands); the continuation
        is appended, so everything the world measures along the route is unchanged before its end
        and well defined after it. A dead end gives the route unchanged.
        """
        net = self.network
        last = int(route.lanes[-1])
        end = route.xy[-1]
        s_end = net.project_to_lane(last, float(end[0]), float(end[1])).s
        lanes = self.continuation_lanes(last, min_length)
        if len(lanes) == 1 and net.lanes[last].length - s_end < 1.0:
            return route
        ext = self.build_route(lanes, start_s=s_end)
        if len(ext.xy) < 2:
            return route
        offset = route.length
        return Route(lanes=[*route.lanes, *lanes[1:]], xy=np.concatenate([route.xy, ext.xy[1:]]),
                     heading=np.concatenate([route.heading, ext.heading[1:]]),
                     s=np.concatenate([route.s, offset + ext.s[1:]]),
                     lane=np.concatenate([route.lane, ext.lane[1:]]),
                     command=np.concatenate([route.command, ext.command[1:]]),
                     lane_entry_s=np.concatenate([route.lane_entry_s, offset + ext.lane_entry_s[1:]]))

    def random_route_from(self, start_lane: int, rng: np.random.Generator, min_length: float = 200.0,
                          start_s: float = 0.0, max_tries: int = 50) -> Route:
        """A route from ``start_lane`` (from arc length ``start_s``) to a random lane at least ``min_length`` away."""
        net = self.network
        driving = [lane.index for lane in net.lanes if lane.kind == 0 and lane.length > 8.0]
        for _ in range(max_tries):
            goal = int(rng.choice(driving))
            if goal == start_lane:
                continue
            path = net.shortest_lane_path(start_lane, goal)
            if path is None:
                continue
            try:
                route = self.build_route(path, start_s=start_s)
            except RouteError:  # a lane change that does not fit before a junction from start_s
                continue
            if route.length >= min_length:
                return route
        raise RouteError(f"{net.name}: no route of at least {min_length} m from lane {net.lanes[start_lane].lane_id}")

    def route_via(self, rng: np.random.Generator, via_lanes: list[int], min_length: float = 200.0,
                  start_lane: int | None = None, start_s: float = 0.0, max_tries: int = 50) -> Route:
        """A random route that passes through one of ``via_lanes`` (e.g. stop-sign approaches).

        Used for the scenario mix of data collection, so rare situations get enough frames.
        """
        net = self.network
        driving = [lane.index for lane in net.lanes if lane.kind == 0 and lane.length > 8.0]
        for _ in range(max_tries):
            start = start_lane if start_lane is not None else int(rng.choice(driving))
            via = int(rng.choice(via_lanes))
            goal = int(rng.choice(driving))
            first = net.shortest_lane_path(start, via)
            second = net.shortest_lane_path(via, goal)
            if first is None or second is None or goal == via:
                continue
            try:
                route = self.build_route(first + second[1:], start_s=start_s if start_lane is not None else 0.0)
            except RouteError:
                continue
            if route.length >= min_length:
                return route
        raise RouteError(f"{net.name}: no route through the requested lanes found in {max_tries} tries")

    def random_route(self, rng: np.random.Generator, min_length: float = 200.0, max_tries: int = 50) -> Route:
        """A route between two random lanes at least ``min_length`` metres apart along the route."""
        net = self.network
        driving = [lane.index for lane in net.lanes if lane.kind == 0 and lane.length > 8.0]
        for _ in range(max_tries):
            start, goal = rng.choice(driving, size=2, replace=False)
            path = net.shortest_lane_path(int(start), int(goal))
            if path is None:
                continue
            try:
                route = self.build_route(path)
            except RouteError:
                continue
            if route.length >= min_length:
                return route
        raise RouteError(f"{net.name}: no route of at least {min_length} m found in {max_tries} tries")
