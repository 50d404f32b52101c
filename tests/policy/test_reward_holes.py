"""Regression tests for the reward / env holes a red team found by driving the env adversarially.

Each builds the scene on a real World (procedural town, no traffic) and checks the rewarded values:
- standing at a red light, weaving in its stop zone,
- creeping through a stop sign,
- the speed observation above 15 m/s,
- a teleported ego,
- the no-progress count of a car that never moves or only creeps,
- parking far before a stop sign (R1), constraints the observation cannot show (R4).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from data_engine.affordances import Affordances
from data_engine.sim.vehicle import EgoVehicleConfig
from policy.env import (
    SPEED_SCALE,
    DrivingEnv,
    EnvConfig,
    Termination,
    build_observation,
    constraint_observable,
    decode_observation,
)
from policy.reward import RewardConfig, RewardInputs, compute_reward
from tests.policy.helpers import TINY, find_connector, free_start, route_through

BRAKE = np.array([0.0, -1.0], dtype=np.float32)
COAST = np.array([0.0, 0.0], dtype=np.float32)


def make(**overrides: object) -> DrivingEnv:
    cfg = TINY | {"town": "procedural:3", "num_vehicles": 0, "pedestrians": False} | overrides
    return DrivingEnv(EnvConfig(**cfg))  # type: ignore[arg-type]


def _at_line(env: DrivingEnv, *, light: bool, gap: float, speed: float = 0.0) -> int:
    """Reset on a route through a light (or stop-sign) connector with the front ``gap`` m before its line."""
    net = env.world.network
    conn = find_connector(net, light=light, stop=None if light else True)
    env.reset(seed=0, options={"route": route_through(net, conn)})
    world = env.world
    world.place_ego(world.route.lane_entry_s[1] - world.ego.cfg.length / 2.0 - gap, speed=speed)
    if light:
        lane = net.lanes[conn]
        program = net.traffic_lights[lane.tl_id]
        red = next(i for i, (_, st) in enumerate(program.phases) if st[lane.link_index] in "r")
        world.signals.set_phase(lane.tl_id, red)
        world.invalidate()
    return conn


def test_standing_at_a_red_light_earns_the_bonus_for_one_second_only() -> None:
    env = make()
    _at_line(env, light=True, gap=1.5)
    assert env.world.stopping_constraint().kind == "red_light"
    rules, totals = [], []
    for _ in range(40):
        _, reward, terminated, truncated, info = env.step(BRAKE)
        assert not (terminated or truncated)
        assert env.world.stopping_constraint().kind == "red_light"
        rules.append(info["reward_rule"])
        totals.append(reward)
    # The paper's bonus on every step made standing worth 3.35 per step; now 10 steps (1 s) per stop.
    assert rules[:10] == pytest.approx([1.5] * 10) and rules[10:] == pytest.approx([0.0] * 30)
    assert sum(rules) == pytest.approx(15.0)
    assert max(totals[10:]) < 2.0  # lane 1.2 + speed <= 0.65: below driving (~1.8-2.2 per step)


def test_weaving_inside_the_stop_zone_does_not_pay_the_bonus_again() -> None:
    """Steering hard left and right at creep speed before a red line: odometer without progress.

    The ledger's stand point was odometer + distance, so ~2 m of weaving made the same line a new stop and paid
    its bonus again (1.8 here before the front crossed the line); in route progress the line stays put.
    """
    env = make()
    _at_line(env, light=True, gap=1.95)
    for _ in range(12):
        env.step(BRAKE)
    odometer, progress = env.world.odometer, env.world.route_progress
    again = 0.0
    for t in range(200):
        steer = 1.0 if (t // 8) % 2 == 0 else -1.0
        creep = 0.3 if env.world.ego.speed < 0.9 and t % 8 < 6 else -1.0
        _, _, terminated, truncated, info = env.step(np.array([steer, creep], dtype=np.float32))
        again += max(info["reward_rule"], 0.0)
        if terminated or truncated:
            break
    assert env.world.odometer - odometer > 2.0 > env.world.route_progress - progress  # it did weave
    assert again == 0.0


def test_creeping_through_a_stop_sign_earns_no_bonus_the_stop_does() -> None:
    env = make()
    _at_line(env, light=False, gap=1.8, speed=0.12)
    world = env.world
    assert world.stopping_constraint().kind == "stop_sign"
    creeping = []
    for _ in range(10):  # ~0.12 m/s (drag only): above the world's completed-stop threshold of 0.1 m/s
        _, _, _, _, info = env.step(COAST)
        assert 0.1 < world.ego.speed < 0.13 and world.stopping_constraint().kind == "stop_sign"
        creeping.append(info["reward_rule"])
    assert max(creeping) <= 0.0  # was 1.5 * (1 - 0.12 / 1.0) = 1.32 per step
    stopped = []
    for _ in range(15):
        _, _, _, _, info = env.step(BRAKE)
        stopped.append(info["reward_rule"])
    # The stop below 0.1 m/s completes the sign (the constraint goes) and is what earns the bonus, 1 s of it.
    assert world.stopping_constraint() is None and world.affordances().stop_sign == 0
    assert stopped[:10] == pytest.approx([1.5] * 10) and stopped[10:] == pytest.approx([0.0] * 5)


def test_speed_observation_does_not_saturate_below_the_top_speed() -> None:
    assert SPEED_SCALE == EgoVehicleConfig().max_speed
    aff = np.zeros(9)
    for v in (13.89, 20.0, 24.0):
        obs = build_observation(aff, v, np.zeros(2, dtype=np.float32))
        assert obs[9] < 1.0 and decode_observation(obs)["speed"] == pytest.approx(v, rel=1e-6)
    env = make()
    free_start(env)
    env.world.place_ego(env.world.route_progress + 5.0, speed=20.0)
    obs, *_ = env.step(COAST)
    assert obs[9] == pytest.approx(env.world.ego.speed / SPEED_SCALE, rel=1e-6) and obs[9] < 1.0


def test_place_ego_between_steps_is_not_rewarded_as_progress() -> None:
    env = make()
    free_start(env)
    for _ in range(5):
        env.step(np.array([0.0, 0.5], dtype=np.float32))
    world = env.world
    world.place_ego(world.route_progress + 30.0, speed=world.ego.speed)  # a harness teleports the ego
    _, _, _, _, info = env.step(COAST)
    # Driven in 0.1 s at < 2 m/s: < 0.2 m, i.e. R_prog < 0.08 (was 0.4 x 30 m = 12).
    assert 0.0 <= info["reward_prog"] < 0.1
    obs = env.sync()  # explicit form, for harnesses; the observation of the moved state
    assert obs.shape == (12,)
    _, _, _, _, info = env.step(COAST)
    assert 0.0 <= info["reward_prog"] < 0.1


def test_a_car_that_never_moves_ends_after_exactly_no_progress_steps() -> None:
    env = make(no_progress_steps=12)  # a fresh env: its world has never been asked for the counter
    free_start(env)
    for k in range(1, 30):  # noqa: B007 (k is checked after the loop)
        _, _, terminated, _, info = env.step(BRAKE)
        if terminated:
            break
    assert k == 12 and info["termination"] == Termination.NO_PROGRESS and info["reward_event"] == -50.0


def test_a_creeping_car_ends_with_no_progress() -> None:
    env = make()  # the default 50 steps; the world needs 2.5 m of progress in them (0.5 m/s on average)
    free_start(env)
    env.world.place_ego(env.world.route_progress + 1.0, speed=0.3)
    for k in range(1, 80):  # noqa: B007
        _, _, terminated, _, info = env.step(COAST)  # drag only: ~0.3 m/s, 1.5 m in 5 s
        if terminated:
            break
    assert info["termination"] == Termination.NO_PROGRESS and k == 50
    assert 1.0 < info["distance_m"] < 2.5


def test_parking_far_before_a_stop_sign_is_not_moving() -> None:
    """Red team R1: SAC stood 14-28 m before a stop sign until the time cap, ~1.4 per step with no risk,
    because any stopping constraint within 30 m made I_free 0. Now only one within hold_distance (6 m) does."""
    env = make()
    _at_line(env, light=False, gap=18.0)
    world = env.world
    c = world.stopping_constraint()
    assert c.kind == "stop_sign" and 17.0 < c.distance < 19.0
    progs, totals = [], []
    for _ in range(20):
        _, reward, terminated, truncated, info = env.step(BRAKE)
        assert not (terminated or truncated)
        progs.append(info["reward_prog"])
        totals.append(reward)
    assert world.ego.speed < 0.01 and world.stopping_constraint().kind == "stop_sign"
    assert progs[-10:] == pytest.approx([-0.4] * 10)  # the "not moving" penalty (was 0.0)
    assert max(totals[-10:]) < 1.2  # was ~1.6: lane 1.2 + speed 0.4 (v_des 8.5 m/s)
    # Standing where the expert stands at a red light (4 m before the line) is still held: no penalty.
    _at_line(env, light=True, gap=4.0)
    for _ in range(5):
        _, _, _, _, info = env.step(BRAKE)
    c = env.world.stopping_constraint()
    assert c.kind == "red_light" and 3.5 < c.distance < 4.5 and info["reward_prog"] == 0.0


def test_a_red_light_wait_is_held_by_the_counter_and_the_reward_alike() -> None:
    """A red light turns green by itself: within its window (the lookahead D by default) standing is waiting for
    the world's no-progress counter *and* for I_free (RewardInputs.hold_window = World.hold_distance); with the
    15 m window of 2026-12-24 (``no_progress_light_hold=15``) 18 m short is "not moving" for both."""
    for hold, cases in ((None, ((10.0, 0.0, False), (18.0, 0.0, False), (26.0, 0.0, False))),
                        (15.0, ((10.0, 0.0, False), (18.0, -0.4, True)))):
        env = make() if hold is None else make(no_progress_light_hold=hold)
        for gap, prog, counted in cases:
            _at_line(env, light=True, gap=gap)
            world = env.world
            start = world.no_progress_steps
            for _ in range(20):
                _, _, terminated, truncated, info = env.step(BRAKE)
                assert not (terminated or truncated)
            c = world.stopping_constraint()
            assert c.kind == "red_light" and abs(c.distance - gap) < 1.0 and world.ego.speed < 0.01
            assert info["reward_prog"] == pytest.approx(prog), (hold, gap)
            assert (world.no_progress_steps > start + 5) is counted, (hold, gap)


def test_waiting_far_back_at_a_red_light_earns_less_than_waiting_at_the_line() -> None:
    """With the red-light window over the whole lookahead, standing 26 m short is not "not moving", yet it must not
    pay: v_des there is ~10 m/s (the stopping profile), so R_speed is low, while at the line v_des is ~0 and
    tracking it pays (no incentive to stop far back and wait out the phase)."""
    env = make()
    means = {}
    for gap in (3.0, 26.0):
        _at_line(env, light=True, gap=gap)
        rewards = [env.step(BRAKE)[1] for _ in range(20)][-10:]
        assert env.world.stopping_constraint().kind == "red_light" and env.world.ego.speed < 0.01
        means[gap] = sum(rewards) / len(rewards)
    assert means[26.0] < means[3.0] - 0.2, means


def _aff(**overrides: float) -> Affordances:
    base = dict(lateral_distance=0.0, relative_angle=0.0, vehicle_distance=30.0, traffic_light_distance=30.0,
                stop_sign_distance=30.0, pedestrian_distance=30.0, red_light=0, stop_sign=0, hazard_stop=0,
                command=0, speed_limit=13.89, in_junction=False, target_point=(5.0, 0.0))
    return Affordances(**(base | overrides))  # type: ignore[arg-type]


def test_constraints_the_observation_cannot_show_do_not_shape_the_reward() -> None:
    """Red team R4: a held crossing movement (JUNCTION_YIELD) or a walker beside the route is in none of the
    observation's entries, yet capped v_des and charged R_rule; now they only hold the car (I_free)."""
    assert not constraint_observable("junction_yield", 8.0, _aff())
    assert not constraint_observable("pedestrian", 12.0, _aff())  # beside the route: pedestrian_distance 30
    assert constraint_observable("pedestrian", 12.0, _aff(pedestrian_distance=12.0))  # in the path corridor
    assert constraint_observable("red_light", 9.0, _aff(red_light=1, traffic_light_distance=9.0))
    assert constraint_observable("vehicle", 6.0, _aff(vehicle_distance=6.0))
    assert constraint_observable(None, None, _aff())
    cfg = RewardConfig()
    base = dict(lateral_distance=0.0, relative_angle=0.0, prev_relative_angle=0.0, speed=8.0, free_speed=12.0,
                speed_limit=13.89, steer=0.0, prev_steer=0.0, progress_delta=0.8)
    for kind in ("junction_yield", "pedestrian"):
        seen = compute_reward(cfg, RewardInputs(**base, constraint_distance=9.0, constraint_kind=kind))
        unseen = compute_reward(cfg, RewardInputs(**base, constraint_distance=9.0, constraint_kind=kind,
                                                  constraint_observable=False))
        # v_des: the free-road 12 m/s, not sqrt(2 * 2 * 9) = 6 m/s (the old cap)
        assert unseen.speed == pytest.approx(0.65 * (1 - 4.0 / 13.89)), kind
        assert seen.speed == pytest.approx(0.65 * (1 - 2.0 / 13.89)), kind
        assert unseen.rule == 0.0
    seen = compute_reward(cfg, RewardInputs(**base, constraint_distance=9.0, constraint_kind="pedestrian"))
    assert seen.rule == pytest.approx(-1.8 * (1 - 9.0 / 15.0) * 8.0 / 13.89)  # the walker in the path: charged
    standing = base | {"speed": 0.0, "progress_delta": 0.0}
    held = compute_reward(cfg, RewardInputs(**standing, constraint_distance=4.0, constraint_kind="junction_yield",
                                            constraint_observable=False))
    assert held.prog == 0.0 and held.rule == 0.0  # yielding to the unseen crossing car is not "not moving"


def test_env_does_not_cap_v_des_for_a_junction_yield() -> None:
    """The env marks a JUNCTION_YIELD unobservable: its speed term tracks the free-road target (town03 traffic)."""
    from policy.agents import ExpertAgent
    from policy.reward import desired_speed, speed_reward, v_max

    env = DrivingEnv(EnvConfig(town="town03", num_vehicles=60, pedestrians=False))
    agent = ExpertAgent(env)
    cfg, world = env.config.reward, env.world

    def yield_met(seed: int) -> tuple[dict, object] | None:
        obs, info = env.reset(seed=seed)
        agent.reset(seed)
        for _ in range(1500):
            obs, _, terminated, truncated, info = env.step(agent.act(obs, info))
            c = world.stopping_constraint()
            if c is not None and c.kind == "junction_yield" and world.ego.speed > 0.3:
                return info, c
            if terminated or truncated:
                return None
        return None

    # (which seeds meet one depends on the traffic; the first of a few that does)
    found = next((met for met in map(yield_met, range(1, 6)) if met is not None), None)
    if found is None:
        pytest.fail("no junction yield met while moving in 1500 steps of seeds 1-5")
    info, c = found
    vmax = v_max(cfg, info["speed_limit"])
    free = speed_reward(cfg, world.ego.speed, world.desired_speed(), vmax)
    capped = speed_reward(cfg, world.ego.speed, desired_speed(cfg, world.desired_speed(), c.distance), vmax)
    assert info["reward_speed"] == pytest.approx(free) and abs(free - capped) > 0.05  # capped: the old value


def test_a_dead_end_destination_truncates_a_replanning_episode() -> None:
    """Red team R9: with replanning (training) a destination with no route onwards terminated the episode, so
    the +100 was worth less than staying alive; now it truncates (bootstrap). Without replanning it terminates."""
    for replan, terminal in ((True, False), (False, True)):
        env = DrivingEnv(EnvConfig(town="town03", num_vehicles=0, pedestrians=False, replan_at_destination=replan))
        route = env.world.planner.build_route([env.world.network.lane_by_id["6_1"]])  # a dead end (town03)
        env.reset(seed=0, options={"route": route})
        world = env.world
        world.place_ego(route.length - 9.0 - world.ego.cfg.length / 2, speed=4.0)
        for _ in range(60):
            _, _, terminated, truncated, info = env.step(np.array([0.0, 0.2], dtype=np.float32))
            if terminated or truncated:
                break
        assert info["termination"] == Termination.ROUTE_COMPLETED and info["reward_event"] == 100.0
        assert (terminated, truncated) == (terminal, not terminal), replan
        assert info["routes_completed"] == 1


def test_a_crash_at_the_goal_earns_the_crash_not_the_destination_too(monkeypatch) -> None:
    """Red team 2026-12-25: a collision in the sim step that also reached the destination paid -100 + 100 = 0."""
    from data_engine.sim.events import Event, EventKind

    env = make()
    env.reset(seed=2)
    world = env.world
    world.place_ego(world.route.length - 12.0, speed=5.0)
    step = world.step

    def crash_at_the_goal(control):
        result = step(control)
        if any(e.kind == EventKind.DESTINATION for e in result.events):
            crash = Event(EventKind.COLLISION_VEHICLE, result.step, world.ego.speed)
            result = dataclasses.replace(result, events=(*result.events, crash))
        return result

    monkeypatch.setattr(world, "step", crash_at_the_goal)
    for _ in range(60):
        _, _, terminated, _, info = env.step(np.array([0.0, 0.3], dtype=np.float32))
        if terminated:
            break
    assert info["termination"] == Termination.COLLISION_VEHICLE
    assert "destination_reached" in [e["kind"] for e in info["events"]]
    assert info["reward_event"] == -100.0 and info["routes_completed"] == 0


def test_standing_still_earns_no_route_progress() -> None:
    """Red team 2026-12-25: progress behind the car's projection (after cutting a corner) crept up by the 0.02 m
    slack every sim step while the car stood, which read as moving (no 'not moving' penalty)."""
    env = make()
    free_start(env)
    world = env.world
    for _ in range(10):
        env.step(np.array([0.0, 0.5], dtype=np.float32))
    world._progress -= 1.0  # the gap a corner cut leaves between credited progress and the projection
    while world.ego.speed > 0.0:
        env.step(BRAKE)
    before = world.route_progress
    for _ in range(5):
        env.step(BRAKE)
    assert world.route_progress == before
