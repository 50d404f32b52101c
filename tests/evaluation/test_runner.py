import csv
import json
import shutil

import pytest

from evaluation.cli import main
from evaluation.config import LEGACY_VALUES, EvalConfig, episode_seed
from evaluation.records import COLUMNS, WALL_COLUMNS, episode_filename
from evaluation.routes import make_routes
from evaluation.runner import EvalInputError, merge, read_config_json, run

CONTRACT = ["town", "route_id", "density", "repeat", "seed", "agent", "termination", "distance_m",
            "route_completion", "avg_speed_kmh", "collision_speed_kmh"]
TERMINATIONS = {"collision_vehicle", "collision_pedestrian", "collision_other", "red_light_violation",
                "stop_sign_violation", "off_road", "off_lane", "no_progress", "route_completed", "time_cap"}


@pytest.fixture(scope="module")
def routes(tmp_path_factory):
    path = tmp_path_factory.mktemp("routes") / "p3.json"
    make_routes("procedural:3", count=2, seed=0, out=path, target_length=70.0)
    return str(path)


def cfg(routes, out, **kw):
    base = dict(out=str(out), agent="expert", towns=(), routes=(routes,), densities=(3,), repeats=2,
                time_cap_base_s=20.0, time_cap_min_speed_mps=4.0, report=False)
    return EvalConfig(**(base | kw))


def rows(path):
    with open(path / "episodes.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def without_wall(table):
    # git_sha too: other commits land in this shared checkout between two runs of a test.
    return [{k: v for k, v in r.items() if not k.startswith("wall_") and k != "git_sha"} for r in table]


@pytest.fixture(scope="module")
def first_run(routes, tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "a"
    info = run(cfg(routes, out), progress=False)
    return out, info


def test_records_follow_the_contract(first_run):
    out, info = first_run
    table = rows(out)
    assert len(table) == 4  # 2 routes x 1 density x 2 repeats
    assert list(table[0])[: len(CONTRACT)] == CONTRACT and list(table[0]) == list(COLUMNS)
    assert [(r["route_id"], r["repeat"]) for r in table] == [
        ("procedural3_00", "0"), ("procedural3_01", "0"), ("procedural3_00", "1"), ("procedural3_01", "1")]
    for r in table:
        assert r["termination"] in TERMINATIONS
        assert int(r["seed"]) == episode_seed(0, "procedural:3", r["route_id"], 3, int(r["repeat"]))
        assert 0.0 <= float(r["route_completion"]) <= 1.0 and float(r["distance_m"]) > 0
        assert int(r["steps"]) <= int(r["time_cap_steps"])
        assert float(r["sim_seconds"]) == pytest.approx(int(r["steps"]) * 0.1)
        assert len(r["git_sha"]) >= 7
    # The expert drives these short routes to the end.
    assert sum(r["termination"] == "route_completed" for r in table) >= 3
    cell = info["aggregated"]["procedural:3"]["3"]
    for m in ("AS", "RC", "TD", "CR", "CS", "DPV"):
        assert set(cell[m]) == {"mean", "std"}
    assert len(info["per_episode"]) == 4
    saved = json.loads((out / "eval_info.json").read_text())
    assert saved["aggregated"]["procedural:3"]["3"]["TD"]["mean"] == pytest.approx(cell["TD"]["mean"])
    assert json.loads((out / "config.json").read_text())["agent"] == "expert"
    stored = json.loads((out / "episodes" / episode_filename("procedural:3/procedural3_00/3/0")).read_text())
    xyv = stored["trajectory"]["xyv"]
    assert len(xyv) >= 2 and all(len(p) == 3 for p in xyv)


def test_same_arguments_give_identical_records_and_workers_do_not_matter(routes, first_run, tmp_path):
    out, _ = first_run
    again = tmp_path / "again"
    run(cfg(routes, again), progress=False)
    assert without_wall(rows(again)) == without_wall(rows(out))
    assert all(c in rows(again)[0] for c in WALL_COLUMNS)
    parallel = tmp_path / "parallel"
    run(cfg(routes, parallel, workers=2), progress=False)
    assert without_wall(rows(parallel)) == without_wall(rows(out))


def test_resume_reruns_only_missing_episodes(routes, first_run, tmp_path):
    out, _ = first_run
    partial = tmp_path / "partial"
    run(cfg(routes, partial), progress=False)
    victim = partial / "episodes" / episode_filename("procedural:3/procedural3_01/3/1")
    victim.unlink()  # as if the run was killed while this episode was in flight
    (partial / "episodes" / ".half-written.json.123.tmp").write_text("{")
    kept = (partial / "episodes" / episode_filename("procedural:3/procedural3_00/3/0")).read_text()
    with pytest.raises(EvalInputError, match="--resume"):
        run(cfg(routes, partial), progress=False)
    run(cfg(routes, partial, resume=True), progress=False)
    assert victim.is_file()
    assert (partial / "episodes" / episode_filename("procedural:3/procedural3_00/3/0")).read_text() == kept
    assert without_wall(rows(partial)) == without_wall(rows(out))
    with pytest.raises(EvalInputError, match="seed changed"):
        run(cfg(routes, partial, resume=True, seed=5), progress=False)


def test_a_grid_from_before_the_hold_windows_reads_as_6_m_and_is_not_resumed_at_today_s(routes, first_run, tmp_path):
    """Configs written before the red-light / queue hold windows existed ran the general 6 m window: they read as
    None (evaluation.config.LEGACY_VALUES), not as today's defaults (30 / 15 m), so a resume cannot mix the two."""
    out, _ = first_run
    old = tmp_path / "old"
    shutil.copytree(out, old)
    raw = json.loads((old / "config.json").read_text())
    assert raw["no_progress_light_hold"] == 30.0 and raw["no_progress_queue_hold"] == 15.0
    for key in LEGACY_VALUES:
        del raw[key]
    (old / "config.json").write_text(json.dumps(raw))
    legacy, _ = read_config_json(old / "config.json")
    assert legacy.no_progress_light_hold is None and legacy.no_progress_queue_hold is None
    with pytest.raises(EvalInputError, match="no_progress_light_hold, no_progress_queue_hold changed"):
        run(cfg(routes, old, resume=True), progress=False)
    run(cfg(routes, old, resume=True, no_progress_light_hold=None, no_progress_queue_hold=None), progress=False)


def test_shards_merge_to_the_full_grid(routes, first_run, tmp_path):
    out, _ = first_run
    a, b = tmp_path / "s0", tmp_path / "s1"
    run(cfg(routes, a, shard_index=0, num_shards=2), progress=False)
    info_b = run(cfg(routes, b, shard_index=1, num_shards=2), progress=False)
    assert len(rows(a)) == 2 and len(rows(b)) == 2 and not info_b["provenance"]["complete"]
    merged = merge([a, b], tmp_path / "merged")
    assert merged["provenance"]["complete"]
    assert without_wall(rows(tmp_path / "merged")) == without_wall(rows(out))
    report = (tmp_path / "merged" / "report.md").read_text()
    assert "## 3 background vehicles" in report and "## Provenance" in report  # the merged grid's own report


def test_cli_run_writes_the_report(routes, tmp_path, capsys):
    out = tmp_path / "cli"
    code = main(["run", "--agent", "random", "--routes", routes, "--densities", "2", "--repeats", "1",
                 "--max-routes", "1", "--time-cap-base", "5", "--quiet", "--out", str(out)])
    assert code == 0
    table = rows(out)
    assert len(table) == 1 and table[0]["agent"] == "random"
    report = (out / "report.md").read_text()
    assert "| procedural:3 | **random (ground_truth)** (ours, run) |" in report
    assert (out / "plots" / "metrics.png").stat().st_size > 1000
    assert (out / "plots" / "trajectories_procedural_3.png").stat().st_size > 1000


@pytest.mark.parametrize("args, message", [
    (["--towns", "town09"], "town09"),
    (["--towns", "procedural:2"], "make-routes"),
    (["--routes", "ROUTES_BAD"], "rebuilds differently"),
    (["--routes", "nope.json"], "not found"),
    (["--routes", "ROUTES", "--observation", "predicted", "--perception", "missing.pt"], "missing.pt"),
    (["--routes", "ROUTES", "--agent", "sac:missing.zip"], "missing.zip"),
    (["--routes", "ROUTES", "--agent", "teleport"], "agent"),
    (["--routes", "ROUTES", "--observation", "noisy"], "error_model"),
    (["--routes", "ROUTES", "--observation", "noisy", "--error-model", "none.json"], "none.json"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(routes, tmp_path, capsys, args, message):
    bad = tmp_path / "bad.json"
    data = json.loads(open(routes).read())
    data["routes"][0]["route_sha256"] = "0" * 64
    bad.write_text(json.dumps(data))
    args = [str(bad) if a == "ROUTES_BAD" else routes if a == "ROUTES" else a for a in args]
    out = tmp_path / "out"
    code = main(["run", *args, "--densities", "2", "--repeats", "1", "--quiet", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def _sac_zip(path, obs_dim):
    import gymnasium as gym
    import numpy as np
    from stable_baselines3 import SAC

    class Dummy(gym.Env):
        observation_space = gym.spaces.Box(-1.0, 1.0, (obs_dim,), np.float32)
        action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

        def reset(self, *, seed=None, options=None):
            return np.zeros(obs_dim, np.float32), {}

        def step(self, action):
            return np.zeros(obs_dim, np.float32), 0.0, False, False, {}

    SAC("MlpPolicy", Dummy(), policy_kwargs={"net_arch": [8]}, buffer_size=10, seed=0, device="cpu").save(path)
    return path


def test_sac_checkpoint_is_hashed_and_a_mismatching_one_is_refused(routes, tmp_path, capsys):
    import hashlib

    good = _sac_zip(tmp_path / "sac12.zip", 12)
    out = tmp_path / "sac"
    info = run(cfg(routes, out, agent=f"sac:{good}", repeats=1, max_routes=1, time_cap_base_s=3.0), progress=False)
    record = info["per_episode"][0]
    assert record["checkpoint_sha256"] == hashlib.sha256(good.read_bytes()).hexdigest()
    assert record["agent"] == f"sac:{good}" and record["steps"] >= 1
    bad = _sac_zip(tmp_path / "sac5.zip", 5)
    code = main(["run", "--agent", f"sac:{bad}", "--routes", routes, "--densities", "2", "--repeats", "1", "--quiet",
                 "--out", str(tmp_path / "bad")])
    err = capsys.readouterr().err
    assert code == 2 and "observes shape (5,)" in err and err.count("\n") == 1
    assert not (tmp_path / "bad").exists()


def test_noisy_observations_use_the_fitted_error_model(routes, first_run, tmp_path):
    """The rule agent on noisy observations: the error model changes what it sees, not the episode seeds."""
    from policy.error_model import ErrorModel
    from tests.policy.helpers import predictions_table

    model_path = ErrorModel.fit(predictions_table(), fps=10.0).save(tmp_path / "error_model.json")
    noisy = tmp_path / "noisy"
    run(cfg(routes, noisy, agent="rule", observation="noisy", error_model=str(model_path)), progress=False)
    again = tmp_path / "noisy_again"
    run(cfg(routes, again, agent="rule", observation="noisy", error_model=str(model_path)), progress=False)
    table = rows(noisy)
    assert without_wall(table) == without_wall(rows(again))  # the noise is seeded per episode
    assert {r["observation"] for r in table} == {"noisy"}
    clean = tmp_path / "clean"
    run(cfg(routes, clean, agent="rule"), progress=False)
    # Same episode grid and seeds as ground truth; the drive differs because the agent saw other values.
    assert [r["seed"] for r in table] == [r["seed"] for r in rows(clean)]
    assert [(r["distance_m"], r["steps"]) for r in table] != [(r["distance_m"], r["steps"]) for r in rows(clean)]
    saved = json.loads((noisy / "config.json").read_text())
    assert saved["observation"] == "noisy" and saved["error_model"] == str(model_path)


class _FullThrottle:
    """Drives straight at full throttle: the shield has something to do."""

    def reset(self, seed: int) -> None:
        pass

    def act(self, observation, info):
        import numpy as np

        return np.array([0.0, 1.0], dtype=np.float32)


@pytest.mark.parametrize("shield", [False, True])
def test_the_safety_wrapper_ablation_runs_through_the_evaluation(routes, tmp_path, shield):
    """--safety-wrapper builds the env with the shield; each record counts the control steps it changed."""
    from evaluation.runner import build_grid, load_route_sets, make_env, resolve_route_files, run_episode

    config = cfg(routes, tmp_path / "e", safety_wrapper=shield, repeats=1)
    spec = build_grid(config, load_route_sets(resolve_route_files(config)))[0]
    route_set = load_route_sets([spec.route_file])[0]
    env = make_env(config, route_set.town, spec.density, spec.cap_steps)
    assert env.config.safety_wrapper is shield
    seen: list[bool] = []
    record, _ = run_episode(env, _FullThrottle(), route_set.routes[spec.route_index], spec, config, {},
                            on_frame=lambda info: seen.append(bool(info.get("safety_override", False))))
    assert record["safety_overrides"] == sum(seen[1:])  # frames after reset, one per control step
    assert (record["safety_overrides"] > 0) is shield
