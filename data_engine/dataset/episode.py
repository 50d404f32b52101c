"""Driving one episode: world + sensor rig + expert per (town, density), and the per-frame records.

``EpisodeRunner.run`` drives the expert and calls back once per recorded frame with the frame
dict (LeRobot feature key -> value); :func:`mcap_record` turns the same frame into the
:class:`~data_engine.dataset.mcap_log.FrameRecord` the episode log is written from, so the mcap
writer knows nothing of the world or the rig.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from data_engine.dataset.config import GenerateConfig
from data_engine.dataset.mcap_log import FrameRecord
from data_engine.dataset.plan import EpisodeSpec
from data_engine.drivers import SupervisedDriver
from data_engine.expert import ExpertDriver
from data_engine.sensors.rig import SensorConfig, SensorFrame, SensorRig
from data_engine.sensors.weather import WeatherConfig
from data_engine.sim.planner import lane_change_spans
from data_engine.sim.towns import load_town
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.world import World, WorldConfig


def frame_vectors(world: World, clean_action: tuple[float, float]) -> dict[str, np.ndarray]:
    ego = world.ego
    aff = world.affordances()
    prev = ego.prev_control
    return {
        "observation.state": np.array([ego.speed, ego.yaw_rate, ego.accel, prev.steer, prev.long], np.float32),
        "observation.pose": np.array([ego.x, ego.y, 0.0, ego.yaw], np.float32),
        "observation.route": np.array([aff.target_point[0], aff.target_point[1], aff.command], np.float32),
        "observation.affordances": aff.as_array(),
        "action": np.array(clean_action, np.float32),
    }


def in_lane_change(world: World) -> bool:
    """Whether the ego centre's route s lies inside one of its route's lane-change blends."""
    s = float(world.route_frame().s)
    return any(s0 <= s < s1 for s0, s1 in lane_change_spans(world.network, world.route))


class EpisodeRunner:
    """One worker's world / sensors / expert per (town, density), reused across episodes."""

    def __init__(self, config: GenerateConfig) -> None:
        self.config = config
        self._cache: dict[tuple[str, int], tuple[World, SensorRig, ExpertDriver]] = {}
        self._drivers: dict[tuple[str, int], SupervisedDriver] = {}

    def get(self, town: str, vehicles: int) -> tuple[World, SensorRig, ExpertDriver]:
        key = (town, vehicles)
        if key not in self._cache:
            cfg = self.config
            world_cfg = WorldConfig(town=town, traffic=TrafficConfig(num_vehicles=vehicles),
                                    pedestrian_crossings_per_minute=cfg.pedestrian_rate)
            world = World(world_cfg, load_town(town))
            weather = WeatherConfig(randomize=cfg.weather == "random")
            rig = SensorRig(world, SensorConfig(camera=cfg.camera, lidar_config=cfg.lidar, weather=weather))
            self._cache[key] = (world, rig, ExpertDriver(world, cfg.expert))
            if cfg.driver.on_policy:
                self._drivers[key] = SupervisedDriver(world, rig, cfg.driver)
        return self._cache[key]

    def close(self) -> None:
        for _, rig, _ in self._cache.values():
            rig.close()
        self._cache.clear()
        self._drivers.clear()

    def run(self, spec: EpisodeSpec, on_frame, progress=None, render: bool = True) -> dict:
        """Drive one episode; ``on_frame(frame_dict, sensor_frame, world, events)`` is called per recorded frame.

        ``render=False`` replays the episode's world and expert without reading the sensors (``sensor_frame`` is
        None, the frame has no images or LiDAR): the same states, since the rig only observes the world (analyses
        of recorded episodes, e.g. ``benchmarks/lead_classes.py``; not with an on-policy driver, which acts on
        the sensors)."""
        cfg = self.config
        world, rig, expert = self.get(spec.town, spec.vehicles)
        driver = self._drivers.get((spec.town, spec.vehicles))  # get() builds it on a scene's first episode
        if not render and driver is not None:
            raise ValueError("EpisodeRunner.run(render=False): an on-policy driver acts on the sensors")
        seeds = np.random.SeedSequence(spec.seed).spawn(4 if driver is not None else 3)
        expert.reset(np.random.default_rng(seeds[2]))
        world.reset(int(seeds[0].generate_state(1)[0]), route=expert.plan_route())
        rig.reset(int(seeds[1].generate_state(1)[0]))
        if driver is not None:
            driver.reset(int(seeds[3].generate_state(1)[0]))
        control_dt = 1.0 / world.config.control_hz
        events: dict[str, int] = {}
        pending: list[dict] = []  # events since the last recorded frame (for mcap logs)

        def advance(control) -> None:
            for _ in range(world.config.control_interval):
                for event in world.step(control).events:
                    events[str(event.kind)] = events.get(str(event.kind), 0) + 1
                    pending.append(event.as_dict())

        def executed_control(executed, sensors=None):
            """The expert's executed control, or the on-policy driver's while the expert does not take over."""
            return executed if driver is None else driver.act(sensors, executed, control_dt)

        def control_step() -> None:
            advance(executed_control(expert.act(control_dt)[1]))

        for _ in range(round(cfg.warmup_seconds * world.config.control_hz)):
            control_step()
        pending.clear()
        distance0 = world.odometer
        lane_change_frames: list[int] = []
        for frame_index in range(cfg.frames_per_episode):
            if in_lane_change(world):
                lane_change_frames.append(frame_index)
            sensors = rig.read() if render else None  # observation at time t ...
            clean, executed = expert.act(control_dt)  # ... the expert's action at t
            frame = frame_vectors(world, (clean.steer, clean.long))
            if sensors is not None:
                for name, image in sensors.images.items():
                    frame[f"observation.images.{name}"] = image
                frame["observation.lidar.range"] = sensors.lidar.range_image
            executed = executed_control(executed, sensors)
            on_frame(frame, sensors, world, list(pending))
            pending.clear()
            advance(executed)
            for _ in range(cfg.record_every - 1):
                control_step()
            if progress is not None:
                progress.update(1)
        meta = {"episode": spec.episode, "town": spec.town, "vehicles": spec.vehicles, "seed": spec.seed,
                "frames": cfg.frames_per_episode, "events": events, "weather": rig.weather.as_dict(),
                "distance_m": round(world.odometer - distance0, 2), "replans": expert.replans,
                "noise_events": expert.noise_events, "junction_noise_events": expert.junction_noise_events,
                "offset_events": expert.offset_events, "green_waits": expert.green_waits,
                "late_turns": expert.late_turns,
                "world": world.config.to_dict(),
                # The scenario mix is documented as probability bands: record what each plan forced.
                "scenario": list(expert.scenario_log), "scenario_fallbacks": int(expert.scenario_fallbacks),
                # Recorded frames whose ego is inside a lane-change blend of its route (the lateral label moves
                # across to the neighbour lane there, which no camera shows): perception.breakdown groups by it.
                "lane_change_frames": lane_change_frames}
        if driver is not None:
            meta["driver"] = driver.summary()
        return meta


def mcap_record(frame: Mapping[str, Any], sensors: SensorFrame, world: World, frame_index: int,
                events: Sequence[Mapping[str, Any]] | None = None) -> FrameRecord:
    """The episode-log record of one recorded frame (``frame`` as passed to ``EpisodeRunner.run``'s callback)."""
    missing = [k for k in ("observation.state", "observation.pose", "action") if k not in frame]
    if missing:
        raise ValueError(f"frame {frame_index} has no {missing} (keys: {sorted(frame)})")
    lidar = sensors.lidar
    return FrameRecord(
        time_ns=round(float(sensors.time) * 1e9), frame_index=frame_index, images=sensors.images,
        points=lidar.points if lidar is not None else None,
        point_labels=lidar.point_labels if lidar is not None else None,
        state=np.asarray(frame["observation.state"]), pose=np.asarray(frame["observation.pose"]),
        action=np.asarray(frame["action"]), affordances=world.affordances().as_dict(), events=events)
