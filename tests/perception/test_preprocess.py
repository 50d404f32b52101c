"""perception.preprocess: hand-computed BEV cells, target disks, positional grid, composite and normalisation.

Default BEVConfig: 256 cells over 32 m, res = 0.125 m (a power of two, so every boundary below is exact),
hist_max 5, ground below z = 0.2, target radius 5 cells. Half-open rule under test (lower bound included):
row = 255 - floor(x / 0.125), col = 255 - floor((y + 16) / 0.125).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from perception.config import BEVConfig
from perception.preprocess import (
    IMAGENET_MEAN,
    IMAGENET_STD,
    bev_from_range_image,
    composite_from_chw,
    composite_tensor,
    latent_bev,
    lidar_bev,
    normalize_image,
)

CFG = BEVConfig()


def _bev(*points: tuple[float, float, float], target: tuple[float, float] | None = None,
         cfg: BEVConfig = CFG) -> np.ndarray:
    return lidar_bev(np.array(points, dtype=np.float64).reshape(-1, 3), target, cfg)


def _hits(bev: np.ndarray) -> list[tuple[int, int, int]]:
    """(channel, row, col) of every non-zero LiDAR cell."""
    return [tuple(int(v) for v in idx) for idx in np.argwhere(bev[:2] > 0)]


def test_output_shape_dtype_and_empty_cloud() -> None:
    bev = lidar_bev(np.zeros((0, 3), np.float32), None, CFG)
    assert bev.shape == (3, 256, 256)
    assert bev.dtype == np.float32
    assert not bev.any()


def test_point_near_ego_lands_in_bottom_row_either_side_of_centre_line() -> None:
    # x = 0.0625 -> floor(0.5) = 0 -> row 255. y = 0 -> floor(128) = 128 -> col 127 (y = 0 is the lower bound of
    # col 127's [0, 0.125)); any y < 0 falls in col 128.
    assert _hits(_bev((0.0625, 0.0, 1.0))) == [(1, 255, 127)]
    assert _hits(_bev((0.0625, 1e-6, 1.0))) == [(1, 255, 127)]
    assert _hits(_bev((0.0625, -1e-6, 1.0))) == [(1, 255, 128)]
    assert _hits(_bev((0.0625, -0.0625, 1.0))) == [(1, 255, 128)]
    assert _hits(_bev((0.0, 0.0, 1.0))) == [(1, 255, 127)]  # x = 0 (the ego) is included


def test_far_left_corner_is_row0_col0() -> None:
    assert _hits(_bev((32.0 - 1e-6, 16.0 - 1e-6, 1.0))) == [(1, 0, 0)]


def test_half_open_edges_far_and_left_dropped_right_kept() -> None:
    assert _hits(_bev((32.0, 0.0, 1.0))) == []  # x = extent: upper bound excluded
    assert _hits(_bev((10.0, 16.0, 1.0))) == []  # y = +extent/2: upper bound excluded
    assert _hits(_bev((10.0, -16.0, 1.0))) == [(1, 255 - 80, 255)]  # y = -extent/2: lower bound -> last column


def test_points_behind_and_non_finite_are_dropped() -> None:
    assert _hits(_bev((-0.01, 0.0, 1.0), (-5.0, 3.0, 0.0))) == []
    assert _hits(_bev((math.nan, 0.0, 1.0), (5.0, math.inf, 0.0), (1e30, 0.0, 0.0))) == []


def test_grid_spans_exactly_extent_transfuser_binning_regression() -> None:
    # TransFuser 2021's bins made the "32 m" grid 65 m wide; these must fall outside a 32 m grid.
    assert _hits(_bev((10.0, 16.5, 1.0), (10.0, -16.5, 1.0), (32.5, 0.0, 1.0))) == []
    # the first and last columns are 31.875 m apart centre to centre, i.e. 256 cells of 0.125 m.
    assert _hits(_bev((10.0, 16.0 - 0.0625, 1.0), (10.0, -16.0 + 0.0625, 1.0))) == [(1, 175, 0), (1, 175, 255)]


def test_ground_vs_obstacle_height_rule() -> None:
    bev = _bev((5.0, 2.0, 0.05), (5.0, 2.0, 1.0), (5.0, 2.0, 0.2), (5.0, 2.0, -0.3))
    row, col = 255 - 40, 255 - 144
    assert bev[0, row, col] == pytest.approx(2 / 5)  # z = 0.05 and z = -0.3
    assert bev[1, row, col] == pytest.approx(2 / 5)  # z = 1.0 and z = 0.2 (the rule is strict: z < 0.2)
    assert np.count_nonzero(bev[:2]) == 2


def test_counts_clip_at_hist_max() -> None:
    bev = lidar_bev(np.array([[8.0, 0.0, 1.0]] * 6 + [[8.0, -4.0, 1.0]] * 2 + [[8.0, 4.0, 0.0]]), None, CFG)
    assert bev[1, 255 - 64, 127] == 1.0  # 6 -> min(6, 5) / 5
    assert bev[1, 255 - 64, 255 - 96] == pytest.approx(0.4)  # 2 / 5
    assert bev[0, 255 - 64, 255 - 160] == pytest.approx(0.2)  # 1 / 5, ground channel
    assert bev.max() == 1.0


def test_extra_point_columns_are_ignored_and_bad_shapes_rejected() -> None:
    pts = np.array([[8.0, 0.0, 1.0, 0.7]], dtype=np.float32)
    assert _hits(lidar_bev(pts, None, CFG)) == [(1, 191, 127)]
    with pytest.raises(ValueError):
        lidar_bev(np.zeros((4, 2)), None, CFG)
    with pytest.raises(ValueError):
        lidar_bev(np.zeros((4, 3)), None, CFG, ground_plane="plane")  # type: ignore[arg-type]


def test_target_disk_centre_and_cell_count() -> None:
    # (16.0625, 0.0625): floor(128.5) = 128 -> row 127; floor(128.5) = 128 -> col 127.
    target = _bev(target=(16.0625, 0.0625))[2]
    assert set(np.unique(target)) == {0.0, 1.0}
    cells = np.argwhere(target > 0)
    assert len(cells) == 81  # integer points with dr^2 + dc^2 <= 25
    assert cells.mean(axis=0).tolist() == [127.0, 127.0]
    assert cells.min(axis=0).tolist() == [122, 122] and cells.max(axis=0).tolist() == [132, 132]
    small = _bev(target=(16.0625, 0.0625), cfg=BEVConfig(size=128, target_radius_px=3))[2]
    assert np.count_nonzero(small) == 29  # radius 3; (16.0625, 0.0625) -> row 63, col 63 at res 0.25
    assert small[63, 63] == 1.0 and small[60, 63] == 1.0 and small[60, 64] == 0.0


def test_target_disk_clipped_at_grid_edge_and_absent_outside() -> None:
    # centre at row 255, col 127: only dr in [-5, 0] survives -> 11 + 9 + 9 + 9 + 7 + 1 = 46 cells.
    target = _bev(target=(0.0625, 0.0))[2]
    assert np.count_nonzero(target) == 46
    assert target[255, 122:133].all() and target[250, 127] == 1.0 and target[250, 126] == 0.0
    for outside in (None, (-1.0, 0.0), (40.0, 0.0), (10.0, 16.0), (math.nan, 0.0)):
        assert not _bev(target=outside)[2].any()
    assert np.count_nonzero(lidar_bev(np.zeros((0, 3)), np.array([16.0625, 0.0625], np.float32), CFG)[2]) == 81
    with pytest.raises(ValueError):
        _bev(target=(1.0, 2.0, 3.0))  # type: ignore[arg-type]


def test_bev_from_range_image_unprojects_then_bins() -> None:
    # one return of 10 m at elevation 0, azimuth 0 from a sensor at (1.3, 0, 2.5): point (11.3, 0, 2.5), obstacle,
    # row 255 - floor(11.3 / 0.125) = 255 - 90 = 165, col 127.
    image = np.array([[10.0, 0.0]], dtype=np.float32)
    bev = bev_from_range_image(image, np.array([0.0]), np.array([0.0, math.pi / 2]), (1.3, 0.0, 2.5), None, CFG)
    assert _hits(bev) == [(1, 165, 127)]


def test_ransac_ground_follows_fitted_plane() -> None:  # open3d is a hard dependency: a broken install fails here
    rng = np.random.default_rng(0)
    ground = np.c_[rng.uniform(1, 30, (4000, 2)) - [0, 15], np.full(4000, 0.5)]  # ground 0.5 m up (mount error)
    obstacle = np.array([[10.0, 3.0, 1.6]] * 3)  # 1.1 m above that plane
    pts = np.r_[ground, obstacle]
    by_height = lidar_bev(pts, None, CFG)
    by_plane = lidar_bev(pts, None, CFG, ground_plane="ransac")
    assert not by_height[0].any()  # z = 0.5 >= 0.2: the height rule calls the offset ground an obstacle
    assert by_plane[0].sum() == pytest.approx(by_height[1].sum() - 3 / 5)
    assert by_plane[1, 255 - 80, 255 - 152] == pytest.approx(3 / 5)
    assert np.count_nonzero(by_plane[1]) == 1


def test_latent_bev_corners() -> None:
    grid = latent_bev(CFG)
    assert grid.shape == (2, 256, 256) and grid.dtype == np.float32
    assert grid[:, 0, 0].tolist() == [-1.0, -1.0]
    assert grid[:, -1, -1].tolist() == [1.0, 1.0]
    assert grid[:, 0, -1].tolist() == [-1.0, 1.0]  # channel 0 = row (top -1), channel 1 = column (right +1)
    assert grid[:, -1, 0].tolist() == [1.0, -1.0]


def _cameras(height: int = 160, width: int = 320) -> list[np.ndarray]:
    rng = np.random.default_rng(1)
    return [rng.integers(0, 256, (height, width, 3), dtype=np.uint8) for _ in range(3)]


def test_composite_tensor_shape_range_and_centre_column() -> None:
    left, front, right = _cameras()
    out = composite_tensor([left, front, right], 704, (160, 704))
    assert out.shape == (3, 160, 704) and out.dtype == np.float32
    assert 0.0 <= out.min() and out.max() <= 1.0
    # 960 wide, crop starts at (960 - 704) // 2 = 128: composite column 352 is front column 160 (its centre).
    np.testing.assert_array_equal(out[:, :, 352], front[:, 160].T / np.float32(255))
    np.testing.assert_array_equal(out[:, :, 0], left[:, 128].T / np.float32(255))
    np.testing.assert_array_equal(out[:, :, 703], right[:, 191].T / np.float32(255))


def test_composite_tensor_resizes_with_area_average() -> None:
    images = [np.full((160, 320, 3), v, np.uint8) for v in (10, 100, 250)]
    out = composite_tensor(images, 704, (64, 352))
    assert out.shape == (3, 64, 352)
    assert out[:, :, 176] == pytest.approx(100 / 255)  # 2x horizontal area average of two front columns
    assert out[:, :, 0] == pytest.approx(10 / 255) and out[:, :, -1] == pytest.approx(250 / 255)


def test_composite_tensor_rejects_float_images_and_oversized_width() -> None:
    images = _cameras()
    with pytest.raises(TypeError):
        composite_tensor([im.astype(np.float32) / 255 for im in images], 704, (160, 704))
    with pytest.raises(ValueError):
        composite_tensor(images, 961, (160, 704))


def test_composite_from_chw_matches_uint8_path() -> None:
    images = _cameras()
    chw = [im.transpose(2, 0, 1).astype(np.float32) / 255 for im in images]
    np.testing.assert_array_equal(composite_from_chw(chw, 704, (160, 704)), composite_tensor(images, 704, (160, 704)))
    torch_frames = [torch.from_numpy(frame) for frame in chw]
    small = composite_from_chw(torch_frames, 704, (64, 352))
    assert small.shape == (3, 64, 352) and small.dtype == np.float32
    np.testing.assert_allclose(small, composite_tensor(images, 704, (64, 352)), atol=1 / 255)


def test_normalize_image_constant_equals_formula() -> None:
    expected = [(0.5 - m) / s for m, s in zip(IMAGENET_MEAN, IMAGENET_STD, strict=True)]
    out_np = normalize_image(np.full((3, 4, 5), 0.5, np.float32))
    assert out_np.dtype == np.float32
    np.testing.assert_allclose(out_np[:, 2, 3], expected, rtol=1e-6)
    out_t = normalize_image(torch.full((2, 3, 4, 5), 0.5))
    assert out_t.shape == (2, 3, 4, 5)
    np.testing.assert_allclose(out_t[1, :, 0, 0].numpy(), expected, rtol=1e-6)
    assert expected[0] == pytest.approx(0.0655, abs=1e-4)  # (0.5 - 0.485) / 0.229
    with pytest.raises(TypeError):
        normalize_image(torch.zeros((3, 2, 2), dtype=torch.uint8))
    with pytest.raises(TypeError):
        normalize_image(np.zeros((3, 2, 2), np.uint8))
    with pytest.raises(ValueError):
        normalize_image(np.zeros((4, 2, 2), np.float32))
