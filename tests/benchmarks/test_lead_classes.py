"""benchmarks/lead_classes.py: episode ids, the plan's episode sources, the lead kind on a real world, the summary."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from lead_classes import episode_sources, lead_kind, parse_episode_id, replay_episode, summarise

from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.world import World, WorldConfig

ROOT = Path(__file__).resolve().parents[2]


def test_episode_ids_and_the_plans_episode_sources() -> None:
    assert parse_episode_id("town01/v60/s165440881/raee6776a97") == ("town01", 60, 165440881)
    assert parse_episode_id("procedural:23/v40/s42/rabc") == ("procedural:23", 40, 42)
    with pytest.raises(ValueError, match="not town"):
        parse_episode_id("town01/60/165440881")
    sources = episode_sources(ROOT / "perception" / "plans" / "smoke.json")
    assert sources
    for (town, vehicles, seed), (config, spec) in sources.items():
        assert (spec.town, spec.vehicles, spec.seed) == (town, vehicles, seed) and town in config.towns
    config, spec = next(iter(sources.values()))
    replayed = replay_episode(config, spec, {1, 3})
    assert set(replayed) == {1, 3}
    for value in replayed.values():
        assert set(value) == {"vehicle_distance", "lead", "lane_change"} and isinstance(value["lane_change"], bool)
        assert (value["lead"] is None) == (value["vehicle_distance"] >= 30.0)


def test_lead_kind_names_a_parked_car_on_the_route_and_none_without_a_lead() -> None:
    world = World.from_config(WorldConfig(town="procedural:1", traffic=TrafficConfig(num_vehicles=0),
                                          pedestrian_crossings_per_minute=0.0, ambient_pedestrians_per_minute=0.0))
    world.reset(3)
    assert lead_kind(world) is None  # no traffic, no parked car in the path
    x, y, heading = world.extended_route.point_at(world.route_frame().s + 15.0)
    world.add_parked_vehicle(x, y, heading)
    assert lead_kind(world) == {"kind": "parked", "lead_speed": 0.0}
    assert 10.0 < world.affordances().vehicle_distance < 15.0


def test_summary_per_kind_and_distance() -> None:
    rows = [{"true": 12.0, "pred": 29.0, "kind": "past_a_junction", "lead_speed": 3.0},
            {"true": 14.0, "pred": 14.5, "kind": "past_a_junction", "lead_speed": 0.0},
            {"true": 4.0, "pred": 4.0, "kind": "same_road", "lead_speed": 0.0}]
    summary = summarise(rows)
    junction = summary["past_a_junction"]
    assert junction["10-20"]["n"] == 2 and junction["10-20"]["read_absent_pct"] == 50.0
    assert junction["10-20"]["mae"] == pytest.approx((17.0 + 0.5) / 2)
    assert junction["moving"]["n"] == 1 and junction["standing"]["n"] == 1
    assert summary["same_road"]["0-10"]["mae"] == 0.0 and summary["parked"]["all"] == {"n": 0}
