"""LiDAR ray-casting speed: our open3d/Embree ``Lidar.scan`` next to ``pybullet.rayTestBatch``, in one run.

What it measures: rays per second (and ms per scan) on a synthetic town-like scene, a large ground
plane, ~300 building boxes on a street grid and ~60 vehicle boxes around the sensor.

* Ours: the whole ``Lidar.scan`` call (static + per-scan dynamic scene, nearer hit, quantisation,
  points), the dynamic vehicles nudged every scan as in a real run. Median over ``--scans``.
* open3d cast only: ``RaycastingScene.cast_rays`` on one scene holding all the same geometry
  (ground, buildings and vehicles), the raw ray rate that ``Lidar.scan`` builds on.
* pybullet: ``rayTestBatch`` over the SAME rays (``Lidar.rays_world``, each to ``max_range``) against
  the same boxes as ``GEOM_BOX`` bodies in a DIRECT client and the ground as a ``GEOM_PLANE``. Only the
  ``rayTestBatch`` calls are timed (moving the vehicle bodies is not), which favours pybullet. A batch
  of exactly 16,384 rays returns nothing, so the rays go in chunks of at most 16,383.

Why: this is the measurement behind casting the LiDAR with open3d rather than the pybullet scene the
cameras use. ``agreement`` is the share of rays on which both casters agree (hit/miss equal and range
within 1 cm), to show that both really saw the same geometry.

    .venv/bin/python benchmarks/lidar_speed.py
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import open3d as o3d
import pybullet
from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.sensors.lidar import Lidar, LidarConfig
from data_engine.sensors.semantics import SemanticLabel
from data_engine.sensors.shapes import BoxSet, TriangleMesh

HERE = Path(__file__).resolve().parent
PYBULLET_MAX_BATCH = 16_383  # 16,384 rays in one rayTestBatch come back empty
BLOCK = 36.0  # building pitch: 24 m blocks + 12 m streets
STREET = 12.0


def town(rng: np.random.Generator, blocks: tuple[int, int] = (18, 17)) -> tuple[TriangleMesh, BoxSet]:
    """A ground square plus one building per block of a ``blocks`` grid centred on the origin.

    The streets run along x = (i + 0.5) * BLOCK and y = (j + 0.5) * BLOCK, so the origin's nearest
    intersection is at (BLOCK / 2, BLOCK / 2).
    """
    half = 1000.0
    ground = TriangleMesh(np.array([[-half, -half, 0.0], [half, -half, 0.0], [half, half, 0.0], [-half, half, 0.0]]),
                          np.array([[0, 1, 2], [0, 2, 3]]), int(SemanticLabel.ROAD), "asphalt")
    ix, iy = np.meshgrid(np.arange(blocks[0]) - blocks[0] // 2, np.arange(blocks[1]) - blocks[1] // 2, indexing="ij")
    n = ix.size
    footprint = BLOCK - STREET
    length = rng.uniform(0.6, 1.0, n) * footprint
    width = rng.uniform(0.6, 1.0, n) * footprint
    height = rng.uniform(6.0, 40.0, n)
    centers = np.stack([ix.ravel() * BLOCK, iy.ravel() * BLOCK, height / 2.0], axis=1)
    half_extents = np.stack([length, width, height], axis=1) / 2.0
    buildings = BoxSet(centers, half_extents, rng.uniform(-0.1, 0.1, n),
                       np.full(n, int(SemanticLabel.BUILDING)), ["concrete"] * n)
    return ground, buildings


def vehicles(rng: np.random.Generator, sensor_xy: tuple[float, float], count: int) -> BoxSet:
    """``count`` 4.6 x 1.9 x 1.5 cars on the two streets through the sensor's intersection, within ~45 m."""
    sx, sy = sensor_xy
    along_x = rng.random(count) < 0.5
    offset = rng.uniform(4.0, 45.0, count) * rng.choice([-1.0, 1.0], count)
    lane = rng.choice([-1.5, 1.5], count)
    x = np.where(along_x, sx + offset, sx + lane)
    y = np.where(along_x, sy + lane, sy + offset)
    yaw = np.where(along_x, 0.0, math.pi / 2) + rng.normal(0.0, 0.05, count)
    centers = np.stack([x, y, np.full(count, 0.75)], axis=1)
    half_extents = np.tile([2.3, 0.95, 0.75], (count, 1))
    return BoxSet(centers, half_extents, yaw, np.full(count, int(SemanticLabel.VEHICLE)), ["paint"] * count)


class PybulletScene:
    """The same boxes as static GEOM_BOX bodies and the ground as a GEOM_PLANE, in a DIRECT client."""

    def __init__(self, static_boxes: BoxSet, dynamic_boxes: BoxSet) -> None:
        self.client = pybullet.connect(pybullet.DIRECT)
        plane = pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=self.client)
        pybullet.createMultiBody(0.0, plane, -1, [0.0, 0.0, 0.0], physicsClientId=self.client)
        self._add(static_boxes)
        self.dynamic_ids = self._add(dynamic_boxes)

    def _add(self, boxes: BoxSet) -> list[int]:
        ids = []
        for center, half, yaw in zip(boxes.centers, boxes.half_extents, boxes.yaw, strict=True):
            shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half.tolist(),
                                                  physicsClientId=self.client)
            ids.append(pybullet.createMultiBody(0.0, shape, -1, center.tolist(),
                                                pybullet.getQuaternionFromEuler([0.0, 0.0, float(yaw)]),
                                                physicsClientId=self.client))
        return ids

    def move_dynamic(self, boxes: BoxSet) -> None:
        for body, center, yaw in zip(self.dynamic_ids, boxes.centers, boxes.yaw, strict=True):
            pybullet.resetBasePositionAndOrientation(body, center.tolist(),
                                                     pybullet.getQuaternionFromEuler([0.0, 0.0, float(yaw)]),
                                                     physicsClientId=self.client)

    def cast(self, origins: np.ndarray, ends: np.ndarray, threads: int) -> tuple[np.ndarray, float]:
        """(hit fraction per ray, 1 = miss; seconds spent inside rayTestBatch)."""
        fractions = np.ones(len(origins))
        elapsed = 0.0
        for start in range(0, len(origins), PYBULLET_MAX_BATCH):
            stop = min(start + PYBULLET_MAX_BATCH, len(origins))
            t0 = time.perf_counter()
            hits = pybullet.rayTestBatch(origins[start:stop], ends[start:stop], numThreads=threads,
                                         physicsClientId=self.client)
            elapsed += time.perf_counter() - t0
            if len(hits) != stop - start:
                raise RuntimeError(f"rayTestBatch returned {len(hits)} results for {stop - start} rays")
            fractions[start:stop] = [h[2] if h[0] >= 0 else 1.0 for h in hits]
        return fractions, elapsed

    def close(self) -> None:
        pybullet.disconnect(physicsClientId=self.client)


def nudge(boxes: BoxSet, rng: np.random.Generator) -> BoxSet:
    """The vehicles a few cm further on, as between two frames."""
    step = rng.normal(0.0, 0.05, (len(boxes), 2))
    centers = boxes.centers.copy()
    centers[:, :2] += step
    return BoxSet(centers, boxes.half_extents, boxes.yaw, boxes.labels, boxes.materials)


def measure(channels: int, azimuth_steps: int, args: argparse.Namespace) -> dict:
    rng = np.random.default_rng(args.seed)
    ground, buildings = town(rng)
    ego = (BLOCK / 2 - 1.3, BLOCK / 2 + 1.5, 0.0)  # in the right lane, sensor near the intersection centre
    config = LidarConfig(channels=channels, azimuth_steps=azimuth_steps, threads=args.threads)
    t0 = time.perf_counter()
    lidar = Lidar(config, [ground], buildings)
    build_s = time.perf_counter() - t0
    sensor = lidar.sensor_position(ego)
    cars = vehicles(rng, (float(sensor[0]), float(sensor[1])), args.vehicles)

    scans = max(1, round(args.scans * 32 * 1024 / lidar.rays_per_scan))
    lidar.scan(ego, cars)  # warm up
    ours_s, frame = [], cars
    for _ in range(scans):
        frame = nudge(frame, rng)
        t0 = time.perf_counter()
        scan = lidar.scan(ego, frame)
        ours_s.append(time.perf_counter() - t0)

    raw = o3d.t.geometry.RaycastingScene(nthreads=args.threads)
    for vertices, triangles in ((ground.vertices, ground.triangles), buildings.triangles(), frame.triangles()):
        raw.add_triangles(o3d.core.Tensor(vertices.astype(np.float32)), o3d.core.Tensor(triangles.astype(np.uint32)))
    ray_tensor = o3d.core.Tensor(np.concatenate(lidar.rays_world(ego), axis=1))
    raw.cast_rays(ray_tensor, nthreads=args.threads)  # the first cast builds the BVH
    raw_s = []
    for _ in range(scans):
        t0 = time.perf_counter()
        raw.cast_rays(ray_tensor, nthreads=args.threads)
        raw_s.append(time.perf_counter() - t0)

    bullet = PybulletScene(buildings, frame)
    origins, directions = lidar.rays_world(ego)
    ends = origins + directions * np.float32(config.max_range)
    bullet_s = []
    try:
        fractions, _ = bullet.cast(origins, ends, args.threads)  # warm up, on the frame of the last scan
        for _ in range(max(1, scans // 4)):
            bullet.move_dynamic(frame)
            _, elapsed = bullet.cast(origins, ends, args.threads)
            bullet_s.append(elapsed)
    finally:
        bullet.close()

    theirs = np.where(fractions < 1.0, fractions * config.max_range, 0.0).reshape(config.shape)
    theirs[theirs < config.min_range] = 0.0
    ours = scan.range_image.astype(np.float64)
    agree = ((ours > 0) == (theirs > 0)) & (np.abs(ours - theirs) < 0.01)
    ours_ms, bullet_ms = 1e3 * statistics.median(ours_s), 1e3 * statistics.median(bullet_s)
    raw_ms = 1e3 * statistics.median(raw_s)
    rays = lidar.rays_per_scan
    return {
        "channels": channels, "azimuth_steps": azimuth_steps, "rays_per_scan": rays, "threads": args.threads,
        "static_boxes": len(buildings), "dynamic_boxes": len(frame), "static_build_ms": round(1e3 * build_s, 2),
        "scans_ours": scans, "scans_pybullet": len(bullet_s),
        "ours_ms_per_scan": round(ours_ms, 3), "ours_rays_per_s": round(rays / ours_ms * 1e3),
        "open3d_cast_only_ms_per_scan": round(raw_ms, 3), "open3d_cast_only_rays_per_s": round(rays / raw_ms * 1e3),
        "pybullet_ms_per_scan": round(bullet_ms, 3), "pybullet_rays_per_s": round(rays / bullet_ms * 1e3),
        "ratio": round(bullet_ms / ours_ms, 2), "returns": int((scan.range_image > 0).sum()),
        "agreement": round(float(agree.mean()), 5),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["32x1024", "64x2048"], help="CHANNELSxAZIMUTH_STEPS")
    parser.add_argument("--scans", type=int, default=40, help="scans of ours at 32x1024 (scaled down for larger)")
    parser.add_argument("--vehicles", type=int, default=60)
    parser.add_argument("--threads", type=int, default=1, help="threads for both casters (0 = automatic)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=HERE / "results" / "lidar_speed.json")
    args = parser.parse_args(argv)

    results = []
    for size in args.sizes:
        channels, steps = (int(v) for v in size.lower().split("x"))
        results.append(measure(channels, steps, args))
        print(f"{size}: done", flush=True)

    header = (f"{'scan':<10} {'rays':>7} {'ours ms':>8} {'ours rays/s':>12} {'cast-only rays/s':>17} "
              f"{'pybullet ms':>12} {'pybullet rays/s':>16} {'ratio':>7} {'agreement':>10}")
    print(f"\nthreads={args.threads}, {results[0]['static_boxes']} buildings + ground, "
          f"{results[0]['dynamic_boxes']} vehicles; ratio = pybullet ms / ours ms\n{header}")
    for r in results:
        print(f"{r['channels']}x{r['azimuth_steps']:<7} {r['rays_per_scan']:>7} {r['ours_ms_per_scan']:>8.2f} "
              f"{r['ours_rays_per_s']:>12,} {r['open3d_cast_only_rays_per_s']:>17,} {r['pybullet_ms_per_scan']:>12.2f} "
              f"{r['pybullet_rays_per_s']:>16,} {r['ratio']:>6.1f}x {100 * r['agreement']:>9.2f}%")

    write_result(args.out, {"open3d_version": o3d.__version__, "pybullet_api_version": pybullet.getAPIVersion(),
                            "results": results},
                 benchmark="lidar_speed",
                 reference="pybullet.rayTestBatch over the same rays against the same boxes + ground plane, same "
                           "run, same threads (only the rayTestBatch calls timed); ratio = pybullet ms / ours ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
