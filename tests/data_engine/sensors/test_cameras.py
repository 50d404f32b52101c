import math

import numpy as np
import pytest

from data_engine.sensors.cameras import CameraConfig, camera_poses, carla_yaw_to_ccw, composite
from data_engine.sensors.pybullet_scene import PybulletScene
from data_engine.sensors.scene_geometry import build_static_scene, dynamic_boxes, lamp_states
from data_engine.sensors.weather import WeatherConfig, sample_weather
from tests.data_engine.sim.helpers import find_connector, quiet_world, route_through

CALM = WeatherConfig(randomize=False, noise_std=(0.0, 0.0))


def _scene(world, buildings=False):
    lines = world.stop_lines
    stop_lines = np.column_stack([lines.xy, lines.direction, lines.half_width])
    static = build_static_scene(world.network, world.all_static(), stop_lines, world.config.props.sidewalk_width)
    return static, PybulletScene(static, CameraConfig())


def _front(scene, world, weather, actors=None, rng=None):
    snap = world.snapshot()
    if actors is None:
        actors = dynamic_boxes(snap.vehicles, snap.pedestrians)
    scene.set_actors(actors)
    scene.set_lamps(lamp_states(scene.static.lamp_info, snap.light_states))
    return scene.render(world.ego.x, world.ego.y, world.ego.yaw, weather, rng)


def test_carla_yaw_to_ccw_flips_the_sign_for_scalars_and_arrays():
    # CARLA: + is to the right; the world: counter-clockwise, so cam_left (CARLA -60) looks at +60 deg.
    assert carla_yaw_to_ccw(-60.0) == math.radians(60.0) and type(carla_yaw_to_ccw(-60.0)) is float
    assert carla_yaw_to_ccw(90.0) == -math.pi / 2
    out = carla_yaw_to_ccw(np.array([-60.0, 0.0, 60.0], np.float32))
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, [math.radians(60.0), 0.0, -math.radians(60.0)])
    # The renderer's camera poses and perception's projection layout agree (the mcap transforms: test_mcap).
    from perception.models.geometric import _camera_layout

    yaws, *_ = _camera_layout(CameraConfig())
    poses = [yaw for _, yaw in camera_poses(CameraConfig(), 0.0, 0.0, 0.0)]
    np.testing.assert_array_equal(yaws, poses)


def test_fov_conversion_and_composite_geometry():
    cfg = CameraConfig()
    assert cfg.vfov_deg == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(30)) / 2)))
    images = [np.full((160, 320, 3), k, np.uint8) for k in range(3)]
    comp = composite(images, 704)
    assert comp.shape == (160, 704, 3)
    assert comp[0, 0, 0] == 0 and comp[0, 703, 0] == 2 and comp[0, 352, 0] == 1
    (eye, yaw_left), (_, yaw_front), (_, yaw_right) = camera_poses(cfg, 0.0, 0.0, 0.0)
    assert yaw_front == 0.0 and yaw_left == pytest.approx(math.radians(60)) and yaw_right == pytest.approx(
        -math.radians(60))
    assert eye.tolist() == [1.3, 0.0, 2.3]
    with pytest.raises(ValueError, match="hfov_deg"):
        CameraConfig(hfov_deg=0.0)


def test_vehicle_ten_metres_ahead_is_in_the_front_image_centre():
    world = quiet_world("procedural:3")
    conn = find_connector(world.network, light=False)
    world.reset(0, route=route_through(world.network, conn))
    world.place_ego(8.0)
    _, scene = _scene(world)
    weather = sample_weather(CALM, np.random.default_rng(0))
    empty = _front(scene, world, weather)[1].astype(int)
    x, y, yaw = world.route.point_at(8.0 + world.ego.cfg.length / 2 + 10.0 + 2.3)
    car = np.array([[x, y, yaw, 0.0, 4.6, 1.9, 1.5, 0.0]])
    with_car = _front(scene, world, weather, dynamic_boxes(car, np.zeros((0, 4))))[1].astype(int)
    changed = np.abs(with_car - empty).sum(axis=2) > 30
    assert changed.sum() > 300
    rows, cols = np.nonzero(changed)
    assert abs(cols.mean() - 160) < 12  # horizontally centred
    # The roof (1.5 m) is below the camera (2.3 m): the car sits just under the horizon row 80;
    # its rear top edge is ~11 m from the camera -> row 80 + fy * 0.8 / 11 = ~100.
    assert 85 < rows.min() < 105 and rows.max() > 110
    scene.close()


def _light_scene():
    world = quiet_world("procedural:3")
    net = world.network
    conn = find_connector(net, light=True)
    world.reset(0, route=route_through(net, conn))
    world.place_ego(world.route.lane_entry_s[1] - 18.0 - world.ego.cfg.length / 2)
    lane = net.lanes[conn]
    program = net.traffic_lights[lane.tl_id]
    red = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] == "r")
    green = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] in "Gg")
    return world, lane.tl_id, red, green


def _lamp_pixels(image):
    img = image.astype(int)
    red = (img[..., 0] > 180) & (img[..., 1] < 70) & (img[..., 2] < 70)
    green = (img[..., 1] > 180) & (img[..., 0] < 90) & (img[..., 2] < 140)
    return red, green


def test_red_light_ahead_then_green_after_phase_change():
    world, tl_id, red_phase, green_phase = _light_scene()
    _, scene = _scene(world)
    weather = sample_weather(CALM, np.random.default_rng(0))
    world.signals.set_phase(tl_id, red_phase)
    red, green = _lamp_pixels(_front(scene, world, weather)[1])
    assert red.sum() >= 4 and green.sum() == 0
    rows, cols = np.nonzero(red)
    assert rows.mean() < 80  # above the horizon (head at ~5 m, camera at 2.3 m)
    assert cols.mean() > 140  # ahead, on the right-hand side (pole at the right curb)
    world.signals.set_phase(tl_id, green_phase)
    red2, green2 = _lamp_pixels(_front(scene, world, weather)[1])
    assert green2.sum() >= 4 and red2.sum() == 0
    g_rows, g_cols = np.nonzero(green2)
    assert abs(g_cols.mean() - cols.mean()) < 6 and g_rows.mean() > rows.mean()  # green lamp below red
    scene.close()


def test_same_seed_same_images_other_weather_seed_differs():
    world = quiet_world("procedural:3", vehicles=4)
    world.reset(0)
    _, scene = _scene(world)
    config = WeatherConfig()
    a = _front(scene, world, sample_weather(config, np.random.default_rng(1)), rng=np.random.default_rng(5))
    b = _front(scene, world, sample_weather(config, np.random.default_rng(1)), rng=np.random.default_rng(5))
    c = _front(scene, world, sample_weather(config, np.random.default_rng(2)), rng=np.random.default_rng(5))
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[1], c[1])
    scene.close()
