import math

import numpy as np
import pytest

from data_engine.sensors.lidar import (
    Lidar,
    LidarConfig,
    points_to_range_image,
    quantise_range,
    range_image_to_points,
)
from data_engine.sensors.semantics import SemanticLabel
from data_engine.sensors.shapes import BoxSet, TriangleMesh

# Small but not degenerate: 32 beams, 1 degree azimuth steps (column 90 looks left).
CONFIG = LidarConfig(azimuth_steps=360)
MOUNT_X, _, MOUNT_Z = CONFIG.mount


def ground(half: float = 200.0, z: float = 0.0) -> TriangleMesh:
    vertices = np.array([[-half, -half, z], [half, -half, z], [half, half, z], [-half, half, z]])
    return TriangleMesh(vertices, np.array([[0, 1, 2], [0, 2, 3]]), int(SemanticLabel.ROAD), "asphalt")


def boxes(*specs: tuple[float, float, float, float, float, float, float, SemanticLabel]) -> BoxSet:
    """Boxes from (x, y, z, length, width, height, yaw, label) rows."""
    rows = np.array([s[:7] for s in specs], dtype=np.float64).reshape(-1, 7)
    return BoxSet(rows[:, :3], rows[:, 3:6] / 2.0, rows[:, 6], np.array([int(s[7]) for s in specs], dtype=np.int64),
                  ["paint"] * len(specs))


def car_ahead(ego: tuple[float, float, float], gap: float = 10.0) -> BoxSet:
    """A 4.6 x 1.9 x 1.5 car straight ahead of the ego, its rear face ``gap`` metres ahead of the sensor."""
    x, y, yaw = ego
    ahead = MOUNT_X + gap + 2.3
    return boxes((x + ahead * math.cos(yaw), y + ahead * math.sin(yaw), 0.75, 4.6, 1.9, 1.5, yaw,
                  SemanticLabel.VEHICLE))


@pytest.mark.parametrize("ego", [(0.0, 0.0, 0.0), (0.0, 0.0, 0.7), (120.0, -35.0, -2.4)])
def test_car_ahead_at_ten_metres_in_column_zero(ego):
    lidar = Lidar(CONFIG, [], BoxSet())
    scan = lidar.scan(ego, car_ahead(ego))
    hits = (scan.cols == 0) & (scan.point_labels == SemanticLabel.VEHICLE)
    ahead = scan.points[hits, 0] - MOUNT_X
    z = scan.points[hits, 2]
    # Beams below the car's top edge hit the rear face; the descending beams just above it land on the roof.
    rear = z < 1.5 - 2e-3
    assert rear.sum() >= 5
    np.testing.assert_allclose(ahead[rear], 10.0, atol=0.1)
    assert np.all(z[rear] > 0.0)
    np.testing.assert_allclose(z[~rear], 1.5, atol=2e-3)
    assert np.all((ahead[~rear] > 9.9) & (ahead[~rear] < 14.7))
    np.testing.assert_allclose(scan.points[hits, 1], 0.0, atol=1e-4)
    # Nothing else in the scene: every return is the car, and only around azimuth 0.
    assert np.all(scan.point_labels == SemanticLabel.VEHICLE)
    assert np.all(np.abs(scan.points[:, 1]) <= 0.95 + 1e-3)


def test_ground_returns_match_mount_height_over_sin_elevation():
    lidar = Lidar(CONFIG, [ground()], BoxSet())
    scan = lidar.scan((3.0, -4.0, 1.1), BoxSet())
    down = lidar.elevations < 0
    expected = MOUNT_Z / np.sin(-lidar.elevations)
    reach = down & (expected <= CONFIG.max_range)
    assert reach.sum() >= 10
    for row in np.flatnonzero(reach):
        np.testing.assert_allclose(scan.range_image[row], expected[row], atol=1e-3)
        assert np.all(scan.labels[row] == SemanticLabel.ROAD)
    assert np.all(scan.range_image[~down] == 0)  # upward beams see nothing: no sky geometry
    np.testing.assert_allclose(scan.points[:, 2], 0.0, atol=1e-3)  # ego frame: the ground is z = 0


def test_azimuth_and_elevation_conventions():
    az, el = CONFIG.azimuths, CONFIG.elevations
    assert az[0] == 0.0 and az[90] == pytest.approx(math.pi / 2) and az[180] == pytest.approx(math.pi)
    assert az[270] == pytest.approx(-math.pi / 2)
    assert np.all((az > -math.pi) & (az <= math.pi))
    assert el[0] == pytest.approx(math.radians(10.0)) and el[-1] == pytest.approx(math.radians(-30.0))
    assert np.all(np.diff(el) < 0)
    origins, directions = Lidar(CONFIG, [], BoxSet()).rays_world((0.0, 0.0, math.pi / 2))
    assert origins.dtype == directions.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(origins[0], [0.0, MOUNT_X, MOUNT_Z], atol=1e-6)  # yawed left: mount is at +y
    assert Lidar(CONFIG, [], BoxSet()).rays_per_scan == len(directions) == 32 * 360


def test_upward_beams_hit_building_and_dynamic_pedestrian_on_the_left():
    building = boxes((30.0, 0.0, 10.0, 10.0, 40.0, 20.0, 0.0, SemanticLabel.BUILDING))
    pedestrian = boxes((MOUNT_X, 5.0, 0.9, 0.5, 0.5, 1.8, 0.0, SemanticLabel.PEDESTRIAN))
    lidar = Lidar(CONFIG, [ground()], building)
    scan = lidar.scan((0.0, 0.0, 0.0), pedestrian)
    up = lidar.elevations > 0
    assert np.all(scan.labels[up, 0] == SemanticLabel.BUILDING)
    np.testing.assert_allclose(scan.points[(scan.cols == 0) & (scan.rows < up.sum()), 0], 25.0, atol=1e-3)
    left = scan.labels[:, 90]  # column 90 = azimuth +90 deg = +y
    assert (left == SemanticLabel.PEDESTRIAN).sum() >= 3
    assert not np.any(scan.labels[:, 270] == SemanticLabel.PEDESTRIAN)  # not mirrored to the right
    ped = scan.point_labels == SemanticLabel.PEDESTRIAN
    assert np.all(scan.points[ped, 1] > 4.7)
    # A far pedestrian is culled from the per-scan scene and changes nothing.
    far = boxes((500.0, 0.0, 0.9, 0.5, 0.5, 1.8, 0.0, SemanticLabel.PEDESTRIAN))
    empty = lidar.scan((0.0, 0.0, 0.0), BoxSet())
    assert np.array_equal(lidar.scan((0.0, 0.0, 0.0), far).range_image, empty.range_image)


def test_dynamic_box_occludes_static_geometry():
    building = boxes((30.0, 0.0, 10.0, 10.0, 40.0, 20.0, 0.0, SemanticLabel.BUILDING))
    lidar = Lidar(CONFIG, [ground()], building)
    scan = lidar.scan((0.0, 0.0, 0.0), car_ahead((0.0, 0.0, 0.0)))
    column = scan.labels[:, 0]
    assert SemanticLabel.VEHICLE in column and SemanticLabel.BUILDING in column
    car_rows = np.flatnonzero(column == SemanticLabel.VEHICLE)
    assert np.all(scan.range_image[car_rows, 0] < 15.0)  # the nearer hit wins over the building behind (25 m)


@pytest.mark.parametrize("ego", [(0.0, 0.0, 0.0), (40.0, -7.0, 2.9)])
def test_two_scenes_equal_one_merged_scene(ego):
    """Static + per-scan dynamic scene (culled to reach and to the columns they span) == everything static."""
    rng = np.random.default_rng(1)
    n = 40
    x, y, yaw = ego
    dist, bearing = rng.uniform(3.0, 60.0, n), rng.uniform(-math.pi, math.pi, n)
    bearing[:3] = [0.0, math.pi, -math.pi + 1e-3]  # straddling column 0 and the +-pi wrap
    cars = BoxSet(np.stack([x + dist * np.cos(bearing + yaw), y + dist * np.sin(bearing + yaw), np.full(n, 0.75)], 1),
                  np.tile([2.3, 0.95, 0.75], (n, 1)), rng.uniform(-math.pi, math.pi, n),
                  np.full(n, int(SemanticLabel.VEHICLE)), ["paint"] * n)
    building = boxes((x + 20.0, y - 15.0, 10.0, 10.0, 10.0, 20.0, 0.3, SemanticLabel.BUILDING))
    split = Lidar(CONFIG, [ground()], building).scan(ego, cars)
    merged = Lidar(CONFIG, [ground()], BoxSet.concat([building, cars])).scan(ego, BoxSet())
    assert (split.labels == SemanticLabel.VEHICLE).sum() > 200
    assert np.array_equal(split.range_image, merged.range_image) and np.array_equal(split.labels, merged.labels)
    # The sensor above a dynamic footprint (a 12 m wide, 1 m high platform under it): every column goes
    # to the dynamic scene, and the beams steeper than atan(1.5 / 6) see the platform all around.
    under = boxes((x + MOUNT_X * math.cos(yaw), y + MOUNT_X * math.sin(yaw), 0.5, 12.0, 12.0, 1.0, yaw,
                   SemanticLabel.VEHICLE))
    split = Lidar(CONFIG, [ground()], building).scan(ego, under)
    merged = Lidar(CONFIG, [ground()], BoxSet.concat([building, under])).scan(ego, BoxSet())
    assert np.array_equal(split.range_image, merged.range_image) and np.array_equal(split.labels, merged.labels)
    steep = CONFIG.elevations < -math.atan(1.5 / 6.0)
    assert steep.sum() >= 10 and np.all(split.labels[steep] == SemanticLabel.VEHICLE)


def test_round_trip_is_bit_exact_on_a_real_scan():
    building = boxes((30.0, 8.0, 10.0, 10.0, 40.0, 20.0, 0.4, SemanticLabel.BUILDING))
    lidar = Lidar(CONFIG, [ground()], building)
    scan = lidar.scan((7.0, 2.0, 0.3), car_ahead((7.0, 2.0, 0.3)))
    points, rows, cols = range_image_to_points(scan.range_image, lidar.elevations, lidar.azimuths, CONFIG.mount)
    assert np.array_equal(points, scan.points) and np.array_equal(rows, scan.rows) and np.array_equal(cols, scan.cols)
    back = points_to_range_image(points, rows, cols, CONFIG.shape, CONFIG.mount, CONFIG.range_resolution)
    assert back.dtype == np.float32 and np.array_equal(back, scan.range_image)
    assert len(points) > 1000 and np.all(np.diff(rows * CONFIG.azimuth_steps + cols) > 0)  # row-major order


@pytest.mark.parametrize("resolution", [0.001, 0.002, 0.01])
def test_round_trip_is_bit_exact_on_random_quantised_images(resolution):
    config = LidarConfig(channels=64, azimuth_steps=512, max_range=120.0, range_resolution=resolution)
    rng = np.random.default_rng(3)
    image = quantise_range(rng.uniform(config.min_range, config.max_range, config.shape), resolution)
    image[rng.random(config.shape) < 0.3] = 0.0
    points, rows, cols = range_image_to_points(image, config.elevations, config.azimuths, config.mount)
    back = points_to_range_image(points, rows, cols, config.shape, config.mount, resolution)
    assert np.array_equal(back, image)
    # And the quantiser really changes unquantised input (so the test is not vacuous).
    raw = rng.uniform(1.0, 50.0, 100).astype(np.float32)
    assert not np.array_equal(quantise_range(raw, resolution), raw)


def test_min_range_max_range_and_dropout_give_zeros():
    near = boxes((MOUNT_X + 0.3 + 0.25, 0.0, 1.5, 0.5, 4.0, 3.0, 0.0, SemanticLabel.POLE))  # 0.3 m from the sensor
    config = LidarConfig(azimuth_steps=360, min_range=1.0, max_range=20.0)
    lidar = Lidar(config, [ground()], near)
    scan = lidar.scan((0.0, 0.0, 0.0), BoxSet())
    assert np.all(scan.range_image[:, 0] == 0) and np.all(scan.labels[:, 0] == 0)  # blocked, inside min_range
    far_ground = lidar.elevations > -math.asin(MOUNT_Z / 20.0)  # ground beyond max_range
    assert np.all(scan.range_image[far_ground, 90:271] == 0)  # behind the ego, away from the pole
    assert np.all(scan.range_image[~far_ground & (lidar.elevations < 0), 90:271] > 0)
    valid = scan.range_image > 0
    assert valid.any() and scan.range_image[valid].min() >= 1.0 and scan.range_image.max() <= 20.0
    assert np.array_equal(valid, scan.labels > 0)

    dropped = Lidar(LidarConfig(azimuth_steps=360, dropout=0.5), [ground()], BoxSet())
    full = Lidar(LidarConfig(azimuth_steps=360), [ground()], BoxSet()).scan((0.0, 0.0, 0.0), BoxSet())
    partial = dropped.scan((0.0, 0.0, 0.0), BoxSet(), rng=np.random.default_rng(0))
    kept = partial.range_image > 0
    assert 0.4 < kept.sum() / (full.range_image > 0).sum() < 0.6
    assert np.array_equal(partial.range_image[kept], full.range_image[kept])  # dropout only removes returns
    assert np.all(partial.labels[~kept] == 0)


def test_noise_is_deterministic_per_seed():
    lidar = Lidar(LidarConfig(azimuth_steps=360, noise_std=0.02, dropout=0.05), [ground()], BoxSet())
    ego = (0.0, 0.0, 0.0)
    a = lidar.scan(ego, car_ahead(ego), rng=np.random.default_rng(42))
    b = lidar.scan(ego, car_ahead(ego), rng=np.random.default_rng(42))
    c = lidar.scan(ego, car_ahead(ego), rng=np.random.default_rng(43))
    assert np.array_equal(a.range_image, b.range_image) and np.array_equal(a.points, b.points)
    assert not np.array_equal(a.range_image, c.range_image)
    clean = Lidar(LidarConfig(azimuth_steps=360), [ground()], BoxSet()).scan(ego, car_ahead(ego))
    both = (a.range_image > 0) & (clean.range_image > 0)
    diff = a.range_image[both] - clean.range_image[both]
    assert 0.01 < diff.std() < 0.03  # the configured 2 cm noise, not more, not less
    # Noisy ranges are still quantised, so the round trip holds for them too.
    back = points_to_range_image(a.points, a.rows, a.cols, a.range_image.shape, lidar.config.mount, 0.001)
    assert np.array_equal(back, a.range_image)
    with pytest.raises(ValueError, match="rng is required"):
        lidar.scan(ego, BoxSet())


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"channels": 0}, "channels"),
    ({"azimuth_steps": 0}, "azimuth_steps"),
    ({"fov_up_deg": -30.0, "fov_down_deg": -30.0}, "fov_up_deg"),
    ({"min_range": 0.0}, "min_range"),
    ({"min_range": 60.0, "max_range": 50.0}, "min_range"),
    ({"range_resolution": 0.0}, "range_resolution"),
    ({"range_resolution": 1e-6}, "range_resolution"),  # too fine for float32 points to round-trip
    ({"noise_std": -0.1}, "noise_std"),
    ({"dropout": 1.0}, "dropout"),
    ({"dropout": -0.1}, "dropout"),
    ({"mount": (1.0, 2.0)}, "mount"),
    ({"threads": -1}, "threads"),
])
def test_invalid_config_raises_naming_the_field(kwargs, field):
    with pytest.raises(ValueError, match=rf"LidarConfig\.{field}"):
        LidarConfig(**kwargs)
