"""End-to-end data generation speed: recorded frames/s (simulation, expert, sensors, encoding, writing)
with 1 and 2 workers at the default sensor config (3 x 320x160 cameras, 32 x 1024 LiDAR), town03.

Reference in the same run: the sensor rig alone (one world step + one ``SensorRig.read`` per frame),
i.e. the floor that recording adds encoding / writing / process overhead to.

    .venv/bin/python benchmarks/datagen_speed.py --episodes-per-worker 2 --frames 60
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.bench import measure_sensor_speed
from data_engine.dataset.generate import GenerateConfig, generate


def disk_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def run(workers: int, episodes_per_worker: int, frames: int, vehicles: int, scratch: Path) -> dict:
    out = scratch / f"w{workers}"
    if out.exists():
        shutil.rmtree(out)
    config = GenerateConfig(out=str(out), towns=("town03",), episodes=workers * episodes_per_worker,
                            frames_per_episode=frames, vehicles=(vehicles,), workers=workers,
                            episodes_per_shard=episodes_per_worker, seed=1)
    start = time.perf_counter()
    manifest = generate(config)
    elapsed = time.perf_counter() - start
    size = disk_bytes(out)
    return {"workers": workers, "frames": manifest["frames"], "seconds": round(elapsed, 2),
            "frames_per_s": round(manifest["frames"] / elapsed, 2),
            "bytes_per_frame": round(size / max(manifest["frames"], 1)),
            "hours_for_220k_frames": round(220_000 / (manifest["frames"] / elapsed) / 3600, 1)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes-per-worker", type=int, default=2)
    parser.add_argument("--frames", type=int, default=150, help="recorded frames per episode")
    parser.add_argument("--vehicles", type=int, default=40)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "datagen_speed.json"))
    args = parser.parse_args(argv)
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    reference = measure_sensor_speed("town03", args.vehicles, 100, "all")
    print(f"reference (sensors only, 1 process): {reference['frames_per_s']:.1f} frames/s", flush=True)
    results = []
    with tempfile.TemporaryDirectory(prefix="mtarl-datagen-") as tmp:
        for workers in args.workers:
            result = run(workers, args.episodes_per_worker, args.frames, args.vehicles, Path(tmp))
            result["ratio_to_sensor_floor"] = round(result["frames_per_s"] / reference["frames_per_s"], 2)
            results.append(result)
            print(f"{workers} worker(s): {result['frames_per_s']:.2f} recorded frames/s "
                  f"({result['frames']} frames in {result['seconds']} s, {result['bytes_per_frame'] / 1024:.0f} KiB "
                  f"per frame, 220k frames in {result['hours_for_220k_frames']} h)", flush=True)
    write_result(args.out, {"town": "town03", "vehicles": args.vehicles, "frames_per_episode": args.frames,
                            "episodes_per_worker": args.episodes_per_worker,
                            "reference_sensors_only": reference, "results": results},
                 benchmark="datagen_speed",
                 reference="the sensor rig alone (one world step + one SensorRig.read per frame, one process, "
                           "default sensors), measured first in the same run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
