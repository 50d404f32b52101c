import json
import math

import numpy as np
import pytest

from data_engine.demo import run_world_demo
from data_engine.sim.procedural import ProceduralTownConfig, generate_town
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl, EgoVehicle, EgoVehicleConfig
from data_engine.sim.world import World, WorldConfig


def test_bicycle_model_accelerates_brakes_and_turns_left_for_positive_steer():
    ego = EgoVehicle(EgoVehicleConfig())
    ego.reset(0.0, 0.0, 0.0)
    for _ in range(40):
        ego.step(EgoControl(0.0, 1.0), 0.05)
    assert ego.speed == pytest.approx(2.0 * 3.5 - 0.02 * 2.0 * 3.5, rel=0.05)
    assert abs(ego.y) < 1e-9 and ego.x > 0
    for _ in range(20):
        ego.step(EgoControl(1.0, 0.0), 0.05)
    assert ego.yaw_rate > 0 and ego.y > 0  # + steer = left = counter-clockwise
    for _ in range(40):
        ego.step(EgoControl(0.0, -1.0), 0.05)
    assert ego.speed == 0.0
    with pytest.raises(ValueError, match="wheelbase"):
        EgoVehicleConfig(wheelbase=0.0)


def test_min_turn_radius_is_the_circle_the_car_drives_at_full_steer():
    cfg = EgoVehicleConfig()
    ego = EgoVehicle(cfg)
    ego.reset(0.0, 0.0, 0.0, speed=3.0)
    points = []
    for _ in range(400):  # 20 s at ~3 m/s: more than a full circle; drag slows it, the radius does not change
        ego.step(EgoControl(1.0, 0.1), 0.05)
        points.append((ego.x, ego.y))
    xy = np.array(points[100:])  # after the steering has reached full lock
    centre = (xy.max(axis=0) + xy.min(axis=0)) / 2.0
    radius = np.linalg.norm(xy - centre, axis=1)
    assert radius.mean() == pytest.approx(cfg.min_turn_radius, rel=0.02)
    assert cfg.min_turn_radius == pytest.approx(4.39, abs=0.01)


def test_world_config_validation_names_the_field():
    with pytest.raises(ValueError, match="dt"):
        WorldConfig(dt=0.0)
    with pytest.raises(ValueError, match="num_vehicles"):
        TrafficConfig(num_vehicles=-1)
    with pytest.raises(ValueError, match="control_hz"):
        WorldConfig(dt=0.05, control_hz=7.0)
    cfg = WorldConfig(town="procedural:1", traffic=TrafficConfig(num_vehicles=5))
    assert WorldConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg


def test_multilane_town_traffic_changes_lanes_without_collisions():
    net = generate_town(ProceduralTownConfig(seed=4, blocks_x=3, blocks_y=2, lanes_per_direction=2))
    world = World(WorldConfig(town="procedural:4", traffic=TrafficConfig(num_vehicles=40)), net)
    world.reset(1)
    for _ in range(round(120 / world.dt)):
        world.step(EgoControl(0.0, -1.0))
    tr = world.traffic
    assert tr.lane_changes > 0
    assert world.bg_collision_count == 0
    assert tr.red_light_crossings == 0
    assert np.mean(tr.odometer > 100.0) > 0.8


def test_pedestrian_crossing_ahead_walks_across_the_road():
    from tests.data_engine.sim.helpers import quiet_world

    world = quiet_world("procedural:3")
    world.reset(0)
    assert world.spawn_crossing_ahead(20.0, from_right=True, speed=1.5)
    ped = world.pedestrians.active[0]
    start = (ped.x, ped.y)
    total = ped.remaining
    farthest = 0.0
    for _ in range(round((total / 1.5 + 1.0) / world.dt)):
        world.step(EgoControl(0.0, -1.0))
        for walker in world.pedestrians.active:
            farthest = max(farthest, math.hypot(walker.x - start[0], walker.y - start[1]))
    assert not world.pedestrians.active  # reached the far curb and left
    assert total > 6.0  # crossed at least the two lanes
    assert farthest > total - 0.5  # walked its whole path across, not back to where it started


def test_demo_writes_png_and_summary(tmp_path):
    summary = run_world_demo(tmp_path, town="procedural:2", vehicles=10, seconds=5.0)
    png = tmp_path / "topdown.png"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk["background"]["vehicles"] == 10 == summary["background"]["vehicles"]
    expected = WorldConfig(town="procedural:2", traffic=TrafficConfig(num_vehicles=10))
    assert WorldConfig.from_dict(json.loads((tmp_path / "config.json").read_text())) == expected  # reloadable
    assert summary["config"] == expected.to_dict()


def test_render_takes_plain_data_and_does_not_import_the_world():
    """No render <-> world import cycle (not even for type checking): render_topdown draws a network,
    props, a snapshot and a route."""
    import ast
    from pathlib import Path

    import data_engine.sim.render as render

    tree = ast.parse(Path(render.__file__).read_text())
    modules = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    modules |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    assert "data_engine.sim.world" not in modules
