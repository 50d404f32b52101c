"""On-policy perception data: an agent driving on a perception checkpoint's predictions inside the data engine.

``perception_driver`` is a :class:`data_engine.drivers.Driver` factory. With it, ``mtarl-data generate``
(or a perception plan's generation) records the states the deployed system visits, with the
ground-truth labels, while the expert keeps the wheel whenever the agent would leave its lane, run
a constraint or stand still for nothing (``data_engine.drivers.SupervisedDriver``):

    mtarl-data generate --town town03 --episodes 20 --out data/onpolicy-town03 \\
        --driver factory=policy.onpolicy:perception_driver \\
        --driver 'options={"checkpoint": "runs/perception-v4/best.pt", "agent": "rule"}'

Options: ``checkpoint`` (required), ``agent`` (``"rule"`` or ``"sac:PATH"``, default ``"rule"``),
``device`` (default ``"cpu"``). The observation is the env's (``policy.env.build_observation``
from the predicted affordances, the ego's speed and the executed previous control), so the agent
drives exactly as it does in ``DrivingEnv(observation="predicted")``.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import torch

from data_engine.sensors.rig import SensorFrame, SensorRig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World
from perception.evaluate import sha256_file
from policy.env import (
    build_observation,
    load_predictor,
    observation_space,
    predict_affordances,
    route_curvature,
    sensors_of_checkpoint,
)

logger = logging.getLogger(__name__)

OPTIONS = ("checkpoint", "agent", "device")


def _check_sensors(rig: SensorRig, state: dict[str, Any], checkpoint: Path) -> None:
    """The generation's cameras and LiDAR must be what the network was trained on (else its inputs differ)."""
    trained, source = sensors_of_checkpoint(state)
    if trained is None:
        logger.warning("%s: %s; cannot check that the generation's sensors match its training data", checkpoint,
                       source)
        return
    mine = json.loads(json.dumps(asdict(rig.config)))
    for key in ("camera", "lidar_config"):
        if key in trained and trained[key] != mine.get(key):
            changed = sorted(k for k in set(trained[key]) | set(mine.get(key, {}))
                             if trained[key].get(k) != mine.get(key, {}).get(k))
            raise ValueError(f"{checkpoint}: the generation's sensors differ from the checkpoint's training data "
                             f"({source}) in {key} fields {changed}; generate with the same --camera / --lidar "
                             "settings (or without --tiny)")


class PerceptionDriver:
    """An ``Agent`` (policy.agents) on the affordances a frozen perception checkpoint predicts from the rig."""

    def __init__(self, world: World, rig: SensorRig, checkpoint: str | Path, agent: str = "rule",
                 device: str = "cpu") -> None:
        from policy.agents import load_agent

        self.world = world
        self.rig = rig
        self.checkpoint = Path(checkpoint)
        self.predictor, state = load_predictor(self.checkpoint, device)
        _check_sensors(rig, state, self.checkpoint)
        if agent == "expert":
            raise ValueError("perception_driver: agent 'expert' drives on the truth, not on perception; use the "
                             "data engine's default driver")
        self.agent_spec = agent
        self.agent = load_agent(agent)
        space = observation_space()
        self._low, self._high = space.low, space.high
        self._describe = {"checkpoint": str(self.checkpoint), "checkpoint_sha256": sha256_file(self.checkpoint),
                          "agent": agent, "variant": state["model_config"].variant}

    def reset(self, seed: int) -> None:
        self.agent.reset(seed)

    def act(self, sensors: SensorFrame | None, dt: float) -> EgoControl:
        frame = sensors if sensors is not None else self.rig.read()
        aff = self.world.affordances()  # only the route's target point and command: what the env gives the agent
        with torch.inference_mode():
            predicted = predict_affordances(self.predictor, self.rig, frame, aff.target_point)
        prev = self.world.ego.prev_control  # the executed control (the expert's while it holds the wheel)
        obs = build_observation(predicted, self.world.ego.speed, np.array([prev.steer, prev.long], np.float32))
        np.clip(obs, self._low, self._high, out=obs)
        info = {"command": int(aff.command), "route_curvature": route_curvature(self.world),
                "speed_limit": float(aff.speed_limit)}
        action = self.agent.act(obs, info)
        return EgoControl(float(action[0]), float(action[1]))

    def describe(self) -> dict[str, Any]:
        return dict(self._describe)


def perception_driver(world: World, rig: SensorRig, options: Mapping[str, Any]) -> PerceptionDriver:
    """``DriverConfig.factory`` "policy.onpolicy:perception_driver" (options: see the module docstring)."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise ValueError(f"perception_driver: unknown option(s) {unknown} (expected some of {list(OPTIONS)})")
    if "checkpoint" not in options:
        raise ValueError("perception_driver: options need 'checkpoint' (a perception best.pt)")
    return PerceptionDriver(world, rig, options["checkpoint"], agent=str(options.get("agent", "rule")),
                            device=str(options.get("device", "cpu")))
