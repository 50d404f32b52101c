"""The expert's scenario mix: explicit probability bands per town, forced scenario and fallbacks recorded."""

import numpy as np

from data_engine.expert import ExpertDriver
from data_engine.sim.planner import RouteError
from tests.data_engine.sim.helpers import quiet_world

DRAWS = 200


def _plan_many(town: str, draws: int = DRAWS):
    """(expert, scenario records, the via-lane sets route_via was asked for) over ``draws`` first routes."""
    world = quiet_world(town)
    expert = ExpertDriver(world)
    calls = []
    real = world.planner.route_via

    def counting(rng, via, *args, **kwargs):
        calls.append(frozenset(via))
        return real(rng, via, *args, **kwargs)

    world.planner.route_via = counting
    expert.reset(np.random.default_rng(3))
    records = []
    for _ in range(draws):
        expert.plan_route()
        records.append(dict(getattr(expert, "last_scenario", None) or {}))  # (the old expert had none)
    return world, expert, records, calls


def _light_lanes(world) -> frozenset:
    return frozenset(ln.from_lane for ln in world.network.lanes if ln.is_connector and ln.tl_id is not None)


def test_a_town_without_stop_signs_gets_the_documented_share_of_light_routes():
    world, expert, records, calls = _plan_many("town01")
    assert not world.network.stop_sign_lanes
    p_light = expert.config.via_traffic_light_probability
    share = sum(c == _light_lanes(world) for c in calls) / DRAWS  # forced signalised routes asked for
    # 20 % +- 4.5 sigma over 200 draws; the old sliding band gave p_stop + p_light = 70 %.
    assert abs(share - p_light) < 4.5 * np.sqrt(p_light * (1 - p_light) / DRAWS)
    drawn = [r["scenario"] for r in records]
    assert drawn.count("stop_sign") == 0 and drawn.count("traffic_light") == len(calls)
    for r in records:  # the record says which band u fell in
        assert r["scenario"] == ("traffic_light" if 0.5 <= r["u"] < 0.7 else "random")


def test_a_town_with_stop_signs_keeps_both_bands():
    world, expert, records, _ = _plan_many("procedural:1", draws=120)
    assert world.network.stop_sign_lanes
    for r in records:
        expected = "stop_sign" if r["u"] < 0.5 else "traffic_light" if r["u"] < 0.7 else "random"
        assert r["scenario"] == expected
        assert r["route"] == (r["scenario"] if r["fallback"] is None else "random")
    assert len(expert.scenario_log) == 1  # every plan without start_lane starts a new episode's log


def test_a_route_fallback_is_recorded_and_counted():
    world = quiet_world("procedural:1")
    expert = ExpertDriver(world)

    def failing(*args, **kwargs):
        raise RouteError("no route through the requested lanes")

    world.planner.route_via = failing
    expert.reset(np.random.default_rng(0))
    route = expert.plan_route()
    forced = 0
    for _ in range(20):
        start = int(route.lanes[-1])
        route = expert.plan_route(start_lane=start)
        assert int(route.lanes[0]) == start  # the random fallback still starts where the car is
        forced += expert.last_scenario["scenario"] != "random"
    log = expert.scenario_log
    assert len(log) == 21
    assert expert.scenario_fallbacks == sum(r["fallback"] is not None for r in log) > 0
    assert forced <= expert.scenario_fallbacks
    for r in log:
        assert (r["fallback"] is not None) == (r["scenario"] != "random")
        assert r["route"] == "random"
        if r["fallback"]:
            assert r["fallback"].startswith("RouteError: no route")
