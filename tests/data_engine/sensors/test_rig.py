import numpy as np
import pytest

from data_engine.cli import main
from data_engine.sensors.lidar import LidarConfig, points_to_range_image, range_image_to_points
from data_engine.sensors.rig import SensorConfig, SensorRig
from data_engine.sensors.semantics import SemanticLabel
from data_engine.sensors.snapshot import write_snapshot
from data_engine.sim.vehicle import EgoControl
from tests.data_engine.sim.helpers import find_connector, quiet_world, route_through

SMALL_LIDAR = LidarConfig(channels=16, azimuth_steps=360)


def test_vehicle_ten_metres_ahead_in_lidar_and_labelled_vehicle():
    world = quiet_world("procedural:3")
    conn = find_connector(world.network, light=False)
    world.reset(0, route=route_through(world.network, conn))
    world.place_ego(8.0)
    lidar_x = LidarConfig().mount[0]
    # Rear face 10 m ahead of the sensor along the route (straight lane).
    x, y, yaw = world.route.point_at(8.0 + lidar_x + 10.0 + 2.3)
    world.add_parked_vehicle(x, y, yaw, length=4.6)
    rig = SensorRig(world, SensorConfig(cameras=False, lidar_config=LidarConfig()))
    frame = rig.read()
    scan = frame.lidar
    column0 = scan.labels[:, 0] == SemanticLabel.VEHICLE
    assert column0.any()
    hits = scan.points[(scan.cols == 0) & (scan.point_labels == SemanticLabel.VEHICLE)]
    face = hits[hits[:, 2] < 0.85]  # the rear face, not the bonnet / roof tops (chassis top at 0.93 m)
    assert len(face) and np.all(np.abs(face[:, 0] - lidar_x - 10.0) < 0.1)
    rig.close()


def test_frames_carry_the_step_and_repeat_with_the_seed():
    world = quiet_world("procedural:2", vehicles=6)
    config = SensorConfig(lidar_config=LidarConfig(channels=16, azimuth_steps=360, noise_std=0.02, dropout=0.05))
    world.reset(3)
    for _ in range(30):
        world.step(EgoControl(0.0, -1.0))
    rig = SensorRig(world, config)
    rig.reset(11)
    a = rig.read()
    rig.reset(11)
    b = rig.read()
    rig.reset(12)
    c = rig.read()
    assert a.step == world.step_count == 30 and a.time == pytest.approx(1.5)
    assert all(np.array_equal(a.images[k], b.images[k]) for k in a.images)
    assert np.array_equal(a.lidar.range_image, b.lidar.range_image)
    assert not np.array_equal(a.images["cam_front"], c.images["cam_front"])
    assert not np.array_equal(a.lidar.range_image, c.lidar.range_image)
    assert a.composite().shape == (160, 704, 3)
    # The exact point <-> range image contract holds for rig scans too.
    pts, rows, cols = range_image_to_points(a.lidar.range_image, rig.lidar.elevations, rig.lidar.azimuths,
                                            config.lidar_config.mount)
    back = points_to_range_image(pts, rows, cols, a.lidar.range_image.shape, config.lidar_config.mount,
                                 config.lidar_config.range_resolution)
    assert np.array_equal(back, a.lidar.range_image)
    meta = rig.metadata()
    assert set(meta["cameras"]) == {"cam_left", "cam_front", "cam_right"}
    assert len(meta["lidar"]["elevations_rad"]) == 16
    rig.close()


def test_sensors_can_be_switched_off():
    world = quiet_world("procedural:2")
    world.reset(0)
    rig = SensorRig(world, SensorConfig(cameras=False, lidar=False))
    frame = rig.read()
    assert frame.images == {} and frame.lidar is None
    import sys

    assert "pybullet" not in sys.modules or rig.scene is None


def test_snapshot_png(tmp_path):
    out = tmp_path / "frame.png"
    summary = write_snapshot(out, town="procedural:1", seed=0, vehicles=8, warmup_steps=20,
                             sensor_config=SensorConfig(lidar_config=SMALL_LIDAR))
    assert out.stat().st_size > 50_000 and summary["lidar_points"] > 100
    import json

    saved = json.loads((tmp_path / "frame.json").read_text())
    assert saved["lidar_points"] == summary["lidar_points"] and saved["png"] == str(out)


def test_bench_with_sensors_prints_one_json_object(capsys):
    import json

    assert main(["bench", "--town", "procedural:1", "--vehicles", "5", "--steps", "3", "--sensors", "lidar",
                 "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["frames_per_s"] > 0 and result["rays_per_s"] > 0
