"""Road network model: lanes with dense waypoints, junction connectors, signals, stop signs.

The network is pure data plus a few vectorised lookups. Loaders (SUMO nets, the
procedural generator) build :class:`Lane` / :class:`Junction` objects and call
:meth:`RoadNetwork.build`, which resamples every lane to waypoints at most 1 m apart,
stores them in flat arrays (global waypoint ids), and builds a spatial hash over them.

Junction connectors are whole turning paths through a junction: SUMO splits some
connections into a chain of internal lanes (internal junctions for left turns); we
merge each chain into one connector lane so routing, reservations and signals work per
movement, like CARLA's junction lanes.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections import defaultdict
from dataclasses import dataclass, field
from enum import IntEnum
from pathlib import Path

import numpy as np

from data_engine.sim.geometry import polyline_headings, resample_polyline, wrap_angle
from data_engine.sim.vehicle import EgoVehicleConfig

WAYPOINT_SPACING = 1.0
STRAIGHT_TURN = math.radians(15.0)  # connector_turn_radius: heading changes below this are straight
TURN_WINDOW = 3.0  # m, connector_turn_radius: the stretch over which a turn's radius is measured
# m; routes (shortest_lane_path) avoid a connector needing a tighter turn. 10 % allowance: a 3 m
# window over CARLA's 5-point connectors reads a vertex's kink as a little tighter than the curve it
# samples (Town03's :1441_1_0: 4.37 m). Background traffic follows its lanes exactly and still drives them.
DRIVABLE_TURN_RADIUS = 0.9 * EgoVehicleConfig().min_turn_radius
UNDRIVABLE_TURN_COST = 1000.0  # m added to a route through such a connector (shortest_lane_path)
HASH_CELL = 4.0


# Lane changes on routes (RoutePlanner): a change ends at least this far before the next junction
# entry / stop line, and is squeezed to no less than MIN_LANE_CHANGE_LENGTH before it is refused.
LANE_CHANGE_JUNCTION_CLEARANCE = 15.0  # m
MIN_LANE_CHANGE_LENGTH = 8.0  # m
SERIES_JOINT_LENGTH = 5.0  # m: connectors joined by less than this (lanes between) are one path, not conflicting


class LaneKind(IntEnum):
    DRIVING = 0
    CONNECTOR = 1  # a movement through a junction
    PARKING = 2  # road surface, not routable; parked cars stand here
    # OpenDRIVE "bidirectional" (Town03's shared centre lanes): road surface both directions may use,
    # not routable and not a lane-change neighbour, as CARLA's traffic manager treats them.
    BIDIRECTIONAL = 3


class Signal(IntEnum):
    """Per-connector signal state codes (SUMO link states)."""

    NONE = 0  # no traffic light
    GREEN = 1  # 'G' priority green
    GREEN_MINOR = 2  # 'g' green, must yield (permissive left turn)
    YELLOW = 3  # 'y'
    RED = 4  # 'r' (and 'u' red-yellow, treated as red)
    OFF = 5  # 'o'/'O' signal off


SIGNAL_CODES = {"G": Signal.GREEN, "g": Signal.GREEN_MINOR, "y": Signal.YELLOW, "Y": Signal.YELLOW,
                "r": Signal.RED, "R": Signal.RED, "u": Signal.RED, "s": Signal.RED,
                "o": Signal.OFF, "O": Signal.OFF}


@dataclass
class Lane:
    index: int
    lane_id: str
    edge_id: str
    kind: LaneKind
    shape: np.ndarray  # (K, 2) polyline, travel direction
    width: float
    speed_limit: float
    lane_offset: int = 0  # SUMO lane index inside its edge (0 = rightmost)
    successors: list[int] = field(default_factory=list)
    predecessors: list[int] = field(default_factory=list)
    left: int | None = None  # same-direction neighbour lanes of the same edge
    right: int | None = None
    junction_id: str | None = None
    # Connector attributes (kind == CONNECTOR).
    from_lane: int | None = None
    to_lane: int | None = None
    tl_id: str | None = None
    link_index: int = -1
    direction: str = "s"  # SUMO dir: s, l, r, t (turnaround), L, R (partial)
    stop_sign: bool = False  # entering this connector requires a full stop first
    # Filled by RoadNetwork.build().
    length: float = 0.0
    wp_start: int = 0
    wp_count: int = 0  # segments; the lane owns waypoints wp_start .. wp_start + wp_count

    @property
    def is_connector(self) -> bool:
        return self.kind == LaneKind.CONNECTOR

    @property
    def routable(self) -> bool:
        return self.kind in (LaneKind.DRIVING, LaneKind.CONNECTOR)


@dataclass
class Junction:
    junction_id: str
    kind: str  # SUMO junction type: traffic_light, priority, ...
    center: np.ndarray
    shape: np.ndarray  # polygon (M, 2); may be empty
    tl_id: str | None = None
    connectors: list[int] = field(default_factory=list)
    incoming_lanes: list[int] = field(default_factory=list)
    num_approaches: int = 0  # distinct incoming roads


@dataclass
class TrafficLightProgram:
    tl_id: str
    junction_id: str
    phases: list[tuple[float, str]]  # (duration s, state string indexed by link index)

    @property
    def cycle(self) -> float:
        return float(sum(d for d, _ in self.phases))


@dataclass(frozen=True)
class StopSign:
    junction_id: str
    lane: int  # incoming lane whose end is the stop line
    position: tuple[float, float]  # stop-line centre
    heading: float  # travel direction at the stop line


@dataclass(frozen=True)
class LanePosition:
    lane: int
    s: float  # arc length along the lane
    d: float  # signed lateral offset, + left
    heading: float  # lane heading at s
    distance: float  # |d| clipped to the segment (Euclidean distance to the centreline)


class RoadNetwork:
    """Lanes, junctions, signals and stop signs, with dense waypoint arrays and a spatial hash."""

    def __init__(self, name: str, lanes: list[Lane], junctions: dict[str, Junction],
                 traffic_lights: dict[str, TrafficLightProgram], source: str = "") -> None:
        self.name = name
        self.source = source
        self.lanes = lanes
        self.junctions = junctions
        self.traffic_lights = traffic_lights
        self.stop_signs: list[StopSign] = []
        self.stop_sign_lanes: set[int] = set()
        self.lane_by_id = {lane.lane_id: lane.index for lane in lanes}
        self._junction_gap_cache: dict[tuple[int, float], float] = {}
        self._turn_radius_cache: dict[int, float] = {}

    # ------------------------------------------------------------------ build
    def build(self) -> RoadNetwork:
        """Resample lanes, link the graph, place stop signs, compute conflicts and the hash."""
        xy_parts, s_parts, lane_parts, spacing_parts = [], [], [], []
        offset = 0
        for lane in self.lanes:
            xy, s, spacing = resample_polyline(lane.shape, WAYPOINT_SPACING)
            lane.length = float(s[-1])
            lane.wp_start = offset
            lane.wp_count = len(xy) - 1
            offset += len(xy)
            xy_parts.append(xy)
            s_parts.append(s)
            lane_parts.append(np.full(len(xy), lane.index, dtype=np.int32))
            sp = np.full(len(xy), spacing)
            sp[-1] = 0.0
            spacing_parts.append(sp)
        self.wp_xy = np.concatenate(xy_parts)
        self.wp_s = np.concatenate(s_parts)
        self.wp_lane = np.concatenate(lane_parts)
        self.wp_spacing = np.concatenate(spacing_parts)
        headings = [polyline_headings(xy) for xy in xy_parts]
        self.wp_heading = np.concatenate(headings)
        self.wp_dir = np.stack([np.cos(self.wp_heading), np.sin(self.wp_heading)], axis=1)
        self.lane_length = np.array([lane.length for lane in self.lanes])
        self.lane_width = np.array([lane.width for lane in self.lanes])
        self.lane_speed = np.array([lane.speed_limit for lane in self.lanes])
        self.lane_kind = np.array([int(lane.kind) for lane in self.lanes], dtype=np.int8)
        self.lane_wp_start = np.array([lane.wp_start for lane in self.lanes], dtype=np.int64)
        self.lane_wp_count = np.array([lane.wp_count for lane in self.lanes], dtype=np.int64)
        self.wp_width = self.lane_width[self.wp_lane]
        for lane in self.lanes:
            lane.predecessors = []
        for lane in self.lanes:
            for succ in lane.successors:
                self.lanes[succ].predecessors.append(lane.index)
        self._build_hash()
        self._place_stop_signs()
        self._compute_conflicts()
        self.connector_ids = np.array([lane.index for lane in self.lanes if lane.is_connector], dtype=np.int64)
        return self

    def _build_hash(self) -> None:
        cells = np.floor(self.wp_xy / HASH_CELL).astype(np.int64)
        buckets: dict[tuple[int, int], list[int]] = defaultdict(list)
        for gid, (cx, cy) in enumerate(cells.tolist()):
            buckets[(cx, cy)].append(gid)
        self._hash = {k: np.array(v, dtype=np.int64) for k, v in buckets.items()}
        self._empty = np.zeros(0, dtype=np.int64)

    def _place_stop_signs(self) -> None:
        """Deterministic stop-sign rule (documented in README):

        at every unsignalized junction with at least three approaching roads, each approach
        whose movements are all minor links (SUMO link state 'm', i.e. it must yield to
        every other road) gets a stop sign on each of its lanes. Loaders may pre-mark
        connectors with ``stop_sign=True`` (the procedural generator does).
        """
        signed: set[int] = set()
        self.stop_signs = []
        for junction in sorted(self.junctions.values(), key=lambda j: j.junction_id):
            if junction.tl_id is not None or junction.num_approaches < 3:
                continue
            for lane_index in sorted(junction.incoming_lanes):
                lane = self.lanes[lane_index]
                conns = [self.lanes[c] for c in lane.successors if self.lanes[c].is_connector]
                if conns and all(c.stop_sign for c in conns):
                    end = self.wp_xy[lane.wp_start + lane.wp_count]
                    heading = float(self.wp_heading[lane.wp_start + lane.wp_count - 1])
                    self.stop_signs.append(StopSign(junction.junction_id, lane_index,
                                                    (float(end[0]), float(end[1])), heading))
                    signed.add(lane_index)
        # Minor links without a sign (merges, two-road joints) only yield; they need no full stop.
        for lane in self.lanes:
            if lane.is_connector:
                lane.stop_sign = lane.from_lane in signed
        self.stop_sign_lanes = signed

    def _compute_conflicts(self) -> None:
        """Connectors conflict when their paths cross or merge (also across adjacent junctions).

        Paths that start on the same incoming lane only diverge (the follower logic handles
        them); parallel movements stay a lane width apart and do not conflict.
        """
        conns = [lane.index for lane in self.lanes if lane.is_connector]
        samples = {c: self.wp_xy[self.lanes[c].wp_start: self.lanes[c].wp_start + self.lanes[c].wp_count + 1]
                   for c in conns}
        if conns:
            lo = np.array([samples[c].min(axis=0) for c in conns]) - 2.0
            hi = np.array([samples[c].max(axis=0) for c in conns]) + 2.0
            overlap = np.all((lo[:, None, :] <= hi[None, :, :]) & (lo[None, :, :] <= hi[:, None, :]), axis=2)
            candidate_pairs = np.argwhere(np.triu(overlap, k=1))
        else:
            candidate_pairs = np.zeros((0, 2), dtype=np.int64)
        pairs: dict[int, set[int]] = defaultdict(set)
        in_series = self._series_connectors()
        for ia, ib in candidate_pairs.tolist():
            a, b = conns[ia], conns[ib]
            la, lb = self.lanes[a], self.lanes[b]
            if la.from_lane == lb.from_lane or (a, b) in in_series or (b, a) in in_series:
                continue
            threshold = 0.5 * (la.width + lb.width) * 0.75
            pa, pb = samples[a], samples[b]
            d2 = ((pa[:, None, :] - pb[None, :, :]) ** 2).sum(axis=2)
            if d2.min() < threshold * threshold:
                pairs[a].add(b)
                pairs[b].add(a)
        self.conflicts: dict[int, np.ndarray] = {a: np.array(sorted(o), dtype=np.int64) for a, o in pairs.items()}

    def _series_connectors(self) -> set[tuple[int, int]]:
        """Pairs (a, b) of connectors where b follows a through lanes shorter than SERIES_JOINT_LENGTH in all.

        They are one path, driven one after the other (the follower logic handles cars on them), yet their
        ends touch, so the geometric test made them conflict: 97 of Town03's 407 conflict pairs, mostly along
        the roundabout ring (:1205_1_0 -> -11_0 (0.2 m) -> :35.11_0_0 -> :1082_5_0), so a car passing one
        ring connector blocked every car wanting the next, followers on the ring included.
        """
        out: set[tuple[int, int]] = set()
        for a in self.lanes:
            if not a.is_connector or a.to_lane is None:
                continue
            stack = [(a.to_lane, 0.0)]
            while stack:
                lane_index, between = stack.pop()
                lane = self.lanes[lane_index]
                if lane.is_connector:
                    out.add((a.index, lane_index))
                between += lane.length
                if between < SERIES_JOINT_LENGTH:
                    stack.extend((s, between) for s in lane.successors)
        return out

    # ------------------------------------------------------------------ queries
    def in_conflict(self, a: int, b: int) -> bool:
        """Whether two connectors' paths cross or merge."""
        others = self.conflicts.get(a)
        return others is not None and bool(np.any(others == b))

    def doubles_back(self, from_lane: int, to_lane: int) -> bool:
        """Whether the step ``from_lane`` -> ``to_lane`` turns more than 90 deg at the joint (both lanes longer
        than 1 mm): netconvert's joint lanes between overlapping OpenDRIVE roads that run backwards (Town03's
        ``:38.12_0_1`` runs 7.7 m north between two southbound lanes). The route planner drops such pieces
        (geometry.forward_points), background rows hold over them (traffic), benchmarks count them."""
        a, b = self.lanes[from_lane], self.lanes[to_lane]
        if a.length <= 1e-3 or b.length <= 1e-3:
            return False
        end = float(self.wp_heading[a.wp_start + a.wp_count - 1])
        start = float(self.wp_heading[b.wp_start])
        return abs(wrap_angle(start - end)) > 0.5 * math.pi

    def reversed_joint_lanes(self) -> np.ndarray:
        """Per lane: whether it doubles back from some predecessor (:meth:`doubles_back`)."""
        return np.array([any(self.doubles_back(p, lane.index) for p in lane.predecessors) for lane in self.lanes],
                        dtype=bool)

    def nearby_waypoints(self, x: float, y: float, radius: float = HASH_CELL) -> np.ndarray:
        """Global waypoint ids within ``radius`` (<= HASH_CELL) of (x, y), unsorted."""
        cx, cy = math.floor(x / HASH_CELL), math.floor(y / HASH_CELL)
        parts = [self._hash[k] for k in ((cx + i, cy + j) for i in (-1, 0, 1) for j in (-1, 0, 1)) if k in self._hash]
        if not parts:
            return self._empty
        gids = np.concatenate(parts)
        d2 = ((self.wp_xy[gids] - (x, y)) ** 2).sum(axis=1)
        return gids[d2 <= radius * radius]

    def project_to_lane(self, lane_index: int, x: float, y: float) -> LanePosition:
        """Project a point onto one lane's centreline (exact segment projection)."""
        lane = self.lanes[lane_index]
        start, count = lane.wp_start, lane.wp_count
        pts = self.wp_xy[start: start + count + 1]
        a, b = pts[:-1], pts[1:]
        ab = b - a
        ab2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
        t = np.clip((((x, y) - a) * ab).sum(axis=1) / ab2, 0.0, 1.0)
        proj = a + ab * t[:, None]
        d2 = ((proj - (x, y)) ** 2).sum(axis=1)
        k = int(np.argmin(d2))
        return self._lane_position(lane_index, start + k, t[k], x, y)

    def _lane_position(self, lane_index: int, gid: int, t: float, x: float, y: float) -> LanePosition:
        p0 = self.wp_xy[gid]
        seg = self.wp_xy[gid + 1] - p0
        proj = p0 + seg * t
        heading = math.atan2(seg[1], seg[0]) if (seg[0] or seg[1]) else float(self.wp_heading[gid])
        dx, dy = x - proj[0], y - proj[1]
        d = -math.sin(heading) * dx + math.cos(heading) * dy
        s = float(self.wp_s[gid] + t * math.hypot(seg[0], seg[1]))
        return LanePosition(lane_index, s, d, heading, math.hypot(dx, dy))

    def _project_on_segments(self, gids: np.ndarray, xy: np.ndarray | tuple[float, float]
                             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Project ``xy`` (one point or one per waypoint) on each waypoint's outgoing segment within its
        lane (the lane's last waypoint uses the segment into it): ``(lane, segment start, t in [0, 1],
        projected point)``."""
        lane_of = self.wp_lane[gids]
        last = self.lane_wp_start[lane_of] + self.lane_wp_count[lane_of]
        seg_start = np.where(gids >= last, gids - 1, gids)
        a = self.wp_xy[seg_start]
        ab = self.wp_xy[seg_start + 1] - a
        ab2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
        t = np.clip(((xy - a) * ab).sum(axis=1) / ab2, 0.0, 1.0)
        return lane_of, seg_start, t, a + ab * t[:, None]

    def locate(self, x: float, y: float, yaw: float | None = None, radius: float = HASH_CELL,
               kinds: tuple[LaneKind, ...] = (LaneKind.DRIVING, LaneKind.CONNECTOR),
               heading_weight: float = 2.0) -> LanePosition | None:
        """Best lane for a pose: nearest centreline, preferring lanes aligned with ``yaw``.

        Returns None when no lane of the given kinds has a waypoint within ``radius``.
        """
        gids = self.nearby_waypoints(x, y, radius)
        if len(gids) == 0:
            return None
        kind_ok = np.isin(self.lane_kind[self.wp_lane[gids]], [int(k) for k in kinds])
        gids = gids[kind_ok]
        if len(gids) == 0:
            return None
        lane_of, seg_start, t, proj = self._project_on_segments(gids, (x, y))
        dist = np.sqrt(((proj - (x, y)) ** 2).sum(axis=1))
        cost = dist.copy()
        if yaw is not None:
            cost += heading_weight * np.abs(wrap_angle(self.wp_heading[seg_start] - yaw))
        k = int(np.argmin(cost))
        return self._lane_position(int(lane_of[k]), int(seg_start[k]), float(t[k]), x, y)

    def surface_lanes_at(self, x: float, y: float, margin: float = 0.0) -> np.ndarray:
        """Lanes (any kind) whose surface contains (x, y): lateral offset within width/2 + margin."""
        gids = self.nearby_waypoints(x, y, HASH_CELL)
        if len(gids) == 0:
            return np.zeros(0, dtype=np.int64)
        lane_of, _, _, proj = self._project_on_segments(gids, (x, y))
        dist = np.sqrt(((proj - (x, y)) ** 2).sum(axis=1))
        inside = dist <= self.lane_width[lane_of] / 2.0 + margin
        return np.unique(lane_of[inside])

    def surface_segments_at(self, points: np.ndarray, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Lane segments whose surface contains each point: ``(point index, lane, segment heading)``.

        A segment (waypoint to the next one of the same lane) contains a point when the point is
        within ``width / 2 + margin`` of it. One row per containing segment (a lane can appear
        more than once near a vertex); any lane kind.
        """
        parts = [self.nearby_waypoints(float(x), float(y), HASH_CELL) for x, y in points]
        counts = [len(p) for p in parts]
        if sum(counts) == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, np.zeros(0)
        gids = np.concatenate(parts)
        owner = np.repeat(np.arange(len(points)), counts)
        xy = np.asarray(points, dtype=np.float64)[owner]
        lane_of, seg_start, _, proj = self._project_on_segments(gids, xy)
        d2 = ((proj - xy) ** 2).sum(axis=1)
        half = self.lane_width[lane_of] / 2.0 + margin
        inside = d2 <= half * half
        return owner[inside], lane_of[inside].astype(np.int64), self.wp_heading[seg_start[inside]]

    def waypoint_position(self, gid: int | np.ndarray) -> np.ndarray:
        return self.wp_xy[gid]

    def connector_turn_radius(self, lane_index: int) -> float:
        """Tightest turning radius a car needs through a connector, m (``inf`` for lanes and straight connectors).

        The least arc length over heading change of any stretch of ``TURN_WINDOW`` metres (the whole
        connector when shorter) of the heading profile: the incoming lane's end heading at the connector's
        start, its segments, the outgoing lane's start heading at its end. A bend of two short roads at a
        SUMO node can turn 65 deg in 1.9 m, and a 119 deg right turn of netgenerate's turns 71 deg in its
        middle 4 m (radius 3.4 m), which no car drives in its lane (``EgoVehicleConfig.min_turn_radius``).
        Connectors whose whole heading change is under 15 deg count as straight: CARLA's nets join road
        pieces with connectors of a few cm that carry a kink of 2-7 deg, which a car drives through.
        """
        cache = self._turn_radius_cache
        if lane_index not in cache:
            cache[lane_index] = self._connector_turn_radius(lane_index)
        return cache[lane_index]

    def _connector_turn_radius(self, lane_index: int) -> float:
        lane = self.lanes[lane_index]
        if not lane.is_connector or lane.from_lane is None or lane.to_lane is None:
            return math.inf
        before, after = self.lanes[lane.from_lane].shape, self.lanes[lane.to_lane].shape
        heading_in = math.atan2(before[-1][1] - before[-2][1], before[-1][0] - before[-2][0])
        heading_out = math.atan2(after[1][1] - after[0][1], after[1][0] - after[0][0])
        if abs(math.remainder(heading_out - heading_in, 2.0 * math.pi)) < STRAIGHT_TURN:
            return math.inf
        steps = np.diff(np.asarray(lane.shape, dtype=np.float64), axis=0)
        lengths = np.hypot(steps[:, 0], steps[:, 1])
        keep = lengths > 1e-6
        steps, lengths = steps[keep], lengths[keep]
        # Heading profile at arc positions: lane end, segment midpoints, lane start of the next lane.
        at = np.concatenate([[0.0], np.cumsum(lengths) - lengths / 2.0, [lengths.sum()]])
        headings = np.unwrap(np.concatenate([[heading_in], np.arctan2(steps[:, 1], steps[:, 0]), [heading_out]]))
        tightest = math.inf
        for i in range(len(at) - 1):
            j = min(int(np.searchsorted(at, at[i] + TURN_WINDOW)), len(at) - 1)
            turn = abs(headings[j] - headings[i])
            if turn > 1e-6:
                tightest = min(tightest, max(at[j] - at[i], 1e-6) / turn)
        return tightest

    def lane_point(self, lane_index: int, s: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length s of a lane."""
        lane = self.lanes[lane_index]
        s = min(max(s, 0.0), lane.length)
        spacing = lane.length / lane.wp_count
        k = min(int(s / spacing), lane.wp_count - 1)
        gid = lane.wp_start + k
        t = (s - self.wp_s[gid]) / max(spacing, 1e-9)
        p = self.wp_xy[gid] + (self.wp_xy[gid + 1] - self.wp_xy[gid]) * t
        return float(p[0]), float(p[1]), float(self.wp_heading[gid])

    # ------------------------------------------------------------------ stats
    @property
    def bounds(self) -> tuple[float, float, float, float]:
        mn, mx = self.wp_xy.min(axis=0), self.wp_xy.max(axis=0)
        return float(mn[0]), float(mn[1]), float(mx[0]), float(mx[1])

    def routable_lanes(self) -> list[int]:
        return [lane.index for lane in self.lanes if lane.routable]

    def summary(self) -> dict:
        driving = [lane for lane in self.lanes if lane.kind == LaneKind.DRIVING]
        intersections = [j for j in self.junctions.values() if j.num_approaches >= 3 or j.tl_id is not None]
        return {
            "name": self.name,
            "source": self.source,
            "lanes": len(driving),
            "lane_km": round(sum(lane.length for lane in driving) / 1000.0, 3),
            "connectors": sum(1 for lane in self.lanes if lane.is_connector),
            "junctions": len(intersections),
            "traffic_lights": sum(1 for j in self.junctions.values() if j.tl_id is not None),
            "stop_signs": len(self.stop_signs),
            "stop_sign_junctions": len({s.junction_id for s in self.stop_signs}),
        }

    # ------------------------------------------------------------------ routing helpers
    def junction_gap(self, lane_index: int, cap: float = LANE_CHANGE_JUNCTION_CLEARANCE) -> float:
        """Metres from the end of ``lane_index`` to the nearest junction entry (stop line) over any
        chain of plain successor lanes, capped at ``cap`` (0 when a successor is a connector)."""
        key = (lane_index, cap)
        cache = self._junction_gap_cache
        if key not in cache:
            gap, frontier, seen = cap, [(0.0, lane_index)], {lane_index}
            while frontier:
                dist, current = heapq.heappop(frontier)
                if dist >= gap:
                    break
                for succ in self.lanes[current].successors:
                    lane = self.lanes[succ]
                    if lane.is_connector:
                        gap = min(gap, dist)
                    elif succ not in seen:
                        seen.add(succ)
                        heapq.heappush(frontier, (dist + lane.length, succ))
            cache[key] = gap
        return cache[key]

    def lane_change_limit(self, lane_from: int, lane_to: int,
                          clearance: float = LANE_CHANGE_JUNCTION_CLEARANCE) -> float:
        """Latest arc length on ``lane_from`` where a change into its neighbour ``lane_to`` may end, so
        that it ends ``clearance`` m before the next junction entry (stop line) after ``lane_to``.

        The route blends across a change by arc-length fraction (``RoutePlanner._blend``); the
        result may be <= 0 (no room for a change on this lane at all).
        """
        a, b = self.lanes[lane_from], self.lanes[lane_to]
        need = max(clearance - self.junction_gap(lane_to, clearance), 0.0)
        if need <= 0.0:
            return a.length
        return a.length * (1.0 - need / max(b.length, 1e-6))

    def shortest_lane_path(self, start: int, goal: int, lane_change_cost: float = 5.0) -> list[int] | None:
        """A* over the lane graph (successors + same-direction lane changes), Euclidean heuristic.

        A lane change is a move only where it fits before the next junction: its end (from 2 m into
        the lane, at least ``MIN_LANE_CHANGE_LENGTH`` long) ``LANE_CHANGE_JUNCTION_CLEARANCE`` m
        before the stop line (see :meth:`lane_change_limit`), so a route never changes lanes at a
        stop line (the car would cross one lane's line and enter the junction from the other).
        A connector tighter than the ego car can turn (:meth:`connector_turn_radius` below
        ``DRIVABLE_TURN_RADIUS``) costs ``UNDRIVABLE_TURN_COST`` m more: taken only where no other way
        exists (a two-lane procedural town's right turns from the right lane are all 3.2 m).
        """
        if start == goal:
            return [start]
        goal_xy = self.lanes[goal].shape[0]

        def heuristic(lane_index: int) -> float:
            end = self.lanes[lane_index].shape[-1]
            return float(math.hypot(end[0] - goal_xy[0], end[1] - goal_xy[1]))

        best = {start: 0.0}
        parent: dict[int, int] = {}
        heap = [(heuristic(start), 0.0, start)]
        while heap:
            _, cost, node = heapq.heappop(heap)
            if node == goal:
                path = [node]
                while node in parent:
                    node = parent[node]
                    path.append(node)
                return path[::-1]
            if cost > best.get(node, math.inf):
                continue
            lane = self.lanes[node]
            moves = [(succ, lane.length) for succ in lane.successors]
            if not lane.is_connector:
                for side in (lane.left, lane.right):
                    if side is not None and self.lane_change_limit(node, side) >= 2.0 + MIN_LANE_CHANGE_LENGTH:
                        moves.append((side, lane_change_cost))
            for nxt, step in moves:
                if not self.lanes[nxt].routable:
                    continue
                new_cost = cost + step
                if self.connector_turn_radius(nxt) < DRIVABLE_TURN_RADIUS:
                    new_cost += UNDRIVABLE_TURN_COST
                if new_cost < best.get(nxt, math.inf) - 1e-9:
                    best[nxt] = new_cost
                    parent[nxt] = node
                    heapq.heappush(heap, (new_cost + heuristic(nxt), new_cost, nxt))
        return None


def link_neighbours(lanes: list[Lane]) -> None:
    """Set left/right same-direction neighbours from each edge's lane order (0 = rightmost)."""
    by_edge: dict[str, list[Lane]] = defaultdict(list)
    for lane in lanes:
        if lane.kind == LaneKind.DRIVING:
            by_edge[lane.edge_id].append(lane)
    for group in by_edge.values():
        group.sort(key=lambda lane: lane.lane_offset)
        for right, left in itertools.pairwise(group):
            if left.lane_offset == right.lane_offset + 1:
                right.left = left.index
                left.right = right.index


def resolve_path(path: str | Path) -> Path:
    return Path(path).expanduser().resolve()
