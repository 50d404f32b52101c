"""Camera rig (three RGB cameras) rendered with pybullet's TinyRenderer, plus the 704x160 composite."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import overload

import numpy as np

from data_engine.config_io import DictConfig


@overload
def carla_yaw_to_ccw(yaw_deg: float) -> float: ...


@overload
def carla_yaw_to_ccw(yaw_deg: np.ndarray) -> np.ndarray: ...


def carla_yaw_to_ccw(yaw_deg: float | np.ndarray) -> float | np.ndarray:
    """A camera yaw in CARLA's convention (degrees, + is to the right) as a counter-clockwise angle in radians.

    The world, the ego frame and every log use counter-clockwise yaw (x forward, y left, z up), so
    ``cam_left`` at CARLA yaw -60 deg looks at +60 deg. The one place this sign flip is written:
    the renderer, the mcap transforms and perception's projection all call it. A scalar gives a
    Python float (``math``), an array a float64 array (``numpy``); both are the same IEEE values.
    """
    if isinstance(yaw_deg, np.ndarray):
        return -np.radians(yaw_deg.astype(np.float64))
    return -math.radians(yaw_deg)


@dataclass(frozen=True)
class CameraConfig(DictConfig):
    """Three cameras at yaw -60 / 0 / +60 deg (CARLA's sign convention: + is to the right).

    In the world's counter-clockwise frame cam_left therefore looks at +60 deg. Each image is
    ``width x height`` with ``hfov_deg`` horizontal field of view; pybullet's ``fov`` argument
    is vertical, so it is converted with the aspect ratio.
    """

    names: tuple[str, ...] = ("cam_left", "cam_front", "cam_right")
    yaws_deg: tuple[float, ...] = (-60.0, 0.0, 60.0)
    width: int = 320
    height: int = 160
    hfov_deg: float = 60.0
    mount: tuple[float, float, float] = (1.3, 0.0, 2.3)
    near: float = 0.3
    far: float = 150.0
    composite_width: int = 704
    cull_distance: float = 75.0  # static tiles / props farther than this are hidden before rendering
    frustum_culling: bool = True  # also hide static bodies outside each camera's horizontal field of view

    def __post_init__(self) -> None:
        if len(self.names) != len(self.yaws_deg) or not self.names:
            raise ValueError("CameraConfig.names and yaws_deg must have the same non-zero length")
        if self.width < 8 or self.height < 8:
            raise ValueError(f"CameraConfig.width/height must be >= 8, got {self.width}x{self.height}")
        if not 1.0 <= self.hfov_deg < 179.0:
            raise ValueError(f"CameraConfig.hfov_deg must be in [1, 179), got {self.hfov_deg}")
        if not 0 < self.near < self.far:
            raise ValueError(f"CameraConfig.near/far must satisfy 0 < near < far, got {self.near}, {self.far}")
        if self.composite_width > self.width * len(self.names):
            raise ValueError(f"CameraConfig.composite_width {self.composite_width} exceeds the concatenated width "
                             f"{self.width * len(self.names)}")

    @property
    def vfov_deg(self) -> float:
        return math.degrees(2.0 * math.atan(math.tan(math.radians(self.hfov_deg) / 2.0) * self.height / self.width))

    def intrinsics(self) -> dict[str, float]:
        """Pinhole intrinsics in pixels (for the dataset sidecar)."""
        fx = (self.width / 2.0) / math.tan(math.radians(self.hfov_deg) / 2.0)
        return {"fx": fx, "fy": fx, "cx": self.width / 2.0, "cy": self.height / 2.0, "width": self.width,
                "height": self.height, "hfov_deg": self.hfov_deg, "vfov_deg": self.vfov_deg}


def composite(images: list[np.ndarray], width: int) -> np.ndarray:
    """Concatenate left | front | right and centre-crop to ``width`` columns (704 -> 132 deg)."""
    wide = np.concatenate(images, axis=1)
    start = (wide.shape[1] - width) // 2
    return np.ascontiguousarray(wide[:, start: start + width])


def camera_poses(config: CameraConfig, ego_x: float, ego_y: float, ego_yaw: float) -> list[tuple[np.ndarray, float]]:
    """(eye position, world yaw) of each camera."""
    mx, my, mz = config.mount
    c, s = math.cos(ego_yaw), math.sin(ego_yaw)
    eye = np.array([ego_x + c * mx - s * my, ego_y + s * mx + c * my, mz])
    return [(eye, ego_yaw + carla_yaw_to_ccw(yaw)) for yaw in config.yaws_deg]
