"""Evaluation throughput against the world's own stepping, in one run.

What it measures, per worker (one process), on the shipped routes of one town:

* evaluation: control steps/s of :func:`evaluation.runner.run_episode` (``DrivingEnv`` reset and
  steps, observation, reward, the agent, the episode record and its trajectory), wall time of
  whole episodes;
* reference: the same episodes replayed through ``World.reset`` + ``World.step`` alone with the
  controls the agent executed (recorded during the evaluation), the same number of sim steps per
  control step and the same early stop at terminal events. The replay must end in the same world
  state (checked with ``World.state_hash``), so both sides did the same simulation work.

Each episode runs ``--rounds`` times, evaluation and replay interleaved, and the best time of each
side counts (the machine is shared). Ratio = evaluation steps/s / World.step-alone steps/s (target
>= 0.8: the evaluation loop must not cost more than a quarter of the world's own time).
World.step itself includes the oracle queries the world needs for its own bookkeeping
(no-progress counter); the expert, observation and reward are the evaluation's overhead.

With ``--perception CKPT`` it also measures ``predicted`` observations (sensor rig + Predictor in
the loop) against the sensor rig + Predictor alone on the same frames.

    .venv/bin/python benchmarks/eval_speed.py --town town03 --vehicles 60 --routes 3
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from evaluation.config import EvalConfig
from evaluation.runner import build_grid, load_route_sets, make_env, resolve_route_files, run_episode
from policy.agents import load_agent

TERMINAL = {EventKind.COLLISION_VEHICLE, EventKind.COLLISION_PEDESTRIAN, EventKind.COLLISION_OTHER,
            EventKind.RED_LIGHT, EventKind.STOP_SIGN, EventKind.OFF_ROAD, EventKind.OFF_LANE}


class Recording:
    """Wraps an agent and keeps the actions it returns (what the env executed, clipped to [-1, 1])."""

    def __init__(self, agent):
        self.agent = agent
        self.actions: list[np.ndarray] = []

    def reset(self, seed: int) -> None:
        self.actions = []
        self.agent.reset(seed)

    def act(self, observation, info):
        action = self.agent.act(observation, info)
        self.actions.append(np.clip(np.asarray(action, dtype=np.float64).reshape(2), -1.0, 1.0))
        return action


def replay(world, seed: int, route, actions: list[np.ndarray]) -> tuple[float, str]:
    """World.reset + World.step alone with the recorded controls; (seconds, final state hash)."""
    interval = world.config.control_interval
    t0 = time.perf_counter()
    world.reset(seed, route=route)
    for action in actions:
        control = EgoControl(float(action[0]), float(action[1]))
        for _ in range(interval):
            result = world.step(control)
            if any(e.kind in TERMINAL for e in result.events):
                break
    return time.perf_counter() - t0, world.state_hash()


def predicted_speed(args: argparse.Namespace, route_sets, steps: int) -> dict:
    """Evaluation with ``predicted`` observations vs the sensor rig + Predictor alone on the same frames."""
    import tempfile

    import torch
    from policy_speed import tiny_checkpoint  # same untrained-preset checkpoint as the policy benchmark

    rs = route_sets[0]
    with tempfile.TemporaryDirectory() as tmp:
        ckpt = args.perception or str(tiny_checkpoint(Path(tmp) / "perception.pt", args.preset))
        cfg = EvalConfig(out=tmp, agent=args.agent, observation="predicted", perception=ckpt, towns=(args.town,),
                         densities=(args.vehicles,), repeats=1, max_routes=1)
        torch.set_num_threads(cfg.torch_threads)  # as the runner's workers do
        spec = build_grid(cfg, route_sets)[0]
        spec = type(spec)(**{**spec.__dict__, "cap_steps": steps})
        env = make_env(cfg, rs.town, args.vehicles, steps)
        agent = Recording(load_agent(args.agent, env))
        route = rs.routes[spec.route_index]
        run_episode(env, agent, route, type(spec)(**{**spec.__dict__, "cap_steps": 5}), cfg, {})  # warm-up
        t0 = time.perf_counter()
        record, _ = run_episode(env, agent, route, spec, cfg, {})
        eval_s = time.perf_counter() - t0
        # Reference: replay the world (untimed) and time only rig.read() + Predictor.predict() per control step.
        world = env.world
        world.reset(spec.seed, route=route)
        env._rig.reset(spec.seed)
        perception_s = 0.0
        for action in agent.actions:
            control = EgoControl(float(action[0]), float(action[1]))
            for _ in range(world.config.control_interval):
                world.step(control)
            t1 = time.perf_counter()
            env._predict(world.affordances())
            perception_s += time.perf_counter() - t1
        env.close()
    n = record["steps"]
    return {"control_steps": n, "preset": args.preset if not args.perception else "checkpoint",
            "evaluation_control_steps_per_s": round(n / eval_s, 2),
            "rig_plus_predictor_alone_steps_per_s": round(n / perception_s, 2), "torch_threads": cfg.torch_threads,
            "ratio_eval_to_rig_plus_predictor": round((n / eval_s) / (n / perception_s), 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--town", default="town03")
    parser.add_argument("--vehicles", type=int, default=60)
    parser.add_argument("--routes", type=int, default=3, help="first N shipped routes of the town")
    parser.add_argument("--agent", default="expert")
    parser.add_argument("--max-steps", type=int, default=1500, help="control steps per episode at most")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved eval / replay rounds, best of each")
    parser.add_argument("--load", default="", help="what else ran on the machine (recorded)")
    parser.add_argument("--predicted-steps", type=int, default=0,
                        help="also measure predicted observations over this many control steps (0: skip)")
    parser.add_argument("--preset", default="cpu", help="perception preset of the untrained model (no --perception)")
    parser.add_argument("--perception", help="a perception checkpoint instead of an untrained --preset model")
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "eval_speed.json"))
    args = parser.parse_args()

    cfg = EvalConfig(out="/tmp/eval_speed", agent=args.agent, towns=(args.town,), densities=(args.vehicles,),
                     repeats=1, max_routes=args.routes)
    route_sets = load_route_sets(resolve_route_files(cfg))
    rs = route_sets[0]
    grid = build_grid(cfg, route_sets)
    env = make_env(cfg, rs.town, args.vehicles, args.max_steps)
    agent = Recording(load_agent(args.agent, env))
    episodes = []
    for spec in grid:
        spec = type(spec)(**{**spec.__dict__, "cap_steps": min(spec.cap_steps, args.max_steps)})
        route = rs.routes[spec.route_index]
        run_episode(env, agent, route, spec, cfg, {})  # warm-up of caches (first episode only matters)
        # Interleaved rounds, best of each side: a load spike on the shared machine hits one round only.
        eval_s = world_s = float("inf")
        same = True
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            record, _ = run_episode(env, agent, route, spec, cfg, {})
            eval_s = min(eval_s, time.perf_counter() - t0)
            eval_hash = env.world.state_hash()
            seconds, world_hash = replay(env.world, spec.seed, route, agent.actions)
            world_s = min(world_s, seconds)
            same = same and eval_hash == world_hash
        episodes.append({"key": spec.key, "steps": record["steps"], "termination": record["termination"],
                         "eval_s": round(eval_s, 3), "world_s": round(world_s, 3), "same_final_state": same})
    steps = sum(e["steps"] for e in episodes)
    eval_sps = steps / sum(e["eval_s"] for e in episodes)
    world_sps = steps / sum(e["world_s"] for e in episodes)
    predicted = predicted_speed(args, route_sets, args.predicted_steps) if args.predicted_steps else None
    write_result(args.out, {
        "load": args.load,
        "setting": {"town": args.town, "vehicles": args.vehicles, "agent": args.agent, "observation": "ground_truth",
                    "routes": args.routes, "max_steps": args.max_steps, "control_hz": 10,
                    "sim_steps_per_control_step": env.world.config.control_interval},
        "episodes": episodes,
        "figures": {"control_steps": steps, "evaluation_control_steps_per_s": round(eval_sps, 1),
                    "world_step_alone_control_steps_per_s": round(world_sps, 1),
                    "ratio_eval_to_world": round(eval_sps / world_sps, 3),
                    "all_replays_reproduce_the_state": all(e["same_final_state"] for e in episodes)},
        "predicted": predicted,
    }, benchmark="eval_speed",
        reference="World.reset + World.step replaying the controls the evaluation executed (same final state "
                  "hash), interleaved rounds, best of each; predicted: sensor rig + Predictor alone on the same frames")


if __name__ == "__main__":
    main()
