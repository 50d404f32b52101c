"""SAC training end to end on a tiny procedural town: it learns, it checkpoints atomically, it resumes exactly."""

from __future__ import annotations

import csv
import json
import pickle

import numpy as np
import pytest

from policy.cli import main
from policy.env import EnvConfig
from policy.quick_eval import run_episodes, summarise
from policy.train import CSV_COLUMNS, ResumeError, TrainConfig, latest_checkpoint, train
from tests.policy.helpers import TINY

TINY_ENV = EnvConfig(**TINY, num_vehicles=0, pedestrians=False, max_episode_steps=200)


def tiny_train(out, steps: int, **overrides: object) -> TrainConfig:
    """SB3 unless a test says otherwise: these tests load and compare SB3 models, whatever ``auto`` resolves to."""
    base = dict(env=TINY_ENV, out=str(out), steps=steps, learning_starts=300, buffer_size=5000, batch_size=64,
                net_arch=(64, 64), learning_rate=1e-3, checkpoint_every=1000, progress_bar=False, backend="sb3")
    return TrainConfig(**(base | overrides))  # type: ignore[arg-type]


def test_config_round_trip_and_validation() -> None:
    cfg = TrainConfig()
    assert (cfg.learning_rate, cfg.buffer_size, cfg.learning_starts, cfg.batch_size, cfg.gamma, cfg.tau,
            cfg.net_arch) == (3e-4, 400_000, 50_000, 256, 0.99, 0.005, (256, 256))  # paper Table II
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    with pytest.raises(ValueError, match="workers"):
        TrainConfig(workers=0)
    with pytest.raises(ValueError, match="backend"):
        TrainConfig(backend="jax")  # type: ignore[arg-type]


@pytest.mark.slow
def test_tiny_training_learns_to_drive(tmp_path) -> None:
    out = tmp_path / "run"
    final = train(tiny_train(out, 2600))
    assert final.is_file() and (out / "reward_curve.png").is_file() and list((out / "tb").glob("events.*"))
    saved = json.loads((out / "config.json").read_text())
    assert saved["config"]["steps"] == 2600 and saved["config"]["env"]["town"] == TINY["town"]
    with open(out / "progress.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS and len(rows) >= 5
    assert {r["termination"] for r in rows} <= {"no_progress", "off_lane", "off_road", "time_cap", "collision_other",
                                               "collision_vehicle", "red_light_violation", "stop_sign_violation"}
    for r in rows:  # the logged terms add up to the logged episode reward
        assert float(r["reward"]) == pytest.approx(sum(float(r[f"reward_{t}"]) for t in
                                                       ("lane", "speed", "smooth", "prog", "rule", "event")), abs=0.01)
    from policy.env import DrivingEnv

    env = DrivingEnv(TINY_ENV)
    seeds = [1000, 1001, 1002]
    trained = summarise(run_episodes(env, f"sac:{final}", seeds, max_steps=150))
    random_ = summarise(run_episodes(env, "random", seeds, max_steps=150))
    # Random actions barely roll (~1-5 m in 150 steps); the trained policy drives along its route (~30 m).
    assert trained["mean_distance_m"] > max(5.0 * random_["mean_distance_m"], 12.0), (trained, random_)
    assert trained["mean_progress"] > random_["mean_progress"]


def test_checkpoint_resume_continues_the_run(tmp_path) -> None:
    out = tmp_path / "run"
    train(tiny_train(out, 400, learning_starts=100, checkpoint_every=200))
    ckpt = latest_checkpoint(out)
    assert ckpt is not None and ckpt.name == "step_000000400"
    assert not list((out / "checkpoints").glob("*.tmp"))
    with pytest.raises(ResumeError, match="--resume"):
        train(tiny_train(out, 400, learning_starts=100, checkpoint_every=200))  # would overwrite the run
    with pytest.raises(ResumeError, match=r"learning_rate .*env\.num_vehicles|env\.num_vehicles.*learning_rate"):
        bad_env = EnvConfig(**TINY, num_vehicles=3, pedestrians=False, max_episode_steps=200)
        train(tiny_train(out, 600, learning_starts=100, checkpoint_every=200, learning_rate=5e-4, env=bad_env),
              resume=True)
    with open(ckpt / "rng.pkl", "rb") as fh:
        saved_rng = pickle.load(fh)
    train(tiny_train(out, 600, learning_starts=100, checkpoint_every=200), resume=True)
    state = json.loads((latest_checkpoint(out) / "state.json").read_text())
    assert state["num_timesteps"] == 600 and state["n_updates"] == 500  # one update per step after 100
    from stable_baselines3 import SAC

    model = SAC.load(out / "final.zip")
    model.load_replay_buffer(latest_checkpoint(out) / "replay_buffer.pkl")
    assert model.replay_buffer.size() == 600  # the 400 saved transitions + 200 new ones
    with open(out / "progress.csv", newline="") as fh:
        steps = [int(r["timesteps"]) for r in csv.DictReader(fh)]
    assert steps == sorted(steps) and steps[-1] <= 600
    assert isinstance(saved_rng["numpy"], tuple) and saved_rng["torch"].numel() > 0
    saved = json.loads((out / "config.json").read_text())
    assert saved["resumed_at"] == 400 and saved["config"]["steps"] == 600
    from data_engine.version import code_version

    assert saved["versions"]["mtarl"] == code_version()  # the code the run started with ...
    assert [r["at_step"] for r in saved["resumes"]] == [400]  # ... and each resume's
    assert saved["resumes"][0]["versions"]["stable_baselines3"] == saved["versions"]["stable_baselines3"]


def test_keep_models_every_keeps_evaluated_models_past_the_checkpoint_pruning(tmp_path) -> None:
    out = tmp_path / "run"
    train(tiny_train(out, 300, learning_starts=100, checkpoint_every=100, keep_checkpoints=1))
    assert not (out / "models").exists()  # not asked for: no copies
    # A bookkeeping field, so it may be switched on when resuming.
    train(tiny_train(out, 600, learning_starts=100, checkpoint_every=100, keep_checkpoints=1, keep_models_every=200),
          resume=True)
    assert sorted(p.name for p in (out / "models").iterdir()) == ["step_000000400.zip", "step_000000600.zip"]
    assert [p.name for p in (out / "checkpoints").glob("step_*")] == ["step_000000600"]  # pruned to 1
    assert (out / "models" / "step_000000600.zip").read_bytes() == (
        out / "checkpoints" / "step_000000600" / "model.zip").read_bytes()
    from stable_baselines3 import SAC

    SAC.load(out / "models" / "step_000000400.zip")  # a loadable model without its checkpoint
    with pytest.raises(ValueError, match="keep_models_every must be a multiple of checkpoint_every"):
        tiny_train(out, 600, checkpoint_every=200, keep_models_every=300)


def _cli(*args: str) -> int:
    return main(list(args))


def test_cli_bad_input_is_one_line_and_exit_2(tmp_path, capsys) -> None:
    common = ["--steps", "10", "--out", str(tmp_path / "x"), "--no-progress"]
    cases = [
        (["train", "--town", "town09", *common], "no such built-in town"),
        (["train", "--town", "procedural", "--observation", "noisy", "--error-model", str(tmp_path / "e.json"),
          *common], "error model file not found"),
        (["train", "--town", "procedural", "--observation", "predicted", "--perception-checkpoint",
          str(tmp_path / "p.pt"), *common], "perception checkpoint not found"),
        (["train", "--town", "procedural", "--resume", *common], "nothing to resume"),
        (["fit-error-model", "--predictions", str(tmp_path / "p.parquet"), "--out", str(tmp_path / "e.json")],
         "predictions file not found"),
        (["evaluate-quick", "--town", "procedural", "--agent", "sac:" + str(tmp_path / "m.zip")], "not found"),
    ]
    for argv, message in cases:
        assert _cli(*argv) == 2, argv
        err = capsys.readouterr().err.strip()
        assert message in err and len(err.splitlines()) == 1, err


def test_cli_fit_error_model_and_evaluate_quick(tmp_path, capsys) -> None:
    from tests.policy.helpers import predictions_table

    parquet = tmp_path / "predictions.parquet"
    predictions_table().to_parquet(parquet)
    em = tmp_path / "error_model.json"
    assert _cli("fit-error-model", "--predictions", str(parquet), "--out", str(em)) == 0
    assert json.loads(em.read_text())["meta"]["episodes"] == 6
    out = tmp_path / "quick.json"
    assert _cli("evaluate-quick", "--town", "procedural", "--vehicles", "2", "--route-min-length", "150",
                "--observation", "noisy", "--error-model", str(em), "--agent", "rule", "--episodes", "2",
                "--max-steps", "60", "--out", str(out)) == 0
    result = json.loads(out.read_text())
    assert result["summary"]["episodes"] == 2 and len(result["episodes"]) == 2
    assert all(0 < r["steps"] <= 60 for r in result["episodes"])
    assert np.isfinite(result["summary"]["mean_reward"])
    assert "rule on procedural" in capsys.readouterr().out


def test_cli_compare_sources_noisy_vs_predicted(tmp_path, tiny_checkpoint) -> None:
    from tests.policy.helpers import predictions_table

    parquet = tmp_path / "predictions.parquet"
    predictions_table().to_parquet(parquet)
    em = tmp_path / "error_model.json"
    assert _cli("fit-error-model", "--predictions", str(parquet), "--out", str(em)) == 0
    out = tmp_path / "compare.json"
    assert _cli("compare-sources", "--town", "procedural", "--vehicles", "2", "--route-min-length", "150",
                "--error-model", str(em), "--perception-checkpoint", str(tiny_checkpoint),
                "--sources", "ground_truth", "noisy", "predicted", "--agent", "rule", "--episodes", "1",
                "--max-steps", "4", "--out", str(out)) == 0
    result = json.loads(out.read_text())
    gt, noisy, predicted = (result["sources"][s] for s in ("ground_truth", "noisy", "predicted"))
    assert all(v in (0.0, None) for v in gt["observation_errors"].values())  # the oracle has no error
    assert noisy["observation_errors"]["mae.lateral_distance"] > 0.0
    assert predicted["observation_errors"]["mae.lateral_distance"] > 0.0
    assert predicted["driving"]["episodes"] == 1 and predicted["episodes"][0]["steps"] <= 4


def test_backend_auto_resolves_to_an_installed_one() -> None:
    from policy.train import sbx_available

    assert TrainConfig().backend == ("sbx" if sbx_available() else "sb3")
    assert TrainConfig(backend="sb3").backend == "sb3"


@pytest.mark.parametrize("body, backend", [("", "sbx"), ("raise ImportError('jaxlib is broken')\n", "sb3"),
                                           ("raise RuntimeError('no CPU backend')\n", "sb3")])
def test_backend_auto_picks_sbx_only_when_it_imports(tmp_path, monkeypatch, body: str, backend: str) -> None:
    """auto = sbx when sbx-rl imports; a package that is present but fails at import falls back to sb3."""
    import sys

    from policy.train import sbx_available

    if "sbx" in sys.modules or sbx_available():
        pytest.skip("a real sbx-rl is installed here (test_backend_auto_resolves_to_an_installed_one covers it)")
    (tmp_path / "sbx").mkdir()
    (tmp_path / "sbx" / "__init__.py").write_text(body)
    monkeypatch.syspath_prepend(str(tmp_path))
    sbx_available.cache_clear()
    try:
        assert TrainConfig().backend == backend
    finally:
        sys.modules.pop("sbx", None)  # the fake must not outlive the test (monkeypatch drops its path)
        sbx_available.cache_clear()


@pytest.mark.slow
def test_sbx_backend_trains_resumes_and_loads(tmp_path) -> None:
    pytest.importorskip("sbx")
    from policy.agents import SACAgent
    from policy.env import DrivingEnv

    out = tmp_path / "sbx"
    train(tiny_train(out, 300, learning_starts=100, checkpoint_every=150, backend="sbx"))
    train(tiny_train(out, 450, learning_starts=100, checkpoint_every=150, backend="sbx"), resume=True)
    state = json.loads((latest_checkpoint(out) / "state.json").read_text())
    assert state["num_timesteps"] == 450
    agent = SACAgent(out / "final.zip")
    env = DrivingEnv(TINY_ENV)
    obs, info = env.reset(seed=0)
    action = agent.act(obs, info)
    assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
    assert type(agent.model).__module__.startswith("sbx")


@pytest.mark.slow
def test_resume_is_deterministic_and_workers_keep_one_update_per_step(tmp_path) -> None:
    import shutil

    import torch
    from stable_baselines3 import SAC

    base = tmp_path / "base"
    train(tiny_train(base, 300, learning_starts=100, checkpoint_every=300, workers=2))
    state = json.loads((latest_checkpoint(base) / "state.json").read_text())
    assert state["num_timesteps"] == 300 and state["n_updates"] == 200  # 2 envs: 2 updates per vector step
    finals = []
    for name in ("a", "b"):
        shutil.copytree(base, tmp_path / name)
        train(tiny_train(tmp_path / name, 400, learning_starts=100, checkpoint_every=300, workers=2), resume=True)
        finals.append(SAC.load(tmp_path / name / "final.zip").policy.state_dict())
    for key, value in finals[0].items():
        assert torch.equal(value, finals[1][key]), key  # same checkpoint, same continuation


@pytest.mark.slow
def test_train_freq_bursts_keep_one_update_per_env_step(tmp_path) -> None:
    from stable_baselines3 import SAC

    out = tmp_path / "bursts"
    train(tiny_train(out, 300, learning_starts=100, checkpoint_every=300, train_freq=4))
    model = SAC.load(out / "final.zip")
    assert (model.train_freq.frequency, model.gradient_steps) == (4, 4)
    assert model._n_updates == 200  # 4 updates after every 4th env step past learning_starts
    assert json.loads((out / "config.json").read_text())["config"]["train_freq"] == 4
    with pytest.raises(ResumeError, match="train_freq"):  # what is learned: not switchable on resume
        train(tiny_train(out, 400, learning_starts=100, checkpoint_every=300, train_freq=1), resume=True)
    with pytest.raises(ValueError, match="train_freq"):
        TrainConfig(train_freq=0)


def test_demo_trains_and_compares_agents(tmp_path, capsys) -> None:
    from policy.demo import PolicyDemoConfig, run_policy_demo

    with pytest.raises(ValueError, match="learning_starts"):
        PolicyDemoConfig(out=str(tmp_path), steps=100, learning_starts=100)
    summary = run_policy_demo(PolicyDemoConfig(out=str(tmp_path), steps=300, learning_starts=100, episodes=1,
                                               episode_steps=40))
    assert set(summary["agents"]) == {"sac", "rule", "expert", "random"}
    assert json.loads((tmp_path / "policy_demo.json").read_text())["seeds"] == summary["seeds"]
    from policy.agents import load_agent

    final = load_agent(f"sac:{tmp_path / 'sac' / 'final.zip'}")  # a loadable model (SB3 or SBX) ...
    assert final.model.num_timesteps == 300  # ... that trained the demo's steps
    png = (tmp_path / "sac" / "reward_curve.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5_000  # a drawn figure, not an empty file
    assert summary["agents"]["expert"]["mean_distance_m"] > summary["agents"]["random"]["mean_distance_m"]


def test_cli_train_sparse_reward_ablation(tmp_path) -> None:
    out = tmp_path / "sparse"
    assert _cli("train", "--town", "procedural", "--vehicles", "2", "--route-min-length", "150",
                "--max-episode-steps", "60", "--steps", "180", "--learning-starts", "60", "--buffer-size", "500",
                "--batch-size", "32", "--net-arch", "16,16", "--checkpoint-every", "90", "--reward", "sparse",
                "--safety-wrapper", "--out", str(out), "--no-progress") == 0
    saved = json.loads((out / "config.json").read_text())["config"]
    assert saved["env"]["reward"]["shaping"] == "sparse" and saved["env"]["safety_wrapper"] is True
    assert saved["buffer_size"] == 500 and saved["net_arch"] == [16, 16]
    with open(out / "progress.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) >= 2 and all(float(r["reward_rule"]) == 0.0 for r in rows)
    assert (out / "final.zip").is_file() and latest_checkpoint(out).name == "step_000000180"
