"""DrivingEnv throughput per observation source and SAC training throughput, each against its reference.

Measured in one run, interleaved in rounds so a change of machine load hits both sides alike:

1. Env control steps/s (one core, fixed action ``(0, 0.3)``, only ``env.step`` timed) for
   ``ground_truth`` and ``noisy`` against ``World.step`` alone (two sim steps = one control step,
   same town, same traffic, on a separate World of the same config that is never asked an oracle
   query, so it does not count no-progress steps either: what data generation pays): the ratio is
   what the env (the oracle queries the observation and the reward need, reward, observation, noise)
   costs on top of the world.
2. ``predicted``: env steps/s against the sensor rig + ``Predictor`` alone (``rig.read()`` and
   ``predictor.predict()`` on the same world, no env); the ratio is the env's overhead around
   perception. Without ``--perception-checkpoint`` a randomly initialised model of the ``--preset``
   is used: same architecture, same cost.
3. SAC training: env steps/s including one gradient update per env step (paper Table II settings,
   ``learning_starts`` lowered so every timed step trains, timed from the 50th update on so JAX's
   compilation is not counted) on DrivingEnv against the same SAC on a trivial 12-dim env (random
   observations, zero reward): the ratio is the share of training time the env does not take. With
   ``sbx-rl`` importable (run the script with an interpreter that has it), SBX's JAX SAC is measured
   the same way beside SB3's, and once more with ``train_freq`` K (``--sbx-train-freq``, default 8):
   bursts of K updates every K env steps, still one update per env step.

    .venv/bin/python benchmarks/policy_speed.py --skip-env --skip-predicted --skip-sb3 \
        --out benchmarks/results/policy_speed_train_freq.json   # the train_freq figures alone

    .venv/bin/python benchmarks/policy_speed.py --town town03 --vehicles 60
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when run as a script

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from data_engine.sim.vehicle import EgoControl  # noqa: E402
from data_engine.sim.world import World  # noqa: E402
from policy.env import DrivingEnv, EnvConfig  # noqa: E402

ACTION = np.array([0.0, 0.3], dtype=np.float32)


def time_world(world: World, steps: int, seed: int) -> float:
    world.reset(seed)
    control = EgoControl(float(ACTION[0]), float(ACTION[1]))
    interval = world.config.control_interval
    elapsed = 0.0
    for _ in range(steps):
        t0 = time.perf_counter()
        for _ in range(interval):
            world.step(control)
        elapsed += time.perf_counter() - t0
    return steps / elapsed


def time_env(env: DrivingEnv, steps: int, seed: int) -> float:
    env.reset(seed=seed)
    elapsed = 0.0
    for _ in range(steps):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(ACTION)
        elapsed += time.perf_counter() - t0
        if terminated or truncated:
            env.reset()
    return steps / elapsed


def time_perception_alone(env: DrivingEnv, steps: int, seed: int) -> float:
    """rig.read() + predictor on the env's own world (stepped outside the timer), no env bookkeeping."""
    env.reset(seed=seed)
    world = env.world
    elapsed = 0.0
    control = EgoControl(float(ACTION[0]), float(ACTION[1]))
    for _ in range(steps):
        for _ in range(world.config.control_interval):
            world.step(control)
        t0 = time.perf_counter()
        env._predict(world.affordances())
        elapsed += time.perf_counter() - t0
    return steps / elapsed


def tiny_checkpoint(path: Path, preset: str) -> Path:
    import torch

    from perception.config import ModelConfig
    from perception.models import build_model
    from perception.train import TrainConfig, save_checkpoint

    torch.manual_seed(0)
    cfg = ModelConfig.from_preset(preset, "transfuser")
    model = build_model(cfg)
    opt = torch.optim.SGD(model.parameters(), lr=0.0)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda _: 1.0)
    save_checkpoint(path, model, opt, sched, 0, 0, TrainConfig(data=("none",), out=str(path.parent)), cfg, 0.0, {})
    return path


def synthetic_error_model(path: Path) -> Path:
    sys.path.insert(0, str(ROOT))
    from policy.error_model import ErrorModel
    from tests.policy.helpers import predictions_table

    return ErrorModel.fit(predictions_table(), source="synthetic (speed only)").save(path)


def sac_model(env, learning_starts: int, backend: str = "sb3", train_freq: int = 1):
    """SAC with the Table II settings, already past ``learning_starts`` and 50 updates (jit compiled).

    ``train_freq`` K: bursts of K updates after every K env steps (TrainConfig.train_freq), still one per step.
    """
    from policy.train import sac_class

    SAC = sac_class(backend)
    model = SAC("MlpPolicy", env, buffer_size=50_000, learning_starts=learning_starts, batch_size=256,
                learning_rate=3e-4, gamma=0.99, tau=0.005, policy_kwargs={"net_arch": [256, 256]}, seed=0,
                train_freq=train_freq, gradient_steps=train_freq,
                device="cpu" if backend == "sb3" else "auto", verbose=0)
    model.learn(learning_starts + 50)
    return model


def sac_rate(model, steps: int) -> float:
    """Env steps/s of ``steps`` more training steps (one update each)."""
    t0 = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - t0)


def trivial_env():
    import gymnasium as gym
    from gymnasium import spaces

    class Trivial(gym.Env):
        observation_space = spaces.Box(-1.0, 1.0, (12,), np.float32)
        action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self.t = 0
            return self.observation_space.sample(), {}

        def step(self, action):
            self.t += 1
            return self.observation_space.sample(), 0.0, False, self.t >= 1000, {}

    return Trivial()


def measure_envs(args: argparse.Namespace, base: dict, error_model: str, figures: dict[str, object]) -> None:
    envs = {"ground_truth": DrivingEnv(EnvConfig(**base)),
            "noisy": DrivingEnv(EnvConfig(**base, observation="noisy", error_model=error_model))}
    # A World of its own: the env's world counts no-progress steps (oracle queries) once the env read the counter.
    reference = World.from_config(EnvConfig(**base).world_config())
    world_rates: list[float] = []
    env_rates: dict[str, list[float]] = {k: [] for k in envs}
    for r in range(args.rounds):
        world_rates.append(time_world(reference, args.steps, 100 + r))
        for name, env in envs.items():
            env_rates[name].append(time_env(env, args.steps, 100 + r))
    figures["world_control_steps_per_s"] = max(world_rates)
    for name, rates in env_rates.items():
        figures[f"{name}_env_steps_per_s"] = max(rates)
        figures[f"{name}_vs_world"] = max(rates) / max(world_rates)
        print(f"{name}: {max(rates):.0f} env steps/s vs world {max(world_rates):.0f} control steps/s "
              f"-> {max(rates) / max(world_rates):.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--town", default="town03")
    parser.add_argument("--vehicles", type=int, default=60)
    parser.add_argument("--steps", type=int, default=400, help="control steps per round (ground_truth / noisy)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--predicted-steps", type=int, default=15)
    parser.add_argument("--perception-checkpoint", help="default: a random model of --preset")
    parser.add_argument("--preset", default="cpu", choices=("cpu", "paper"))
    parser.add_argument("--error-model", help="default: fitted on a synthetic predictions table")
    parser.add_argument("--sac-steps", type=int, default=200, help="timed SAC steps per round and variant")
    parser.add_argument("--skip-predicted", action="store_true")
    parser.add_argument("--skip-sac", action="store_true")
    parser.add_argument("--skip-env", action="store_true", help="only the SAC training figures")
    parser.add_argument("--skip-sb3", action="store_true", help="SAC figures of SBX only")
    parser.add_argument("--sbx-train-freq", type=int, default=8,
                        help="also SBX with bursts of K updates every K steps (TrainConfig.train_freq); 1: not")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "policy_speed.json"))
    args = parser.parse_args()

    import torch

    torch.set_num_threads(1)
    tmp = Path(tempfile.mkdtemp(prefix="policy_speed_"))
    error_model = args.error_model or str(synthetic_error_model(tmp / "error_model.json"))
    base = dict(town=args.town, num_vehicles=args.vehicles)
    figures: dict[str, object] = {}
    if not args.skip_env:
        measure_envs(args, base, error_model, figures)
    if not args.skip_predicted:
        ckpt = args.perception_checkpoint or str(tiny_checkpoint(tmp / "perception.pt", args.preset))
        env = DrivingEnv(EnvConfig(**base, observation="predicted", perception_checkpoint=ckpt))
        alone, full = [], []
        for r in range(2):
            alone.append(time_perception_alone(env, args.predicted_steps, 200 + r))
            full.append(time_env(env, args.predicted_steps, 200 + r))
        env.close()
        figures.update(predicted_env_steps_per_s=max(full), rig_plus_predictor_per_s=max(alone),
                       predicted_vs_rig_plus_predictor=max(full) / max(alone),
                       predicted_checkpoint="given" if args.perception_checkpoint else f"random {args.preset} preset")
        print(f"predicted: {max(full):.2f} env steps/s vs rig + predictor {max(alone):.2f}/s "
              f"-> {max(full) / max(alone):.2f}x")
    sbx_note = "not measured (sbx-rl / JAX not importable in this interpreter)"
    if not args.skip_sac:
        backends = [] if args.skip_sb3 else ["sb3"]
        try:
            import sbx

            backends.append("sbx")
            sbx_note = f"sbx-rl {sbx.__version__}"
            if args.sbx_train_freq > 1:
                backends.append(f"sbx_tf{args.sbx_train_freq}")
        except ImportError:
            pass

        def build(variant: str, env_kind: str):
            env = DrivingEnv(EnvConfig(**base)) if env_kind == "env" else trivial_env()
            if variant.startswith("sbx_tf"):
                return sac_model(env, 100, "sbx", train_freq=args.sbx_train_freq)
            return sac_model(env, 100, variant)

        # Models built once; timed in interleaved rounds so load changes hit every variant alike.
        models = {(b, e): build(b, e) for b in backends for e in ("env", "trivial")}
        rates: dict[tuple[str, str], list[float]] = {k: [] for k in models}
        for _ in range(args.rounds):
            for key, model in models.items():
                rates[key].append(sac_rate(model, args.sac_steps))
        for backend in backends:
            prefix = "sac" if backend == "sb3" else backend
            on_env, on_trivial = max(rates[(backend, "env")]), max(rates[(backend, "trivial")])
            figures.update({f"{prefix}_env_steps_per_s": on_env, f"{prefix}_trivial_env_steps_per_s": on_trivial,
                            f"{prefix}_env_vs_trivial": on_env / on_trivial,
                            f"{prefix}_rounds": {f"{k[1]}": [round(x, 1) for x in rates[k]] for k in rates
                                                 if k[0] == backend}})
            print(f"{backend} SAC training: {on_env:.1f} env steps/s on DrivingEnv vs {on_trivial:.1f} on a trivial "
                  f"12-dim env -> {on_env / on_trivial:.2f}x")
        if f"sbx_tf{args.sbx_train_freq}" in backends:
            figures[f"sbx_tf{args.sbx_train_freq}_vs_sbx_on_env"] = (
                figures[f"sbx_tf{args.sbx_train_freq}_env_steps_per_s"] / figures["sbx_env_steps_per_s"])
            figures["sbx_train_freq"] = args.sbx_train_freq
        if "sbx" in backends and "sb3" in backends:
            figures["sbx_vs_sb3_on_env"] = figures["sbx_env_steps_per_s"] / figures["sac_env_steps_per_s"]
    write_result(args.out, {
        "settings": {**base, "steps": args.steps, "rounds": args.rounds, "predicted_steps": args.predicted_steps,
                     "sac_steps": args.sac_steps, "torch_threads": 1, "sac": "Table II (learning_starts 100)",
                     "sbx_train_freq": args.sbx_train_freq},
        "note": "best of rounds; the CPU is shared with other jobs, see the load averages",
        "figures": figures, "sbx": sbx_note},
        benchmark="policy_speed",
        reference="ground_truth / noisy: World.step alone on a World of the same config; predicted: sensor rig + "
                  "Predictor alone; SAC: the same SAC on a trivial 12-dim env; interleaved rounds in the same run")


if __name__ == "__main__":
    main()
