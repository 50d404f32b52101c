"""A spinning LiDAR ray-cast against the scene geometry with open3d's Embree ``RaycastingScene``.

Why open3d and not pybullet for the rays: open3d's Embree-backed ``RaycastingScene.cast_rays`` casts
about 10x the rays per second of ``pybullet.rayTestBatch`` over the same rays and geometry, with
identical hits, single-threaded. The figures come from ``benchmarks/sensor_speed.py`` (town03, 60
vehicles, whole ``Lidar.scan`` calls) and ``benchmarks/lidar_speed.py`` (synthetic grid, 32 x 1024
and 64 x 2048); their JSON is in ``benchmarks/results/`` and the table in BENCHMARKS.md.
The pybullet scene is still what the cameras render (another module); the LiDAR only shares the
geometry containers of ``data_engine.sensors.shapes``.

open3d API details this module relies on: vertices must be float32 and triangle indices *uint32*
(int32 raises); rays are float32 ``[ox, oy, oz, dx, dy, dz]`` and ``t_hit`` is in units of the
direction's length (unit directions here, so metres); a miss is ``t_hit = inf`` with geometry and
primitive ids ``INVALID_ID`` (2**32 - 1); geometry ids are handed out 0, 1, 2, ... per scene and
primitive ids index the triangles of that geometry; the BVH is built lazily on the first cast.

Frames and conventions
----------------------
* World frame: x, y on the ground plane, z up, metres; the ego pose is (x, y, yaw) of the ego
  reference point, which lies on the ground (z = 0).
* Ego frame: x forward, y left, z up, origin at the ego reference point. The sensor sits at
  ``LidarConfig.mount`` in this frame with its axes aligned to the ego's (no tilt).
* Range image: ``(channels, azimuth_steps)``. Row 0 is the top beam (``fov_up``), the last row the
  bottom beam (``fov_down``). Column 0 looks straight ahead (azimuth 0) and azimuth increases
  counter-clockwise seen from above, i.e. toward +y (left): column ``azimuth_steps // 4`` looks left.
  Azimuths are wrapped to (-pi, pi]. A pixel of 0 means no return.
* Ranges are quantised to ``range_resolution`` (a real sensor's mm resolution). That is what makes
  range image -> points -> range image bit-exact: float32 point coordinates lose far less than half
  a resolution step, so re-quantising recovers the same integer step and hence the same float32.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import open3d as o3d  # Embree rays, ~10x pybullet.rayTestBatch (see the module docstring)

from data_engine.config_io import DictConfig
from data_engine.sensors.shapes import BoxSet, TriangleMesh

_INVALID_ID = int(o3d.t.geometry.RaycastingScene.INVALID_ID)  # 2**32 - 1 (uint32) for a miss

# float32 point coordinates near magnitude R carry <= ~2e-7 R of rounding error per coordinate; keeping
# range_resolution / 2 well above that (>= 5e-7 R) is what guarantees the bit-exact round trip.
_MIN_RELATIVE_RESOLUTION = 1e-6


@dataclass(frozen=True)
class LidarConfig(DictConfig):
    """Intrinsics, mount and noise of the spinning LiDAR (defaults: a 32-beam automotive sensor)."""

    channels: int = 32
    azimuth_steps: int = 1024
    fov_up_deg: float = 10.0
    fov_down_deg: float = -30.0
    max_range: float = 50.0  # m; farther hits are no return
    min_range: float = 0.5  # m; nearer hits (blind zone) are no return
    mount: tuple[float, float, float] = (1.3, 0.0, 2.5)  # ego frame: x forward, y left, z up, metres
    range_resolution: float = 0.001  # m; ranges are quantised to this
    noise_std: float = 0.0  # m, Gaussian noise on the range of each return
    dropout: float = 0.0  # probability that a return is dropped
    threads: int = 1  # Embree threads for building and casting; 0 = all cores

    def __post_init__(self) -> None:
        for name in ("channels", "azimuth_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"LidarConfig.{name} must be >= 1, got {getattr(self, name)}")
        if not -90.0 <= self.fov_down_deg < self.fov_up_deg <= 90.0:
            raise ValueError(f"LidarConfig.fov_up_deg must be > fov_down_deg (both within [-90, 90]), got "
                             f"fov_up_deg={self.fov_up_deg}, fov_down_deg={self.fov_down_deg}")
        if not 0.0 < self.min_range < self.max_range:
            raise ValueError(f"LidarConfig.min_range must satisfy 0 < min_range < max_range, got "
                             f"min_range={self.min_range}, max_range={self.max_range}")
        if len(self.mount) != 3:
            raise ValueError(f"LidarConfig.mount must be (x, y, z), got {self.mount}")
        object.__setattr__(self, "mount", tuple(float(v) for v in self.mount))
        if not self.range_resolution > 0.0:
            raise ValueError(f"LidarConfig.range_resolution must be > 0, got {self.range_resolution}")
        reach = self.max_range + math.hypot(*self.mount)
        if self.range_resolution < _MIN_RELATIVE_RESOLUTION * reach:
            raise ValueError(f"LidarConfig.range_resolution must be >= {_MIN_RELATIVE_RESOLUTION:g} * "
                             f"(max_range + |mount|) = {_MIN_RELATIVE_RESOLUTION * reach:.3g} m for float32 points "
                             f"to round-trip exactly, got {self.range_resolution}")
        if not self.noise_std >= 0.0:
            raise ValueError(f"LidarConfig.noise_std must be >= 0, got {self.noise_std}")
        if not 0.0 <= self.dropout < 1.0:
            raise ValueError(f"LidarConfig.dropout must be in [0, 1), got {self.dropout}")
        if self.threads < 0:
            raise ValueError(f"LidarConfig.threads must be >= 0 (0 = all cores), got {self.threads}")

    @property
    def elevations(self) -> np.ndarray:
        """(channels,) beam elevations in radians, row 0 = fov_up down to the last row = fov_down (inclusive)."""
        return np.linspace(math.radians(self.fov_up_deg), math.radians(self.fov_down_deg), self.channels)

    @property
    def azimuths(self) -> np.ndarray:
        """(azimuth_steps,) ego-frame azimuths in radians: ``2 pi j / steps`` wrapped to (-pi, pi].

        Column 0 is straight ahead (+x); azimuth grows counter-clockwise, toward +y (left).
        """
        az = 2.0 * np.pi * np.arange(self.azimuth_steps) / self.azimuth_steps
        return np.where(az > np.pi, az - 2.0 * np.pi, az)

    @property
    def shape(self) -> tuple[int, int]:
        return self.channels, self.azimuth_steps


@dataclass(frozen=True)
class LidarScan:
    """One sweep: the range image and the same returns as an ego-frame point cloud."""

    range_image: np.ndarray  # (channels, azimuth_steps) float32 metres; 0 = no return
    labels: np.ndarray  # (channels, azimuth_steps) uint8 SemanticLabel; 0 where no return
    points: np.ndarray  # (N, 3) float32, ego frame (x forward, y left, z up), valid returns in row-major order
    point_labels: np.ndarray  # (N,) uint8
    rows: np.ndarray  # (N,) int64 range-image row of each point
    cols: np.ndarray  # (N,) int64 range-image column of each point


def quantise_range(ranges: np.ndarray | float, range_resolution: float) -> np.ndarray:
    """``round(r / resolution) * resolution`` in float64, then float32: the one quantiser of scans and round trips."""
    r = np.asarray(ranges, dtype=np.float64)
    return (np.round(r / range_resolution) * range_resolution).astype(np.float32)


def _beam_trig(elevations: np.ndarray, azimuths: np.ndarray) -> tuple[np.ndarray, ...]:
    """cos/sin of each row's elevation and each column's azimuth: (cos_el, sin_el, cos_az, sin_az), float64.

    Trigonometry per row and per column (channels + azimuth_steps calls) instead of per point, then gathered.
    """
    el = np.asarray(elevations, dtype=np.float64)
    az = np.asarray(azimuths, dtype=np.float64)
    return np.cos(el), np.sin(el), np.cos(az), np.sin(az)


def range_image_to_points(range_image: np.ndarray, elevations: np.ndarray, azimuths: np.ndarray,
                          mount: Sequence[float] | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ego-frame points of the non-zero pixels, in row-major order: ``(points float32 (N, 3), rows, cols)``.

    Computed in float64 and cast once, so that ``points_to_range_image`` recovers the image bit-exactly.
    """
    image = np.asarray(range_image)
    if image.shape != (len(elevations), len(azimuths)):
        raise ValueError(f"range_image shape {image.shape} != (len(elevations), len(azimuths)) = "
                         f"{(len(elevations), len(azimuths))}")
    rows, cols = np.nonzero(image > 0)
    cos_el, sin_el, cos_az, sin_az = _beam_trig(elevations, azimuths)
    r = image[rows, cols].astype(np.float64)
    r_flat = r * cos_el[rows]  # range projected onto the ground plane
    mx, my, mz = (float(v) for v in mount)
    points = np.empty((len(r), 3), dtype=np.float32)
    points[:, 0] = mx + r_flat * cos_az[cols]
    points[:, 1] = my + r_flat * sin_az[cols]
    points[:, 2] = mz + r * sin_el[rows]
    return points, rows, cols


def points_to_range_image(points: np.ndarray, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int],
                          mount: Sequence[float] | np.ndarray, range_resolution: float) -> np.ndarray:
    """The float32 range image of ego-frame ``points`` at pixels ``(rows, cols)``, quantised like a scan.

    Inverse of ``range_image_to_points`` for images whose ranges are already quantised to
    ``range_resolution`` (every scan's are): the result is then ``np.array_equal`` to the original.
    """
    offsets = np.asarray(points, dtype=np.float64) - np.asarray(mount, dtype=np.float64)[None, :]
    image = np.zeros(shape, dtype=np.float32)
    image[rows, cols] = quantise_range(np.linalg.norm(offsets, axis=-1), range_resolution)
    return image


def _add_to_scene(scene: o3d.t.geometry.RaycastingScene, vertices: np.ndarray, triangles: np.ndarray) -> int:
    """Add one triangle soup; open3d insists on float32 vertices and *uint32* indices (int32 is rejected)."""
    return int(scene.add_triangles(o3d.core.Tensor(np.ascontiguousarray(vertices, dtype=np.float32)),
                                   o3d.core.Tensor(np.ascontiguousarray(triangles, dtype=np.uint32))))


def _cast(scene: o3d.t.geometry.RaycastingScene, rays: o3d.core.Tensor, threads: int) -> tuple[np.ndarray, ...]:
    """``(t_hit float32, geometry_ids uint32, primitive_ids uint32)``; a miss is t_hit = inf, ids = INVALID_ID."""
    hits = scene.cast_rays(rays, nthreads=threads)
    return hits["t_hit"].numpy(), hits["geometry_ids"].numpy(), hits["primitive_ids"].numpy()


class _LabelledScene:
    """A RaycastingScene plus a per-triangle label table addressed by (geometry id, primitive id)."""

    def __init__(self, threads: int) -> None:
        self.scene = o3d.t.geometry.RaycastingScene(nthreads=threads)
        self._offsets: list[int] = []  # geometry id -> first row of that geometry in the label table
        self._labels: list[np.ndarray] = []
        self._count = 0
        self._table: tuple[np.ndarray, np.ndarray] | None = None  # (labels, offsets), concatenated on first cast

    def add(self, vertices: np.ndarray, triangles: np.ndarray, triangle_labels: np.ndarray) -> None:
        if len(triangles) == 0:
            return  # an empty geometry buys nothing and would still take a geometry id
        geometry_id = _add_to_scene(self.scene, vertices, triangles)
        if geometry_id != len(self._offsets):  # ids are handed out 0, 1, 2, ... per scene; the table relies on it
            raise RuntimeError(f"unexpected open3d geometry id {geometry_id}, expected {len(self._offsets)}")
        self._offsets.append(self._count)
        self._labels.append(np.asarray(triangle_labels, dtype=np.uint8))
        self._count += len(triangles)
        self._table = None

    def add_boxes(self, boxes: BoxSet) -> None:
        vertices, triangles = boxes.triangles()
        self.add(vertices, triangles, np.repeat(np.asarray(boxes.labels, dtype=np.uint8), 12))

    def cast(self, rays: o3d.core.Tensor, threads: int) -> tuple[np.ndarray, np.ndarray]:
        """``(t_hit float32, label uint8)`` per ray; label 0 (NONE) for misses."""
        t_hit, geometry_ids, primitive_ids = _cast(self.scene, rays, threads)
        labels = np.zeros(t_hit.shape, dtype=np.uint8)
        hit = geometry_ids != _INVALID_ID
        if self._count and hit.any():
            if self._table is None:
                self._table = np.concatenate(self._labels), np.asarray(self._offsets, dtype=np.int64)
            table, offsets = self._table
            labels[hit] = table[offsets[geometry_ids[hit]] + primitive_ids[hit].astype(np.int64)]
        return t_hit, labels


class Lidar:
    """A spinning LiDAR over fixed static geometry plus per-scan dynamic boxes.

    The static scene (meshes + boxes) is built into one Embree BVH once, because rebuilding it per
    frame would cost more than the rays. Dynamic boxes move every frame, so each scan builds a tiny
    second scene from only the boxes in reach and keeps the nearer hit of the two per ray.
    """

    def __init__(self, config: LidarConfig, static_meshes: list[TriangleMesh], static_boxes: BoxSet) -> None:
        self.config = config
        self.elevations = config.elevations
        self.azimuths = config.azimuths
        self._cos_el, self._sin_el = np.cos(self.elevations), np.sin(self.elevations)
        self._static = _LabelledScene(config.threads)
        for mesh in static_meshes:
            self._static.add(mesh.vertices, mesh.triangles, np.full(len(mesh.triangles), mesh.label, np.uint8))
        self._static.add_boxes(static_boxes)

    @property
    def rays_per_scan(self) -> int:
        return self.config.channels * self.config.azimuth_steps

    def sensor_position(self, ego_pose: tuple[float, float, float]) -> np.ndarray:
        """World-frame sensor origin (float64 (3,)) for an ego pose (x, y, yaw)."""
        x, y, yaw = ego_pose
        mx, my, mz = self.config.mount
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([x + c * mx - s * my, y + s * mx + c * my, mz])

    def _rays(self, ego_pose: tuple[float, float, float]) -> np.ndarray:
        """World-frame rays ``(channels, azimuth_steps, 6)`` float32: origin xyz, unit direction xyz."""
        world_az = self.azimuths + ego_pose[2]  # the sensor axes are the ego's, so yaw just shifts the azimuth
        rays = np.empty((*self.config.shape, 6), dtype=np.float32)
        rays[..., :3] = self.sensor_position(ego_pose)
        rays[..., 3] = self._cos_el[:, None] * np.cos(world_az)[None, :]
        rays[..., 4] = self._cos_el[:, None] * np.sin(world_az)[None, :]
        rays[..., 5] = self._sin_el[:, None]
        return rays

    def rays_world(self, ego_pose: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """World-frame ``(origins, directions)``, float32 ``(rays_per_scan, 3)`` each, row-major over the image."""
        rays = self._rays(ego_pose).reshape(-1, 6)
        return rays[:, :3].copy(), rays[:, 3:].copy()

    def _dynamic_in_reach(self, sensor: np.ndarray, boxes: BoxSet) -> BoxSet:
        """The boxes that any ray could reach: centre within max_range + the box's half diagonal."""
        if len(boxes) == 0:
            return boxes
        centers = np.asarray(boxes.centers, dtype=np.float64)
        reach = self.config.max_range + np.linalg.norm(np.asarray(boxes.half_extents, dtype=np.float64), axis=1)
        keep = np.flatnonzero(np.linalg.norm(centers - sensor[None, :], axis=1) <= reach)
        return BoxSet(centers[keep], np.asarray(boxes.half_extents)[keep], np.asarray(boxes.yaw)[keep],
                      np.asarray(boxes.labels)[keep], [boxes.materials[k] for k in keep] if boxes.materials else [])

    def _dynamic_ray_mask(self, ego_pose: tuple[float, float, float], boxes: BoxSet) -> np.ndarray:
        """``(channels, azimuth_steps)`` bool: the rays that can reach any of ``boxes`` (a conservative superset).

        open3d's per-ray cost barely depends on the scene size, so a 60-box scene would cost about as much
        as the static town if every ray went into it. Each box instead claims a window of the range image:
        the azimuths spanned by its 4 footprint corners (a convex footprint that does not surround the
        sensor in xy lies inside that wedge; one that does claims every column), with a column of margin,
        times the elevations from its bottom to its top over its nearest and farthest horizontal distance.
        Cars seen from a roof-mounted sensor then claim a few rows of a few columns each.
        """
        cfg = self.config
        sensor = self.sensor_position(ego_pose)
        centers = np.asarray(boxes.centers, dtype=np.float64)
        half = np.asarray(boxes.half_extents, dtype=np.float64)
        offsets = centers[:, :2] - sensor[None, :2]
        dist = np.linalg.norm(offsets, axis=1)
        half_diag = np.linalg.norm(half[:, :2], axis=1)
        surrounds = dist <= half_diag  # the sensor is over (or at the corner of) the footprint

        c, s = np.cos(boxes.yaw)[:, None], np.sin(boxes.yaw)[:, None]
        signs = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, 1.0], [-1.0, -1.0]])
        lx, ly = signs[None, :, 0] * half[:, None, 0], signs[None, :, 1] * half[:, None, 1]
        cx = offsets[:, None, 0] + c * lx - s * ly
        cy = offsets[:, None, 1] + s * lx + c * ly
        centre_az = np.arctan2(offsets[:, 1], offsets[:, 0]) - ego_pose[2]  # ego-frame azimuth of the centre
        spread = np.angle(np.exp(1j * (np.arctan2(cy, cx) - np.arctan2(offsets[:, 1], offsets[:, 0])[:, None])))
        step = 2.0 * np.pi / cfg.azimuth_steps
        start = np.floor((centre_az + spread.min(axis=1)) / step).astype(np.int64) - 1
        width = np.ceil((centre_az + spread.max(axis=1)) / step).astype(np.int64) + 1 - start
        columns = (np.arange(cfg.azimuth_steps)[None, :] - start[:, None]) % cfg.azimuth_steps <= width[:, None]
        columns[surrounds] = True

        near = np.maximum(dist - half_diag, 0.0)
        far = dist + half_diag
        top = centers[:, 2] + half[:, 2] - sensor[2]
        bottom = centers[:, 2] - half[:, 2] - sensor[2]
        el_max = np.arctan2(top, np.where(top > 0, near, far)) + 1e-6
        el_min = np.arctan2(bottom, np.where(bottom > 0, far, near)) - 1e-6
        rows = (self.elevations[None, :] >= el_min[:, None]) & (self.elevations[None, :] <= el_max[:, None])
        return (rows.T.astype(np.float32) @ columns.astype(np.float32)) > 0

    def scan(self, ego_pose: tuple[float, float, float], dynamic_boxes: BoxSet,
             rng: np.random.Generator | None = None) -> LidarScan:
        """One full sweep from ``ego_pose`` (world x, y, yaw) against static + ``dynamic_boxes``.

        Noise and dropout draw only from ``rng`` (one full-image draw each, whatever is hit), so equal
        seeds give identical scans; with noise or dropout configured an rng is required.
        """
        cfg = self.config
        if rng is None and (cfg.noise_std > 0.0 or cfg.dropout > 0.0):
            raise ValueError("Lidar.scan: an rng is required when LidarConfig.noise_std or dropout is > 0")
        rays = self._rays(ego_pose)
        t_hit, labels = self._static.cast(o3d.core.Tensor.from_numpy(rays.reshape(-1, 6)), cfg.threads)
        t_hit, labels = t_hit.reshape(cfg.shape), labels.reshape(cfg.shape)
        nearby = self._dynamic_in_reach(self.sensor_position(ego_pose), dynamic_boxes)
        if len(nearby):
            dynamic = _LabelledScene(cfg.threads)
            dynamic.add_boxes(nearby)
            reach = np.flatnonzero(self._dynamic_ray_mask(ego_pose, nearby))
            t_dyn, labels_dyn = dynamic.cast(o3d.core.Tensor.from_numpy(rays.reshape(-1, 6)[reach]), cfg.threads)
            nearer = t_dyn < t_hit.flat[reach]  # the nearer of the two scenes' first hits
            t_hit.flat[reach[nearer]] = t_dyn[nearer]
            labels.flat[reach[nearer]] = labels_dyn[nearer]

        ranges = t_hit.astype(np.float64)  # directions are unit, so t_hit is metres
        if cfg.noise_std > 0.0:
            ranges = ranges + rng.normal(0.0, cfg.noise_std, cfg.shape)
        ranges = quantise_range(np.where(np.isfinite(ranges), ranges, 0.0), cfg.range_resolution)
        valid = (ranges >= cfg.min_range) & (ranges <= cfg.max_range)
        if cfg.dropout > 0.0:
            valid &= rng.random(cfg.shape) >= cfg.dropout
        range_image = np.where(valid, ranges, np.float32(0.0)).astype(np.float32)
        label_image = np.where(valid, labels, 0).astype(np.uint8)
        points, rows, cols = range_image_to_points(range_image, self.elevations, self.azimuths, cfg.mount)
        return LidarScan(range_image, label_image, points, label_image[rows, cols], rows, cols)


__all__ = ["Lidar", "LidarConfig", "LidarScan", "points_to_range_image", "quantise_range",
           "range_image_to_points"]
