"""CAL's controller in curves outside junctions: the route curvature ahead (info["route_curvature"]) limits its
speed. Town01 / Town02's corner curves (9.2 m radius) are lane-follow roads; at the 43 km/h cruise the car
drifted 0.9-1.1 m outward and its outer front corner crossed into the oncoming lane (rule agent off_lane on
town01_02 9/9, town01_03 7/9, town02_00 8/9, town02_01 4/9 episodes)."""

from __future__ import annotations

import math

import pytest

from data_engine.sim.planner import RoadOption
from policy.agents import CALConfig, RuleBasedAgent
from policy.env import CURVATURE_OFFSETS, DrivingEnv, EnvConfig, route_curvature
from tests.policy.helpers import obs_of

# Town01, the map corner at (0, 0): 5_0 runs west, -20_0 bends 81 deg right (north) over 13 m.
CORNER = ("5_0", ":5.20_0_0", "-20_0")
STRAIGHT = {"command": int(RoadOption.LANEFOLLOW)}


def _curvature(**at: float) -> list[float]:
    """A route_curvature list: 0 everywhere except {"d<metres>": kappa}."""
    values = dict.fromkeys(CURVATURE_OFFSETS, 0.0)
    for key, kappa in at.items():
        values[float(key[1:])] = kappa
    return [values[d] for d in CURVATURE_OFFSETS]


def test_curve_limit_is_the_lateral_acceleration_speed_reachable_by_braking() -> None:
    cfg = CALConfig()
    agent = RuleBasedAgent(cfg)
    assert agent.curve_limit_kmh(None) == math.inf and agent.curve_limit_kmh(_curvature()) == math.inf
    assert agent.curve_limit_kmh(_curvature(d0=1 / 9.2)) == pytest.approx(math.sqrt(3.0 * 9.2) * 3.6)
    assert agent.curve_limit_kmh(_curvature(d0=-1 / 9.2)) == pytest.approx(math.sqrt(3.0 * 9.2) * 3.6)
    far = agent.curve_limit_kmh(_curvature(d30=1 / 9.2))  # 30 m ahead: can still brake to it from 43 km/h
    assert far == pytest.approx(math.sqrt(3.0 * 9.2 + 2 * 2.0 * 30.0) * 3.6) and far > cfg.speed_limit_kmh
    # A kink sharper than the car can turn (town03's double-back reads 1.1-1.3 / m) counts as the tightest turn.
    assert agent.curve_limit_kmh(_curvature(d0=1.2)) == pytest.approx(math.sqrt(3.0 / 0.24) * 3.6)
    assert agent.curve_limit_kmh(_curvature(d0=0.0005)) == math.inf  # straight enough


def test_a_curve_ahead_brakes_like_a_turn_and_a_gentle_one_does_not() -> None:
    agent = RuleBasedAgent()
    a = agent.act(obs_of(12.0), STRAIGHT | {"route_curvature": _curvature(d9=-0.11)})
    assert agent.state == "over_limit" and a[1] < 0  # limit sqrt(3 / 0.11 + 2 * 2 * 9) = 28.6 km/h < 43.2 - 2
    agent.reset(0)
    a = agent.act(obs_of(12.0), STRAIGHT)
    assert agent.state == "cruising" and a[1] > 0
    a = agent.act(obs_of(12.0), STRAIGHT | {"route_curvature": _curvature(d0=1 / 60.0)})  # 60 m radius: 48 km/h
    assert agent.state == "cruising" and a[1] > 0


@pytest.fixture(scope="module")
def corner_env():
    env = DrivingEnv(EnvConfig(town="town01", num_vehicles=0, pedestrians=False, replan_at_destination=False,
                               max_episode_steps=400))
    net = env.world.network
    lanes = [net.lane_by_id[lane] for lane in CORNER]
    while len(lanes) < 7:  # on past the corner (single successors / the junction's first movement)
        lanes.append(net.lanes[lanes[-1]].successors[0])
    return env, env.world.planner.build_route(lanes)


def _reset(env, route):
    """Reset on ``route`` with the corner's light (5.20, at the corner's entry) green for the next 10+ s."""
    _, info = env.reset(seed=0, options={"route": route})
    net, signals = env.world.network, env.world.signals
    conn = net.lanes[net.lane_by_id[CORNER[1]]]
    phases = net.traffic_lights[conn.tl_id].phases
    green = max((k for k, (_, state) in enumerate(phases) if state[conn.link_index] in "Gg"),
                key=lambda k: phases[k][0])
    assert phases[green][0] >= 10.0
    signals.set_phase(conn.tl_id, green)
    return env.sync(), info


def test_route_curvature_reads_the_corner(corner_env) -> None:
    env, route = corner_env
    _reset(env, route)
    world = env.world
    world.place_ego(float(route.lane_entry_s[2]) - 9.0)  # 9 m before the corner
    kappa = route_curvature(world)
    assert len(kappa) == len(CURVATURE_OFFSETS)
    assert kappa[0] == pytest.approx(0.0, abs=1e-3)  # still straight under the car
    assert 1 / 12.0 < -min(kappa) < 1 / 5.0  # a right bend of 7-10 m radius ahead
    _, info = env.reset(seed=0, options={"route": route})
    assert info["route_curvature"] == pytest.approx(route_curvature(env.world))
    assert len(info["route_curvature"]) == len(CURVATURE_OFFSETS)


def test_rule_agent_takes_a_town01_corner_in_its_lane(corner_env) -> None:
    """From a 70 m run-up (12 m/s), the old controller entered the corner at 46 km/h and left its lane."""
    env, route = corner_env
    agent = RuleBasedAgent(CALConfig(dt=env.world.config.control_interval * env.world.dt))
    obs, info = _reset(env, route)
    agent.reset(0)
    entry = float(route.lane_entry_s[2])
    peak, speed_in = 0.0, None
    while env.world.route_frame().s < entry + 20.0:
        obs, _, terminated, truncated, info = env.step(agent.act(obs, info))
        assert not (terminated or truncated), info["termination"]
        s = env.world.route_frame().s
        assert agent.state != "red_light"
        if entry <= s <= entry + 13.0:
            peak = max(peak, abs(info["affordances"]["lateral_distance"]))
            speed_in = speed_in or info["speed_mps"]
    assert speed_in is not None and speed_in < 7.0  # ~20 km/h into a 9 m radius (was 12.7 m/s)
    assert peak < 0.7  # was 0.87 m when the outer front corner crossed the centre line
