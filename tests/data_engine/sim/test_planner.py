import numpy as np
import pytest

from data_engine.sim.geometry import wrap_angle
from data_engine.sim.planner import RoadOption, RoutePlanner
from data_engine.sim.road_network import LaneKind
from data_engine.sim.towns import load_town


def test_routes_avoid_connectors_tighter_than_the_car_can_turn(monkeypatch):
    from data_engine.sim import road_network
    from data_engine.sim.road_network import DRIVABLE_TURN_RADIUS

    net = load_town("netgen07")
    bend = net.lane_by_id[":93_1_0"]  # 65 deg in 1.9 m: the right bend of a two-road node
    assert net.connector_turn_radius(bend) < DRIVABLE_TURN_RADIUS
    before, after = net.lanes[bend].from_lane, net.lanes[bend].to_lane
    assert net.shortest_lane_path(before, after) == [before, bend, after]  # the only way: still a route

    def tight_connectors(cost: float) -> int:
        monkeypatch.setattr(road_network, "UNDRIVABLE_TURN_COST", cost)
        planner = RoutePlanner(net)
        rng = np.random.default_rng(0)
        routes = [planner.random_route(rng, min_length=300.0) for _ in range(40)]
        return sum(net.connector_turn_radius(int(i)) < DRIVABLE_TURN_RADIUS for r in routes for i in set(r.lanes))

    # The rest of the penalised ones are forced: routes that start or end on a road whose only way
    # on is the bend (netgen07's tight bends sit at its edge).
    unpenalised = tight_connectors(0.0)
    assert unpenalised >= 10 and tight_connectors(1000.0) < 0.7 * unpenalised


@pytest.mark.parametrize("town", ["town01", "town02", "town03", "procedural:1"])
def test_random_routes_are_connected_and_dense(town):
    net = load_town(town)
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    driving = [lane.index for lane in net.lanes if lane.kind == LaneKind.DRIVING]
    for _ in range(100):
        start, goal = (int(v) for v in rng.choice(driving, size=2, replace=False))
        route = planner.plan(start, goal)
        assert route.lanes[0] == start and route.lanes[-1] == goal
        for a, b in zip(route.lanes, route.lanes[1:], strict=False):
            lane = net.lanes[a]
            assert b in lane.successors or b in (lane.left, lane.right)
        gaps = np.linalg.norm(np.diff(route.xy, axis=0), axis=1)
        assert gaps.max() <= 1.5
        assert np.all(np.diff(route.s) > 0)
        assert set(np.unique(route.command)) <= {int(o) for o in RoadOption}


def test_turn_commands_label_left_and_right():
    net = load_town("procedural:2")
    planner = RoutePlanner(net)
    seen = set()
    for lane in net.lanes:
        if lane.is_connector and lane.direction in ("l", "r"):
            route = planner.build_route([lane.from_lane, lane.index, lane.to_lane])
            before = max(route.index_at(route.lane_entry_s[1]) - 5, 0)  # 5 m before the junction
            seen.add(int(route.command[before]))
            assert route.command[before] == (RoadOption.LEFT if lane.direction == "l" else RoadOption.RIGHT)
    assert seen == {int(RoadOption.LEFT), int(RoadOption.RIGHT)}


def _heading_steps(route) -> np.ndarray:
    """Absolute heading change between consecutive route segments (rad)."""
    d = np.diff(route.xy, axis=0)
    heading = np.arctan2(d[:, 1], d[:, 0])
    return np.abs(wrap_angle(np.diff(heading)))


def test_forward_points_skips_a_piece_that_doubles_back():
    from data_engine.sim.geometry import forward_points

    south = np.stack([np.zeros(11), np.linspace(10.0, 0.0, 11)], axis=1)  # y 10 -> 0
    back_north = np.stack([np.zeros(8), np.linspace(1.0, 8.0, 8)], axis=1)  # the reversed joint
    on_south = np.stack([np.full(15, 0.3), np.linspace(7.5, -6.5, 15)], axis=1)  # the next lane, overlapping
    pts = np.vstack([south, south[-1:], back_north, on_south])  # with a duplicate joint point
    keep = forward_points(pts)
    kept = pts[keep]
    assert np.all(np.diff(kept[:, 1]) < 0)  # never north again
    assert keep[:11].all() and not keep[11:19].any()  # the duplicate and the reversed piece go
    assert kept[-1].tolist() == pts[-1].tolist() and kept[11][1] < 0.0  # rejoins past the turn point
    assert forward_points(south).all()
    # A real hairpin drawn with one sharp vertex is not a joint lane doubling back: past max_skip m it is kept.
    east = np.stack([np.arange(11.0), np.zeros(11)], axis=1)
    west = np.stack([np.arange(9.5, -30.0, -1.0), np.full(40, 0.5)], axis=1)
    hairpin = forward_points(np.vstack([east, west]), max_skip=25.0)
    assert hairpin.all()
    # The running direction can be given: a polyline that starts on the reversed piece.
    assert not forward_points(np.vstack([back_north, on_south]), initial_heading=-np.pi / 2)[1:8].any()


def test_smooth_polyline_keeps_ends_and_straight_pieces_and_rounds_corners():
    from data_engine.sim.geometry import smooth_polyline

    straight = np.stack([np.arange(20.0), np.zeros(20)], axis=1)
    np.testing.assert_allclose(smooth_polyline(straight, 1.5), straight, atol=1e-12)
    corner = np.vstack([straight, np.stack([np.full(19, 19.0), np.arange(1.0, 20.0)], axis=1)])  # 90 deg
    out = smooth_polyline(corner, 1.5)
    assert out[0].tolist() == corner[0].tolist() and out[-1].tolist() == corner[-1].tolist()
    steps = np.linalg.norm(np.diff(out, axis=0), axis=1)
    assert steps.max() <= 1.0 + 1e-9  # averaging never stretches the spacing
    turn = np.abs(np.diff(np.arctan2(np.diff(out[:, 1]), np.diff(out[:, 0]))))
    assert turn.max() < 0.6  # the 1.57 rad corner spread over several metres
    assert 0.2 < np.linalg.norm(out - corner, axis=1).max() < 1.0  # rounded, not moved away
    with pytest.raises(ValueError, match="smoothing_sigma"):
        RoutePlanner(load_town("procedural:1"), smoothing_sigma=-1.0)


@pytest.mark.parametrize("town", ["town01", "town02", "town03"])
def test_route_heading_turns_smoothly_and_never_reverses(town):
    """The relative_angle label is measured against the route's segment heading: before the
    smoothing it stepped by up to 0.47 rad at the SUMO connector shapes' vertices (13.7 / 20.7 /
    13.9 steps above 0.2 rad per km), and Town03's reversed joint lanes gave steps of pi."""
    net = load_town(town)
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    steps = np.concatenate([_heading_steps(planner.random_route(rng, 200.0)) for _ in range(15)])
    assert steps.max() < 0.35
    assert (steps > 0.2).sum() <= 3
    raw = RoutePlanner(net, smoothing_sigma=0.0)
    rng = np.random.default_rng(0)
    for _ in range(5):  # smoothing keeps the route on its lanes: within 0.35 m of the raw polygon
        smooth_route = planner.random_route(rng, 200.0)
        raw_route = raw.build_route(smooth_route.lanes)
        dist = np.min(np.linalg.norm(smooth_route.xy[:, None] - raw_route.xy[None], axis=2), axis=1)
        assert dist.max() < 0.35


def test_town03_reversed_joint_lane_is_skipped():
    """Town03's :38.12_0_1 runs 7.7 m north between two southbound lanes (a netconvert link between
    overlapping OpenDRIVE roads): the route used to drive it north and back (shipped route town03_00)."""
    net = load_town("town03")
    ids = ["-25_1", ":1469_1_1", "-38_1", ":38.12_0_1", "-12_1", ":1469_6_1", "-13_1"]
    lanes = [net.lane_by_id[i] for i in ids]
    route = RoutePlanner(net).build_route(lanes)
    d = np.diff(route.xy, axis=0)
    assert np.all(d[:, 1] < 0.0)  # southbound throughout
    assert _heading_steps(route).max() < 0.35
    assert np.all(np.diff(route.lane_entry_s) >= 0.0) and route.lane_entry_s[0] == 0.0
    raw_length = sum(net.lanes[i].length for i in lanes)
    assert route.length < raw_length - 14.0  # the 2 x 7.7 m detour is gone


def test_lane_change_spans_cover_the_blend_to_the_neighbour_lane():
    from data_engine.dataset.episode import in_lane_change
    from data_engine.sim.planner import lane_change_spans
    from tests.data_engine.sim.helpers import quiet_world

    world = quiet_world("town03")
    net, planner = world.network, world.planner
    lane = next(ln for ln in net.lanes if ln.left is not None and ln.length > 60.0 and ln.successors)
    changed = planner.build_route([lane.index, lane.left])
    followed = planner.build_route([lane.index, lane.successors[0]])
    assert lane_change_spans(net, followed) == []
    [(s0, s1)] = lane_change_spans(net, changed)
    assert s1 == pytest.approx(changed.lane_entry_s[1])  # ends where the new lane's own slice begins
    assert 9.0 <= s1 - s0 <= planner.lane_change_length + 1e-6
    # The route moves by about a lane width across the span, measured against the old lane's centre.
    for s, expect in ((s0 - 2.0, 0.0), (s1 + 1.0, lane.width)):
        x, y, _ = changed.point_at(s)
        assert net.project_to_lane(lane.index, x, y).distance == pytest.approx(expect, abs=0.5)
    world.reset(0, route=changed)
    for s, inside in ((s0 - 3.0, False), (0.5 * (s0 + s1), True), (s1 + 3.0, False)):
        world.place_ego(s)
        assert in_lane_change(world) is inside
