"""Every world config reloads from its saved JSON (to_dict -> JSON -> from_dict), and bad input names the field."""

import json

import pytest

from data_engine.expert import ExpertConfig
from data_engine.sim.procedural import ProceduralTownConfig
from data_engine.sim.props import PropsConfig
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoVehicleConfig
from data_engine.sim.world import WorldConfig


@pytest.mark.parametrize("config", [
    WorldConfig(town="town01", traffic=TrafficConfig(num_vehicles=7, speed_factor_range=(0.8, 0.9)), dt=0.1),
    TrafficConfig(num_vehicles=3), EgoVehicleConfig(), PropsConfig(buildings=False), ProceduralTownConfig(seed=4),
    ExpertConfig(replan=False, noise_duration=(0.2, 0.4), stop_at_route_end=False),
])
def test_config_round_trips_through_json(config):
    again = type(config).from_dict(json.loads(json.dumps(config.to_dict())))
    assert again == config


def test_world_config_from_dict_rejects_unknown_fields_by_name():
    data = WorldConfig().to_dict()
    data["traffic"]["num_vehicels"] = 3
    with pytest.raises(ValueError, match="num_vehicels"):
        WorldConfig.from_dict(data)
    with pytest.raises(ValueError, match="dt"):
        WorldConfig.from_dict({"dt": 0.5})
