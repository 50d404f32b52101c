"""mtarl-policy's options derive from EnvConfig / TrainConfig (data_engine.config_cli); documented lines still parse."""

from __future__ import annotations

import json

import pytest

from data_engine.config_cli import cli_fields, config_from_args
from policy.cli import _env_config, build_parser
from policy.env import EnvConfig
from policy.reward import RewardConfig
from policy.train import TrainConfig


def _sub(name: str):
    return next(a for a in build_parser()._subparsers._group_actions if a.dest == "command").choices[name]


def _options(name: str) -> set[str]:
    return {s for a in _sub(name)._actions for s in a.option_strings} - {"-h", "--help"}


def _negations(cls: type) -> set[str]:
    """The --no-X of the bool fields whose default is True (argparse.BooleanOptionalAction)."""
    return {"--no-" + flag[2:] for f, flag, hint in cli_fields(cls) if hint is bool and f.default is True}


def _train_config(*argv: str) -> TrainConfig:
    args = build_parser().parse_args(["train", *argv])
    return config_from_args(TrainConfig, args, base=TrainConfig(env=_env_config(args), out=args.out))


def test_train_options_are_the_config_fields() -> None:
    env = {flag for _, flag, _ in cli_fields(EnvConfig)} | _negations(EnvConfig)
    train = {flag for _, flag, _ in cli_fields(TrainConfig)} | _negations(TrainConfig)
    assert _options("train") == env | train | {"--reward", "--resume"}
    # the names the READMEs and tests use, where they differ from the field names
    assert {"--vehicles", "--env-seed", "--lr", "--no-pedestrians", "--no-progress", "--net-arch"} <= _options("train")
    assert "--num-vehicles" not in _options("train") and "--sensors" not in _options("train")
    help_text = " ".join(_sub("train").format_help().split())
    assert "background vehicles (default: 60)" in help_text
    assert "hidden layer widths, comma separated (default: 256,256)" in help_text
    assert {"--no-replan", "--seed", "--agent"} <= _options("evaluate-quick")


def test_defaults_are_the_configs_defaults() -> None:
    assert _train_config("--out", "runs/x") == TrainConfig(out="runs/x")


def test_documented_train_line_gives_the_same_config_as_before() -> None:
    cfg = _train_config("--town", "town03", "--vehicles", "60", "--observation", "noisy", "--error-model", "em.json",
                        "--steps", "1000000", "--out", "runs/policy/sac-noisy-sparse", "--reward", "sparse",
                        "--safety-wrapper", "--no-pedestrians", "--env-seed", "4", "--route-min-length", "150",
                        "--seed", "9", "--lr", "1e-3", "--net-arch", "16,16", "--no-progress", "--backend", "sb3")
    env = EnvConfig(town="town03", num_vehicles=60, observation="noisy", error_model="em.json", seed=4,
                    pedestrians=False, reward=RewardConfig(shaping="sparse"), safety_wrapper=True,
                    route_min_length=150.0, replan_min_length=150.0)  # replanned routes no longer than random ones
    assert cfg == TrainConfig(env=env, out="runs/policy/sac-noisy-sparse", steps=1_000_000, seed=9,
                              learning_rate=1e-3, net_arch=(16, 16), progress_bar=False, backend="sb3")
    assert TrainConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg
    assert _train_config("--net-arch", "8", "8", "--out", "x").net_arch == (8, 8)
    assert _train_config("--replan-min-length", "90", "--out", "x").env.replan_min_length == 90.0


def test_evaluate_quick_keeps_its_own_seed_and_no_replan() -> None:
    args = build_parser().parse_args(["evaluate-quick", "--agent", "rule", "--seed", "3", "--no-replan"])
    env = _env_config(args)
    assert args.seed == 3 and env.seed == 0 and env.replan_at_destination is False
    sources = build_parser().parse_args(["compare-sources", "--agent", "rule", "--out", "c.json",
                                         "--error-model", "em.json", "--perception-checkpoint", "p.pt"])
    assert _env_config(sources, observation="predicted").observation == "predicted"


@pytest.mark.parametrize("argv, field", [
    (["--ent-coef", "lots"], "TrainConfig.ent_coef"),
    (["--observation", "predicted"], "EnvConfig.perception_checkpoint"),
    (["--batch-size", "0"], "TrainConfig.batch_size"),
])
def test_bad_values_name_the_field(argv: list[str], field: str) -> None:
    with pytest.raises(ValueError, match=field):
        _train_config(*argv, "--out", "x")


# ---------------------------------------------------------------------- every policy config: dict round trip
def _policy_configs() -> dict[str, type]:
    """Every dataclass named *Config defined in a policy module (so a new one without from_dict fails here)."""
    import dataclasses
    import importlib
    import pkgutil

    import policy

    found = {}
    for info in pkgutil.iter_modules(policy.__path__):
        module = importlib.import_module(f"policy.{info.name}")
        for name, obj in vars(module).items():
            if (name.endswith("Config") and dataclasses.is_dataclass(obj) and isinstance(obj, type)
                    and obj.__module__ == module.__name__):
                found[name] = obj
    return found


def _non_default_configs() -> list:
    from policy.agents import CALConfig
    from policy.demo import PolicyDemoConfig
    from policy.error_model import FitErrorModelConfig
    from policy.progress import CurveConfig
    from policy.quick_eval import CompareSourcesConfig, QuickEvalConfig
    from policy.safety import SafetyConfig
    from policy.train import PlotConfig

    reward = RewardConfig(shaping="sparse", w_l1=0.5, stop_bonus_steps=3)
    env = EnvConfig(town="town01", num_vehicles=7, observation="noisy", error_model="em.json", reward=reward,
                    safety_wrapper=True)
    return [
        reward, env,
        TrainConfig(env=env, out="runs/x", net_arch=(32, 16, 8), learning_rate=1e-3, backend="sb3"),
        CALConfig(cruise_pid=(0.1, 0.2, 0.3), speed_limit_kmh=30.0),
        SafetyConfig(decel=3.0, stop_release_s=2.0),
        PolicyDemoConfig(out="out/demo", steps=600, learning_starts=50, episodes=2, seed=4),
        QuickEvalConfig(agent="rule", episodes=2, seed=3, max_steps=40, out="q.json"),
        CompareSourcesConfig(agent="expert", out="c.json", sources=("ground_truth", "noisy"), max_steps=9),
        FitErrorModelConfig(predictions="p.parquet", out="em.json", fps=20.0),
        PlotConfig(out="r.png", runs=("dense=runs/a", "sparse=runs/b"), window=5),
        CurveConfig(run="runs/a", window=25_000, top=2),
    ]


def test_every_policy_config_round_trips_through_json() -> None:
    configs = _non_default_configs()
    assert {type(c).__name__ for c in configs} == set(_policy_configs())  # none left out of this test
    for cfg in configs:
        data = json.loads(json.dumps(cfg.to_dict()))
        back = type(cfg).from_dict(data)
        assert back == cfg and type(back) is type(cfg), type(cfg).__name__
        assert back.to_dict() == cfg.to_dict()


@pytest.mark.parametrize("name", sorted(_policy_configs()))
def test_unknown_field_is_an_error_naming_it(name: str) -> None:
    cls = _policy_configs()[name]
    cfg = next(c for c in _non_default_configs() if type(c) is cls)
    data = cfg.to_dict() | {"no_such_field": 1}
    with pytest.raises(ValueError, match=rf"config.json: unknown field\(s\) \['no_such_field'\] for {name}"):
        cls.from_dict(data, where="config.json")


def test_nested_unknown_field_names_its_path_and_bad_value_names_the_field() -> None:
    data = TrainConfig(out="x").to_dict()
    data["env"]["reward"]["w_lane"] = 1.0
    with pytest.raises(ValueError, match=r"run/config.json.env.reward: unknown field\(s\) \['w_lane'\]"):
        TrainConfig.from_dict(data, where="run/config.json")
    from policy.safety import SafetyConfig

    with pytest.raises(ValueError, match=r"SafetyConfig\.decel must be > 0"):
        SafetyConfig.from_dict({"decel": 0.0})


# ---------------------------------------------------------------------- the other subcommands' options
def _subcommand_configs() -> dict[str, tuple[type, dict]]:
    """subcommand -> (its config class, the required options' values)."""
    from policy.demo import PolicyDemoConfig
    from policy.error_model import FitErrorModelConfig
    from policy.progress import CurveConfig
    from policy.quick_eval import CompareSourcesConfig, QuickEvalConfig
    from policy.train import PlotConfig

    return {
        "demo": (PolicyDemoConfig, {"out": "out/demo"}),
        "evaluate-quick": (QuickEvalConfig, {"agent": "rule"}),
        "compare-sources": (CompareSourcesConfig, {"agent": "rule", "out": "c.json"}),
        "fit-error-model": (FitErrorModelConfig, {"predictions": "p.parquet", "out": "em.json"}),
        "plot": (PlotConfig, {"out": "r.png", "runs": ("a=runs/a",)}),
        "curve": (CurveConfig, {"run": "runs/a"}),
    }


def _argv(required: dict) -> list[str]:
    argv = []
    for name, value in required.items():
        argv += ["--run", *value] if name == "runs" else ["--" + name.replace("_", "-"), str(value)]
    return argv


@pytest.mark.parametrize("command", ["demo", "evaluate-quick", "compare-sources", "fit-error-model", "plot", "curve"])
def test_subcommand_options_and_defaults_are_the_dataclass(command: str) -> None:
    import dataclasses

    cls, required = _subcommand_configs()[command]
    expected = {flag for _, flag, _ in cli_fields(cls)} | _negations(cls)
    if command in ("evaluate-quick", "compare-sources"):
        expected |= {flag for _, flag, _ in cli_fields(EnvConfig)} | _negations(EnvConfig) | {"--reward"}
    if command == "plot":
        expected |= {"--run"}  # PlotConfig.runs, repeatable (cli=None in the dataclass)
    assert _options(command) == expected
    help_text = " ".join(_sub(command).format_help().split())
    for f, flag, _ in cli_fields(cls):
        assert flag in help_text and f.metadata["help"].split(" (")[0] in help_text, (command, flag)
        if f.default is not dataclasses.MISSING and f.type != "bool":
            default = " ".join(map(str, f.default)) if isinstance(f.default, tuple) else f.default
            assert f"(default: {default})" in help_text, (command, flag)
    args = build_parser().parse_args([command, *_argv(required)])
    if command == "plot":
        base = cls(**required)
        assert config_from_args(cls, args, base=base) == base
    else:
        assert config_from_args(cls, args) == cls(**required)  # nothing typed: the dataclass defaults


def test_demo_and_quick_eval_options_reach_their_configs() -> None:
    from policy.demo import PolicyDemoConfig
    from policy.quick_eval import CompareSourcesConfig, QuickEvalConfig

    args = build_parser().parse_args(["demo", "--out", "o", "--steps", "900", "--learning-starts", "30",
                                      "--episodes", "1", "--episode-steps", "50", "--seed", "2"])
    assert config_from_args(PolicyDemoConfig, args) == PolicyDemoConfig(
        out="o", steps=900, learning_starts=30, episodes=1, episode_steps=50, seed=2)
    args = build_parser().parse_args(["evaluate-quick", "--agent", "expert", "--episodes", "2", "--max-steps", "7",
                                      "--out", "q.json", "--env-seed", "5"])
    assert config_from_args(QuickEvalConfig, args) == QuickEvalConfig(agent="expert", episodes=2, max_steps=7,
                                                                      out="q.json")
    assert _env_config(args).seed == 5
    args = build_parser().parse_args(["compare-sources", "--agent", "rule", "--out", "c.json",
                                      "--sources", "ground_truth", "noisy"])
    assert config_from_args(CompareSourcesConfig, args).sources == ("ground_truth", "noisy")
    with pytest.raises(SystemExit):  # argparse: not a source
        build_parser().parse_args(["compare-sources", "--agent", "rule", "--out", "c.json", "--sources", "lidar"])


@pytest.mark.parametrize("argv, message", [
    (["demo", "--out", "o", "--steps", "100"], "PolicyDemoConfig.learning_starts must be in [0, steps)"),
    (["evaluate-quick", "--agent", "rule", "--episodes", "0"], "QuickEvalConfig.episodes must be an integer >= 1"),
    (["fit-error-model", "--predictions", "p", "--out", "e", "--fps", "-1"], "FitErrorModelConfig.fps"),
    (["plot", "--run", "nolabel", "--out", "r.png"], "PlotConfig.runs: 'nolabel' is not LABEL=RUN_DIR"),
])
def test_bad_subcommand_values_exit_2_naming_the_field(argv: list[str], message: str, capsys) -> None:
    from policy.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err


def test_resume_without_backend_keeps_the_runs_backend(tmp_path) -> None:
    """A run started as sbx (auto with sbx-rl installed) resumes as sbx where auto would now say sb3, and the
    other way round; an explicit --backend still wins (and check_resume then names the difference)."""
    from policy.cli import _train_config as cli_train_config
    from policy.train import sbx_available

    run = tmp_path / "run"
    run.mkdir()
    other = "sb3" if sbx_available() else "sbx"
    saved = TrainConfig(out=str(run), backend=other).to_dict()
    (run / "config.json").write_text(json.dumps({"config": saved}))
    args = build_parser().parse_args(["train", "--out", str(run), "--resume"])
    assert cli_train_config(args).backend == other
    args = build_parser().parse_args(["train", "--out", str(run)])  # a new run: auto
    assert cli_train_config(args).backend == TrainConfig().backend != other
    args = build_parser().parse_args(["train", "--out", str(run), "--resume", "--backend", "sb3"])
    assert cli_train_config(args).backend == "sb3"
    (run / "config.json").write_text("{")
    with pytest.raises(ValueError, match=r"config\.json: not a run config"):
        cli_train_config(build_parser().parse_args(["train", "--out", str(run), "--resume"]))
