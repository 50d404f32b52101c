"""Ego vehicle: kinematic bicycle model with the limits of a mid-size car."""

from __future__ import annotations

import math
from dataclasses import dataclass

from data_engine.config_io import DictConfig
from data_engine.sim.geometry import wrap_angle


@dataclass(frozen=True)
class EgoControl:
    """Normalised control. ``steer`` > 0 turns left (counter-clockwise, the world's +y side;
    note CARLA's sign is the opposite); ``long`` > 0 is throttle, < 0 is brake."""

    steer: float = 0.0
    long: float = 0.0

    def clipped(self) -> EgoControl:
        if -1.0 <= self.steer <= 1.0 and -1.0 <= self.long <= 1.0:
            return self
        return EgoControl(min(max(float(self.steer), -1.0), 1.0), min(max(float(self.long), -1.0), 1.0))


@dataclass(frozen=True)
class EgoVehicleConfig(DictConfig):
    length: float = 4.7
    width: float = 1.9
    height: float = 1.5
    wheelbase: float = 2.9
    max_steer: float = math.radians(35.0)  # road-wheel angle at |steer| = 1
    max_steer_rate: float = math.radians(180.0)  # rad/s of road-wheel angle
    max_accel: float = 3.5  # m/s^2 at full throttle
    max_brake: float = 8.0  # m/s^2 at full brake
    drag: float = 0.02  # 1/s rolling + air resistance (linearised)
    max_speed: float = 25.0

    def __post_init__(self) -> None:
        for name in ("length", "width", "wheelbase", "max_steer", "max_accel", "max_brake", "max_speed"):
            if getattr(self, name) <= 0:
                raise ValueError(f"EgoVehicleConfig.{name} must be > 0, got {getattr(self, name)}")

    @property
    def min_turn_radius(self) -> float:
        """Radius of the centre's path at full steer, m: the kinematic bicycle of ``EgoVehicle.step``
        (slip angle beta = atan(tan(delta) / 2), yaw rate v sin(beta) / (wheelbase / 2)); 4.4 m by default."""
        beta = math.atan(0.5 * math.tan(self.max_steer))
        return (self.wheelbase / 2.0) / math.sin(beta)


class EgoVehicle:
    """Bicycle model about the box centre (highway-env's kinematics with slip angle beta)."""

    def __init__(self, config: EgoVehicleConfig) -> None:
        self.cfg = config
        self.x = 0.0
        self.y = 0.0
        self.yaw = 0.0
        self.speed = 0.0
        self.steer_angle = 0.0
        self.accel = 0.0
        self.yaw_rate = 0.0
        self.prev_control = EgoControl()

    def reset(self, x: float, y: float, yaw: float, speed: float = 0.0) -> None:
        self.x, self.y, self.yaw, self.speed = float(x), float(y), float(yaw), float(speed)
        self.steer_angle = 0.0
        self.accel = 0.0
        self.yaw_rate = 0.0
        self.prev_control = EgoControl()

    def step(self, control: EgoControl, dt: float) -> float:
        """Integrate one step; returns the distance travelled."""
        cfg = self.cfg
        control = control.clipped()
        target = control.steer * cfg.max_steer
        max_delta = cfg.max_steer_rate * dt
        self.steer_angle += min(max(target - self.steer_angle, -max_delta), max_delta)
        if control.long >= 0:
            accel = control.long * cfg.max_accel
        else:
            accel = control.long * cfg.max_brake
        accel -= cfg.drag * self.speed
        new_speed = min(max(self.speed + accel * dt, 0.0), cfg.max_speed)
        self.accel = (new_speed - self.speed) / dt
        mean_speed = 0.5 * (self.speed + new_speed)
        beta = math.atan(0.5 * math.tan(self.steer_angle))
        self.yaw_rate = mean_speed * math.sin(beta) / (cfg.wheelbase / 2.0)
        self.x += mean_speed * math.cos(self.yaw + beta) * dt
        self.y += mean_speed * math.sin(self.yaw + beta) * dt
        yaw = self.yaw + self.yaw_rate * dt
        self.yaw = yaw if -math.pi < yaw <= math.pi else float(wrap_angle(yaw))
        self.speed = new_speed
        self.prev_control = control
        return mean_speed * dt

    @property
    def front(self) -> tuple[float, float]:
        h = self.cfg.length / 2.0
        return self.x + h * math.cos(self.yaw), self.y + h * math.sin(self.yaw)

    @property
    def rear(self) -> tuple[float, float]:
        h = self.cfg.length / 2.0
        return self.x - h * math.cos(self.yaw), self.y - h * math.sin(self.yaw)
