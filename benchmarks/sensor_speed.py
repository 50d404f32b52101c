"""Sensor speed on town03 with 60 vehicles: frames/s for cameras only, LiDAR only and both, and
LiDAR rays/s of our ray caster next to a plain ``pybullet.rayTestBatch`` over the same rays.

The pybullet reference loads the same static scene (road / sidewalk / terrain meshes as concave
triangle meshes, props and lamps as boxes) plus the actor boxes as collision shapes in a DIRECT
client and casts exactly the rays of one of our scans (chunks of 16,383: a batch of exactly
16,384 returns nothing). Only the ``rayTestBatch`` calls are timed, which favours pybullet.

    .venv/bin/python benchmarks/sensor_speed.py --frames 100
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pybullet
from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.bench import measure_sensor_speed
from data_engine.sensors.cameras import CameraConfig
from data_engine.sensors.rig import SensorConfig, SensorRig
from data_engine.sensors.scene_geometry import dynamic_boxes
from data_engine.sensors.shapes import BoxSet
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig

PYBULLET_MAX_BATCH = 16383


def pybullet_reference(rig: SensorRig, actors: BoxSet, repeats: int) -> dict:
    client = pybullet.connect(pybullet.DIRECT)
    for mesh in rig.static.meshes:
        shape = pybullet.createCollisionShape(pybullet.GEOM_MESH, vertices=mesh.vertices.astype(float).tolist(),
                                              indices=mesh.triangles.ravel().tolist(),
                                              flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH, physicsClientId=client)
        pybullet.createMultiBody(0.0, shape, -1, physicsClientId=client)
    boxes = BoxSet.concat([rig.static.boxes, rig.static.lamps, actors])
    for center, half, yaw in zip(boxes.centers, boxes.half_extents, boxes.yaw, strict=True):
        shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half.tolist(), physicsClientId=client)
        pybullet.createMultiBody(0.0, shape, -1, center.tolist(), pybullet.getQuaternionFromEuler([0, 0, float(yaw)]),
                                 physicsClientId=client)
    ego = rig.world.ego
    origins, directions = rig.lidar.rays_world((ego.x, ego.y, ego.yaw))
    ends = origins + directions * rig.config.lidar_config.max_range
    best = np.inf
    hits = 0
    for _ in range(repeats):
        elapsed = 0.0
        hits = 0
        for start in range(0, len(origins), PYBULLET_MAX_BATCH):
            stop = min(start + PYBULLET_MAX_BATCH, len(origins))
            t0 = time.perf_counter()
            result = pybullet.rayTestBatch(origins[start:stop], ends[start:stop], numThreads=1,
                                           physicsClientId=client)
            elapsed += time.perf_counter() - t0
            hits += sum(1 for r in result if r[0] >= 0)
        best = min(best, elapsed)
    pybullet.disconnect(client)
    return {"rays": len(origins), "ms_per_scan": round(1000 * best, 2), "rays_per_s": round(len(origins) / best, 1),
            "hits": hits}


def ours_lidar_only(rig: SensorRig, actors: BoxSet, repeats: int) -> dict:
    ego = rig.world.ego
    best = np.inf
    scan = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        scan = rig.lidar.scan((ego.x, ego.y, ego.yaw), actors, rig.rng)
        best = min(best, time.perf_counter() - t0)
    rays = rig.lidar.rays_per_scan
    return {"rays": rays, "ms_per_scan": round(1000 * best, 2), "rays_per_s": round(rays / best, 1),
            "hits": int(np.count_nonzero(scan.range_image))}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--town", default="town03")
    parser.add_argument("--vehicles", type=int, default=60)
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "sensor_speed.json"))
    args = parser.parse_args(argv)
    modes = {}
    # Reference for the cameras: the same TinyRenderer calls with every body drawn (no culling).
    no_culling = SensorConfig(camera=CameraConfig(cull_distance=1e9, frustum_culling=False))
    runs = [("cameras", "cameras", None), ("cameras_no_culling", "cameras", no_culling), ("lidar", "lidar", None),
            ("all", "all", None)]
    for name, sensors, sensor_config in runs:
        modes[name] = measure_sensor_speed(args.town, args.vehicles, args.frames, sensors,
                                           sensor_config=sensor_config)
        print(f"{name:>18}: {modes[name]['frames_per_s']:7.2f} frames/s "
              f"({modes[name]['sensor_ms_per_frame']:.1f} ms sensors per frame)", flush=True)
    config = replace(WorldConfig(town=args.town), traffic=TrafficConfig(num_vehicles=args.vehicles))
    world = World.from_config(config)
    world.reset(0)
    for _ in range(40):
        world.step(EgoControl(0.0, -1.0))
    rig = SensorRig(world, SensorConfig(cameras=False, lidar=True))
    snap = world.snapshot()
    actors = dynamic_boxes(snap.vehicles, snap.pedestrians)
    ours = ours_lidar_only(rig, actors, args.repeats)
    reference = pybullet_reference(rig, actors, max(1, args.repeats // 2))
    ratio = ours["rays_per_s"] / reference["rays_per_s"]
    print(f"LiDAR {ours['rays']} rays: ours {ours['rays_per_s'] / 1e6:.2f} M rays/s ({ours['ms_per_scan']} ms), "
          f"pybullet.rayTestBatch {reference['rays_per_s'] / 1e6:.2f} M rays/s ({reference['ms_per_scan']} ms), "
          f"ratio {ratio:.1f}x; hits ours {ours['hits']} vs pybullet {reference['hits']}")
    write_result(args.out, {"town": args.town, "vehicles": args.vehicles, "frames": args.frames,
                            "repeats": args.repeats, "modes": modes,
                            "camera_culling_speedup": round(modes["cameras"]["frames_per_s"]
                                                            / modes["cameras_no_culling"]["frames_per_s"], 2),
                            "lidar": {"ours": ours, "pybullet_rayTestBatch": reference, "ratio": round(ratio, 2)}},
                 benchmark="sensor_speed",
                 reference="cameras: the same TinyRenderer cameras with every body drawn (no culling); LiDAR: "
                           "pybullet.rayTestBatch over the same rays, scene and actors (only the calls timed); "
                           "both in the same run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
