"""The oracle's vectorised box outline points are bit-identical to box_corners + edge midpoints."""

from __future__ import annotations

import numpy as np

from data_engine.sim.geometry import box_corners
from data_engine.sim.oracle import box_outline_points


def reference_outline(x, y, yaw, length, width) -> np.ndarray:
    corners = box_corners(x, y, yaw, length, width)
    mids = 0.5 * (corners + np.roll(corners, -1, axis=1))
    return np.concatenate([corners, mids], axis=1)


def test_box_outline_points_bit_identical_on_random_boxes() -> None:
    rng = np.random.default_rng(7)
    for n in (1, 2, 3, 7, 16, 33, 200):
        x, y = rng.uniform(-500.0, 500.0, (2, n))
        yaw = rng.uniform(-4.0, 4.0, n)
        length, width = rng.uniform(0.5, 12.0, n), rng.uniform(0.5, 3.0, n)
        got = box_outline_points(x, y, yaw, length, width)
        want = reference_outline(x, y, yaw, length, width)
        assert got.shape == (n, 8, 2)
        assert np.array_equal(got, want)  # exact, not allclose: the affordances must not move a bit


def test_box_outline_points_geometry_of_one_box() -> None:
    pts = box_outline_points(np.array([10.0]), np.array([-2.0]), np.array([np.pi / 2]), np.array([4.0]),
                             np.array([2.0]))[0]
    # Facing +y: front-left corner at (x - 1, y + 2); the first edge midpoint is the left side's centre.
    assert np.allclose(pts[0], (9.0, 0.0))
    assert np.allclose(pts[4], (9.0, -2.0))
    assert np.allclose(pts[6], (11.0, -2.0))  # right side (rear-right to front-right)
    assert np.allclose(pts[7], (10.0, 0.0))  # front face
