"""Geometric (ContFuse-style) fusion: exchange features between the camera and the BEV grid by projection.

This is the ``geometric`` variant's replacement for the attention block. Instead of learning which
tokens relate, every BEV cell reads the image features at the pixels its ground patch projects to,
and every image cell reads the BEV features at the ground point its pixels look at. TransFuser 2022
had such a baseline; this one differs where that code was wrong or data dependent:

* The correspondences are computed once, from the camera rig and the BEV contract, under a flat
  ground assumption (z = 0 in the ego frame), and stored as buffers. TransFuser 2022 computed them
  per sample from the LiDAR points inside the data loader.
* Every sample point carries a validity mask. A point behind the camera, outside its field of view,
  below the bottom image row or (inverse direction) a pixel at or above the horizon or whose ground
  point falls outside the BEV contributes nothing. TransFuser 2022 padded missing slots with index 0,
  so empty cells silently summed copies of token 0.
* A cell with no valid point at all gets an exact zero update (the MLP output is masked too).

Camera model (``data_engine.sensors.cameras.CameraConfig``, the rig that rendered the data): three
pinhole cameras at the same mount (x = 1.3 m forward, z = 2.3 m up) with CARLA yaws -60 / 0 / +60 deg
(+ to the right, so ``cam_left`` looks at +60 deg counter-clockwise), each ``width`` x ``height`` pixels
with a 60 deg horizontal field of view. The composite concatenates left | front | right (960 px) and
keeps the centre ``composite_width`` (704) columns, about 133 deg. Pixel coordinates are handled
normalised to the composite, ``u, v in [0, 1)``, so a network input resized to any resolution (the
``cpu`` preset's 64x352) uses the same correspondences.

Sample points: each cell of the target grid contributes ``K = 5`` points, its centre and the four
diagonal points at a quarter of the cell size from it; their features are gathered from the source
token grid (integer token indices, one ``index_select``), zeroed where invalid and summed.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import Tensor, nn

from data_engine.sensors.cameras import CameraConfig, carla_yaw_to_ccw
from perception.config import BEVConfig
from perception.models.transformer import grid_to_tokens, tokens_to_grid

# Centre and four diagonal offsets, in units of the cell size.
SAMPLE_OFFSETS: tuple[tuple[float, float], ...] = ((0.0, 0.0), (-0.25, -0.25), (-0.25, 0.25), (0.25, -0.25),
                                                   (0.25, 0.25))


def _camera_layout(camera: CameraConfig) -> tuple[np.ndarray, float, float, float, float]:
    """Counter-clockwise yaws (rad) of the cameras in composite order, fx, cx, cy and the crop start (px)."""
    yaws_ccw = carla_yaw_to_ccw(np.asarray(camera.yaws_deg, dtype=np.float64))
    fx = (camera.width / 2.0) / math.tan(math.radians(camera.hfov_deg) / 2.0)
    crop_start = (len(camera.yaws_deg) * camera.width - camera.composite_width) // 2
    return yaws_ccw, fx, camera.width / 2.0, camera.height / 2.0, float(crop_start)


def project_ground_points(x: np.ndarray, y: np.ndarray, camera: CameraConfig | None = None
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Project ego-frame ground points ``(x fwd, y left, z = 0)`` into the composite.

    Returns normalised composite coordinates ``u, v`` (0 = left / top edge, 1 = right / bottom edge) and
    a validity mask: the point is in front of a camera (depth > ``near``), inside that camera's field of
    view, inside the composite's crop and inside the image rows. Each point is assigned to the camera
    whose optical axis is closest in azimuth (the three fields of view tile without overlap).
    """
    camera = camera or CameraConfig()
    yaws, fx, cx, cy, crop_start = _camera_layout(camera)
    mx, my, mz = camera.mount
    dx, dy = np.asarray(x, dtype=np.float64) - mx, np.asarray(y, dtype=np.float64) - my
    azimuth = np.arctan2(dy, dx)
    rel = np.angle(np.exp(1j * (azimuth[..., None] - yaws)))  # (..., n_cameras), wrapped to (-pi, pi]
    k = np.argmin(np.abs(rel), axis=-1)
    alpha = np.take_along_axis(rel, k[..., None], axis=-1)[..., 0]
    depth = np.hypot(dx, dy) * np.cos(alpha)  # along the chosen camera's optical axis
    safe_depth = np.where(depth > 0, depth, 1.0)
    u_cam = cx - fx * np.tan(alpha)  # + alpha is to the left -> smaller column
    v_cam = cy + fx * mz / safe_depth  # square pixels: fy = fx; ground is mz below the camera
    u = (k * camera.width + u_cam - crop_start) / camera.composite_width
    v = v_cam / camera.height
    valid = ((depth > camera.near) & (np.abs(alpha) <= math.radians(camera.hfov_deg) / 2.0)
             & (u >= 0.0) & (u < 1.0) & (v >= 0.0) & (v < 1.0))
    return u, v, valid


def backproject_composite_pixels(u: np.ndarray, v: np.ndarray, camera: CameraConfig | None = None
                                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Intersect the rays of normalised composite pixels ``(u, v)`` with the ground plane.

    Inverse of :func:`project_ground_points` for valid points. Returns ego-frame ``x, y`` and a mask
    that is False for pixels outside the composite and for rays at or above the horizon.
    """
    camera = camera or CameraConfig()
    yaws, fx, cx, cy, crop_start = _camera_layout(camera)
    mx, my, mz = camera.mount
    u, v = np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64)
    wide = u * camera.composite_width + crop_start
    k = np.clip(np.floor(wide / camera.width).astype(np.int64), 0, len(yaws) - 1)
    alpha = np.arctan((cx - (wide - k * camera.width)) / fx)
    below = v * camera.height - cy
    depth = fx * mz / np.where(below > 0, below, 1.0)
    lateral = depth * np.tan(alpha)
    yaw = yaws[k]
    x = mx + depth * np.cos(yaw) - lateral * np.sin(yaw)
    y = my + depth * np.sin(yaw) + lateral * np.cos(yaw)
    valid = (below > 0) & (u >= 0.0) & (u < 1.0) & (v >= 0.0) & (v < 1.0)
    return x, y, valid


def _cell_samples(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """Normalised ``(row, col)`` positions in [0, 1] of the K sample points of each cell: (rows * cols, K)."""
    r, c = np.meshgrid(np.arange(rows, dtype=np.float64), np.arange(cols, dtype=np.float64), indexing="ij")
    off = np.asarray(SAMPLE_OFFSETS)
    rn = (r.reshape(-1, 1) + 0.5 + off[None, :, 0]) / rows
    cn = (c.reshape(-1, 1) + 0.5 + off[None, :, 1]) / cols
    return rn, cn


def bev_to_image_correspondences(bev: BEVConfig, lidar_anchors: tuple[int, int], img_anchors: tuple[int, int],
                                 camera: CameraConfig | None = None) -> tuple[Tensor, Tensor]:
    """For every cell of the pooled BEV grid, the image tokens its ground samples project to.

    Returns ``index`` (N_lidar, K) int64 into the row-major image token grid (0 where invalid) and
    ``mask`` (N_lidar, K) bool. BEV contract (``BEVConfig``): row 0 is x = extent, column 0 is
    y = +extent / 2.
    """
    rn, cn = _cell_samples(*lidar_anchors)
    x = bev.extent * (1.0 - rn)
    y = bev.extent * (0.5 - cn)
    u, v, valid = project_ground_points(x, y, camera)
    h, w = img_anchors
    row = np.clip(np.floor(v * h), 0, h - 1).astype(np.int64)
    col = np.clip(np.floor(u * w), 0, w - 1).astype(np.int64)
    index = np.where(valid, row * w + col, 0)
    return torch.from_numpy(index), torch.from_numpy(valid)


def image_to_bev_correspondences(bev: BEVConfig, lidar_anchors: tuple[int, int], img_anchors: tuple[int, int],
                                 camera: CameraConfig | None = None) -> tuple[Tensor, Tensor]:
    """For every cell of the pooled image grid, the BEV tokens its pixels' ground points fall in.

    Returns ``index`` (N_img, K) int64 into the row-major BEV token grid (0 where invalid) and ``mask``.
    """
    vn, un = _cell_samples(*img_anchors)
    x, y, valid = backproject_composite_pixels(un, vn, camera)
    h, w = lidar_anchors
    safe_x, safe_y = np.where(valid, x, 0.0), np.where(valid, y, 0.0)
    row = np.floor((bev.extent - safe_x) / bev.extent * h)
    col = np.floor((bev.extent / 2.0 - safe_y) / bev.extent * w)
    valid = valid & (row >= 0) & (row < h) & (col >= 0) & (col < w)
    index = np.where(valid, row * w + col, 0).astype(np.int64)
    return torch.from_numpy(index), torch.from_numpy(valid)


def gather_masked_sum(source: Tensor, index: Tensor, mask: Tensor) -> Tensor:
    """``source`` (B, N_src, C) gathered at ``index`` (N_dst, K), invalid samples zeroed, summed over K."""
    batch, _, channels = source.shape
    n_dst, k = index.shape
    gathered = source.index_select(1, index.reshape(-1)).view(batch, n_dst, k, channels)
    return (gathered * mask.to(source.dtype)[None, :, :, None]).sum(dim=2)


class GeometricFusion(nn.Module):
    """Drop-in replacement of :class:`~perception.models.transformer.GPT` for one stage (both directions).

    ``forward(image_grid, lidar_grid)`` takes the pooled grids ``(B, C, *img_anchors)`` and
    ``(B, C, *lidar_anchors)`` and returns updates of the same shapes: the LiDAR update gathers image
    tokens through :func:`bev_to_image_correspondences`, the image update gathers LiDAR tokens through
    :func:`image_to_bev_correspondences`; each masked sum goes through an MLP
    (``Linear(C, C) -> ReLU -> Linear(C, C)``, no output ReLU so the additive update can be negative).
    """

    def __init__(self, n_embd: int, bev: BEVConfig, img_anchors: tuple[int, int], lidar_anchors: tuple[int, int],
                 camera: CameraConfig | None = None) -> None:
        super().__init__()
        self.img_anchors = tuple(img_anchors)
        self.lidar_anchors = tuple(lidar_anchors)
        l_index, l_mask = bev_to_image_correspondences(bev, self.lidar_anchors, self.img_anchors, camera)
        i_index, i_mask = image_to_bev_correspondences(bev, self.lidar_anchors, self.img_anchors, camera)
        # Derived from the config, so not saved in checkpoints (persistent=False): a checkpoint stays loadable
        # if the geometry code is corrected.
        self.register_buffer("lidar_index", l_index, persistent=False)
        self.register_buffer("lidar_mask", l_mask, persistent=False)
        self.register_buffer("lidar_any", l_mask.any(dim=1), persistent=False)
        self.register_buffer("image_index", i_index, persistent=False)
        self.register_buffer("image_mask", i_mask, persistent=False)
        self.register_buffer("image_any", i_mask.any(dim=1), persistent=False)
        self.image_to_lidar_mlp = nn.Sequential(nn.Linear(n_embd, n_embd), nn.ReLU(inplace=True),
                                                nn.Linear(n_embd, n_embd))
        self.lidar_to_image_mlp = nn.Sequential(nn.Linear(n_embd, n_embd), nn.ReLU(inplace=True),
                                                nn.Linear(n_embd, n_embd))

    def forward(self, image: Tensor, lidar: Tensor) -> tuple[Tensor, Tensor]:
        if tuple(image.shape[2:]) != self.img_anchors or tuple(lidar.shape[2:]) != self.lidar_anchors:
            raise ValueError(f"GeometricFusion expects grids {self.img_anchors} and {self.lidar_anchors}, got "
                             f"{tuple(image.shape[2:])} and {tuple(lidar.shape[2:])}")
        img_tokens, lidar_tokens = grid_to_tokens(image), grid_to_tokens(lidar)
        to_lidar = self.image_to_lidar_mlp(gather_masked_sum(img_tokens, self.lidar_index, self.lidar_mask))
        to_image = self.lidar_to_image_mlp(gather_masked_sum(lidar_tokens, self.image_index, self.image_mask))
        to_lidar = to_lidar * self.lidar_any.to(to_lidar.dtype)[None, :, None]
        to_image = to_image * self.image_any.to(to_image.dtype)[None, :, None]
        return tokens_to_grid(to_image, *self.img_anchors), tokens_to_grid(to_lidar, *self.lidar_anchors)
