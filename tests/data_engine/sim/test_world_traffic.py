import math

import numpy as np
import pytest

from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig

HOLD = EgoControl(0.0, -1.0)


def _trajectory_hash(seed: int, steps: int = 2000, vehicles: int = 60) -> str:
    import hashlib

    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=vehicles)))
    world.reset(seed)
    h = hashlib.sha256()
    for _ in range(steps):
        world.step(HOLD)
        h.update(world.state_hash().encode())
    return h.hexdigest()


def test_same_seed_same_trajectories_different_seed_differs():
    a = _trajectory_hash(7)
    assert a == _trajectory_hash(7)
    assert a != _trajectory_hash(8)


@pytest.mark.slow
def test_no_gridlock_town03_60_vehicles_five_minutes():
    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=60)))
    world.reset(0)
    tr = world.traffic
    prev = np.stack([tr.x, tr.y], axis=1)
    jumps = 0
    respawn_seen = 0
    longest_chain = 0
    for _ in range(round(300 / world.dt)):
        world.step(HOLD)
        longest_chain = max(longest_chain, max(len(chain) for chain in tr.chain))
        cur = np.stack([tr.x, tr.y], axis=1)
        moved = np.linalg.norm(cur - prev, axis=1)
        teleported = np.nonzero(moved > 2.0)[0]
        new_respawns = tr.respawn_log[respawn_seen:]
        respawn_seen = len(tr.respawn_log)
        respawned = {r[0] for r in new_respawns}
        jumps += sum(1 for i in teleported if int(i) not in respawned)
        for _, fx, fy, to_x, to_y in new_respawns:
            ex, ey = world.ego.x, world.ego.y
            assert math.hypot(fx - ex, fy - ey) >= 60.0
            assert math.hypot(to_x - ex, to_y - ey) >= 60.0
        prev = cur
    assert jumps == 0
    assert world.bg_collision_count == 0
    assert tr.red_light_crossings == 0
    assert np.mean(tr.odometer >= 300.0) >= 0.9, np.sort(tr.odometer)[:10]
    # One lap of the roundabout at most (13 connectors from the 1082 entry round to its exit); rows that
    # circled it twice reserved up to 29 connectors at once here and stood at the entry for a minute.
    assert longest_chain <= 14, longest_chain


def test_random_rows_leave_the_roundabout_within_a_lap():
    """A row's random continuation takes a lane it already passes only when nothing else is left.

    Drawn freely, Town03 cars circled the roundabout twice: a chain of 18 ring connectors that is granted
    only when all are free at once kept one at the entry 63 s (town03_01, 60 vehicles, repeat 1: the queue
    reached the ego through junction 861; the expert ended on the time cap). The inner ring lane has no exit
    at 1469, so the choice to go round again is made a junction earlier: the check looks ahead.
    """
    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=1)))
    tr, net = world.traffic, world.network
    index = {ln.lane_id: ln.index for ln in net.lanes}
    for start in ("28_1", "28_0", "-35_1", "-25_1"):  # lanes into and on the ring
        for seed in range(60):
            lanes = tr._random_continuation(index[start], np.random.default_rng(seed), min_length=800.0)
            ring = [ln for ln in lanes if net.lanes[ln].junction_id in {"1469", "1654", "1736", "1205", "1082"}]
            assert len(ring) == len(set(ring)), (start, seed, [net.lanes[ln].lane_id for ln in lanes])
    # Extensions count the lanes kept on the row as passed too.
    kept = [index["-25_1"], index[":1469_1_1"], index["-38_1"]]
    for seed in range(30):
        lanes = tr._random_continuation(kept[-1], np.random.default_rng(seed), 800.0, on_row=kept)
        assert index["-38_1"] not in lanes[1:] and index[":1469_1_1"] not in lanes[1:]


def test_traffic_stops_for_a_pedestrian_on_its_lane():
    from tests.data_engine.sim.helpers import quiet_world

    world = quiet_world("procedural:5", vehicles=1)
    world.reset(0)
    tr = world.traffic
    for _ in range(40):  # get it rolling
        world.step(HOLD)
    lane = int(tr.current_lane()[0])
    gid = tr.row[0, int(tr.pos[0]) + 15]
    x, y = world.network.wp_xy[gid]
    del lane
    ped = world.pedestrians.spawn(float(x), float(y), 0.0, 0.0, 1.0, wait=1e9)
    assert ped is not None
    for _ in range(200):
        world.step(HOLD)
    dist = math.hypot(tr.x[0] - x, tr.y[0] - y)
    assert tr.speed[0] < 0.1
    assert dist > tr.length[0] / 2 + 0.3


def _block_loop(net):
    """A closed lane cycle (lane, connector, lane, ...) of a procedural town, found by DFS."""
    for start in (ln.index for ln in net.lanes if not ln.is_connector and ln.successors):
        stack = [(start, [start])]
        while stack:
            node, path = stack.pop()
            for nxt in net.lanes[node].successors:
                if nxt == start and len(path) > 2:
                    return path
                if nxt not in path and len(path) < 16:
                    stack.append((nxt, [*path, nxt]))
    raise LookupError("no loop")


def test_reservations_belong_to_one_pass_of_a_row_that_loops():
    """A row passing a connector twice (a block loop, the Town03 roundabout) reserves each pass.

    Before, the second pass reused the first pass's position (start, chain, release point), so the
    reservation was released at once and the vehicle crossed the junction unreserved.
    """
    world = World.from_config(WorldConfig(town="procedural:3", traffic=TrafficConfig(num_vehicles=1)))
    world.reset(0)
    tr, net = world.traffic, world.network
    loop = _block_loop(net)
    tr._release_all(0)
    tr._assign_row(0, loop * 3)
    first_conn = next(k for k, (ln, _, _) in enumerate(tr.row_lanes[0]) if net.lanes[ln].is_connector)
    conn, _, first_start = tr.row_lanes[0][first_conn]
    second_start = next(s for ln, _, s in tr.row_lanes[0][first_conn + 1:] if ln == conn)
    # Past the first pass of the connector, before the second one.
    tr.s[0] = first_start + net.lane_length[conn] + tr.length[0] + 1.0
    tr._sync_pos(np.array([0]))
    tr._update_next_connector(0)
    assert tr.next_conn[0] >= 0 and tr.next_conn_s[0] > tr.s[0]
    # The chain's recorded starts are this pass's, never the pass behind the vehicle.
    assert all(s > tr.s[0] for s in tr.chain_starts[0])
    if tr.next_conn[0] == conn:
        assert tr.next_conn_s[0] == pytest.approx(second_start)
    # Held for the first pass does not count as held for the second.
    tr.held[0], tr.held_end[0] = [conn], [first_start + net.lane_length[conn] + 0.5]
    assert tr._occurrence_held(0, conn, first_start) and not tr._occurrence_held(0, conn, second_start)


def test_rows_hold_over_a_joint_lane_that_doubles_back():
    """Town03's :38.12_0_1 runs 7.7 m north between two southbound lanes (-38_1 and -12_1 -> :1469_6_1):
    cars used to drive it north and back (31 backward steps, 22 yaw flips of > 1 rad in 300 s at 60
    vehicles). The row now holds the last point before the piece until the road passes it again."""
    world = World.from_config(WorldConfig(town="town03", traffic=TrafficConfig(num_vehicles=1),
                                          pedestrian_crossings_per_minute=0.0, ambient_pedestrians_per_minute=0.0))
    world.reset(0)
    tr, net = world.traffic, world.network
    ids = ["-25_1", ":1469_1_1", "-38_1", ":38.12_0_1", "-12_1", ":1469_6_1", "-13_1"]
    lanes = [net.lane_by_id[i] for i in ids]
    tr._release_all(0)
    tr._assign_row(0, lanes)
    n = int(tr.row_len[0])
    assert np.all(np.diff(tr.row_s[0, :n]) >= 0.0)
    xy = net.wp_xy[tr.row[0, :n]]
    step = np.diff(xy, axis=0)
    assert np.all(step[:, 1] <= 1e-9)  # the row never goes north: southbound throughout
    # Driven along the row, the car never moves against its heading nor turns by more than 1 rad at once.
    tr.s[0] = 1.0
    prev = None
    end = tr.row_s[0, n - 1] - 1.0
    for s in np.arange(1.0, end, 0.4):
        tr.s[0] = s
        tr._sync_pos(np.array([0]))
        tr._compute_poses()
        pose = (float(tr.x[0]), float(tr.y[0]), float(tr.yaw[0]))
        if prev is not None:
            along = (pose[0] - prev[0]) * np.cos(prev[2]) + (pose[1] - prev[1]) * np.sin(prev[2])
            assert along > -0.02, s
            assert abs(np.remainder(pose[2] - prev[2] + np.pi, 2 * np.pi) - np.pi) < 1.0, s
        prev = pose
    assert tr.row_held[0, :n].sum() >= 12  # the 7.7 m north and :1469_6_1's first metres
    # Unchanged elsewhere: a row without such a lane holds nothing.
    tr._assign_row(0, lanes[:2])
    assert not tr.row_held[0].any()
