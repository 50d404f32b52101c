"""DrivingEnv on a real World (tiny procedural town): API checks, layout, info contract, episode rules, seeding."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from data_engine.affordances import AFFORDANCE_NAMES, normalise_vector
from policy.env import DrivingEnv, EnvConfig, Termination, build_observation, decode_observation
from policy.reward import TERM_NAMES, RewardConfig
from tests.policy.conftest import TINY_SENSORS
from tests.policy.helpers import TINY, free_start

INFO_KEYS = {"distance_m", "route_completion", "routes_completed", "termination", "events", "affordances",
             "speed_mps", "position", "yaw", "step", *(f"reward_{t}" for t in TERM_NAMES)}


def make(**overrides: object) -> DrivingEnv:
    return DrivingEnv(EnvConfig(**(TINY | {"num_vehicles": 4} | overrides)))  # type: ignore[arg-type]


def test_config_validation_and_round_trip() -> None:
    with pytest.raises(ValueError, match="observation"):
        EnvConfig(observation="lidar")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="perception_checkpoint"):
        EnvConfig(observation="predicted")
    with pytest.raises(ValueError, match="error_model"):
        EnvConfig(observation="noisy")
    with pytest.raises(ValueError, match="max_episode_steps"):
        EnvConfig(max_episode_steps=0)
    cfg = EnvConfig(town="town01", num_vehicles=20, reward=RewardConfig(shaping="sparse"), safety_wrapper=True)
    again = EnvConfig.from_dict(json.loads(json.dumps(cfg.to_dict())))
    assert again == cfg and again.reward.shaping == "sparse"
    with pytest.raises(ValueError, match="unknown"):
        EnvConfig.from_dict({"town": "town01", "vehicles": 3})


def test_unknown_town_is_a_clear_error() -> None:
    with pytest.raises(Exception, match="no such built-in town"):
        DrivingEnv(EnvConfig(town="town99"))


def test_gymnasium_and_sb3_check_env() -> None:
    env = make()
    check_env(env, skip_render_check=True)
    sb3_check_env(make(), warn=True)


def test_observation_layout_and_info_contract() -> None:
    env = make()
    obs, info = env.reset(seed=3)
    assert obs.shape == (12,) and obs.dtype == np.float32
    assert INFO_KEYS <= set(info)
    truth = np.array([info["affordances"][n] for n in AFFORDANCE_NAMES])
    np.testing.assert_allclose(obs[:9], normalise_vector(truth), atol=1e-6)
    assert obs[9] == 0.0 and obs[10] == 0.0 and obs[11] == 0.0
    for _ in range(10):
        obs, reward, terminated, truncated, info = env.step(np.array([0.05, 0.6], dtype=np.float32))
    assert not (terminated or truncated)
    assert obs[10] == pytest.approx(0.05) and obs[11] == pytest.approx(0.6)
    assert obs[9] == pytest.approx(info["speed_mps"] / 25.0, abs=1e-6)  # the ego top speed: never saturates
    assert INFO_KEYS <= set(info) and info["step"] == 10 and info["termination"] is None
    assert reward == pytest.approx(sum(info[f"reward_{t}"] for t in TERM_NAMES))
    assert info["distance_m"] > 0.5 and 0.0 < info["route_completion"] < 1.0
    assert info["position"] == (pytest.approx(env.world.ego.x), pytest.approx(env.world.ego.y))
    decoded = decode_observation(obs)
    assert decoded["speed"] == pytest.approx(info["speed_mps"], abs=1e-4)
    assert decoded["lateral_distance"] == pytest.approx(info["affordances"]["lateral_distance"], abs=1e-5)


def test_build_observation_clips_and_orders() -> None:
    aff = np.array([3.0, -1.0, 40.0, 10.0, 30.0, 0.0, 1, 0, 1], dtype=np.float64)
    obs = build_observation(aff, 20.0, np.array([0.5, -0.25], dtype=np.float32))
    np.testing.assert_allclose(obs, [1.0, -1.0, 1.0, 1 / 3, 1.0, 0.0, 1, 0, 1, 0.8, 0.5, -0.25], atol=1e-6)
    assert build_observation(aff, 30.0, np.zeros(2, dtype=np.float32))[9] == 1.0  # above the top speed: clipped


def _trajectory(env: DrivingEnv, seed: int, steps: int = 40) -> list[tuple]:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(7)
    out = [(obs.tobytes(), 0.0)]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform([-0.1, 0.0], [0.1, 1.0]).astype(np.float32))
        out.append((obs.tobytes(), reward))
        if terminated or truncated:
            break
    return out


def test_same_seed_same_trajectory() -> None:
    a, b = make(), make()
    assert _trajectory(a, 11) == _trajectory(b, 11)
    assert _trajectory(a, 11) != _trajectory(a, 12)
    # Unseeded resets draw episode seeds from EnvConfig.seed: reproducible across instances.
    c, d = make(seed=5), make(seed=5)
    c.reset(), d.reset()
    assert c.episode_seed == d.episode_seed
    c.reset(), d.reset()
    assert c.episode_seed == d.episode_seed


def test_time_cap_truncates() -> None:
    env = make(max_episode_steps=3)
    env.reset(seed=0)
    flags = [env.step(np.array([0.0, 0.2], dtype=np.float32))[2:4] for _ in range(3)]
    assert flags[:2] == [(False, False), (False, False)] and flags[2] == (False, True)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, dtype=np.float32))


def test_no_progress_terminates_on_a_free_road() -> None:
    env = make(num_vehicles=0, pedestrians=False, no_progress_steps=12)
    free_start(env)
    counts = []
    for k in range(1, 30):  # noqa: B007 (k is checked after the loop)
        _, _reward, terminated, _truncated, info = env.step(np.array([0.0, -1.0], dtype=np.float32))
        counts.append(env.world.no_progress_steps)
        if terminated:
            break
    # The env ends the episode the first control step the world's counter reaches the limit.
    assert info["termination"] == Termination.NO_PROGRESS and counts[-1] == 12 and counts[-2] == 11
    assert k in (12, 13)
    assert info["reward_event"] == -50.0 and info["reward_prog"] == pytest.approx(-0.4)


def test_collision_with_a_parked_car_terminates() -> None:
    env = make(num_vehicles=0, pedestrians=False)
    free_start(env)
    world = env.world
    x, y, heading = world.route.point_at(world.route_progress + 12.0)
    world.add_parked_vehicle(x, y, heading)
    for _ in range(80):
        _, _reward, terminated, truncated, info = env.step(np.array([0.0, 1.0], dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and info["termination"] == Termination.COLLISION_VEHICLE
    assert info["reward_event"] == -100.0
    assert "collision_vehicle" in [e["kind"] for e in info["events"]]


def _drive_to_destination(env: DrivingEnv) -> dict:
    from policy.agents import ExpertAgent

    obs, info = env.reset(seed=2)
    world = env.world
    world.place_ego(world.route.length - 25.0, speed=5.0)
    agent = ExpertAgent(env)
    agent.reset(2)
    for _ in range(200):
        obs, _reward, terminated, truncated, info = env.step(agent.act(obs, info))
        if info["reward_event"] != 0.0 or terminated or truncated:
            return info | {"terminated": terminated, "truncated": truncated}
    raise AssertionError("destination not reached")


def test_destination_replans_or_ends() -> None:
    env = make(num_vehicles=0, pedestrians=False)
    info = _drive_to_destination(env)
    assert info["reward_event"] == 100.0 and not info["terminated"] and info["routes_completed"] == 1
    assert info["route_completion"] < 0.2  # a fresh route from here
    assert "destination_reached" in [e["kind"] for e in info["events"]]
    env = make(num_vehicles=0, pedestrians=False, replan_at_destination=False)
    info = _drive_to_destination(env)
    assert info["terminated"] and info["termination"] == Termination.ROUTE_COMPLETED
    assert info["reward_event"] == 100.0 and info["route_completion"] == pytest.approx(1.0, abs=0.02)


def test_options_route_is_used() -> None:
    env = make()
    env.reset(seed=1)
    route = env.world.route
    env.reset(seed=9, options={"route": route})
    assert env.world.route is route


def test_predicted_observations_from_a_frozen_checkpoint(tiny_checkpoint) -> None:
    env = make(observation="predicted", perception_checkpoint=str(tiny_checkpoint))
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    observed = np.array([info["observed_affordances"][n] for n in AFFORDANCE_NAMES])
    np.testing.assert_allclose(obs[:9], normalise_vector(observed), atol=1e-5)
    assert set(np.unique(observed[6:])) <= {0.0, 1.0}
    obs2, *_ = env.step(np.array([0.0, 0.5], dtype=np.float32))
    assert env.observation_space.contains(obs2)
    # The rig renders what the checkpoint's training data was recorded with (its shard sidecar).
    assert env._rig.config == TINY_SENSORS and env.sensor_source.endswith("meta/mtarl.json")
    params = env._predictor.model.parameters()
    assert not env._predictor.model.training and not any(p.requires_grad for p in params)
    env.close()


def test_predicted_rejects_missing_and_foreign_checkpoints(tmp_path, tiny_checkpoint) -> None:
    import torch

    with pytest.raises(FileNotFoundError, match="not found"):
        make(observation="predicted", perception_checkpoint=str(tmp_path / "none.pt"))
    state = torch.load(tiny_checkpoint, weights_only=True)
    spec = json.loads(state["affordance_spec"])
    spec["fields"][2]["scale"] = 50.0
    state["affordance_spec"] = json.dumps(spec)
    foreign = tmp_path / "foreign.pt"
    torch.save(state, foreign)
    with pytest.raises(ValueError, match="affordance spec"):
        make(observation="predicted", perception_checkpoint=str(foreign))


def test_reward_terms_track_the_ground_truth() -> None:
    """Driving straight from rest on a free road: lane ~1.2, progress positive once moving, no rule term."""
    env = make(num_vehicles=0, pedestrians=False)
    free_start(env)
    for _ in range(10):
        _, _, _, _, info = env.step(np.array([0.0, 0.5], dtype=np.float32))
    aff = info["affordances"]
    expected_lane = math.exp(-2.5 * abs(aff["lateral_distance"])) + 0.2 / (1 + 3 * abs(aff["relative_angle"]))
    assert info["reward_lane"] == pytest.approx(expected_lane)
    assert info["reward_prog"] > 0.0 and info["reward_rule"] == 0.0 and info["reward_event"] == 0.0


def test_image_only_perception_runs_without_lidar(tmp_path) -> None:
    import torch

    from perception.config import BEVConfig, ModelConfig
    from perception.models import build_model
    from perception.train import TrainConfig, save_checkpoint

    torch.manual_seed(0)
    cfg = ModelConfig.from_preset("cpu", "image_only", image_height=64, image_width=128, bev=BEVConfig(size=64),
                                  n_layer=1)
    model = build_model(cfg)
    opt = torch.optim.SGD(model.parameters(), lr=0.0)
    path = tmp_path / "image_only.pt"
    save_checkpoint(path, model, opt, torch.optim.lr_scheduler.LambdaLR(opt, lambda _: 1.0), 0, 0,
                    TrainConfig(data=("none",), out=str(tmp_path)), cfg, 0.0, {})
    env = make(observation="predicted", perception_checkpoint=str(path))
    assert env._rig.lidar is None  # the image-only ablation renders no LiDAR
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(np.array([0.0, 0.5], dtype=np.float32))
    assert env.observation_space.contains(obs)
    env.close()


def test_vectorised_normalisation_equals_the_spec() -> None:
    rng = np.random.default_rng(0)
    values = np.column_stack([rng.uniform(-4, 4, 200), rng.uniform(-2, 2, 200), *(rng.uniform(-5, 45, 200)
                              for _ in range(4)), *(rng.integers(0, 2, 200) for _ in range(3))])
    for row in values:
        obs = build_observation(row, 3.0, np.zeros(2, dtype=np.float32))
        np.testing.assert_allclose(obs[:9], normalise_vector(row), atol=1e-6)


def test_predicted_sensors_explicit_or_default(tiny_checkpoint, tmp_path, caplog) -> None:
    import dataclasses

    import torch

    explicit = dataclasses.replace(TINY_SENSORS, tile_size=30.0).to_dict()
    env = make(observation="predicted", perception_checkpoint=str(tiny_checkpoint), sensors=explicit)
    assert env._rig.config.tile_size == 30.0 and env.sensor_source == "EnvConfig.sensors"
    env.close()
    state = torch.load(tiny_checkpoint, weights_only=True)
    train_cfg = json.loads(state["train_config"])
    train_cfg["data"] = [str(tmp_path / "moved")]
    state["train_config"] = json.dumps(train_cfg)
    moved = tmp_path / "moved.pt"
    torch.save(state, moved)
    with caplog.at_level("WARNING"):
        env = make(observation="predicted", perception_checkpoint=str(moved))
    assert env.sensor_source == "SensorConfig defaults" and "default sensors" in caplog.text
    env.close()


def _approach_stop_sign(shaping: str) -> dict:
    env = make(num_vehicles=0, pedestrians=False, reward=RewardConfig(shaping=shaping))
    net = env.world.network
    for seed in range(60):
        env.reset(seed=seed)
        route = env.world.route
        entries = [s for lane, s in zip(route.lanes, route.lane_entry_s, strict=True)
                   if net.lanes[lane].is_connector and net.lanes[lane].stop_sign and s > 30.0]
        if entries:
            break
    else:
        raise AssertionError("no route through a stop sign")
    half = env.world.ego.cfg.length / 2.0
    env.world.place_ego(entries[0] - half - 8.0, speed=6.0)  # 8 m before the line at 6 m/s
    _, _, _, _, info = env.step(np.array([0.0, 0.0], dtype=np.float32))
    assert env.world.stopping_constraint() is not None
    return info


def test_sparse_shaping_drops_only_the_rule_term_near_a_stop_sign() -> None:
    dense, sparse = _approach_stop_sign("dense"), _approach_stop_sign("sparse")
    assert dense["reward_rule"] < -0.3  # late-braking penalty: -1.8 * eta(~7 m) * v / v_max
    assert sparse["reward_rule"] == 0.0
    for term in ("lane", "speed", "smooth", "prog", "event"):
        assert sparse[f"reward_{term}"] == pytest.approx(dense[f"reward_{term}"])


def test_start_pose_augmentation_puts_the_standing_car_off_centre_on_a_legal_pose() -> None:
    """Training augmentation against the pose lock: with probability 1 every random-route episode starts
    standing off the route's centre, on a pose that is neither off-road nor off-lane; the same seed gives the
    same pose; a given route (the evaluation's) and probability 0 start centred; the traffic is the same draw."""
    with pytest.raises(ValueError, match="start_pose_probability"):
        EnvConfig(start_pose_probability=1.5)
    with pytest.raises(ValueError, match="start_heading_max"):
        EnvConfig(start_heading_max=1.2)
    env = make(start_pose_probability=1.0)
    plain = make()
    poses = []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        lateral, heading = env.start_pose
        poses.append((lateral, heading))
        assert info["speed_mps"] == 0.0
        assert not any(env.world.events.footprint_status()) and not env.world.events.ego_overlaps_anything()
        if lateral != 0.0:
            # the observation shows the offset: lateral_distance / 2 m and relative_angle / (pi/4), signed
            assert abs(info["affordances"]["lateral_distance"] - lateral) < 0.3
        _, plain_info = plain.reset(seed=seed)
        assert plain.start_pose == (0.0, 0.0) and abs(plain_info["affordances"]["lateral_distance"]) < 0.3
        np.testing.assert_allclose(env.world.traffic.pos, plain.world.traffic.pos)  # other draws untouched
        *_, step_info = env.step(np.array([0.0, 0.3], dtype=np.float32))
        assert step_info["termination"] not in ("off_road", "off_lane")
    assert sum(abs(lat) > 0.3 for lat, _ in poses) >= 4, poses
    assert len({round(h, 6) for _, h in poses}) == len(poses)
    env.reset(seed=2)
    assert env.start_pose == poses[2]
    route = env.world.route
    env.reset(seed=2, options={"route": route})
    assert env.start_pose == (0.0, 0.0)


def test_ego_overlaps_anything_sees_a_car_under_the_ego_and_records_nothing() -> None:
    env = make(num_vehicles=6)
    env.reset(seed=1)
    world = env.world
    assert not world.events.ego_overlaps_anything()
    tr = world.traffic
    world.ego.reset(float(tr.x[0]), float(tr.y[0]), float(tr.yaw[0]), 0.0)  # on top of background car 0
    assert world.events.ego_overlaps_anything()
    assert world.events.contacts == set()  # a query, not a contact: the next step still reports the collision


def test_start_pose_never_lands_on_a_parked_car_in_town03() -> None:
    """Town03 episode 84's drawn start pose (1.44 m right, 0.41 rad) overlaps a parked car: the first step
    used to end the episode with collision_vehicle at 0 km/h, whatever the agent did."""
    env = DrivingEnv(EnvConfig(town="town03", num_vehicles=0, pedestrians=False, start_pose_probability=1.0))
    env.reset(seed=84)
    assert env.start_pose != (0.0, 0.0)
    assert not env.world.events.ego_overlaps_anything()
    *_, info = env.step(np.array([0.0, -1.0], dtype=np.float32))
    assert info["termination"] is None, info["events"]
