"""Who drives a recorded episode: the expert (default), or an on-policy driver with the expert as safety driver.

Perception trained on expert driving only sees the states the expert visits. A driving agent on
*predicted* affordances drifts into others (entering turns late, standing at a green lamp it reads
as red) where the network has never been trained, and its errors there are systematic, not noise:
the covariate shift DAgger (Ross et al., 2011) answers by recording the states the deployed system
visits, labelled by the oracle. Here the labels are the ground-truth affordances, which do not
depend on who drives, so any driver gives correct labels; the recorded ``action`` stays the
expert's clean action.

``DriverConfig.factory`` names a callable ``factory(world, rig, options) -> Driver`` by import
path (``"package.module:name"``), so an upper package (``policy.onpolicy``: the rule agent or SAC
on a perception checkpoint) can drive without the data engine importing it. The expert takes the
wheel, as HG-DAgger's human does, while the car is too far off its lane, a true constraint (red
light, stop sign, hazard) is within braking reach and the driver does not brake, or the car has
stood still with nothing true holding it for ``max_standstill`` s; it keeps it ``takeover_hold`` s
after the last such condition, so the frames show the driver's mistakes and the recovery from
them but not the crash.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from data_engine.config_io import DictConfig
from data_engine.sensors.rig import SensorFrame, SensorRig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World

TAKEOVER_REASONS = ("lane", "constraint", "standstill")


class Driver(Protocol):
    """An on-policy driver: one control per 10 Hz step from what it sees (``sensors`` when the step is recorded,
    else ``None``: it reads the rig itself if it needs images)."""

    def reset(self, seed: int) -> None: ...

    def act(self, sensors: SensorFrame | None, dt: float) -> EgoControl: ...

    def describe(self) -> dict[str, Any]: ...


@dataclass(frozen=True)
class DriverConfig(DictConfig):
    """``factory`` "" (the expert drives, the default) or ``"package.module:name"`` of an on-policy driver."""

    factory: str = ""
    options: dict[str, Any] = field(default_factory=dict)  # passed to the factory (e.g. the checkpoint)
    max_lateral: float = 1.2  # m, |true lateral distance| beyond which the expert drives
    max_angle: float = 0.6  # rad, |true relative angle| beyond which the expert drives
    constraint_decel: float = 4.0  # m/s^2, the braking reach v^2 / (2 a) + margin of a true red light / stop sign
    constraint_margin: float = 4.0  # m
    brake_below: float = -0.2  # the driver "brakes" when its long is below this
    max_standstill: float = 4.0  # s standing (< 0.3 m/s) with nothing true holding the car
    takeover_hold: float = 2.0  # s the expert keeps the wheel after the last condition cleared

    def __post_init__(self) -> None:
        if self.factory and ":" not in self.factory:
            raise ValueError(f"DriverConfig.factory must be 'package.module:name' (or '' for the expert), got "
                             f"{self.factory!r}")
        for name in ("max_lateral", "max_angle", "constraint_decel", "max_standstill"):
            if getattr(self, name) <= 0:
                raise ValueError(f"DriverConfig.{name} must be > 0, got {getattr(self, name)}")
        if self.constraint_margin < 0 or self.takeover_hold < 0:
            raise ValueError("DriverConfig.constraint_margin and takeover_hold must be >= 0, got "
                             f"{self.constraint_margin}, {self.takeover_hold}")
        if not -1.0 <= self.brake_below <= 0.0:
            raise ValueError(f"DriverConfig.brake_below must be in [-1, 0], got {self.brake_below}")

    @property
    def on_policy(self) -> bool:
        return bool(self.factory)


def resolve_factory(path: str) -> Callable[[World, SensorRig, Mapping[str, Any]], Driver]:
    """The callable ``"package.module:name"`` names (a clear error if it does not import)."""
    module_name, _, attr = path.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"DriverConfig.factory {path!r}: cannot import {module_name!r} ({exc})") from exc
    factory = getattr(module, attr, None)
    if not callable(factory):
        raise ValueError(f"DriverConfig.factory {path!r}: {module_name} has no callable {attr!r}")
    return factory


class SupervisedDriver:
    """An on-policy ``Driver`` with the expert as safety driver (see the module docstring)."""

    def __init__(self, world: World, rig: SensorRig, config: DriverConfig) -> None:
        self.world = world
        self.config = config
        self.driver: Driver = resolve_factory(config.factory)(world, rig, dict(config.options))
        self.reset(0)

    def reset(self, seed: int) -> None:
        self.driver.reset(seed)
        self._hold_left = 0.0
        self._standing = 0.0
        self._active: set[str] = set()
        self.takeovers = dict.fromkeys(TAKEOVER_REASONS, 0)
        self.steps = 0
        self.driver_steps = 0

    def _reasons(self, proposal: EgoControl, dt: float) -> set[str]:
        cfg = self.config
        aff = self.world.affordances()
        speed = self.world.ego.speed
        reasons: set[str] = set()
        if abs(aff.lateral_distance) > cfg.max_lateral or abs(aff.relative_angle) > cfg.max_angle:
            reasons.add("lane")
        reach = speed * speed / (2.0 * cfg.constraint_decel) + cfg.constraint_margin
        red = bool(aff.red_light) and aff.traffic_light_distance <= reach
        stop = bool(aff.stop_sign) and aff.stop_sign_distance <= reach
        held = red or stop or bool(aff.hazard_stop)
        if held and proposal.long > cfg.brake_below and speed > 0.3:
            reasons.add("constraint")
        # Standing behind a near lead vehicle is legitimate: the lookahead's "no vehicle" is a far distance.
        if speed < 0.3 and not held and aff.vehicle_distance > 10.0:
            self._standing += dt
        else:
            self._standing = 0.0
        if self._standing > cfg.max_standstill:
            reasons.add("standstill")
        return reasons

    def act(self, sensors: SensorFrame | None, expert: EgoControl, dt: float) -> EgoControl:
        """The executed control: the driver's, or ``expert`` while a takeover holds. The driver acts every
        step (its own state, e.g. PID integrals and the previous action it observes, keeps running)."""
        proposal = self.driver.act(sensors, dt).clipped()
        reasons = self._reasons(proposal, dt)
        for reason in reasons - self._active:  # count onsets, not steps
            self.takeovers[reason] += 1
        self._active = reasons
        self.steps += 1
        if reasons:
            self._hold_left = self.config.takeover_hold
            if "standstill" in reasons:
                self._standing = 0.0  # the expert drives off; a new standstill counts from zero
            return expert
        if self._hold_left > 1e-9:  # not 0.0: 2.0 - 20 * 0.1 is not exactly zero in floating point
            self._hold_left -= dt
            return expert
        self.driver_steps += 1
        return proposal

    def summary(self) -> dict[str, Any]:
        """Episode metadata: who drove how much, and why the expert took over."""
        return {"factory": self.config.factory, "driver": self.driver.describe(), "takeovers": dict(self.takeovers),
                "driver_fraction": round(self.driver_steps / self.steps, 4) if self.steps else 0.0,
                "steps": self.steps}
