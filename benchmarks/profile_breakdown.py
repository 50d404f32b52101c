"""Where the time goes, measured with cProfile: the world step, a camera frame and a recorded data-generation frame.

Three sections (``--what world camera datagen``, default all), each one profiled run whose
figures are shares of, or milliseconds within, that same run's total (the reference):

* ``world``: town03 with 60 vehicles, ``--steps`` world steps without sensors; own time (tottime)
  per ``data_engine`` module as a share of the step, plus the top functions by cumulative time.
* ``camera``: the three cameras of the default rig (no LiDAR) for ``--frames`` frames;
  ``getCameraImage`` and the image post-processing (sky, tint, noise) per camera, pose sync /
  culling per frame, all against ``SensorRig.read``.
* ``datagen``: one ``generate()`` episode of ``--datagen-frames`` recorded frames (town03, 40
  vehicles, default sensors, one worker), timed with wall-clock wrappers; per recorded frame:
  cameras, LiDAR, world steps and expert for the control steps, LeRobot's add_frame /
  save_episode / finalize and the one-off scene build; ``other_ms`` is the rest of the wall time
  (process set-up, sidecar, card).

cProfile slows Python-heavy code (the world) more than C-heavy code (rendering, ray casting), so
the world and camera shares, not their absolute times, are the figures; speeds come from the
``*_speed.py`` scripts.

    .venv/bin/python benchmarks/profile_breakdown.py --steps 2000 --frames 30 --datagen-frames 40
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import functools
import pstats
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig

HERE = Path(__file__).resolve().parent
TOWN = "town03"


def _entries(profile: cProfile.Profile) -> dict[tuple[str, int, str], tuple]:
    return pstats.Stats(profile).stats  # (file, line, function) -> (primitive calls, calls, tottime, cumtime, callers)


def _find(stats: dict, file_part: str, function: str) -> tuple[int, float, float]:
    """(calls, tottime, cumtime) summed over the entries whose file contains ``file_part`` and name is ``function``."""
    calls, tottime, cumtime = 0, 0.0, 0.0
    for (file, _, name), (_, nc, tt, ct, _) in stats.items():
        if file_part in file and name == function:
            calls, tottime, cumtime = calls + nc, tottime + tt, cumtime + ct
    return calls, tottime, cumtime


def _world(town: str, vehicles: int, seed: int = 0) -> World:
    world = World.from_config(replace(WorldConfig(town=town), traffic=TrafficConfig(num_vehicles=vehicles)))
    world.reset(seed)
    return world


def profile_world(steps: int, vehicles: int = 60) -> dict[str, Any]:
    world = _world(TOWN, vehicles)
    control = EgoControl(0.0, -1.0)
    for _ in range(20):
        world.step(control)
    profile = cProfile.Profile()
    profile.enable()
    for _ in range(steps):
        world.step(control)
    profile.disable()
    stats = _entries(profile)
    total = _find(stats, "data_engine/sim/world.py", "step")[2]
    by_module: dict[str, float] = {}
    for (file, _, _), (_, _, tt, _, _) in stats.items():
        module = file.split("data_engine/", 1)[1] if "data_engine/" in file else "numpy / python / other"
        by_module[module] = by_module.get(module, 0.0) + tt
    top = sorted(((ct, f"{Path(file).name}:{name}") for (file, _, name), (_, _, _, ct, _) in stats.items()
                  if "data_engine/" in file), reverse=True)[:12]
    return {"town": TOWN, "vehicles": vehicles, "steps": steps, "profiled_ms_per_step": round(1000 * total / steps, 3),
            "own_time_share_by_module": {k: round(v / total, 3) for k, v in
                                         sorted(by_module.items(), key=lambda kv: -kv[1]) if v / total >= 0.005},
            "top_cumulative_share": {name: round(ct / total, 3) for ct, name in top}}


def profile_camera(frames: int, vehicles: int = 60) -> dict[str, Any]:
    from data_engine.sensors.rig import SensorConfig, SensorRig

    world = _world(TOWN, vehicles)
    control = EgoControl(0.0, -1.0)
    rig = SensorRig(world, SensorConfig(lidar=False))
    rig.read()  # warm-up: first visibility pass
    profile = cProfile.Profile()
    for _ in range(frames):
        world.step(control)
        profile.enable()
        rig.read()
        profile.disable()
    rig.close()
    stats = _entries(profile)
    cameras = len(rig.config.camera.names)
    total = _find(stats, "data_engine/sensors/rig.py", "read")[2]
    render_calls, _, render = _find(stats, "~", "<built-in method pybullet.getCameraImage>")
    _, _, post = _find(stats, "data_engine/sensors/pybullet_scene.py", "_post_process")
    sync = sum(_find(stats, "data_engine/sensors/pybullet_scene.py", name)[2] for name in ("set_actors", "set_lamps",
                                                                                          "cull"))
    return {"town": TOWN, "vehicles": vehicles, "frames": frames, "cameras": cameras,
            "ms_per_frame": round(1000 * total / frames, 2),
            "getCameraImage_ms_per_camera": round(1000 * render / max(render_calls, 1), 2),
            "getCameraImage_share": round(render / total, 3),
            "post_process_ms_per_camera": round(1000 * post / (frames * cameras), 2),
            "pose_sync_and_culling_ms_per_frame": round(1000 * sync / frames, 2)}


@contextlib.contextmanager
def _timed(targets: dict[str, tuple[type, str]]) -> Iterator[dict[str, float]]:
    """Wrap each ``(class, method)`` to add its wall time to ``totals[label]`` while the block runs.

    Wall-clock wrappers instead of cProfile here: the profiler's entries for code that LeRobot's
    writer calls back into come out empty (it runs its own threads and hooks), the wrappers do not.
    """
    totals = dict.fromkeys(targets, 0.0)
    originals = {label: getattr(cls, name) for label, (cls, name) in targets.items()}

    def wrap(label: str, method: Any) -> Any:
        @functools.wraps(method)
        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return method(*args, **kwargs)
            finally:
                totals[label] += time.perf_counter() - start
        return timed

    for label, (cls, name) in targets.items():
        setattr(cls, name, wrap(label, originals[label]))
    try:
        yield totals
    finally:
        for label, (cls, name) in targets.items():
            setattr(cls, name, originals[label])


def profile_datagen(frames: int, vehicles: int = 40) -> dict[str, Any]:
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from data_engine.dataset.generate import GenerateConfig, generate
    from data_engine.expert import ExpertDriver
    from data_engine.sensors.lidar import Lidar
    from data_engine.sensors.pybullet_scene import PybulletScene
    from data_engine.sensors.rig import SensorRig

    targets = {"cameras_ms": (PybulletScene, "render"), "lidar_ms": (Lidar, "scan"), "world_ms": (World, "step"),
               "expert_ms": (ExpertDriver, "act"), "lerobot_add_frame_ms": (LeRobotDataset, "add_frame"),
               "lerobot_save_episode_ms": (LeRobotDataset, "save_episode"),
               "lerobot_finalize_ms": (LeRobotDataset, "finalize"), "scene_build_ms": (SensorRig, "__init__")}
    with tempfile.TemporaryDirectory() as scratch, _timed(targets) as totals:
        config = GenerateConfig(out=str(Path(scratch) / "gen"), towns=(TOWN,), episodes=1, frames_per_episode=frames,
                                vehicles=(vehicles,), workers=1, seed=1)
        start = time.perf_counter()
        generate(config)
        wall = time.perf_counter() - start
    per_frame = {k: round(1000 * v / frames, 2) for k, v in totals.items()}
    per_frame["other_ms"] = round(1000 * wall / frames - sum(per_frame.values()), 2)
    return {"town": TOWN, "vehicles": vehicles, "frames": frames, "record_every": config.record_every,
            "warmup_seconds": config.warmup_seconds, "wall_s": round(wall, 2),
            "wall_ms_per_frame": round(1000 * wall / frames, 2), "per_recorded_frame": per_frame,
            "note": "world_ms / expert_ms include the warm-up driving and all control steps between recorded frames; "
                    "scene_build_ms is a one-off spread over the frames; encoder threads run alongside"}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--what", nargs="+", choices=["world", "camera", "datagen"],
                        default=["world", "camera", "datagen"])
    parser.add_argument("--steps", type=int, default=2000, help="world steps profiled")
    parser.add_argument("--frames", type=int, default=30, help="camera frames profiled")
    parser.add_argument("--datagen-frames", type=int, default=40, help="recorded frames of the generate() episode")
    parser.add_argument("--out", type=Path, default=HERE / "results" / "profile_breakdown.json")
    args = parser.parse_args(argv)
    sections: dict[str, Any] = {}
    if "world" in args.what:
        sections["world"] = profile_world(args.steps)
    if "camera" in args.what:
        sections["camera"] = profile_camera(args.frames)
    if "datagen" in args.what:
        sections["datagen"] = profile_datagen(args.datagen_frames)
    write_result(args.out, sections, benchmark="profile_breakdown",
                 reference="each section's own total in the same profiled run (World.step, SensorRig.read, "
                           "generate() wall time): shares and ms within it, not speeds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
