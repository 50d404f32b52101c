"""The sensor rig: cameras + LiDAR over one world, all read from the same world state."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from data_engine.config_io import DictConfig
from data_engine.sensors.cameras import CameraConfig, composite
from data_engine.sensors.lidar import Lidar, LidarConfig, LidarScan
from data_engine.sensors.scene_geometry import StaticScene, build_static_scene, dynamic_boxes, lamp_states
from data_engine.sensors.shapes import BoxSet
from data_engine.sensors.weather import Weather, WeatherConfig, sample_weather
from data_engine.sim.world import World

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class SensorConfig(DictConfig):
    cameras: bool = True
    lidar: bool = True
    camera: CameraConfig = field(default_factory=CameraConfig)
    lidar_config: LidarConfig = field(default_factory=LidarConfig)
    weather: WeatherConfig = field(default_factory=WeatherConfig)
    tile_size: float = 40.0

    def __post_init__(self) -> None:
        if self.tile_size <= 0:
            raise ValueError(f"SensorConfig.tile_size must be > 0, got {self.tile_size}")


@dataclass
class SensorFrame:
    """Everything the sensors produced for one sim step (all from the same world state)."""

    step: int
    time: float
    images: dict[str, np.ndarray]  # camera name -> (H, W, 3) uint8
    lidar: LidarScan | None
    weather: Weather

    def composite(self, width: int = 704) -> np.ndarray:
        return composite(list(self.images.values()), width)


class SensorRig:
    """Builds the pybullet scene and the LiDAR scene of a world once; ``read()`` renders a frame."""

    def __init__(self, world: World, config: SensorConfig | None = None) -> None:
        self.world = world
        self.config = config or SensorConfig()
        lines = world.stop_lines
        stop_lines = np.column_stack([lines.xy, lines.direction, lines.half_width])
        self.static: StaticScene = build_static_scene(world.network, world.all_static(), stop_lines,
                                                      world.config.props.sidewalk_width, self.config.tile_size)
        self.scene = None
        if self.config.cameras:
            from data_engine.sensors.pybullet_scene import PybulletScene

            self.scene = PybulletScene(self.static, self.config.camera)
        self.lidar = Lidar(self.config.lidar_config, self.static.meshes,
                           BoxSet.concat([self.static.boxes, self.static.lamps])) if self.config.lidar else None
        self.reset(0)

    def reset(self, seed: int) -> Weather:
        """New episode: weather and sensor-noise streams from the seed."""
        weather_seq, noise_seq = np.random.SeedSequence([seed, 0x5E45]).spawn(2)
        self.weather = sample_weather(self.config.weather, np.random.default_rng(weather_seq))
        self.rng = np.random.default_rng(noise_seq)
        return self.weather

    def read(self) -> SensorFrame:
        world = self.world
        snap = world.snapshot()
        actors = dynamic_boxes(snap.vehicles, snap.pedestrians)
        ego = world.ego
        images: dict[str, np.ndarray] = {}
        if self.scene is not None:
            self.scene.set_actors(actors, (ego.x, ego.y))
            self.scene.set_lamps(lamp_states(self.static.lamp_info, snap.light_states))
            rendered = self.scene.render(ego.x, ego.y, ego.yaw, self.weather, self.rng)
            images = dict(zip(self.config.camera.names, rendered, strict=True))
        scan = self.lidar.scan((ego.x, ego.y, ego.yaw), actors, self.rng) if self.lidar is not None else None
        return SensorFrame(snap.step, snap.time, images, scan, self.weather)

    def metadata(self) -> dict:
        """Intrinsics / extrinsics / LiDAR angles for dataset sidecars."""
        out: dict = {"config": self.config.to_dict()}
        if self.config.cameras:
            out["cameras"] = {name: {"yaw_deg": yaw, "mount": list(self.config.camera.mount),
                                     **self.config.camera.intrinsics()}
                              for name, yaw in zip(self.config.camera.names, self.config.camera.yaws_deg,
                                                   strict=True)}
        if self.lidar is not None:
            out["lidar"] = {"elevations_rad": self.lidar.elevations.tolist(),
                            "azimuths_rad": self.lidar.azimuths.tolist(),
                            "mount": list(self.config.lidar_config.mount)}
        return out

    def close(self) -> None:
        if self.scene is not None:
            self.scene.close()
            self.scene = None
