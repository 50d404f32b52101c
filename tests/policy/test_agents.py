"""Agents: CAL's controller states on hand-built observations, and every agent driving a real env."""

from __future__ import annotations

import math

import numpy as np
import pytest

from data_engine.sim.planner import RoadOption
from policy.agents import Agent, CALConfig, ExpertAgent, RandomAgent, RuleBasedAgent, SACAgent, load_agent
from policy.env import DrivingEnv, EnvConfig
from tests.policy.helpers import TINY, obs_of

STRAIGHT = {"command": int(RoadOption.LANEFOLLOW)}


def act(agent: RuleBasedAgent, speed: float, info: dict | None = None, **aff: float) -> np.ndarray:
    return agent.act(obs_of(speed, **aff), info or STRAIGHT)


def test_hazard_stop_brakes_fully() -> None:
    agent = RuleBasedAgent()
    a = act(agent, 8.0, hazard_stop=1, vehicle_distance=10.0)
    assert agent.state == "hazard_stop" and a[1] == pytest.approx(-1.0)


def test_red_light_uses_cals_braking_law_near_the_line() -> None:
    agent = RuleBasedAgent()
    a = act(agent, 8.0, red_light=1, traffic_light_distance=6.0)
    assert agent.state == "red_light" and a[1] == pytest.approx(-0.8 * 8.0 * 3.6 / 30.0, rel=1e-4)
    a = act(agent, 1.0, red_light=1, traffic_light_distance=2.0)  # below 5 km/h: full brake
    assert agent.state == "red_light" and a[1] == pytest.approx(-1.0)
    # Far from the line the red state waits until CAL's law would stop the car 2 m before it.
    act(agent, 8.0, red_light=1, traffic_light_distance=25.0)
    assert agent.state == "cruising"
    reach = agent._stopping_law_distance(8.0 * 3.6) + 2.0 + 0.8
    assert 8.0 < reach < 14.0
    act(agent, 8.0, red_light=1, traffic_light_distance=reach - 0.1)
    assert agent.state == "red_light"


def test_stop_sign_state() -> None:
    agent = RuleBasedAgent()
    a = act(agent, 5.0, stop_sign=1, stop_sign_distance=4.0)
    assert agent.state == "stop_sign" and a[1] < -0.4
    act(agent, 0.0, stop_sign=0, stop_sign_distance=1.0)  # the stop is done: the flag is off, go
    assert agent.state == "cruising"


def test_over_the_limit_brakes() -> None:
    agent = RuleBasedAgent()
    a = act(agent, 14.9)  # 53.6 km/h > 43.2 + 10
    assert agent.state == "over_limit" and a[1] == pytest.approx(-0.3 * 14.9 * 3.6 / 30.0, rel=1e-4)
    act(agent, 14.0)  # 50.4 km/h: over the cruise target but inside CAL's 10 km/h margin
    assert agent.state == "cruising"
    a = act(agent, 6.0, info={"command": int(RoadOption.RIGHT)})  # 21.6 km/h > turn limit 16 + 2
    assert agent.state == "over_limit" and a[1] < 0
    act(agent, 6.0)
    assert agent.state == "cruising"


def test_following_optimal_velocity_law_and_no_braking() -> None:
    cfg = CALConfig()
    agent = RuleBasedAgent(cfg)
    d, v = 15.0, 4.0
    a = act(agent, v, vehicle_distance=d)
    target = 43.2 * (1 - math.exp(-(3.0 / 43.2) * d + 0.5))
    error = target - v * 3.6
    kp, ki, _ = cfg.follow_pid
    assert agent.state == "following"
    assert a[1] == pytest.approx(min(kp * error + ki * error * 0.1, 0.8), rel=1e-4)
    # Closing in fast on a near leader: the PID output is negative -> zero throttle, but never a brake.
    agent.reset(0)
    a = act(agent, 8.0, vehicle_distance=6.0)
    assert agent.state == "following" and a[1] == 0.0


def test_cruising_pid() -> None:
    cfg = CALConfig()
    agent = RuleBasedAgent(cfg)
    a = act(agent, 11.0)
    error = 43.2 - 39.6
    kp, ki, _ = cfg.cruise_pid
    assert agent.state == "cruising" and a[1] == pytest.approx(kp * error + ki * error * 0.1, rel=1e-4)
    assert act(agent, 2.0)[1] == pytest.approx(0.8)  # throttle clipped at CAL's 0.8


def test_stanley_lateral_control() -> None:
    cfg = CALConfig()
    agent = RuleBasedAgent(cfg)
    a = act(agent, 5.0, lateral_distance=0.5)  # left of the centre -> steer right (negative)
    delta = math.atan2(3.0 * 0.5, 5.0)
    raw = delta / math.radians(35.0)
    assert a[0] == pytest.approx(-(raw - 0.1 * math.exp(-0.1 * raw)), rel=1e-4)
    a = act(agent, 5.0, relative_angle=-0.2)  # heading right of the lane -> steer left
    assert a[0] > 0
    assert act(agent, 5.0, lateral_distance=0.01)[0] == 0.0  # inside CAL's damping dead band
    assert act(agent, 0.0, lateral_distance=1.0)[0] == 0.0  # standing: no steering


def test_rule_agent_drives_a_procedural_route_without_violations() -> None:
    env = DrivingEnv(EnvConfig(**TINY, num_vehicles=0, pedestrians=False))
    agent = load_agent("rule", env)
    assert isinstance(agent, RuleBasedAgent) and isinstance(agent, Agent)
    obs, info = env.reset(seed=0)
    agent.reset(0)
    states, distance = set(), 0.0
    for _ in range(600):
        obs, _, terminated, _truncated, info = env.step(agent.act(obs, info))
        states.add(agent.state)
        distance = info["distance_m"]
        assert not terminated, info["termination"]
    assert distance > 150.0 and "cruising" in states and {"red_light", "stop_sign"} & states


def test_expert_agent_drives_and_never_replans_itself() -> None:
    env = DrivingEnv(EnvConfig(**TINY, num_vehicles=4))
    agent = load_agent("expert", env)
    assert isinstance(agent, ExpertAgent)
    obs, info = env.reset(seed=4)
    agent.reset(4)
    for _ in range(300):
        obs, _, terminated, _truncated, info = env.step(agent.act(obs, info))
        assert not terminated, info["termination"]
    assert info["distance_m"] > 30.0 and agent.driver.replans == 0


def test_random_agent_is_seeded_and_bounded() -> None:
    a, b = RandomAgent(3), RandomAgent(0)
    b.reset(3)
    x = np.stack([a.act(np.zeros(12), {}) for _ in range(50)])
    y = np.stack([b.act(np.zeros(12), {}) for _ in range(50)])
    assert np.array_equal(x, y) and x.dtype == np.float32 and np.all(np.abs(x) <= 1.0) and x.std() > 0.3


def test_load_agent_specs(tmp_path) -> None:
    from stable_baselines3 import SAC

    env = DrivingEnv(EnvConfig(**TINY, num_vehicles=0))
    assert isinstance(load_agent("random", env), RandomAgent)
    with pytest.raises(ValueError, match="unknown agent"):
        load_agent("ppo:x", env)
    with pytest.raises(FileNotFoundError, match="not found"):
        load_agent(f"sac:{tmp_path / 'missing.zip'}", env)
    model = SAC("MlpPolicy", env, learning_starts=10, buffer_size=100, policy_kwargs={"net_arch": [8]}, seed=0)
    model.save(tmp_path / "sac.zip")
    agent = load_agent(f"sac:{tmp_path / 'sac.zip'}", env)
    assert isinstance(agent, SACAgent)
    obs, info = env.reset(seed=0)
    action = agent.act(obs, info)
    expected, _ = model.predict(obs, deterministic=True)
    assert action.shape == (2,) and np.allclose(action, expected)
    # The contract's one-argument form: only the expert needs the env.
    without_env = load_agent(f"sac:{tmp_path / 'sac.zip'}")
    assert np.allclose(without_env.act(obs, info), expected)
    rule = load_agent("rule")
    assert isinstance(rule, RuleBasedAgent) and rule.config.dt == pytest.approx(0.1)
    assert isinstance(load_agent("random"), RandomAgent)
    with pytest.raises(ValueError, match="needs the DrivingEnv"):
        load_agent("expert")


def test_cal_config_validation() -> None:
    with pytest.raises(ValueError, match="dt"):
        CALConfig(dt=0.0)
    with pytest.raises(ValueError, match="stanley_k"):
        CALConfig(stanley_k=(1.0, 2.0))  # type: ignore[arg-type]
