import math

import numpy as np
import pytest

from data_engine.cli import main
from data_engine.sim.planner import RoutePlanner
from data_engine.sim.road_network import LaneKind
from data_engine.sim.sumo_net import NetworkLoadError, _lane_types, load_sumo_network
from data_engine.sim.towns import BUILTIN_TOWNS, builtin_town_path, load_town

EXPECTED_LIGHTS = {"town01": 16, "town02": 14, "town03": 11, "netgen07": 11}


def _count_tl_junctions(path) -> int:
    import xml.etree.ElementTree as ET

    return sum(1 for j in ET.parse(path).getroot().iter("junction") if j.get("type") == "traffic_light")


@pytest.mark.parametrize("name", sorted(BUILTIN_TOWNS))
def test_builtin_town_loads_and_counts_match_net(name):
    net = load_town(name)
    summary = net.summary()
    assert summary["traffic_lights"] == EXPECTED_LIGHTS[name] == _count_tl_junctions(builtin_town_path(name))
    assert len(net.traffic_lights) == EXPECTED_LIGHTS[name]
    assert summary["lane_km"] > 1.0
    # Every connector's ends meet its lanes; every lit connector has a program with its link.
    for lane in net.lanes:
        if lane.is_connector:
            end_in = net.wp_xy[net.lanes[lane.from_lane].wp_start + net.lanes[lane.from_lane].wp_count]
            assert np.linalg.norm(net.wp_xy[lane.wp_start] - end_in) < 1.0
            if lane.tl_id is not None:
                assert lane.link_index < len(net.traffic_lights[lane.tl_id].phases[0][1])
    # Waypoints are at most 1 m apart within every lane.
    for lane in net.lanes:
        pts = net.wp_xy[lane.wp_start: lane.wp_start + lane.wp_count + 1]
        assert np.all(np.linalg.norm(np.diff(pts, axis=0), axis=1) <= 1.0 + 1e-6)


def _max_vertex_bend_deg(shape: np.ndarray) -> float:
    d = np.diff(np.asarray(shape), axis=0)
    d = d[np.linalg.norm(d, axis=1) > 1e-6]
    if len(d) < 2:
        return 0.0
    h = np.arctan2(d[:, 1], d[:, 0])
    return float(np.degrees(np.abs(np.remainder(np.diff(h) + np.pi, 2 * np.pi) - np.pi)).max())


def test_netgen07_connectors_are_smooth_and_its_undrivable_bends_are_known():
    from data_engine.sim.vehicle import EgoVehicleConfig

    def tight(net, limit: float) -> set[str]:
        return {lane.lane_id for lane in net.lanes
                if lane.direction.lower() != "t" and net.connector_turn_radius(lane.index) < limit}

    limit = EgoVehicleConfig().min_turn_radius
    net = load_town("netgen07")
    # netgenerate's default of 5 points per connector bent turns by up to 54 deg at a vertex.
    assert max(_max_vertex_bend_deg(lane.shape) for lane in net.lanes if lane.is_connector) <= 30.0
    # Two-road bends at the map's edge (65 deg in 1.9 m) and the tight middle of 119 deg right turns.
    assert {":93_1_0", ":409_2_0", ":718_0_0", ":590_3_0"} <= tight(net, 0.9 * limit)
    assert net.connector_turn_radius(net.lane_by_id[":93_1_0"]) == pytest.approx(1.46, abs=0.05)
    assert net.connector_turn_radius(net.lane_by_id[":590_3_0"]) == pytest.approx(3.7, abs=0.3)
    assert net.connector_turn_radius(net.lane_by_id["-1083_0"]) == math.inf  # a lane, not a connector
    for town in ("town01", "town02"):  # CARLA's towns: every movement is drivable ...
        assert not tight(load_town(town), 0.9 * limit), town
    assert tight(load_town("town03"), 0.9 * limit) == {":861_9_0"}  # ... but one, which no shipped route takes


def test_town03_stop_signs_follow_the_rule():
    net = load_town("town03")
    assert net.summary()["stop_signs"] > 0
    for sign in net.stop_signs:
        junction = net.junctions[sign.junction_id]
        assert junction.tl_id is None and junction.num_approaches >= 3
        conns = [net.lanes[c] for c in net.lanes[sign.lane].successors]
        assert conns and all(c.stop_sign for c in conns)
    # Minor links without a sign carry no stop flag.
    signed = {s.lane for s in net.stop_signs}
    assert all(lane.from_lane in signed for lane in net.lanes if lane.is_connector and lane.stop_sign)


def test_parking_lanes_are_not_routable():
    net = load_town("town03")
    parking = [lane for lane in net.lanes if lane.kind == LaneKind.PARKING]
    assert parking
    assert all(not lane.routable for lane in parking)


def test_lane_frame_projection_roundtrip():
    net = load_town("town01")
    lane = next(lane for lane in net.lanes if lane.kind == LaneKind.DRIVING and lane.length > 30)
    x, y, heading = net.lane_point(lane.index, 12.0)
    px, py = x - 0.8 * np.sin(heading), y + 0.8 * np.cos(heading)
    pos = net.project_to_lane(lane.index, px, py)
    assert pos.s == pytest.approx(12.0, abs=1e-6)
    assert pos.d == pytest.approx(0.8, abs=1e-6)
    loc = net.locate(px, py, yaw=heading)
    assert loc is not None and loc.lane == lane.index


def test_bad_net_files_give_clear_errors(tmp_path, capsys):
    with pytest.raises(NetworkLoadError, match="not found"):
        load_sumo_network(tmp_path / "missing.net.xml")
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net><edge id='a'>")
    with pytest.raises(NetworkLoadError, match=r"bad\.net\.xml"):
        load_sumo_network(bad)
    assert main(["bench", "--town", str(bad), "--steps", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and "bad.net.xml" in err[0]
    assert main(["bench", "--town", "town99", "--steps", "1"]) == 2


def test_towns_cli_lists_builtin_towns(capsys):
    assert main(["towns"]) == 0
    out = capsys.readouterr().out
    for name in BUILTIN_TOWNS:
        assert name in out


def test_town03_bidirectional_lanes_are_kept_out_of_the_driving_network():
    """Town03's 12 OpenDRIVE 'bidirectional' lanes (1.39 m/s) are road surface, never routed over."""
    net = load_town("town03")
    types = _lane_types(builtin_town_path("town03"))
    shared = {net.lane_by_id[i] for i, kind in types.items() if kind == "bidirectional" and i in net.lane_by_id}
    assert len(shared) == 12
    assert sum(net.lanes[i].length for i in shared) == pytest.approx(1151.0, abs=1.0)
    assert all(net.lanes[i].kind == LaneKind.BIDIRECTIONAL and not net.lanes[i].routable for i in shared)
    assert not any(lane.left in shared or lane.right in shared for lane in net.lanes)
    assert len(net.surface_lanes_at(*net.lanes[min(shared)].shape[0])) > 0  # still road surface
    planner = RoutePlanner(net)
    rng = np.random.default_rng(0)
    for _ in range(40):
        route = planner.random_route(rng, 300.0)
        assert not shared & set(route.lanes)
        assert min(net.lanes[i].speed_limit for i in route.lanes) > 1.39 + 1e-6


def test_reversed_joint_lanes_are_found_once_for_planner_traffic_and_benchmarks():
    """RoadNetwork.doubles_back / reversed_joint_lanes: one definition shared by the traffic and the route
    benchmark (they used 90 deg / 1 mm and 2 rad / 5 cm before)."""
    net = load_town("town03")
    ids = net.lane_by_id
    assert net.doubles_back(ids["-38_1"], ids[":38.12_0_1"])  # 7.7 m north between southbound lanes
    assert not net.doubles_back(ids["-25_1"], ids[":1469_1_1"])
    flags = net.reversed_joint_lanes()
    # The reversed piece and the lane turning back from it (-12_1), not the lanes before.
    assert flags[ids[":38.12_0_1"]] and flags[ids["-12_1"]] and not flags[ids["-38_1"]]
    assert flags.sum() < 0.05 * len(net.lanes)  # a handful of netconvert artefacts (16 of 494), not real turns
    assert not load_town("town01").reversed_joint_lanes().any()
