"""Per-episode lighting / weather randomisation (sun, ambient level, colour tint, sensor noise)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from data_engine.config_io import DictConfig


@dataclass(frozen=True)
class WeatherConfig(DictConfig):
    """Ranges sampled once per episode from the sensor seed; ``randomize=False`` uses the midpoints."""

    randomize: bool = True
    sun_elevation_deg: tuple[float, float] = (20.0, 75.0)
    ambient: tuple[float, float] = (0.45, 0.75)
    diffuse: tuple[float, float] = (0.30, 0.60)
    tint: float = 0.08  # max per-channel multiplicative deviation
    noise_std: tuple[float, float] = (0.0, 3.0)  # Gaussian sensor noise in 8-bit levels

    def __post_init__(self) -> None:
        for name in ("sun_elevation_deg", "ambient", "diffuse", "noise_std"):
            lo, hi = getattr(self, name)
            if lo > hi:
                raise ValueError(f"WeatherConfig.{name} must be (low, high) with low <= high, got {(lo, hi)}")
        if not 0.0 <= self.tint < 1.0:
            raise ValueError(f"WeatherConfig.tint must be in [0, 1), got {self.tint}")


@dataclass(frozen=True)
class Weather:
    sun_direction: tuple[float, float, float]  # unit vector toward the sun (world frame)
    ambient: float
    diffuse: float
    tint: tuple[float, float, float]
    noise_std: float
    sky_top: tuple[int, int, int]
    sky_horizon: tuple[int, int, int]

    def as_dict(self) -> dict:
        return asdict(self)


def sample_weather(config: WeatherConfig, rng: np.random.Generator) -> Weather:
    def pick(bounds: tuple[float, float]) -> float:
        return float(rng.uniform(*bounds)) if config.randomize else 0.5 * (bounds[0] + bounds[1])

    elevation = math.radians(pick(config.sun_elevation_deg))
    azimuth = float(rng.uniform(-math.pi, math.pi)) if config.randomize else math.radians(35.0)
    sun = (math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth), math.sin(elevation))
    tint = tuple(float(1.0 + rng.uniform(-config.tint, config.tint)) if config.randomize else 1.0 for _ in range(3))
    ambient = pick(config.ambient)
    brightness = 0.75 + 0.25 * ambient
    sky_top = tuple(int(min(255, c * brightness * t)) for c, t in zip((92, 140, 205), tint, strict=True))
    sky_horizon = tuple(int(min(255, c * brightness * t)) for c, t in zip((185, 205, 225), tint, strict=True))
    return Weather(sun, ambient, pick(config.diffuse), tint, pick(config.noise_std), sky_top, sky_horizon)
