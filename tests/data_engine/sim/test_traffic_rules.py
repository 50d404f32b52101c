"""The background traffic's decision rules as pure functions: IDM and junction reservations."""

import math

import numpy as np
import pytest

from data_engine.sim.road_network import Signal
from data_engine.sim.towns import load_town
from data_engine.sim.traffic import (
    Traffic,
    TrafficConfig,
    chain_passable,
    clears_before,
    idm_acceleration,
    keep_clear,
    leaves_before,
    movement_free,
    red_queue,
)

CFG = TrafficConfig()


def _idm(v, v0, gap, lead, dt=0.1):
    return idm_acceleration(CFG, np.array([v], float), np.array([v0], float), np.array([gap], float),
                            np.array([lead], float), dt)[0]


def test_idm_free_road_accelerates_from_rest_and_holds_the_desired_speed():
    assert _idm(0.0, 10.0, math.inf, 0.0) == pytest.approx(CFG.max_accel)
    assert _idm(10.0, 10.0, math.inf, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert _idm(12.0, 10.0, math.inf, 0.0) < 0.0  # above the desired speed: slow down


def test_idm_matches_the_formula_behind_a_leader():
    v, v0, gap, lead = 8.0, 12.0, 20.0, 5.0
    s_star = CFG.min_gap + max(0.0, v * CFG.time_headway + v * (v - lead) / (2 * math.sqrt(CFG.max_accel
                                                                                         * CFG.comfort_decel)))
    expected = CFG.max_accel * (1 - (v / v0) ** CFG.delta - (s_star / gap) ** 2)
    assert _idm(v, v0, gap, lead) == pytest.approx(expected)


def test_idm_brakes_hard_when_closing_in_and_never_creeps_into_an_obstacle():
    assert _idm(10.0, 12.0, 3.0, 0.0) == -CFG.max_decel  # clipped to the hardest braking
    a = _idm(0.3, 12.0, 0.2, 0.0, dt=0.1)  # at the bumper, rolling slowly: stop within one step
    assert a <= -0.3 / 0.1 + 1e-12
    # Following at equal speed exactly at the desired gap with no speed limit: steady state.
    v = 6.0
    s_star = CFG.min_gap + v * CFG.time_headway
    assert _idm(v, 1e9, s_star, v) == pytest.approx(0.0, abs=1e-9)  # free term 1, interaction term 1


def test_idm_is_vectorised_per_vehicle():
    v = np.array([0.0, 5.0, 10.0])
    out = idm_acceleration(CFG, v, np.full(3, 10.0), np.array([np.inf, 10.0, 2.0]), np.zeros(3), 0.1)
    assert out.shape == (3,) and out[0] > out[1] > out[2]


def test_movement_free_only_without_held_or_ego_claimed_conflicts():
    held = np.zeros(10, dtype=np.int64)
    conflicts = np.array([2, 5])
    assert movement_free(None, held, -1) and movement_free(np.zeros(0, np.int64), held, 5)
    assert movement_free(conflicts, held, -1)
    assert not movement_free(conflicts, held, 5)  # the ego claims a crossing movement
    assert movement_free(conflicts, held, 7)  # ... a non-conflicting one is fine
    held[5] = 1
    assert not movement_free(conflicts, held, -1)
    held[5], held[3] = 0, 2  # holds elsewhere do not matter
    assert movement_free(conflicts, held, -1)


def test_a_vehicle_is_not_blocked_by_its_own_reservations():
    held = np.zeros(10, dtype=np.int64)
    conflicts = np.array([2, 5])
    held[5] = 1
    assert movement_free(conflicts, held, -1, own=[5])  # the requester holds 5 itself
    assert not movement_free(conflicts, held, -1, own=[3])
    held[5] = 2  # ... and somebody else holds it too
    assert not movement_free(conflicts, held, -1, own=[5])
    held[5] = 1
    assert not movement_free(conflicts, held, 2, own=[5])  # the ego's claim still blocks


def test_town03_junction_1469_car_on_its_held_connector_may_take_the_merging_next_one():
    """Town03 seed 384264051 (20 vehicles, route town03_00): a car standing on :1654_3_0, which it holds,
    waited for :1736_4_1, which 'merged' with :1654_3_0, i.e. for itself; the ego yielded to it for 1535 steps.
    The two are one path (:1654_3_0 -> :9.14_0_1 -> :1736_4_1 through lanes of 0.1 m), so they no longer
    conflict at all (network series rule); a holder of one never blocks a car wanting the other."""
    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    held_conn, next_conn = ids[":1654_3_0"], ids[":1736_4_1"]
    assert not net.in_conflict(held_conn, next_conn)
    traffic = Traffic(net, TrafficConfig(num_vehicles=2), 0.05)
    traffic.held[0] = [held_conn]
    traffic._held_count[held_conn] = 1
    assert traffic._can_enter(0, next_conn)
    assert traffic._can_enter(1, next_conn)  # the car behind follows it on the same path


def test_a_chain_is_entered_only_if_every_later_signal_is_passable():
    signals = np.array([Signal.RED, Signal.GREEN, Signal.NONE, Signal.YELLOW, Signal.GREEN_MINOR, Signal.OFF])
    assert chain_passable(signals, [0])  # the first connector's own signal is checked at the line
    assert chain_passable(signals, [0, 1, 2, 4, 5])
    assert not chain_passable(signals, [1, 3])
    assert not chain_passable(signals, [1, 0])


def test_starvation_wait_must_not_be_negative():
    assert TrafficConfig(starvation_wait=0.0).starvation_wait == 0.0
    with pytest.raises(ValueError, match="starvation_wait"):
        TrafficConfig(starvation_wait=-1.0)


def test_time_to_red_follows_the_light_program():
    from data_engine.sim.signals import SignalController

    net = load_town("town03")
    lane = next(ln for ln in net.lanes if ln.lane_id == ":103_6_0")  # 103: g 42 s, y 3 s, r 42 s, r 3 s
    signals = SignalController(net)
    signals.reset(np.random.default_rng(0))
    signals.set_phase("103", 0, t=0.0)
    assert signals.time_to_red(lane.index) == pytest.approx(45.0)
    signals.set_phase("103", 1, t=0.0)
    assert signals.time_to_red(lane.index) == pytest.approx(3.0)
    signals.set_phase("103", 2, t=0.0)
    assert signals.time_to_red(lane.index) == 0.0
    unsignalised = next(ln for ln in net.lanes if ln.is_connector and ln.tl_id is None)
    assert signals.time_to_red(unsignalised.index) == math.inf


def test_a_chain_is_not_granted_when_a_later_light_turns_red_before_the_car_gets_there():
    """Town03 seed 2, 60 vehicles: a car granted :82_2_0 -> :1019_0_1 -> :103_6_0 on green entered
    :103_6_0 on red (t = 18.45 s)."""
    from data_engine.sim.vehicle import EgoControl
    from data_engine.sim.world import World, WorldConfig

    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=60)))
    world.reset(2)
    for _ in range(400):
        world.step(EgoControl(0.0, -1.0))
    assert world.traffic.red_light_crossings == 0


def test_a_long_vehicle_entering_a_turn_turns_smoothly_and_misses_the_car_beside_it():
    """Town03 town03_01, 20 vehicles, seed 1114197458: a 7.5 m truck on the right turn :1820_3_0 was drawn along
    its centre waypoint's heading, which jumps at the kinks of the SUMO shape (174 -> 157 deg), so its rear
    swung out into the ego passing on the adjacent turn :1820_6_0 (a 23 km/h side collision; the movements do
    not cross, both cars were in their lanes). The body now lies along the chord between its axles."""
    from data_engine.sim.geometry import oriented_boxes_overlap

    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    turn = net.lanes[ids[":1820_3_0"]]
    traffic = Traffic(net, TrafficConfig(num_vehicles=1), 0.05)
    traffic.length[:], traffic.width[:] = 7.5, 2.4
    traffic._assign_row(0, [turn.from_lane, turn.index, turn.to_lane])
    ego = (15.29, 198.86, math.radians(19.3), 4.7, 1.9)  # the ego at the impact, 0.49 m left of its route
    entry = float(net.lanes[turn.from_lane].length)
    yaws = []
    for s in np.arange(entry - 4.0, entry + turn.length + 4.0, 0.25):
        traffic.s[0] = s
        traffic._sync_pos(np.array([0]))
        traffic._compute_poses()
        yaws.append(float(traffic.yaw[0]))
        hit = oriented_boxes_overlap(*ego, traffic.x[:1], traffic.y[:1], traffic.yaw[:1], traffic.length[:1],
                                     traffic.width[:1])
        assert not np.any(hit), f"truck centre {s - entry:.2f} m into the turn hits the ego"
    # No jumps of the waypoint heading (19.7 deg in one step before; the chord moves a waypoint at a time).
    assert np.max(np.abs(np.diff(np.unwrap(yaws)))) < math.radians(7.0)


def test_keep_clear_needs_room_to_stop_past_the_movement():
    # A car 4.6 m long; the movement ends at row metre 10.
    assert keep_clear(CFG, 4.6, 10.0, math.inf, 0.0, math.inf)  # nothing ahead
    assert keep_clear(CFG, 4.6, 10.0, 10.0 + 4.6 + CFG.min_gap + 0.5, 0.0, math.inf)  # just fits behind a stand
    assert not keep_clear(CFG, 4.6, 10.0, 10.0 + 4.6 + CFG.min_gap, 0.0, math.inf)
    # A leader rolling at 6 m/s 3 m past the exit still leaves room (it needs 5.1 m to stop) ...
    assert keep_clear(CFG, 4.6, 10.0, 13.0, 6.0, math.inf)
    # ... one creeping at 2.5 m/s there does not: the car would stop inside the junction
    assert not keep_clear(CFG, 4.6, 10.0, 13.0, 2.5, math.inf)
    # The next junction's line counts like a standing obstacle 1 m behind it.
    assert not keep_clear(CFG, 4.6, 10.0, math.inf, 0.0, 15.0)
    assert keep_clear(CFG, 4.6, 10.0, math.inf, 0.0, 16.2)


def test_a_car_does_not_enter_a_movement_behind_a_slow_queue_on_its_exit_lane():
    """Town02 town02_01, 60 vehicles (seed 1316577962): cars were granted junction movements while the exit
    lane's queue crept at >= 2 m/s (the old check saw only slower cars, in the first car length + 4 m), stopped
    with their rears in the junction for ~30 s and blocked the cross traffic."""
    net = load_town("town02")
    conn = next(ln for ln in net.lanes if ln.lane_id == ":298_5_0")  # into -6_0, where the queue stood
    exit_lane = net.lanes[conn.to_lane]
    traffic = Traffic(net, TrafficConfig(num_vehicles=2), 0.05)
    traffic.length[:], traffic.width[:] = 4.6, 1.85
    traffic._assign_row(0, [conn.from_lane, conn.index, conn.to_lane])
    entry = float(net.lanes[conn.from_lane].length)
    traffic.s[0] = entry - 1.0 - 2.3  # front 1 m before the line
    traffic._assign_row(1, [conn.to_lane])

    def room(leader_centre: float, leader_speed: float) -> bool:
        traffic.s[1], traffic.speed[1] = leader_centre, leader_speed
        traffic._sync_pos(np.arange(2))
        traffic._update_next_connector(0)
        traffic._occ.fill(-1)
        traffic._mark(traffic._occ)
        return traffic._keep_clear(0)

    assert exit_lane.length > 30.0
    assert room(30.0, 0.0)  # a standing car far down the exit lane
    assert not room(2.3 + 3.0, 2.5)  # a slow one just past the junction: the old rule let the car in
    assert room(2.3 + 3.0, 8.0)  # moving away briskly
    assert not room(2.3 + 6.0, 0.0)  # standing with less than a car length behind it


def test_a_chain_cut_by_the_row_end_is_completed_before_it_is_granted():
    """Town03 town03_00, 20 vehicles (seed 384264051, with the keep-clear rule): a row that ended (its
    capacity) inside the roundabout cut a car's chain there; granted so, the car stood inside the ring at the
    cut, on the connector the ego needed next, waiting for a chain through the ego's connector: both for good."""
    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    lanes = [ids[x] for x in ("61_0", ":1469_5_0", "-13_0", ":1654_1_0", "-14_0")]  # ends in the ring
    traffic = Traffic(net, TrafficConfig(num_vehicles=1), 0.05)
    traffic.length[:], traffic.width[:] = 4.6, 1.85
    traffic.ego_state = (1e4, 1e4, 0.0, 0.0)
    traffic.next_lane_change = np.full(1, np.inf)  # (set by reset)
    traffic._assign_row(0, lanes)
    assert not traffic.dead_end[0]
    traffic.s[0] = net.lanes[lanes[0]].length - 1.0 - 2.3  # front 1 m before the roundabout entry
    traffic._sync_pos(np.array([0]))
    traffic._update_next_connector(0)
    rng = np.random.default_rng(0)
    traffic.step(rng, [], np.zeros(0, dtype=np.int64), 0.0)
    held = traffic.held[0]
    assert held[:2] == [ids[":1469_5_0"], ids[":1654_1_0"]]
    # The grant reaches a lane it can wait on: never the 1.4 m ring lane -14_0 between two connectors.
    entries = traffic.row_lanes[0]
    k = max(j for j, (ln, _, _) in enumerate(entries) if ln == held[-1])
    after = entries[k + 1][0]
    assert net.lanes[after].length >= 4.6 + 6.0 or not net.lanes[entries[k + 2][0]].is_connector, \
        [net.lanes[c].lane_id for c in held]


def test_connectors_in_series_do_not_conflict_but_merges_still_do():
    """Town03's roundabout ring is connectors joined by lanes of 0.1-3 m; their touching ends made consecutive
    ring connectors 'conflict', so a car passing one blocked everyone wanting the next, its followers too."""
    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    for a, b in [(":1205_1_0", ":35.11_0_0"), (":1205_1_0", ":1082_5_0"), (":1654_1_0", ":1736_4_0"),
                 (":1082_5_0", ":37.36_0_0"), (":1082_5_0", ":1469_3_0")]:
        assert not net.in_conflict(ids[a], ids[b]) and not net.in_conflict(ids[b], ids[a]), (a, b)
    # The ring still yields to its entries (merges) and crossing movements still conflict.
    assert net.in_conflict(ids[":1469_5_0"], ids[":1469_6_0"])
    assert net.in_conflict(ids[":1082_5_0"], ids[":1082_0_0"])
    assert sum(len(v) for v in net.conflicts.values()) // 2 == 310  # 407 before, 97 of them in series


def test_clear_and_leave_time_windows():
    # From rest, 25 m to clear at <= 2 m/s^2 and 8 m/s takes 5.1 s: a holder 100 m up its chain at 13.9 m/s
    # (7.2 s) is passed, one 80 m up (5.8 s, inside the 2 s margin) is not, nor one inside its movement.
    assert clears_before(CFG, 25.0, 0.0, 100.0, 13.9)
    assert not clears_before(CFG, 25.0, 0.0, 80.0, 13.9)
    assert not clears_before(CFG, 1.0, 8.0, 0.0, 13.9)
    # A holder 10 m from having left, at 10 m/s (assumed to slow to 5), is out in 2 s: a car 60 m from the
    # entry at 13.9 m/s (4.3 s) may go, one 40 m away (2.9 s) may not; a slow holder never counts as leaving.
    assert leaves_before(10.0, 10.0, 60.0, 13.9)
    assert not leaves_before(10.0, 10.0, 40.0, 13.9)
    assert not leaves_before(1.0, 3.0, 500.0, 13.9)


def test_a_far_holder_of_a_ring_connector_does_not_stop_a_car_entering_the_roundabout():
    """Town03 seed 1, 60 vehicles: a car held a lap of the roundabout (14 connectors) from its entry on, and the
    car at the :1736_0_1 entry waited for it while it drove the 100 m to :1736_4_0 (town03_01, 40 and 60
    vehicles: the queues reached the ego's junction)."""
    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    entry, ring = net.lanes[ids[":1736_0_1"]], ids[":1736_4_0"]
    assert net.in_conflict(entry.index, ring)
    traffic = Traffic(net, TrafficConfig(num_vehicles=2), 0.05)
    traffic.length[:], traffic.width[:], traffic.speed_factor[:] = 4.6, 1.85, 1.0
    traffic._assign_row(0, [entry.from_lane, entry.index, entry.to_lane])
    start = float(net.lanes[entry.from_lane].length)
    traffic.s[0] = start - 1.0 - 2.3  # at the line, standing
    traffic.held[1], traffic._held_count[ring] = [ring], 1
    traffic.speed[1] = 12.0

    def may_enter(holder_ahead: float) -> bool:
        traffic.s[1] = 500.0
        traffic.held_end[1] = [500.0 + 2.3 + holder_ahead + float(net.lane_length[ring]) + 0.5]
        traffic._holders = None
        return traffic._can_enter(0, entry.index, start)

    assert may_enter(150.0)  # 10.8 s away at 13.9 m/s: the entering car clears the 31.7 m turn in 6.7 s
    assert not may_enter(30.0)  # ~2 s away: it waits
    traffic.ego_claim = ring
    assert not may_enter(150.0)  # the ego's claim is never overridden


def test_the_ego_marks_a_lane_its_body_straddles():
    """Red team R6 (town03 seed 3): mid lane change the ego's axis was 2.2 m from the target lane's centre line
    and its body well into the lane, but only waypoints within 1.8 m of the axis were marked: a car coming off
    junction 576 on that lane did not see it and hit its side."""
    from tests.data_engine.sim.helpers import quiet_world

    world = quiet_world("town03")
    world.reset(0)
    net = world.network
    lane = next(ln for ln in net.lanes if ln.left is not None and ln.length > 60.0 and ln.kind == ln.kind.DRIVING
                and net.lanes[ln.left].kind == ln.kind.DRIVING)
    neighbour = net.lanes[lane.left]
    x, y, yaw = net.lane_point(lane.index, 30.0)
    gap = math.hypot(*(np.array(net.lane_point(neighbour.index, 30.0)[:2]) - (x, y)))

    def marked_on_neighbour(towards: float) -> bool:
        world.ego.x, world.ego.y, world.ego.yaw = x - math.sin(yaw) * towards, y + math.cos(yaw) * towards, yaw
        marks, _ = world._ego_marks()
        return bool(np.any(net.wp_lane[marks] == neighbour.index))

    assert 3.0 < gap < 4.0
    assert marked_on_neighbour(gap - 2.2)  # its axis 2.2 m from the neighbour's centre line: body 1.25 m in
    assert not marked_on_neighbour(0.5)  # an ordinary tracking error: the neighbour's cars pass freely


def test_a_car_that_can_still_stop_waits_at_a_held_connector_the_ego_claims_a_crossing_of():
    """Red team R4 (town03 seeds 6, 24): a car granted its movement long before drove on while the ego entered
    a conflicting one; like CARLA's traffic manager it now stops at its line if it still can."""
    net = load_town("town03")
    ids = {ln.lane_id: ln.index for ln in net.lanes}
    conn = net.lanes[ids[":1736_0_1"]]
    ego_conn = ids[":1736_4_0"]
    assert net.in_conflict(conn.index, ego_conn)
    traffic = Traffic(net, TrafficConfig(num_vehicles=1), 0.05)
    traffic.length[:], traffic.width[:] = 4.6, 1.85
    traffic._assign_row(0, [conn.from_lane, conn.index, conn.to_lane])
    entry = float(net.lanes[conn.from_lane].length)
    traffic.held[0], traffic.held_end[0] = [conn.index], [entry + conn.length + 0.5]
    traffic._held_count[conn.index] = 1
    traffic._res_version += 1
    half = traffic.length / 2

    def line_gap(front_to_entry: float, speed: float, claim: int) -> float:
        traffic.s[0], traffic.speed[0], traffic.ego_claim = entry - front_to_entry - 2.3, speed, claim
        return float(traffic._ego_yield_gaps(half)[0])

    assert line_gap(20.0, 8.0, ego_conn) == pytest.approx(20.0)  # needs 9.1 m + 1 to stop: it waits
    assert line_gap(6.0, 8.0, ego_conn) == math.inf  # too late to stop: it goes (the ego must yield)
    assert line_gap(20.0, 8.0, -1) == math.inf  # no claim
    assert line_gap(20.0, 8.0, ids[":1736_2_0"]) == math.inf  # a claim that does not conflict


def test_a_queue_held_by_a_red_light_is_waiting_not_stuck():
    # 0 stands at a red line; 1 follows 0, 2 follows 1; 3 follows 4, which stands at a green line in a jam;
    # 5 follows the ego (id n = 6).
    at_red = np.array([True, False, False, False, False, False])
    leader = np.array([-1, 0, 1, 4, -1, 6])
    assert red_queue(at_red, leader, 6).tolist() == [True, True, True, False, False, False]
    assert not red_queue(np.zeros(6, dtype=bool), leader, 6).any()
    assert TrafficConfig().stuck_respawn_time == 40.0  # was 60 s, which the red-light queues reached


def test_near_a_junction_the_ego_marks_where_it_is_about_to_be():
    """Red team R4 follow-up (rule agent, town03 seeds 1, 3): a car inside a junction saw an ego that did not yield
    only once the ego's body was on its path, ~0.3 s before the fronts met at 13 m/s. Near junctions the ego's
    next second along its route is marked too; standing still it marks only its body."""
    from tests.data_engine.sim.helpers import find_connector, quiet_world, route_through

    world = quiet_world("town03")
    world.reset(0)
    net = world.network
    conn = find_connector(net, light=False, stop=False)
    world.set_route(route_through(net, conn))
    entry = float(world.route.lane_entry_s[list(world.route.lanes).index(conn)])
    world.place_ego(entry - 6.0 - world.ego.cfg.length / 2, speed=10.0)  # front 6 m before the entry
    marks, _ = world._ego_marks()
    assert np.any(net.wp_lane[marks] == conn)  # 10 m swept: the first metres of the connector
    world.ego.speed = 0.0
    marks, _ = world._ego_marks()
    assert not np.any(net.wp_lane[marks] == conn)
