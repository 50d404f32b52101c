"""Background traffic (the CARLA Traffic Manager's role), vectorised over vehicles.

Each vehicle drives along a *row*: a fixed-capacity array of global waypoint ids (its
random route through the lane graph, 1 m apart). Its state is a fractional index into
that row, a speed and a lateral offset (used while changing lanes).

Interactions go through an occupancy array over all waypoints: every decision tick,
vehicles, the ego, pedestrians and static obstacles write their id onto the waypoints
they cover; each vehicle then scans the next waypoints of its own row and finds the
first occupied one, which gives IDM its leader exactly along the path, across lane and
junction boundaries, in O(N * lookahead) gathers. Crossing movements inside junctions
never share waypoints, so they are handled by connector reservations: a vehicle may
enter a junction connector only when its signal allows it, its stop (at a stop sign) is
done, its exit lane has room, and no conflicting connector is held (first come, first
served). Lights and unfinished stops act as stopped virtual leaders at the stop line.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from data_engine.config_io import DictConfig
from data_engine.sim.geometry import forward_points
from data_engine.sim.road_network import LaneKind, RoadNetwork, Signal

_PASSABLE = (int(Signal.NONE), int(Signal.GREEN), int(Signal.GREEN_MINOR), int(Signal.OFF))
_SHADOW_SPAN = np.arange(-2, 3)
# Per signal code (Signal values 0..5): passable (_PASSABLE), red or yellow. One gather instead of 4 compares.
_PASSABLE_LUT = np.isin(np.arange(max(Signal) + 1), _PASSABLE)
_RED_OR_YELLOW_LUT = np.isin(np.arange(max(Signal) + 1), (int(Signal.RED), int(Signal.YELLOW)))
ROW_CAPACITY = 768
ROW_BACK = 12  # waypoints kept behind a vehicle when its row is rebuilt
LOOKAHEAD = 48  # waypoints scanned for a leader (~48 m)
CLEAR_ACCEL = 2.0  # m/s^2: how fast a car entering a movement is assumed to clear it (gentler than max_accel)
CLEAR_SPEED = 8.0  # m/s: ... and at most this fast
LEAVE_MIN_SPEED = 4.0  # m/s: a holder slower than this may stop inside its movement (never counted as leaving)
CLEAR_MARGIN = 2.0  # s: it must be out this long before a far holder of a conflicting movement can arrive
AXLE_FRACTION = 0.3  # axles at +-30 % of the body length from its centre (wheelbase ~60 %)
EGO_ID_OFFSET = 0  # occupant ids: [0, N) vehicles, N ego, N+1.. pedestrians, then static


@dataclass(frozen=True)
class TrafficConfig(DictConfig):
    """IDM / behaviour parameters (highway-env / MetaDrive defaults, tuned for towns)."""

    num_vehicles: int = 20
    max_accel: float = 2.5
    comfort_decel: float = 3.5
    max_decel: float = 9.0
    time_headway: float = 1.2
    min_gap: float = 2.5
    delta: float = 4.0
    speed_factor_range: tuple[float, float] = (0.75, 1.0)
    decision_interval: int = 2  # sim steps between IDM / junction decisions
    lane_change_interval: float = 1.0  # s between lane-change considerations per vehicle
    lane_change_duration: float = 2.5  # s to move across one lane
    stuck_respawn_time: float = 40.0  # s standing still (not in a queue at a red light) before a far respawn
    respawn_min_ego_distance: float = 60.0
    spawn_min_gap: float = 12.0
    # s a car may wait at a junction line for conflicting reservations before later conflicting requests
    # wait behind it (without it a permissive left turn facing a steady oncoming stream never went)
    starvation_wait: float = 4.0

    def __post_init__(self) -> None:
        if self.num_vehicles < 0:
            raise ValueError(f"TrafficConfig.num_vehicles must be >= 0, got {self.num_vehicles}")
        if self.decision_interval < 1:
            raise ValueError(f"TrafficConfig.decision_interval must be >= 1, got {self.decision_interval}")
        if self.starvation_wait < 0:
            raise ValueError(f"TrafficConfig.starvation_wait must be >= 0, got {self.starvation_wait}")
        lo, hi = self.speed_factor_range
        if not 0 < lo <= hi <= 1.5:
            raise ValueError(f"TrafficConfig.speed_factor_range must satisfy 0 < lo <= hi <= 1.5, got {lo, hi}")


def idm_acceleration(cfg: TrafficConfig, v: np.ndarray, v0: np.ndarray, gap: np.ndarray, leader_speed: np.ndarray,
                     dt: float) -> np.ndarray:
    """Intelligent Driver Model acceleration (m/s^2) for every vehicle, vectorised.

    ``a = a_max (1 - (v / v0)^delta - (s* / gap)^2)`` with the desired gap
    ``s* = s0 + max(0, v T + v (v - v_leader) / (2 sqrt(a_max b)))``, clipped to
    ``[-max_decel, max_accel]``; ``gap = inf`` means a free road (no interaction term). A vehicle
    already at the bumper of an obstacle (gap < 0.3 m, v < 0.5 m/s) brakes to a stand within ``dt``
    instead of creeping into it.
    """
    free = 1.0 - (v / v0) ** cfg.delta
    dv = v - leader_speed
    s_star = cfg.min_gap + np.maximum(0.0, v * cfg.time_headway + v * dv / (2.0 * math.sqrt(cfg.max_accel
                                                                                             * cfg.comfort_decel)))
    safe_gap = np.maximum(gap, 0.05)
    interaction = np.where(np.isfinite(gap), (s_star / safe_gap) ** 2, 0.0)
    accel = cfg.max_accel * (free - interaction)
    np.minimum(np.maximum(accel, -cfg.max_decel, out=accel), cfg.max_accel, out=accel)  # = np.clip, cheaper
    creeping = (gap < 0.3) & (v < 0.5)
    accel[creeping] = np.minimum(accel[creeping], -v[creeping] / dt)
    return accel


def movement_free(conflicts: np.ndarray | None, held_count: np.ndarray, ego_claim: int,
                  own: list[int] | tuple[int, ...] = ()) -> bool:
    """Whether a junction movement may be entered: no connector that crosses or merges with it
    (``conflicts``) is held by a background vehicle (``held_count`` > 0) or claimed by the ego.

    ``own`` lists the connectors the requesting vehicle holds itself: they do not block it. In Town03's
    junction clusters a car standing on a connector it holds waits for a next connector that merges
    with that very one (:1654_3_0 -> :1736_4_1 in junction 1469); counting its own reservation made it
    wait for itself forever, and everything yielding to its held connector (the ego included) with it.
    """
    if conflicts is None or len(conflicts) == 0:
        return True
    held = held_count[conflicts]
    if np.count_nonzero(held):  # (count_nonzero: a fraction of ndarray.any's cost on these tiny arrays)
        if not own:
            return False
        others = held - np.array([own.count(int(c)) for c in conflicts], dtype=held.dtype)
        if np.count_nonzero(others):
            return False
    return not (ego_claim >= 0 and bool(np.any(conflicts == ego_claim)))


def chain_passable(signals: np.ndarray, chain: list[int]) -> bool:
    """Connectors after the first of a chain entered together must all show a passable signal
    (none, green, minor green, off): the vehicle cannot stop between them."""
    return len(chain) == 1 or all(signals[c] in _PASSABLE for c in chain[1:])


def clears_before(cfg: TrafficConfig, clear_distance: float, speed: float, holder_distance: float,
                  holder_max_speed: float) -> bool:
    """Whether a car ``clear_distance`` m from having cleared a movement (its front past the end plus its
    length) clears it, accelerating gently (CLEAR_ACCEL, at most CLEAR_SPEED) from ``speed``, CLEAR_MARGIN s
    before a car that holds a conflicting movement ``holder_distance`` m ahead of its front can get there at
    ``holder_max_speed``. A holder inside its movement (distance <= 0) is never passed."""
    if holder_distance <= 0.0:
        return False
    v = min(max(speed, 0.0), CLEAR_SPEED)
    ramp = (CLEAR_SPEED ** 2 - v * v) / (2.0 * CLEAR_ACCEL)  # metres until CLEAR_SPEED
    if clear_distance <= ramp:
        t_clear = (-v + math.sqrt(v * v + 2.0 * CLEAR_ACCEL * max(clear_distance, 0.0))) / CLEAR_ACCEL
    else:
        t_clear = (CLEAR_SPEED - v) / CLEAR_ACCEL + (clear_distance - ramp) / CLEAR_SPEED
    return holder_distance / max(holder_max_speed, 1.0) > t_clear + CLEAR_MARGIN


def leaves_before(holder_left: float, holder_speed: float, distance: float, max_speed: float) -> bool:
    """Whether a holder of a conflicting movement, ``holder_left`` m from having left it (rear past its end)
    and moving at ``holder_speed`` (at least LEAVE_MIN_SPEED; it is assumed to slow to half of it), is out
    CLEAR_MARGIN s before a car ``distance`` m from the movement's entry can get there at ``max_speed``."""
    if holder_speed < LEAVE_MIN_SPEED:
        return False
    t_left = max(holder_left, 0.0) / (0.5 * holder_speed)
    return max(distance, 0.0) / max(max_speed, 1.0) > t_left + CLEAR_MARGIN


def red_queue(at_red_line: np.ndarray, leader: np.ndarray, n: int, depth: int = 64) -> np.ndarray:
    """Vehicles held by a red light: those stopping for a red line (``at_red_line``) and, through their
    vehicle leaders (``leader``: index in [0, n), else none), every car queued behind one."""
    held = at_red_line.copy()
    count = np.count_nonzero(held)
    if not count:  # nobody at a red line (common): nothing to grow
        return held
    follows = (leader >= 0) & (leader < n)
    lead = np.where(follows, leader, 0)
    for _ in range(depth):
        grown = held | (follows & held[lead])
        grown_count = np.count_nonzero(grown)
        if grown_count == count:  # grown only adds to held: same count, same array (cheaper than array_equal)
            break
        held, count = grown, grown_count
    return held


def keep_clear(cfg: TrafficConfig, length: float, clear_from: float, obstacle: float, obstacle_speed: float,
               next_line: float) -> bool:
    """The keep-clear rule ("don't block the box"): enter a junction movement only if the car can stop with
    its rear past ``clear_from`` (row metres: where the movement ends).

    It will stop ``min_gap`` behind the first obstacle ahead on its row (at ``obstacle``, moving at
    ``obstacle_speed``, which still rolls on by its comfortable stopping distance) or 1 m before the next
    connector entry ``next_line``. Town02 town02_01, 60 vehicles (seed 1316577962): cars entered behind slow
    queues (the old check saw only cars under 2 m/s in the exit lane's first metres), stopped with their rear
    inside junction 298 and blocked the cross traffic; the queues closed a ring round a block.
    """
    stop_at = min(obstacle + obstacle_speed ** 2 / (2.0 * cfg.comfort_decel) - cfg.min_gap, next_line - 1.0)
    return stop_at - length >= clear_from + 0.5


VEHICLE_TYPES = np.array([  # length, width, height (m): compact, sedan, SUV, van, truck
    [3.9, 1.75, 1.45], [4.6, 1.85, 1.45], [4.8, 1.95, 1.75], [5.2, 2.0, 2.1], [7.5, 2.4, 3.0]])
VEHICLE_TYPE_PROB = np.array([0.25, 0.35, 0.2, 0.12, 0.08])


class Traffic:
    """N background vehicles with IDM car following, signals, stop signs and junction yielding."""

    def __init__(self, network: RoadNetwork, config: TrafficConfig, dt: float) -> None:
        self.net = network
        self.cfg = config
        self.dt = dt
        n = config.num_vehicles
        self.n = n
        self.row = np.zeros((n, ROW_CAPACITY), dtype=np.int64)
        self.row_len = np.zeros(n, dtype=np.int64)
        self.row_s = np.zeros((n, ROW_CAPACITY))  # metres along the row at each row waypoint
        # Row waypoints behind the running direction (a reversed SUMO joint lane, see _assign_row), where the
        # row holds the last point before it.
        self.row_held = np.zeros((n, ROW_CAPACITY), dtype=bool)
        # Per vehicle: (lane, row index of the lane's first waypoint, row metres where the lane starts).
        self.row_lanes: list[list[tuple[int, int, float]]] = [[] for _ in range(n)]
        self.s = np.zeros(n)  # metres along the row (vehicle centre)
        self.pos = np.zeros(n)  # fractional row index of the centre (derived from s)
        self.speed = np.zeros(n)
        self.accel = np.zeros(n)
        self.lat = np.zeros(n)
        self.lat_rate = np.zeros(n)
        self.length = np.zeros(n)
        self.width = np.zeros(n)
        self.height = np.zeros(n)
        self.vtype = np.zeros(n, dtype=np.int64)
        self.color = np.zeros(n, dtype=np.int64)
        self.speed_factor = np.ones(n)
        self.odometer = np.zeros(n)
        self.stopped_time = np.zeros(n)
        # Junction state: next connector on the row (row index of its first waypoint, lane id).
        self.next_conn_s = np.full(n, np.inf)  # row metres of the next connector's entry
        self.next_conn = np.full(n, -1, dtype=np.int64)
        self.held: list[list[int]] = [[] for _ in range(n)]  # connectors reserved by each vehicle
        self.held_end: list[list[float]] = [[] for _ in range(n)]  # row metres where each one ends
        self.release_s = np.full(n, np.inf)  # earliest end among held connectors
        self.chain: list[list[int]] = [[] for _ in range(n)]  # connectors to reserve with the next one
        self.chain_starts: list[list[float]] = [[] for _ in range(n)]  # row metres where each chain member starts
        self.dead_end = np.zeros(n, dtype=bool)  # the row ends where the road ends
        self._at_red = np.zeros(n, dtype=bool)  # approaching a line whose light is red / yellow (this tick)
        self._later_red = np.zeros(n, dtype=bool)  # denied its chain for a later light (until asked again)
        self.chain_truncated = np.zeros(n, dtype=bool)  # the next chain runs past the row's end (extend first)
        self.truncated_chain_extensions = 0
        self.request_time = np.full(n, np.inf)
        self.stop_done = np.zeros(n, dtype=bool)
        self.shadow_gid = np.full(n, -1, dtype=np.int64)  # old-lane waypoint while changing lanes
        self.shadow_end = np.zeros(n, dtype=np.int64)
        self.shadow_pos0 = np.zeros(n)
        self.x = np.zeros(n)
        self.y = np.zeros(n)
        self.yaw = np.zeros(n)
        self.respawns = 0
        self.red_light_crossings = 0  # background fronts entering a connector on red (must stay 0)
        self.lane_changes = 0
        self._front_lane = np.full(n, -1, dtype=np.int64)
        self.respawn_log: list[tuple[int, float, float, float, float]] = []  # (vehicle, from x,y, to x,y)
        self._held_count = np.zeros(len(network.lanes), dtype=np.int64)
        self._pending_count = np.zeros(len(network.lanes), dtype=np.int64)  # connectors starved requests want
        self._occ = np.full(len(network.wp_xy), -1, dtype=np.int64)
        self._occ_static = np.full(len(network.wp_xy), -1, dtype=np.int64)
        self._lookahead = np.arange(1, LOOKAHEAD + 1)
        self._body = np.arange(-4, 5)
        self._body_owner = np.repeat(np.arange(n)[:, None], len(self._body), axis=1)
        self._arange = np.arange(n)
        # Flat views of row / row_s (filled in place, never rebound) and each vehicle's offset in them: a 1-D
        # gather at row_base + index reads the same elements as row[arange, index] at about half the cost
        # (9.2 -> 4.9 us for the (n, LOOKAHEAD) window). Every index used is already clamped to [0, row_len).
        self._row_flat = self.row.reshape(-1)
        self._row_s_flat = self.row_s.reshape(-1)
        self._row_base = self._arange * ROW_CAPACITY
        self._lookahead_base = self._arange * LOOKAHEAD
        self._step = 0
        self.time = 0.0
        self._any_lateral = False
        self._res_version = 0  # bumps on every grant / release, so denied requests are retried only then
        self._denied_version = np.full(n, -1, dtype=np.int64)
        self._seen_ego_claim = -1
        self._reverses = network.reversed_joint_lanes()
        self._spawn_lanes = np.array([ln.index for ln in network.lanes
                                      if ln.kind == LaneKind.DRIVING and ln.length >= 15.0 and ln.successors])
        self._conn_exit = np.array([ln.to_lane if ln.to_lane is not None else -1 for ln in network.lanes])
        self._conn_stop = np.array([ln.stop_sign for ln in network.lanes], dtype=bool)
        self._signal = np.zeros(len(network.lanes), dtype=np.int8)
        self._time_to_red: Callable[[int], float] | None = None
        self._holders: dict[int, list[tuple[int, int]]] | None = None  # see _holder_index
        self._holders_version = -1
        self._v_max = float(network.lane_speed.max(initial=1.0))  # no background car is faster (v0 <= limit)
        self._lit = [ln.tl_id is not None for ln in network.lanes]  # connectors with a traffic light
        # Waypoint coordinates as two contiguous arrays: gathering 60 rows of wp_xy costs ~2 us, x and y ~0.2 each.
        self._wp_x = np.ascontiguousarray(network.wp_xy[:, 0])
        self._wp_y = np.ascontiguousarray(network.wp_xy[:, 1])
        self._is_conn = [ln.is_connector for ln in network.lanes]  # (a list lookup, not a property per row entry)
        self.ego_claim = -1  # connector the ego is on or about to enter
        self.ego_state = (0.0, 0.0, 0.0, 0.0)  # x, y, yaw, speed of the ego

    # ------------------------------------------------------------------ static obstacles
    def set_static_obstacles(self, marks: list[tuple[int, np.ndarray]]) -> None:
        """Waypoints covered by static obstacles (parked cars on driving lanes), as occupant ids."""
        self._occ_static.fill(-1)
        for occupant, gids in marks:
            self._occ_static[gids] = occupant

    # ------------------------------------------------------------------ rows
    def _random_continuation(self, lane: int, rng: np.random.Generator, min_length: float,
                             on_row: Iterable[int] = ()) -> list[int]:
        """``lane`` and random successors after it, at least ``min_length`` metres of them.

        At a choice, lanes already on the row (``on_row``, the part kept by an extension, and this continuation)
        are avoided while another successor exists: drawn freely, a car circled the Town03 roundabout twice
        (town03_01, 60 vehicles: an 18-connector chain :1469_5_0 ... :1682_2_0, entered only when every ring
        connector was free at once, stood 63 s at the entry; the queue behind it reached back through junction
        861 to the ego until the time cap). Drivers leave a roundabout within a lap.
        """
        lanes = [lane]
        seen = {lane, *on_row}  # (the exits of unconnected lanes are -1, never a lane)
        total = 0.0
        net = self.net
        while total < min_length:
            succ = net.lanes[lanes[-1]].successors
            if not succ:
                break
            if len(succ) > 1:
                # Avoid turnarounds unless there is nothing else, then lanes the row already passes.
                non_u = [s for s in succ if net.lanes[s].direction not in ("t", "T")]
                succ = non_u or succ
                fresh = [s for s in succ if not self._leads_back(s, seen)]
                succ = fresh or succ
            nxt = int(succ[int(rng.integers(len(succ)))]) if len(succ) > 1 else int(succ[0])
            lanes.append(nxt)
            seen.add(nxt)
            total += net.lanes[nxt].length
        return lanes

    def _leads_back(self, lane: int, seen: set[int], limit: int = 32) -> bool:
        """Whether ``lane`` or the lanes it is forced onto (single successors, up to ``limit``) are in ``seen``.

        The lookahead matters on the Town03 roundabout: its inner lane offers no exit at 1469, so the choice to
        go round again is made a junction earlier, on a ring connector never passed before.
        """
        succ = self.net.lanes
        for _ in range(limit):
            if lane in seen:
                return True
            nxt = succ[lane].successors
            if len(nxt) != 1:
                return False
            lane = int(nxt[0])
        return False

    def _assign_row(self, i: int, lanes: list[int], first_offset: int = 0,
                    initial_heading: float | None = None) -> None:
        """Fill vehicle i's row with the waypoints of ``lanes`` (first lane from ``first_offset``); ``initial_heading``:
        the running direction at the first waypoint where that is not its lane's (a rebuilt row starting on a
        joint lane that doubles back)."""
        net = self.net
        parts = []
        entries = []
        idx = 0
        for k, ln in enumerate(lanes):
            start = int(net.lane_wp_start[ln])
            count = int(net.lane_wp_count[ln])
            lo = first_offset if k == 0 else 0
            if idx + (count - lo) > ROW_CAPACITY - 1:
                break
            parts.append(np.arange(start + lo, start + count))
            entries.append((ln, idx - lo, float(start + lo)))  # third item fixed below
            idx += count - lo
        last_lane = entries[-1][0]
        self.dead_end[i] = len(entries) == len(lanes) and not net.lanes[last_lane].successors
        end_gid = int(net.lane_wp_start[last_lane] + net.lane_wp_count[last_lane])
        ids = np.concatenate([*parts, [end_gid]])
        # Metres, exact even across zero-length SUMO joint lanes (index steps are not metres there).
        steps = net.wp_spacing[ids[:-1]]
        held = np.zeros(len(ids), dtype=bool)
        if self._reverses[[ln for ln, *_ in entries]].any():
            # Some SUMO joint lanes double back (Town03's :38.12_0_1 runs 7.7 m north between two southbound
            # lanes; the planner's routes skip them too): the row holds its last point before such a piece
            # until the road passes it again, so indices (and every lane offset) stay as they were.
            pts = net.wp_xy[ids]
            heading = float(net.wp_heading[ids[0]]) if initial_heading is None else initial_heading
            keep = forward_points(pts, initial_heading=heading)
            last = np.maximum.accumulate(np.where(keep, np.arange(len(ids)), 0))
            held = ~keep & (np.linalg.norm(pts - pts[last], axis=1) > 1e-3)  # not the 1 mm duplicates
            if held.any():
                ids = ids.copy()
                ids[held] = ids[last[held]]
                touched = held[:-1] | held[1:]
                steps = steps.copy()
                steps[touched] = np.linalg.norm(net.wp_xy[ids[1:][touched]] - net.wp_xy[ids[:-1][touched]], axis=1)
        self.row[i, : len(ids)] = ids
        self.row[i, len(ids):] = end_gid
        self.row_len[i] = len(ids)
        self.row_held[i, : len(ids)] = held
        self.row_held[i, len(ids):] = False
        cum = np.concatenate([[0.0], np.cumsum(steps)])
        self.row_s[i, : len(ids)] = cum
        self.row_s[i, len(ids):] = cum[-1] + 1e-3 * np.arange(1, ROW_CAPACITY - len(ids) + 1)
        fixed = []
        for k, (ln, start_idx, first_gid) in enumerate(entries):
            if k == 0:
                start_s = -float(net.wp_s[int(first_gid)])
            else:
                start_s = float(cum[start_idx])
            fixed.append((ln, start_idx, start_s))
        self.row_lanes[i] = fixed
        self._update_next_connector(i)

    def _update_next_connector(self, i: int) -> None:
        """The first connector on the row, not yet reserved, that the front has not left."""
        front = self.s[i] + self.length[i] / 2
        self.next_conn[i] = -1
        self.next_conn_s[i] = np.inf
        self.stop_done[i] = False
        self.request_time[i] = np.inf
        lengths = self.net.lane_length
        self.chain[i] = []
        self.chain_starts[i] = []
        self.chain_truncated[i] = False
        self._later_red[i] = False
        for k, (ln, _, start_s) in enumerate(self.row_lanes[i]):
            if self._is_conn[ln] and start_s + lengths[ln] > front - 1e-6 and \
                    not self._occurrence_held(i, ln, start_s):
                self.next_conn[i] = ln
                self.next_conn_s[i] = start_s
                self.chain[i], self.chain_starts[i] = self._chain(i, k)
                return

    def _occurrence_held(self, i: int, c: int, start_s: float) -> bool:
        """Whether vehicle i holds connector ``c`` for its pass starting at row metres ``start_s``.

        Rows can pass the same connector twice (loops, the Town03 roundabout), so a reservation
        belongs to one pass: the one whose end (start + length + 0.5 m) it recorded.
        """
        end = start_s + float(self.net.lane_length[c]) + 0.5
        return any(h == c and abs(e - end) < 0.5 for h, e in zip(self.held[i], self.held_end[i], strict=True))

    def _chain(self, i: int, k: int) -> tuple[list[int], list[float]]:
        """Connectors entered together with row entry ``k`` (a connector): those behind exit lanes too
        short to wait on, with the row metres where each starts."""
        entries = self.row_lanes[i]
        chain = [entries[k][0]]
        starts = [entries[k][2]]
        room = self.length[i] + 6.0
        while k + 2 < len(entries):
            lane_between = entries[k + 1][0]
            nxt = entries[k + 2][0]
            if not self._is_conn[nxt] or self.net.lane_length[lane_between] >= room:
                break
            chain.append(nxt)
            starts.append(entries[k + 2][2])
            k += 2
        else:
            # The row (its capacity, not the road) ends inside the chain: the rest is not drawn yet. Granted like
            # this, the car stood inside the junction at the cut for the rest (Town03 roundabout, 20 vehicles, seed
            # 384264051: on :1654_3_0 with the ego behind it), so the row is extended before the grant.
            if not self.dead_end[i] and (k + 1 >= len(entries) or self.net.lane_length[entries[k + 1][0]] < room):
                self.chain_truncated[i] = True
        return chain, starts

    def _extend_row(self, i: int, rng: np.random.Generator) -> None:
        """Rebuild the row from ROW_BACK waypoints behind the vehicle and append a random continuation."""
        entries = self.row_lanes[i]
        r0 = max(int(self.pos[i]) - ROW_BACK, 0)
        heading = None
        if self.row_held[i].any():
            while r0 > 0 and self.row_held[i, r0]:  # start the new row before a held (reversed) piece, not in it
                r0 -= 1
            # The old row's running direction at r0 (towards its next point that is not held), for the new row's
            # filter: r0 may lie on the reversed joint lane's first point, whose own heading points backwards.
            n = int(self.row_len[i])
            xy = self.net.wp_xy[self.row[i, r0:n]]
            ahead = ~self.row_held[i, r0:n] & (np.linalg.norm(xy - xy[0], axis=1) > 1e-3)
            if ahead.any():
                d = xy[int(np.argmax(ahead))] - xy[0]
                heading = math.atan2(float(d[1]), float(d[0]))
        keep_from = 0
        for k, (_, start, _) in enumerate(entries):
            if start <= r0:
                keep_from = k
        kept = [entry[0] for entry in entries[keep_from:]]
        offset = r0 - entries[keep_from][1]
        tail = self._random_continuation(kept[-1], rng, min_length=ROW_CAPACITY * 0.7, on_row=kept)
        shift = float(self.row_s[i, r0])
        self.s[i] -= shift
        self.held_end[i] = [end - shift for end in self.held_end[i]]
        self.release_s[i] -= shift
        self._assign_row(i, kept + tail[1:], first_offset=offset, initial_heading=heading)
        self._sync_pos(np.array([i]))

    def _sync_pos(self, which: np.ndarray) -> None:
        """Recompute the fractional row index of vehicles from their metres along the row."""
        for i in which:
            n = int(self.row_len[i])
            k = int(np.searchsorted(self.row_s[i, :n], self.s[i], side="right")) - 1
            k = min(max(k, 0), n - 2)
            seg = max(self.row_s[i, k + 1] - self.row_s[i, k], 1e-9)
            self.pos[i] = k + min(max((self.s[i] - self.row_s[i, k]) / seg, 0.0), 1.0)

    def current_lane(self) -> np.ndarray:
        gid = self.row[self._arange, np.minimum(self.pos.astype(np.int64), self.row_len - 1)]
        return self.net.wp_lane[gid]

    # ------------------------------------------------------------------ spawning
    def _spawn_candidate(self, rng: np.random.Generator, avoid_xy: np.ndarray, min_dist_xy: np.ndarray,
                         tries: int = 200) -> tuple[int, float] | None:
        net = self.net
        lengths = net.lane_length[self._spawn_lanes]
        prob = lengths / lengths.sum()
        for _ in range(tries):
            lane = int(rng.choice(self._spawn_lanes, p=prob))
            s = float(rng.uniform(5.0, net.lanes[lane].length - 5.0))
            x, y, _ = net.lane_point(lane, s)
            if len(avoid_xy):
                d = np.hypot(avoid_xy[:, 0] - x, avoid_xy[:, 1] - y)
                if np.any(d < min_dist_xy):
                    continue
            return lane, s
        return None

    def _place(self, i: int, lane: int, s: float, rng: np.random.Generator) -> None:
        net = self.net
        spacing = net.lanes[lane].length / net.lanes[lane].wp_count
        k = int(s / spacing)
        back = min(k, ROW_BACK)
        lanes = self._random_continuation(lane, rng, min_length=ROW_CAPACITY * 0.7)
        self.s[i] = s - float(net.wp_s[net.lanes[lane].wp_start + k - back])
        self._assign_row(i, lanes, first_offset=k - back)
        self._sync_pos(np.array([i]))
        self.speed[i] = 0.0
        self.accel[i] = 0.0
        self.lat[i] = 0.0
        self.lat_rate[i] = 0.0
        self._any_lateral = bool(self.lat_rate.any())
        self.stopped_time[i] = 0.0
        self._release_all(i)
        self.request_time[i] = np.inf
        self.stop_done[i] = False
        self.shadow_gid[i] = -1
        self._front_lane[i] = -1
        self._update_next_connector(i)

    def _release_all(self, i: int) -> None:
        for c in self.held[i]:
            self._held_count[c] -= 1
        self.held[i] = []
        self.held_end[i] = []
        self.release_s[i] = np.inf
        self._res_version += 1

    def reset(self, rng: np.random.Generator, ego_xy: tuple[float, float]) -> None:
        n = self.n
        self._held_count.fill(0)
        self._res_version = 0
        self._holders = None
        self._denied_version.fill(-1)
        self._seen_ego_claim = -1
        self._any_lateral = False
        self.held = [[] for _ in range(n)]
        self.held_end = [[] for _ in range(n)]
        self.release_s.fill(np.inf)
        self.time = 0.0
        self._step = 0
        self.respawns = 0
        self.truncated_chain_extensions = 0
        self.red_light_crossings = 0
        self.lane_changes = 0
        self._front_lane.fill(-1)
        self.respawn_log = []
        self.odometer.fill(0.0)
        self.vtype = rng.choice(len(VEHICLE_TYPES), size=n, p=VEHICLE_TYPE_PROB)
        self.length, self.width, self.height = (VEHICLE_TYPES[self.vtype, k].copy() for k in range(3))
        self.color = rng.integers(0, 12, size=n)
        self.speed_factor = rng.uniform(*self.cfg.speed_factor_range, size=n)
        placed = [np.array(ego_xy, dtype=float)]
        min_d = [self.cfg.spawn_min_gap + 3.0]
        for i in range(n):
            cand = self._spawn_candidate(rng, np.array(placed), np.array(min_d))
            if cand is None:
                cand = self._spawn_candidate(rng, np.array(placed[:1]), np.array(min_d[:1]), tries=1000)
            if cand is None:
                raise RuntimeError(f"{self.net.name}: could not place background vehicle {i} of {n}")
            lane, s = cand
            self._place(i, lane, s, rng)
            x, y, _ = self.net.lane_point(lane, s)
            placed.append(np.array([x, y]))
            min_d.append(self.cfg.spawn_min_gap)
        self.next_lane_change = rng.uniform(0, self.cfg.lane_change_interval, size=n)
        self._compute_poses()

    # ------------------------------------------------------------------ poses
    def _compute_poses(self) -> None:
        net = self.net
        base = np.minimum(self.pos.astype(np.int64), self.row_len - 2)
        base = np.maximum(base, 0)
        frac = self.pos - base
        flat = base + self._row_base
        g0 = self._row_flat[flat]
        g1 = self._row_flat[flat + 1]
        wp_x, wp_y = self._wp_x, self._wp_y
        # Per coordinate, the same float operations as on (n, 2) rows; p and chord keep their (n, 2) layout, so
        # x / y stay views of p's columns and arctan2 sees the same (strided) inputs as before.
        p = np.empty((self.n, 2))
        x0 = wp_x[g0]
        p[:, 0] = x0 + (wp_x[g1] - x0) * frac
        y0 = wp_y[g0]
        p[:, 1] = y0 + (wp_y[g1] - y0) * frac
        # The body is oriented along the chord between its axles (the row waypoints about AXLE_FRACTION of the
        # length ahead and behind; they are ~1 m apart), as a real car's is. The heading of the centre waypoint
        # jumps at SUMO shape kinks: a 7.5 m truck entering Town03's right turn :1820_3_0 turned 174 -> 157 deg
        # at once and swung its rear into the ego on the adjacent :1820_6_0 (town03_01, 20 vehicles).
        axle = AXLE_FRACTION * self.length
        ahead = self._row_flat[np.minimum((self.pos + axle).astype(np.int64) + 1, self.row_len - 1) + self._row_base]
        behind = self._row_flat[np.maximum((self.pos - axle).astype(np.int64), 0) + self._row_base]
        chord = np.empty((self.n, 2))
        chord[:, 0] = wp_x[ahead] - wp_x[behind]
        chord[:, 1] = wp_y[ahead] - wp_y[behind]
        heading = np.arctan2(chord[:, 1], chord[:, 0])
        degenerate = ahead == behind
        if np.count_nonzero(degenerate):
            heading[degenerate] = net.wp_heading[g0[degenerate]]
        if self._any_lateral:
            c, s = np.cos(heading), np.sin(heading)
            self.x = p[:, 0] - s * self.lat
            self.y = p[:, 1] + c * self.lat
            self.yaw = heading + np.arctan2(self.lat_rate, np.maximum(self.speed, 1.0))
        else:
            self.x = p[:, 0]
            self.y = p[:, 1]
            self.yaw = heading

    # ------------------------------------------------------------------ stepping
    @property
    def decides_this_step(self) -> bool:
        return self.n > 0 and self._step % self.cfg.decision_interval == 0

    def step(self, rng: np.random.Generator, pedestrian_marks: list[tuple[int, np.ndarray]],
             ego_marks: np.ndarray, ego_speed: float) -> None:
        """Advance one sim step; decisions (IDM, junctions, lane changes) every few steps."""
        if self.n == 0:
            self.time += self.dt
            return
        if self._step % self.cfg.decision_interval == 0:
            self._decide(rng, pedestrian_marks, ego_marks, ego_speed)
        self._step += 1
        self.time += self.dt
        dt = self.dt
        v_new = np.maximum(self.speed + self.accel * dt, 0.0)
        ds = 0.5 * (self.speed + v_new) * dt
        self.speed = v_new
        self.odometer += ds
        row_s, row_base = self._row_s_flat, self._row_base
        row_end = row_s[self.row_len - 1 + row_base]
        self.s = np.minimum(self.s + ds, row_end)
        self.speed[self.s >= row_end] = 0.0  # only dead ends (rows are extended well before their end)
        idx = np.minimum(self.pos.astype(np.int64), self.row_len - 2)
        while True:  # usually 0-1 iterations: advance the waypoint index past the new position
            move = (row_s[idx + 1 + row_base] <= self.s) & (idx < self.row_len - 2)
            if not np.count_nonzero(move):
                break
            idx += move
        flat = idx + row_base
        s0 = row_s[flat]
        seg = np.maximum(row_s[flat + 1] - s0, 1e-9)
        frac = (self.s - s0) / seg
        self.pos = idx + np.minimum(np.maximum(frac, 0.0, out=frac), 1.0, out=frac)  # = np.clip, cheaper
        if self._any_lateral:
            new_lat = self.lat + self.lat_rate * dt
            done = np.sign(new_lat) != np.sign(self.lat)
            new_lat[done] = 0.0
            self.lat_rate[done] = 0.0
            self.shadow_gid[done] = -1
            self.lat = new_lat
            self._any_lateral = bool(self.lat_rate.any())
        self._compute_poses()

    def _mark(self, occ: np.ndarray) -> None:
        """Write vehicle ids onto the waypoints their bodies cover."""
        idx = np.maximum(self.pos.astype(np.int64)[:, None] + self._body[None, :], 0)
        np.minimum(idx, self.row_len[:, None] - 1, out=idx)
        idx += self._row_base[:, None]  # flat indices (see __init__)
        rs = self._row_s_flat[idx] - self.s[:, None]
        half = self.length[:, None] / 2
        within = (rs >= -half - 0.8) & (rs <= half + 0.6)
        gids = self._row_flat[idx]
        occ[gids[within]] = self._body_owner[within]
        changing = np.nonzero(self.shadow_gid >= 0)[0]
        if len(changing):
            # The old lane stays blocked while the vehicle is still partly in it.
            moved = self.pos[changing].astype(np.int64) - self.shadow_pos0[changing].astype(np.int64)
            base = (self.shadow_gid[changing] + moved)[:, None] + _SHADOW_SPAN[None, :]
            np.clip(base, 0, self.shadow_end[changing][:, None], out=base)
            occ[base] = changing[:, None]

    def _decide(self, rng: np.random.Generator, pedestrian_marks: list[tuple[int, np.ndarray]],
                ego_marks: np.ndarray, ego_speed: float) -> None:
        cfg = self.cfg
        net = self.net
        n = self.n
        occ = self._occ
        for i in np.nonzero(self.chain_truncated)[0]:
            self._extend_row(int(i), rng)
            self.truncated_chain_extensions += 1
        if self.ego_claim != self._seen_ego_claim:
            self._seen_ego_claim = self.ego_claim
            self._res_version += 1
        np.copyto(occ, self._occ_static)
        self._mark(occ)
        ego_id = n
        if len(ego_marks):
            occ[ego_marks] = ego_id
        for occupant, gids in pedestrian_marks:
            occ[gids] = occupant
        base = self.pos.astype(np.int64)
        ahead_idx = np.minimum(base[:, None] + self._lookahead[None, :], self.row_len[:, None] - 1)
        ahead_flat = ahead_idx + self._row_base[:, None]  # (see __init__)
        ahead_gid = self._row_flat[ahead_flat]
        owner = occ[ahead_gid]
        blocked = (owner >= 0) & (owner != self._arange[:, None])
        has_leader = blocked.any(axis=1)
        first = blocked.argmax(axis=1) + self._lookahead_base  # flat index into the (n, LOOKAHEAD) window
        half = self.length / 2
        ahead_s = self._row_s_flat[ahead_flat]
        gap = np.where(has_leader, ahead_s.reshape(-1)[first] - self.s - half - 0.3, np.inf)
        leader = np.where(has_leader, owner.reshape(-1)[first], -1)
        leader_speed = np.zeros(n)
        is_vehicle = (leader >= 0) & (leader < n)
        leader_speed[is_vehicle] = self.speed[leader[is_vehicle]]
        leader_speed[leader == ego_id] = ego_speed
        # Row end (dead end): stop before it.
        row_end_s = self._row_s_flat[self.row_len - 1 + self._row_base]
        end_gap = (row_end_s - self.s) - half
        gap = np.minimum(gap, np.where(self.dead_end, end_gap + cfg.min_gap, np.inf))

        # ---------------- junctions
        front_idx = np.minimum(base + (ahead_s <= (self.s + half)[:, None]).sum(axis=1), self.row_len - 1)
        front_lane = net.wp_lane[self._row_flat[front_idx + self._row_base]]
        entered = (front_lane != self._front_lane) & (self._front_lane >= 0)
        self.red_light_crossings += int(np.count_nonzero(entered & (self._signal[front_lane] == Signal.RED)))
        self._front_lane = front_lane
        line_gap = np.minimum(self._junction_gaps(half), self._ego_yield_gaps(half))
        # A virtual line: stop ~1 m before it (the IDM min gap is for vehicles).
        gap_line = line_gap + cfg.min_gap - 1.0
        use_line = gap_line < gap
        gap = np.where(use_line, gap_line, gap)
        leader_speed = np.where(use_line, 0.0, leader_speed)

        # ---------------- IDM
        # Slow down ahead of slower lanes (turning connectors) rather than inside them.
        speed_limit = np.minimum(net.lane_speed[net.wp_lane[ahead_gid[:, 0]]],
                                 net.lane_speed[net.wp_lane[ahead_gid[:, 12]]])
        v0 = np.maximum(speed_limit * self.speed_factor, 1.0)
        self.accel = idm_acceleration(cfg, self.speed, v0, gap, leader_speed, self.dt)

        # ---------------- bookkeeping: rows, respawns, lane changes
        interval = cfg.decision_interval * self.dt
        # Standing in a queue held by a red light is waiting, not being stuck: it does not count towards a
        # respawn (queues at Town03's 41-46 s red phases reached 60 s and were respawned; the gridlocks that
        # really stuck cars, chains cut by the row end, boxes blocked, roundabout laps, are fixed).
        waiting = red_queue((self._at_red | self._later_red) & use_line, np.where(use_line, -1, leader), n)
        self.stopped_time = np.where(self.speed < 0.1, self.stopped_time + np.where(waiting, 0.0, interval), 0.0)
        need_extend = np.nonzero((self.row_len - self.pos < 260) & ~self.dead_end)[0]
        for i in need_extend:
            self._extend_row(int(i), rng)
        at_end = (end_gap < cfg.min_gap + 0.5) & self.dead_end & (self.speed < 0.5)
        stuck = self.stopped_time > cfg.stuck_respawn_time
        for i in np.nonzero(at_end | stuck)[0]:
            self._respawn(int(i), rng)
        self._lane_changes(rng, occ, has_leader, gap, leader_speed)

    def _ego_yield_gaps(self, half: np.ndarray) -> np.ndarray:
        """Gap to the entry of a held, not yet entered connector that conflicts with the ego's claim, for cars
        that can still stop comfortably before it; inf for the rest.

        A reservation is granted only while the ego claims no conflicting movement, but the ego may enter one
        anyway (a learning policy ignores the yield): a car granted its movement 48 m earlier drove on and hit
        it (red team R4, town03 seeds 6, 24). Like CARLA's traffic manager, a car that can still stop waits
        at its line until the ego's claim has moved on; one that cannot goes (the reservation stays).
        """
        out = np.full(self.n, np.inf)
        claim = self.ego_claim
        conflicts = self.net.conflicts.get(claim) if claim >= 0 else None
        if conflicts is None or not self._held_count[conflicts].any():
            return out
        holders = self._holder_index()
        lengths = self.net.lane_length
        for cc in conflicts[self._held_count[conflicts] > 0]:
            for j, k in holders.get(int(cc), ()):
                entry = self.held_end[j][k] - 0.5 - float(lengths[cc])
                ahead = entry - float(self.s[j] + half[j])
                if ahead >= float(self.speed[j]) ** 2 / (2.0 * self.cfg.comfort_decel) + 1.0:
                    out[j] = min(out[j], ahead)
        return out

    def _junction_gaps(self, half: np.ndarray) -> np.ndarray:
        """Gap to the next connector entry when entering is not (yet) allowed, else inf."""
        cfg = self.cfg
        net = self.net
        n = self.n
        out = np.full(n, np.inf)
        # Release connectors the vehicles' rears have left.
        for i in np.nonzero(self.s - half > self.release_s)[0]:
            rear = self.s[i] - half[i]
            keep, keep_end = [], []
            for c, end in zip(self.held[i], self.held_end[i], strict=True):
                if rear > end:
                    self._held_count[c] -= 1
                else:
                    keep.append(c)
                    keep_end.append(end)
            self.held[i], self.held_end[i] = keep, keep_end
            self.release_s[i] = min(keep_end, default=np.inf)
            self._res_version += 1
        conn = self.next_conn
        has = conn >= 0
        dist = np.where(has, self.next_conn_s - self.s - half, np.inf)  # front to stop line
        approach = has & (dist < np.maximum(12.0, self.speed ** 2 / (2 * cfg.comfort_decel) + 8.0))
        if not np.count_nonzero(approach):
            self._at_red.fill(False)
            return out
        idx = np.nonzero(approach)[0]
        sig = self._signal[conn[idx]]
        self._at_red.fill(False)
        self._at_red[idx[_RED_OR_YELLOW_LUT[sig]]] = True
        stop_needed_dist = self.speed[idx] ** 2 / (2 * cfg.comfort_decel)
        can_stop = dist[idx] >= stop_needed_dist - 0.5
        green = _PASSABLE_LUT[sig]
        allowed = green | ((sig == Signal.YELLOW) & ~can_stop)
        # Stop signs: full stop within 3 m of the line first.
        is_stop = self._conn_stop[conn[idx]]
        stopped_here = is_stop & (self.speed[idx] < 0.1) & (dist[idx] < 3.0)
        self.stop_done[idx[stopped_here]] = True
        allowed &= ~is_stop | self.stop_done[idx]
        # Commit only when close: the grant is taken near the line, so it is used right away.
        close = dist[idx] < np.maximum(3.0, stop_needed_dist + 4.0)
        requesting = idx[allowed & close]
        if not len(requesting):  # nobody at a line may go: all wait (the common tick, kept cheap)
            out[idx] = dist[idx]
            return out
        first_ask = requesting[~np.isfinite(self.request_time[requesting])]
        self.request_time[first_ask] = self.time + first_ask * 1e-6
        # A denied request is retried when some reservation changed, and at least every 3rd tick
        # (exit-lane room changes with moving traffic, not with reservations).
        every_third = self._step % (3 * cfg.decision_interval) == 0
        retry = (self._denied_version[requesting] != self._res_version) | every_third
        # Starvation: a car that has waited starvation_wait s at the line for conflicting reservations only
        # makes every later conflicting request wait behind it, so the stream it yields to dries up and it
        # goes (town02 seed 510908054, 60 vehicles: a permissive left turn stood 74 s, and the queue behind
        # it with the ego in it until the time cap). Priority follows request time, a total order: no wait
        # cycles. A car holding a connector that crosses a starved request's movement is exempt: the starved
        # car waits for it to clear (holding anything exempted the circulating Town03 roundabout cars forever).
        aged = self.time - self.request_time[requesting] > cfg.starvation_wait
        if np.count_nonzero(aged):
            retried = set(requesting[retry].tolist())
            requesting = requesting[retry | aged]  # aged ones keep their priority between retries
        else:
            retried = None
            requesting = requesting[retry]
        order = requesting[np.argsort(self.request_time[requesting], kind="stable")]
        granted = np.zeros(n, dtype=bool)
        pending = self._pending_count
        pending_touched: list[int] = []
        for i in order:
            i = int(i)
            chain = self.chain[i]
            if retried is not None and i not in retried:  # denied, nothing changed since: still waiting
                pending[chain] += 1
                pending_touched.extend(chain)
                continue
            if not chain_passable(self._signal, chain):
                self._later_red[i] = True  # a later light of its chain is red: waiting for it
                continue
            self._later_red[i] = False
            # Held back by an earlier starved request (checked first: it is cheaper than the conflicts)?
            if pending_touched and any(self._pending_conflict(c) for c in chain) and \
                    not any(self._pending_conflict(h) for h in self.held[i]):
                free = in_time = False
            else:
                free = all(self._can_enter(i, c, start) for c, start in zip(chain, self.chain_starts[i], strict=True))
                in_time = free and self._keep_clear(i)
                if in_time and not self._chain_in_time(i, chain, self.chain_starts[i]):
                    in_time = False
                    self._later_red[i] = True
            if in_time:
                for c, start in zip(chain, self.chain_starts[i], strict=True):
                    self.held[i].append(c)
                    self.held_end[i].append(start + net.lane_length[c] + 0.5)
                    self._held_count[c] += 1
                self.release_s[i] = min(self.held_end[i])
                self._res_version += 1
                granted[i] = True
                self._update_next_connector(i)
            elif not free and self.time - self.request_time[i] > cfg.starvation_wait:
                # (exit room and lights are judged once the conflicts are clear)
                pending[chain] += 1
                pending_touched.extend(chain)
        if pending_touched:
            pending[pending_touched] = 0
        # Red-light runners are never created: granted vehicles simply pass; others wait at the line.
        self._denied_version[order[~granted[order]]] = self._res_version
        blocked = idx[~granted[idx]]
        out[blocked] = dist[blocked]
        # Count crossings of a red stop line (must stay zero).
        return out

    def holds_any(self, connectors: np.ndarray) -> bool:
        """Whether a background vehicle currently holds (reserves or occupies) any of ``connectors``."""
        return bool(self._held_count[connectors].any())

    def _can_enter(self, i: int, c: int, start: float | None = None) -> bool:
        """Whether vehicle i may take connector ``c`` (starting at row metres ``start``, a member of its chain).

        No conflicting connector may be held by another vehicle (:func:`movement_free`) unless every such holder
        is still so far up its chain that it cannot get there before vehicle i has cleared ``c``
        (:func:`clears_before`). A chain through the Town03 roundabout reserves ring connectors up to a lap
        ahead; counted as held from the grant on, they kept entering cars waiting at every entry the holder
        would pass in the next 10-15 s (town03_01, 40 and 60 vehicles: queues back to the ego's junction).
        """
        conflicts = self.net.conflicts.get(c)
        if movement_free(conflicts, self._held_count, self.ego_claim, self.held[i]):
            return True
        if start is None or (self.ego_claim >= 0 and bool(np.any(conflicts == self.ego_claim))):
            return False
        holders = self._holder_index()
        own = self.held[i]
        front = float(self.s[i] + self.length[i] / 2)
        clear_distance = start + float(self.net.lane_length[c]) + float(self.length[i]) - front
        merge_distance = start + float(self.net.lane_length[c]) + 1.0 - front
        for cc in conflicts[self._held_count[conflicts] > 0]:
            # Merging into the same lane, vehicle i is in the holder's view (its row) once its front is on it.
            merge = self._conn_exit[cc] == self._conn_exit[c]
            need = merge_distance if merge else clear_distance
            for j, k in holders.get(int(cc), ()):
                if j == i and int(cc) in own:
                    continue
                entry = self.held_end[j][k] - 0.5 - float(self.net.lane_length[cc])  # (row metres shift on extension)
                ahead = entry - float(self.s[j] + self.length[j] / 2)
                v_max = max(float(self.speed[j]), self._v_max * float(self.speed_factor[j]))
                if clears_before(self.cfg, need, float(self.speed[i]), ahead, v_max):
                    continue
                # ... or the holder, moving, is out before vehicle i can get there.
                holder_left = ahead + float(self.net.lane_length[cc]) + float(self.length[j])
                v_i = max(float(self.speed[i]), self._v_max * float(self.speed_factor[i]))
                if not leaves_before(holder_left, float(self.speed[j]), start - front, v_i):
                    return False
        return True

    def _holder_index(self) -> dict[int, list[tuple[int, int]]]:
        """connector -> [(holding vehicle, index in its held lists)], rebuilt when reservations change."""
        if self._holders is None or self._holders_version != self._res_version:
            index: dict[int, list[tuple[int, int]]] = {}
            for j, held in enumerate(self.held):
                if held:  # most hold nothing
                    for k, c in enumerate(held):
                        index.setdefault(c, []).append((j, k))
            self._holders = index
            self._holders_version = self._res_version
        return self._holders

    def _pending_conflict(self, c: int) -> bool:
        """Whether a connector crossing or merging with ``c`` is wanted by a starved earlier request."""
        conflicts = self.net.conflicts.get(c)
        return conflicts is not None and len(conflicts) > 0 and np.count_nonzero(self._pending_count[conflicts]) > 0

    def _keep_clear(self, i: int) -> bool:
        """Whether vehicle i's chain leaves it room to stop past the junction (see :func:`keep_clear`).

        Scans its row from the chain's entry for the first occupant (vehicle, ego, walker, parked car) up to
        the next connector entry after the chain.
        """
        chain, starts = self.chain[i], self.chain_starts[i]
        net = self.net
        last, last_start = chain[-1], starts[-1]
        chain_end = last_start + float(net.lane_length[last])
        length = float(self.length[i])
        next_line = math.inf
        is_conn = self._is_conn
        for ln, _, start_s in self.row_lanes[i]:
            if start_s > last_start + 1e-6 and is_conn[ln]:
                next_line = start_s
                break
        scan_end = min(next_line, chain_end + length + 2.0 * self.cfg.min_gap + 20.0)
        n_row = int(self.row_len[i])
        row_s = self.row_s[i, :n_row]
        lo, hi = int(row_s.searchsorted(starts[0])), int(row_s.searchsorted(scan_end))  # (no tuple -> array)
        owners = self._occ[self.row[i, lo:hi]]
        found = ((owners >= 0) & (owners != i)).nonzero()[0]
        obstacle, obstacle_speed = math.inf, 0.0
        if len(found):
            k = int(found[0])
            obstacle = float(self.row_s[i, lo + k])
            o = int(owners[k])
            if o < self.n:
                obstacle_speed = float(self.speed[o])
            elif o == self.n:
                obstacle_speed = float(self.ego_state[3])
        return keep_clear(self.cfg, length, chain_end, obstacle, obstacle_speed, next_line)

    def _respawn(self, i: int, rng: np.random.Generator) -> None:
        ex, ey = self.ego_state[0], self.ego_state[1]
        far = self.cfg.respawn_min_ego_distance
        if math.hypot(self.x[i] - ex, self.y[i] - ey) < far:
            return  # never vanish in front of the ego; try again later
        others = np.stack([self.x, self.y], axis=1)
        avoid = np.vstack([[ex, ey], np.delete(others, i, axis=0)])
        min_d = np.concatenate([[far], np.full(self.n - 1, self.cfg.spawn_min_gap)])
        cand = self._spawn_candidate(rng, avoid, min_d)
        if cand is None:
            return
        old = (float(self.x[i]), float(self.y[i]))
        self._place(i, cand[0], cand[1], rng)
        self._compute_poses()
        self.respawns += 1
        self.respawn_log.append((i, old[0], old[1], float(self.x[i]), float(self.y[i])))

    def _lane_changes(self, rng: np.random.Generator, occ: np.ndarray, has_leader: np.ndarray, gap: np.ndarray,
                      leader_speed: np.ndarray) -> None:
        """MOBIL-like: change to a free neighbour lane when stuck behind a slower leader."""
        cfg = self.cfg
        net = self.net
        due = self.time >= self.next_lane_change
        if not np.count_nonzero(due):
            return
        self.next_lane_change[due] += cfg.lane_change_interval
        due &= has_leader & (gap < 30.0) & (leader_speed < self.speed_factor * 8.0) & (
            self.lat_rate == 0) & ~np.isfinite(self.release_s)
        if not np.count_nonzero(due):
            return
        for i in due.nonzero()[0]:
            # (current_lane() of vehicle i alone: the few due ones, not all n)
            lane = net.lanes[int(net.wp_lane[self.row[i, min(int(self.pos[i]), int(self.row_len[i]) - 1)]])]
            if lane.kind != LaneKind.DRIVING:
                continue
            gid = self.row[i, int(self.pos[i])]
            s = float(net.wp_s[gid])
            if lane.length - s < 35.0 or s < 5.0:
                continue
            options = [o for o in (lane.left, lane.right) if o is not None]
            if not options:
                continue
            target = options[int(rng.integers(len(options)))] if len(options) > 1 else options[0]
            tl = net.lanes[target]
            ratio = tl.length / max(lane.length, 1e-6)
            spacing = tl.length / tl.wp_count
            k = int(s * ratio / spacing)
            lo, hi = max(0, k - 14), min(tl.wp_count, k + 22)
            seg = occ[tl.wp_start + lo: tl.wp_start + hi]
            if np.any((seg >= 0) & (seg != i)):
                continue
            # Where the car is, projected onto the target lane (scaling s by the lane-length ratio put it up
            # to ~2 m ahead or behind on curved Town03 lanes: a visible jump).
            pos_old = net.project_to_lane(target, float(self.x[i]), float(self.y[i]))
            ts = min(max(pos_old.s, 0.0), tl.length - 1e-3)
            k = min(int(ts / spacing), tl.wp_count - 1)
            # Do it: rebuild the row on the target lane, keep the physical position via lateral offset.
            self.shadow_gid[i] = gid
            self.shadow_end[i] = lane.wp_start + lane.wp_count
            back = min(k, ROW_BACK)
            cont = self._random_continuation(target, rng, min_length=ROW_CAPACITY * 0.7)
            pos_new = back + (ts - k * spacing) / spacing
            self.shadow_pos0[i] = pos_new
            self.pos[i] = pos_new
            self.s[i] = ts - float(net.wp_s[tl.wp_start + k - back])
            self._assign_row(i, cont, first_offset=k - back)
            self._sync_pos(np.array([i]))
            self.lat[i] = pos_old.d
            self.lat_rate[i] = -math.copysign(3.5 / cfg.lane_change_duration, pos_old.d)
            self._any_lateral = True
            self.lane_changes += 1
            self.stop_done[i] = False
            self.request_time[i] = np.inf

    # ------------------------------------------------------------------ signals
    def bind_signals(self, signal_state: np.ndarray, time_to_red: Callable[[int], float] | None = None) -> None:
        """The per-connector signal array (updated in place) and, optionally, each connector's time to red."""
        self._signal = signal_state
        self._time_to_red = time_to_red

    def _chain_in_time(self, i: int, chain: list[int], starts: list[float]) -> bool:
        """A chain's later lights must not turn red before the car reaches them (it cannot stop in between).

        Town03 seed 2, 60 vehicles: a car granted :82_2_0 -> :1019_0_1 -> :103_6_0 on green entered :103_6_0
        on red 5 s later. Arrival is estimated at no less than 3 m/s over the distance, plus 1 s.
        """
        if len(chain) == 1 or self._time_to_red is None or not any(self._lit[c] for c in chain[1:]):
            return True
        front = self.s[i] + self.length[i] / 2
        speed = max(float(self.speed[i]), 3.0)
        for c, start in zip(chain[1:], starts[1:], strict=True):
            if self._lit[c] and self._time_to_red(c) <= max(start - front, 0.0) / speed + 1.0:
                return False
        return True
