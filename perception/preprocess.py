"""Per-sample network inputs: the LiDAR BEV histogram, Latent TransFuser's positional BEV, the camera composite.

Everything here runs in DataLoader workers for every sample, so it is vectorised numpy (no Python loop over
points or pixels) and allocates each output once.

BEV orientation (the contract of ``perception.config.BEVConfig``)
-----------------------------------------------------------------
The grid is ``size`` x ``size`` cells of ``res = extent / size`` metres over x (forward) in [0, extent) and
y (left) in [-extent/2, +extent/2) of the ego frame (x forward, y left, z up, ground at z = 0). Row 0 is the far
edge, column 0 the left edge, so the array is what a top-down view with forward up looks like. Bins are
half-open, lower bound included, and exactly ``extent`` wide in total::

    cell (row, col) = x in [extent - (row + 1) * res, extent - row * res)
                      y in [extent/2 - (col + 1) * res, extent/2 - col * res)

i.e. ``row = size - 1 - floor(x / res)`` and ``col = size - 1 - floor((y + extent/2) / res)``. Consequences the
tests pin down: x = 0 (the ego) is in the bottom row and x = extent is dropped; y = -extent/2 is in the last
column and y = +extent/2 is dropped; y = 0 is in column ``size/2 - 1`` (just left of the centre line) and any
y < 0 in column ``size/2``. Points outside the grid (behind the ego, beyond the far edge or the sides) are
dropped rather than clamped to the border. TransFuser 2021 binned with ``np.linspace`` edges plus a spurious
extra bin, which made its "32 m" grid 65 m wide; here ``floor`` on the scaled coordinates cannot do that, and a
regression test checks that a point 0.5 m beyond the left edge is dropped.

Coordinates are binned in float64 (exact for float32 inputs), so the boundaries are exact up to one rounding of
``coordinate / res`` (none at all when ``res`` is a power of two, e.g. 32 m / 256 = 0.125 m). Note that float32
points cannot carry e.g. ``32 - 1e-6``: it rounds to 32.0 and is dropped.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import cv2
import numpy as np
import torch

from data_engine.sensors.cameras import composite
from perception.config import BEVConfig

IMAGENET_MEAN: tuple[float, float, float] = (0.485, 0.456, 0.406)
IMAGENET_STD: tuple[float, float, float] = (0.229, 0.224, 0.225)

RANSAC_DISTANCE = 0.15  # m; segment_plane inlier distance of the optional RANSAC ground fit
_RANSAC_CANDIDATE_HEIGHT = 1.0  # m; only |z| below this feeds RANSAC, so a large wall cannot win the fit
_RANSAC_MAX_TILT_DEG = 20.0  # a fitted "ground" steeper than this is a wall or a ramp side: use the height rule
_RANSAC_ITERATIONS = 100
_RANSAC_SEED = 0  # reseeded per call: the same cloud gives the same BEV in every worker and epoch

GroundPlane = Literal["height", "ransac"]


def _cells(x: np.ndarray, y: np.ndarray, cfg: BEVConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(row, col, inside)``: the cells of the ego-frame (x, y) that fall ``inside`` the grid (module docstring).

    ``row`` / ``col`` hold only the inside points (``len == inside.sum()``), so nothing is cast or indexed for
    the majority of a scan that lies outside. ``inside`` is computed on the floored floats before any integer
    cast, so NaN / inf coordinates (comparisons are False) and far-away points (no int64 overflow) are outside.
    """
    res = cfg.extent / cfg.size
    i = np.floor(np.asarray(x, dtype=np.float64) / res)  # forward bin, 0 at the ego
    j = np.floor((np.asarray(y, dtype=np.float64) + cfg.extent / 2.0) / res)  # bin from the right edge
    inside = (i >= 0) & (i < cfg.size) & (j >= 0) & (j < cfg.size)
    row = (cfg.size - 1) - i[inside].astype(np.int64)
    col = (cfg.size - 1) - j[inside].astype(np.int64)
    return row, col, inside


def _ransac_ground(points: np.ndarray, cfg: BEVConfig) -> np.ndarray:
    """Ground mask from an open3d RANSAC plane: height above the fitted plane ``< cfg.ground_height``.

    For clouds whose ground is not exactly z = 0 (pitch, a mount error, a gentle slope). Falls back to the height
    rule when there are under 3 candidate points or the best plane is tilted more than ``_RANSAC_MAX_TILT_DEG``
    (RANSAC then found a wall, not the road). Raises ImportError if open3d is not installed.
    """
    try:
        import open3d as o3d
    except ImportError as exc:  # pragma: no cover - open3d is a project dependency
        raise ImportError("lidar_bev(ground_plane='ransac') needs open3d; use the default height rule") from exc
    z = points[:, 2]
    candidates = points[np.abs(z) < _RANSAC_CANDIDATE_HEIGHT]
    if len(candidates) < 3:
        return z < cfg.ground_height
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(candidates, dtype=np.float64)))
    o3d.utility.random.seed(_RANSAC_SEED)
    plane, _ = cloud.segment_plane(distance_threshold=RANSAC_DISTANCE, ransac_n=3,
                                   num_iterations=_RANSAC_ITERATIONS)
    a, b, c, d = (float(v) for v in np.asarray(plane).reshape(-1))
    norm = math.sqrt(a * a + b * b + c * c)
    if norm == 0.0 or abs(c) / norm < math.cos(math.radians(_RANSAC_MAX_TILT_DEG)):
        return z < cfg.ground_height
    sign = 1.0 if c > 0 else -1.0  # orient the normal up so "height" is positive above the plane
    height = (points.astype(np.float64) @ np.array([a, b, c]) + d) * (sign / norm)
    return height < cfg.ground_height


def _target_disk(out: np.ndarray, target_point: tuple[float, float] | np.ndarray | None, cfg: BEVConfig) -> None:
    """Fill ``out`` (size, size) with 1.0 on the cells within ``cfg.target_radius_px`` of the target's cell.

    Disk = cells (r, c) with (r - r0)^2 + (c - c0)^2 <= R^2, clipped to the grid; nothing when the target is None
    or its cell is outside the grid (a target beyond the BEV is not drawn at the border, which would lie about
    where it is). Only the (2R + 1)^2 window around the centre is touched.
    """
    if target_point is None:
        return
    target = np.asarray(target_point, dtype=np.float64).reshape(-1)
    if target.shape != (2,):
        raise ValueError(f"target_point must be (x, y) in the ego frame, got shape {np.shape(target_point)}")
    row, col, inside = _cells(target[:1], target[1:], cfg)
    if not inside[0]:
        return
    r0, c0, radius = int(row[0]), int(col[0]), int(cfg.target_radius_px)
    if radius < 0:
        raise ValueError(f"BEVConfig.target_radius_px must be >= 0, got {radius}")
    r_lo, r_hi = max(r0 - radius, 0), min(r0 + radius + 1, cfg.size)
    c_lo, c_hi = max(c0 - radius, 0), min(c0 + radius + 1, cfg.size)
    dr, dc = np.ogrid[r_lo - r0: r_hi - r0, c_lo - c0: c_hi - c0]
    window = out[r_lo:r_hi, c_lo:c_hi]
    window[dr * dr + dc * dc <= radius * radius] = 1.0


def lidar_bev(points: np.ndarray, target_point: tuple[float, float] | np.ndarray | None, cfg: BEVConfig,
              ground_plane: GroundPlane = "height") -> np.ndarray:
    """The (3, size, size) float32 LiDAR BEV: ground / obstacle hit histograms and the route target disk.

    ``points``: (N, >= 3) ego-frame x, y, z (extra columns such as intensity are ignored). Channels:

    * 0 ground returns, 1 obstacle returns: per-cell counts clipped to ``cfg.hist_max_per_pixel`` and divided
      by it, so [0, 1] and a few returns already saturate (density beyond that says little about occupancy).
    * 2 the route target: 1.0 on a disk of ``cfg.target_radius_px`` cells (see ``_target_disk``).

    Ground vs obstacle (``ground_plane``): ``"height"`` (default, cheap and deterministic) calls a return ground
    when ``z < cfg.ground_height`` in the ego frame, whose ground is z = 0 by construction of the simulator.
    ``"ransac"`` fits the ground plane with open3d ``segment_plane`` (inlier distance ``RANSAC_DISTANCE``) and
    applies the same threshold to the height above that plane; it adds ~4 ms per 30k points.
    Binning is the module docstring's half-open rule; points outside the grid are dropped.
    """
    pts = np.asarray(points)
    if pts.ndim != 2 or pts.shape[1] < 3:
        raise ValueError(f"points must be (N, >= 3) ego-frame x, y, z, got shape {pts.shape}")
    if ground_plane not in ("height", "ransac"):
        raise ValueError(f"ground_plane must be 'height' or 'ransac', got {ground_plane!r}")
    size = cfg.size
    out = np.zeros((3, size, size), dtype=np.float32)
    if len(pts):
        row, col, inside = _cells(pts[:, 0], pts[:, 1], cfg)
        if ground_plane == "height":
            ground = pts[inside, 2] < cfg.ground_height
        else:
            ground = _ransac_ground(pts[inside, :3], cfg)  # fitted on the in-grid returns only
        flat = np.where(ground, 0, size * size) + row * size + col  # channel 0 ground, 1 obstacle
        counts = np.bincount(flat, minlength=2 * size * size).reshape(2, size, size)
        np.minimum(counts, cfg.hist_max_per_pixel, out=counts)
        np.copyto(out[:2], counts, casting="unsafe")  # small ints: exact in float32
        np.divide(out[:2], np.float32(cfg.hist_max_per_pixel), out=out[:2])
    _target_disk(out[2], target_point, cfg)
    return out


def bev_from_range_image(range_image: np.ndarray, elevations: np.ndarray, azimuths: np.ndarray,
                         mount: Sequence[float] | np.ndarray, target_point: tuple[float, float] | np.ndarray | None,
                         cfg: BEVConfig, ground_plane: GroundPlane = "height") -> np.ndarray:
    """``lidar_bev`` of a stored range image (what the dataset keeps): unproject with the scan's own geometry.

    ``elevations`` / ``azimuths`` / ``mount`` come from the shard's ``LidarConfig`` (``.elevations``,
    ``.azimuths``, ``.mount``); zeros in the image are no-return pixels and produce no point.
    """
    from data_engine.sensors.lidar import range_image_to_points  # lazy: that module imports open3d at load

    points, _, _ = range_image_to_points(range_image, elevations, azimuths, mount)
    return lidar_bev(points, target_point, cfg, ground_plane=ground_plane)


def latent_bev(cfg: BEVConfig) -> np.ndarray:
    """Latent TransFuser's LiDAR replacement: a (2, size, size) float32 coordinate grid.

    As TransFuser 2022's ``latentTF``: channel 0 is the row coordinate, ``linspace(-1, 1)`` from the top row to
    the bottom; channel 1 the column coordinate, ``linspace(-1, 1)`` from left to right. The LiDAR branch then
    only sees where it is, so the fusion transformer has to take the scene from the cameras. The target disk is
    not included; concatenate ``lidar_bev``'s channel 2 when the model uses it.
    """
    axis = np.linspace(-1.0, 1.0, cfg.size, dtype=np.float32)
    out = np.empty((2, cfg.size, cfg.size), dtype=np.float32)
    out[0] = axis[:, None]
    out[1] = axis[None, :]
    return out


def _check_composite_width(total: int, composite_width: int) -> None:
    """``composite`` silently returns a narrower crop when asked for more than exists; refuse that instead."""
    if not 0 < composite_width <= total:
        raise ValueError(f"composite_width must be in [1, {total}] (the concatenated width), got {composite_width}")


def _resize(image: np.ndarray, out_hw: tuple[int, int]) -> np.ndarray:
    """HWC ``image`` resized to ``out_hw`` with INTER_AREA (anti-aliased when shrinking); no-op when equal."""
    out_h, out_w = (int(v) for v in out_hw)
    if out_h < 1 or out_w < 1:
        raise ValueError(f"out_hw must be positive (height, width), got {out_hw}")
    if image.shape[:2] == (out_h, out_w):
        return image
    return cv2.resize(image, (out_w, out_h), interpolation=cv2.INTER_AREA)


def composite_tensor(images: Sequence[np.ndarray], composite_width: int, out_hw: tuple[int, int]) -> np.ndarray:
    """The network's camera input: (3, out_h, out_w) float32 in [0, 1] from (H, W, 3) uint8 left, front, right.

    Concatenates and centre-crops with ``data_engine.sensors.cameras.composite`` (the same crop the data engine
    documents), resizes in uint8 (fewer bytes, and the source is 8-bit anyway) with INTER_AREA when ``out_hw``
    differs, then scales by 1/255. uint8 is required because the /255 is done here, once: TransFuser 2021 fed
    0-255 pixels to ImageNet normalisation; passing already-[0, 1] floats here would be the opposite bug.
    """
    if not images:
        raise ValueError("composite_tensor needs at least one image")
    for image in images:
        if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
            raise TypeError(f"composite_tensor expects (H, W, 3) uint8 images, got {image.dtype} {image.shape}; "
                            "use composite_from_chw for [0, 1] float frames")
    _check_composite_width(sum(image.shape[1] for image in images), composite_width)
    wide = _resize(composite(list(images), composite_width), out_hw)
    out = np.ascontiguousarray(wide.transpose(2, 0, 1), dtype=np.float32)
    np.divide(out, 255.0, out=out)
    return out


def signal_view(front: np.ndarray, rows: tuple[float, float], out_hw: tuple[int, int]) -> np.ndarray:
    """The signal view strip: rows ``rows`` (fractions of the height, top to bottom) of the front camera
    image (H, W, 3) uint8, resized to ``out_hw`` (INTER_AREA, as the composite); uint8 (out_h, out_w, 3).

    Signal heads stand 4-5.5 m high, 2-3 m above the camera: from 10 m to 40 m ahead they are in the top
    40 % of the front image, where the composite's 2.5x down-scaling leaves a lamp one pixel tall.
    """
    height = front.shape[0]
    top, bottom = round(rows[0] * height), round(rows[1] * height)
    if not 0 <= top < bottom <= height:
        raise ValueError(f"signal view rows {rows} select no rows of a {height}-row image")
    return _resize(np.ascontiguousarray(front[top:bottom]), out_hw)


def network_image(images: Sequence[np.ndarray], composite_width: int, cfg) -> np.ndarray:
    """The image input a ``ModelConfig`` expects: (3, cfg.input_height, cfg.image_width) float32 in [0, 1].

    The composite (``composite_tensor``) and, when ``cfg.signal_view_height`` > 0, the ``signal_view`` of the
    middle (front) camera stacked below it. Training cache and online prediction both call this.
    """
    wide = composite_tensor(images, composite_width, (cfg.image_height, cfg.image_width))
    if not cfg.signal_view_height:
        return wide
    strip = signal_view(images[len(images) // 2], tuple(cfg.signal_view_rows),
                        (cfg.signal_view_height, cfg.image_width))
    strip_chw = np.ascontiguousarray(strip.transpose(2, 0, 1), dtype=np.float32)
    np.divide(strip_chw, 255.0, out=strip_chw)
    return np.concatenate([wide, strip_chw], axis=1)


def composite_from_chw(chw_list: Sequence[np.ndarray | torch.Tensor], composite_width: int,
                       out_hw: tuple[int, int]) -> np.ndarray:
    """``composite_tensor`` for frames that LeRobot decodes as (3, H, W) float in [0, 1] (numpy or CPU torch).

    Stays in float32 throughout (no round trip through uint8); same crop and INTER_AREA resize, no rescaling.
    """
    if not chw_list:
        raise ValueError("composite_from_chw needs at least one frame")
    frames = [np.asarray(frame, dtype=np.float32) for frame in chw_list]
    for frame in frames:
        if frame.ndim != 3 or frame.shape[0] != 3:
            raise ValueError(f"composite_from_chw expects (3, H, W) frames, got {frame.shape}")
    _check_composite_width(sum(frame.shape[2] for frame in frames), composite_width)
    wide = _resize(composite([frame.transpose(1, 2, 0) for frame in frames], composite_width), out_hw)
    return np.ascontiguousarray(wide.transpose(2, 0, 1))


def normalize_image[ArrayT: (np.ndarray, torch.Tensor)](x: ArrayT) -> ArrayT:
    """ImageNet normalisation ``(x - mean) / std`` over the channel axis -3 of a (..., 3, H, W) [0, 1] image.

    Works on numpy arrays and torch tensors (any device, dtype kept). Integer input is rejected: it is almost
    surely 0-255 pixels, the TransFuser 2021 bug (normalising unscaled pixels); scale to [0, 1] first.
    """
    if x.ndim < 3 or x.shape[-3] != 3:
        raise ValueError(f"normalize_image expects (..., 3, H, W), got shape {tuple(x.shape)}")
    if isinstance(x, torch.Tensor):
        if not x.is_floating_point():
            raise TypeError(f"normalize_image expects float input in [0, 1], got {x.dtype}")
        mean = torch.tensor(IMAGENET_MEAN, dtype=x.dtype, device=x.device).view(3, 1, 1)
        std = torch.tensor(IMAGENET_STD, dtype=x.dtype, device=x.device).view(3, 1, 1)
        return (x - mean) / std
    if not np.issubdtype(x.dtype, np.floating):
        raise TypeError(f"normalize_image expects float input in [0, 1], got {x.dtype}")
    mean_np = np.asarray(IMAGENET_MEAN, dtype=x.dtype).reshape(3, 1, 1)
    std_np = np.asarray(IMAGENET_STD, dtype=x.dtype).reshape(3, 1, 1)
    return (x - mean_np) / std_np


__all__ = ["IMAGENET_MEAN", "IMAGENET_STD", "RANSAC_DISTANCE", "bev_from_range_image", "composite_from_chw",
           "composite_tensor", "latent_bev", "lidar_bev", "network_image", "normalize_image", "signal_view"]
