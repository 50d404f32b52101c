import json

import numpy as np
import pytest

from data_engine.sim.planner import RoutePlanner
from data_engine.sim.towns import load_town
from evaluation.routes import (
    MIN_SPEED_LIMIT,
    RouteFileError,
    load_routes,
    make_routes,
    route_features,
    route_sha256,
    shipped_route_file,
)

TOWN = "procedural:3"


@pytest.fixture(scope="module")
def route_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("routes") / "p3.json"
    make_routes(TOWN, count=4, seed=1, out=out, target_length=120.0)
    return out


def test_make_routes_is_seeded_and_meets_the_selection_rule(route_file, tmp_path):
    again = tmp_path / "again.json"
    make_routes(TOWN, count=4, seed=1, out=again, target_length=120.0)
    assert again.read_bytes() == route_file.read_bytes()
    other = make_routes(TOWN, count=4, seed=2, target_length=120.0)
    data = json.loads(route_file.read_text())
    assert [r["lanes"] for r in other["routes"]] != [r["lanes"] for r in data["routes"]]
    net = load_town(TOWN)
    assert data["town"] == TOWN and len(data["routes"]) == 4
    for r in data["routes"]:
        assert 0.85 * 120 <= r["length_m"] <= 1.2 * 120
        assert r["signalised_junctions"] >= 1  # the town has lights
        assert all(net.lanes[net.lane_by_id[lane]].speed_limit >= MIN_SPEED_LIMIT for lane in r["lanes"])
        assert r["start"]["lane"] == r["lanes"][0] and r["goal"]["lane"] == r["lanes"][-1]
    # ceil(4 / 3) = 2 stop-sign routes first (procedural towns have stop signs)
    assert sum(1 for r in data["routes"] if r["stop_signs"] > 0) >= 2
    assert len({r["route_id"] for r in data["routes"]}) == 4


def test_load_rebuilds_the_same_routes(route_file):
    rs = load_routes(route_file)
    net = load_town(TOWN)
    data = json.loads(route_file.read_text())
    assert len(rs) == 4
    for spec, route, raw in zip(rs.specs, rs.routes, data["routes"], strict=True):
        assert route_sha256(net, route) == raw["route_sha256"]
        assert route.length == pytest.approx(raw["length_m"], abs=1e-3)
        feats = route_features(net, route)
        assert feats["signalised_junctions"] == spec.signalised_junctions
        assert sum(feats["commands"].values()) >= 1


def test_route_features_count_lights_stops_and_turns():
    net = load_town(TOWN)
    conn = next(ln for ln in net.lanes if ln.is_connector and ln.tl_id is not None)
    route = RoutePlanner(net).build_route([conn.from_lane, conn.index, conn.to_lane])
    feats = route_features(net, route)
    assert feats["signalised_junctions"] == 1 and feats["stop_signs"] == 0
    assert sum(feats["commands"].values()) == 1


@pytest.mark.parametrize("tamper, message", [
    (lambda d: d.update(net_sha256="0" * 64), "net of procedural:3 changed"),
    (lambda d: d["routes"][1].update(route_sha256="f" * 64), "rebuilds differently"),
    (lambda d: d["routes"][0]["lanes"].__setitem__(0, "no_such_lane"), "no longer has"),
    (lambda d: d["routes"][0].pop("goal"), "malformed"),
    (lambda d: d.update(format="other"), "format"),
])
def test_changed_files_are_refused_with_a_clear_error(route_file, tmp_path, tamper, message):
    data = json.loads(route_file.read_text())
    tamper(data)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(RouteFileError, match=message) as info:
        load_routes(bad)
    assert str(bad) in str(info.value) and "\n" not in str(info.value)


def test_missing_file_is_refused(tmp_path):
    with pytest.raises(RouteFileError, match="not found"):
        load_routes(tmp_path / "nope.json")


@pytest.mark.parametrize("town, length", [("town01", 570.0), ("town02", 200.0), ("town03", 380.0),
                                          ("netgen07", 380.0)])  # netgen07: DEFAULT_ROUTE_LENGTH
def test_shipped_route_files_load_and_match_the_paper_lengths(town, length):
    path = shipped_route_file(town)
    assert path is not None
    rs = load_routes(path)
    assert len(rs) == 10
    mean = sum(s.length_m for s in rs.specs) / 10
    assert 0.9 * length <= mean <= 1.1 * length
    assert all(s.signalised_junctions >= 1 for s in rs.specs)
    if town in ("town03", "netgen07"):  # the built-in towns with stop signs
        assert sum(1 for s in rs.specs if s.stop_signs) >= 4
    from data_engine.sim.road_network import DRIVABLE_TURN_RADIUS

    net = load_town(town)  # no route takes a connector tighter than the car can turn (netgen07 has 12)
    assert all(net.connector_turn_radius(net.lane_by_id[lane]) >= DRIVABLE_TURN_RADIUS
               for s in rs.specs for lane in s.lanes)
    # The geometry the heading label is measured against: no piece that doubles back (Town03's town03_00 drove
    # 7.7 m north and back through :38.12_0_1), no heading step a camera could not show (up to 0.59 rad before).
    for route in rs.routes:
        d = np.diff(route.xy, axis=0)
        heading = np.arctan2(d[:, 1], d[:, 0])
        steps = np.abs(np.remainder(np.diff(heading) + np.pi, 2 * np.pi) - np.pi)
        assert steps.max() < 0.35


def test_a_route_the_planner_now_refuses_is_a_route_file_error(route_file, monkeypatch):
    from data_engine.sim.planner import RouteError

    def refuse(self, lanes, start_s=0.0, goal_s=None):
        raise RouteError("no room to change lanes")

    monkeypatch.setattr(RoutePlanner, "build_route", refuse)
    with pytest.raises(RouteFileError, match="no longer builds"):
        load_routes(route_file)
