"""On-policy drivers (data_engine.drivers): the expert takes over as safety driver, the labels stay the truth."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from data_engine.dataset.generate import EpisodeRunner, GenerateConfig, plan_shards, tiny_config
from data_engine.drivers import DriverConfig, resolve_factory
from data_engine.sim.vehicle import EgoControl


class _FixedDriver:
    """A driver that always does the same thing (the tests' stand-in for an agent on perception)."""

    def __init__(self, control: EgoControl) -> None:
        self.control = control
        self.resets: list[int] = []

    def reset(self, seed: int) -> None:
        self.resets.append(seed)

    def act(self, sensors: Any, dt: float) -> EgoControl:
        return self.control

    def describe(self) -> dict[str, Any]:
        return {"control": [self.control.steer, self.control.long]}


def steer_left_driver(world, rig, options) -> _FixedDriver:
    return _FixedDriver(EgoControl(float(options.get("steer", 0.6)), 0.4))


def braking_driver(world, rig, options) -> _FixedDriver:
    return _FixedDriver(EgoControl(0.0, -1.0))


def _run(factory: str, frames: int = 40, **driver: Any) -> tuple[dict, list[dict], list[float]]:
    config = tiny_config("/tmp/unused", towns=("town01",), vehicles=(0,), frames_per_episode=frames, episodes=1,
                         pedestrian_rate=0.0,
                         driver=DriverConfig(factory=f"tests.data_engine.test_drivers:{factory}", **driver))
    runner = EpisodeRunner(config)
    frames_seen: list[dict] = []
    laterals: list[float] = []

    def on_frame(frame, sensors, world, events) -> None:
        frames_seen.append(frame)
        laterals.append(abs(world.affordances().lateral_distance))

    try:
        meta = runner.run(plan_shards(config)[0].episodes[0], on_frame)
    finally:
        runner.close()
    return meta, frames_seen, laterals


def test_the_expert_takes_the_wheel_when_the_driver_leaves_its_lane():
    meta, frames, laterals = _run("steer_left_driver", max_lateral=0.8, options={"steer": 0.25})
    summary = meta["driver"]
    assert summary["factory"].endswith(":steer_left_driver") and summary["driver"] == {"control": [0.25, 0.4]}
    assert summary["takeovers"]["lane"] >= 2  # it drifts off, the expert brings it back, it drifts off again
    assert 0.05 < summary["driver_fraction"] < 0.95
    assert max(laterals) < 2.0  # the expert recovers before the car leaves the road (seed: 1.5 m)
    assert "off_road" not in meta["events"], meta["events"]
    # The label is the expert's action, not what the driver did (a constant 0.25 / 0.4).
    actions = np.array([f["action"] for f in frames])
    assert not np.allclose(actions, [0.25, 0.4], atol=0.05)


def test_a_standstill_for_nothing_hands_the_wheel_to_the_expert():
    meta, _, _ = _run("braking_driver", frames=60, max_standstill=2.0, takeover_hold=3.0)
    summary = meta["driver"]
    assert summary["takeovers"]["standstill"] >= 1
    assert summary["takeovers"]["lane"] == 0
    assert meta["distance_m"] > 10.0  # the expert drove off each time


def test_the_same_seed_gives_the_same_on_policy_episode():
    first, _, lat1 = _run("steer_left_driver", frames=20)
    second, _, lat2 = _run("steer_left_driver", frames=20)
    assert lat1 == lat2 and first["driver"] == second["driver"]


def test_driver_config_errors_and_the_plan_records_an_on_policy_driver():
    with pytest.raises(ValueError, match=r"package\.module:name"):
        DriverConfig(factory="no_colon")
    with pytest.raises(ValueError, match="max_lateral"):
        DriverConfig(max_lateral=0.0)
    with pytest.raises(ValueError, match="cannot import"):
        resolve_factory("no_such_module_xyz:f")
    with pytest.raises(ValueError, match="no callable"):
        resolve_factory("tests.data_engine.test_drivers:nothing_here")
    expert = GenerateConfig(out="x")
    assert "driver" not in expert.plan_dict()  # expert generations keep the plan they always had
    on_policy = replace(expert, driver=DriverConfig(factory="tests.data_engine.test_drivers:braking_driver"))
    assert on_policy.plan_dict()["driver"]["factory"].endswith(":braking_driver")
    assert GenerateConfig.from_dict(on_policy.to_dict()) == on_policy


class _StubWorld:
    """Just what SupervisedDriver reads: ``affordances()`` and ``ego.speed``."""

    def __init__(self, speed: float, **affordances: float) -> None:
        from types import SimpleNamespace

        base = {"lateral_distance": 0.0, "relative_angle": 0.0, "red_light": 0, "traffic_light_distance": 30.0,
                "stop_sign": 0, "stop_sign_distance": 30.0, "hazard_stop": 0, "vehicle_distance": 30.0}
        self._aff = SimpleNamespace(**(base | affordances))
        self.ego = SimpleNamespace(speed=speed)

    def affordances(self):
        return self._aff


def throttle_driver(world, rig, options) -> _FixedDriver:
    return _FixedDriver(EgoControl(0.0, float(options.get("long", 0.5))))


@pytest.mark.parametrize(("speed", "affordances", "long", "expert_drives"), [
    (8.0, {"red_light": 1, "traffic_light_distance": 10.0}, 0.5, True),    # reach 8^2/8 + 4 = 12 m: runs it
    (8.0, {"red_light": 1, "traffic_light_distance": 10.0}, -0.6, False),  # the driver brakes: its own stop
    (8.0, {"red_light": 1, "traffic_light_distance": 20.0}, 0.5, False),   # beyond the braking reach
    (5.0, {"stop_sign": 1, "stop_sign_distance": 6.0}, 0.3, True),
    (5.0, {"hazard_stop": 1}, 0.3, True),
    (5.0, {"lateral_distance": -1.3}, 0.3, True),
    (5.0, {"relative_angle": 0.7}, 0.3, True),
    (5.0, {}, 0.3, False),
])
def test_takeover_conditions(speed, affordances, long, expert_drives):
    from data_engine.drivers import SupervisedDriver

    driver = SupervisedDriver(_StubWorld(speed, **affordances), None,
                              DriverConfig(factory="tests.data_engine.test_drivers:throttle_driver",
                                           options={"long": long}))
    expert = EgoControl(0.1, -1.0)
    executed = driver.act(None, expert, 0.1)
    assert (executed == expert) is expert_drives
    assert sum(driver.takeovers.values()) == int(expert_drives)
    # The expert keeps the wheel takeover_hold (2 s) after the condition cleared, then hands it back.
    if expert_drives:
        driver.world = _StubWorld(speed)
        assert all(driver.act(None, expert, 0.1) == expert for _ in range(20))
        assert driver.act(None, expert, 0.1) == EgoControl(0.0, long)
        assert sum(driver.takeovers.values()) == 1  # onsets, not steps
