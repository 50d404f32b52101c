"""Simulation speed of our world next to highway-env's ``intersection-v0``, in one run.

What it measures: raw simulation steps per second, without sensors or rendering.

* Ours: ``data_engine.bench.measure_world_speed`` on one town for several traffic sizes
  (ego holds still, background traffic runs), best of ``--repeats``.
* highway-env: ``intersection-v0`` stepped with a fixed action (IDLE) and ``render_mode=None``.
  One ``env.step`` runs ``int(simulation_frequency // policy_frequency)`` simulation frames
  (``AbstractEnv._simulate``), so sim steps/s = policy steps/s x that number. Only ``env.step``
  is timed, as ours times only ``world.step``; the figure counting the resets between episodes
  (frequent: an episode lasts at most 13 policy steps) is reported beside it.

Why: highway-env is the usual light-weight driving simulator for RL; the ratio tells how our
world compares in throughput. highway-env is not a dependency of the project: it is installed
once into its own venv, ``benchmarks/.venv-highway``, and measured there in a subprocess.
Without network the highway-env figure is null and ours are still reported.

    .venv/bin/python benchmarks/world_speed.py --steps 2000
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from _common import write_result  # benchmarks/ is on sys.path when run as a script

from data_engine.bench import measure_world_speed

HERE = Path(__file__).resolve().parent
HIGHWAY_VENV = HERE / ".venv-highway"
HIGHWAY_ENV_ID = "intersection-v0"

# Runs inside the highway-env venv: argv = target sim steps, repeats; prints one JSON line.
HIGHWAY_PROGRAM = r"""
import json, math, os, sys, time
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # never open a window
import gymnasium, highway_env

sim_steps, repeats = int(sys.argv[1]), int(sys.argv[2])
env = gymnasium.make("intersection-v0", render_mode=None)
cfg = env.unwrapped.config
frames = int(cfg["simulation_frequency"] // cfg["policy_frequency"])
idle = env.unwrapped.action_type.actions_indexes["IDLE"]
policy_steps = math.ceil(sim_steps / frames)
best, best_with_resets, episodes, vehicles = 0.0, 0.0, 0, []
for _ in range(repeats):
    env.reset(seed=0)
    for _ in range(5):  # warm up
        env.step(idle)
    env.reset(seed=0)
    elapsed, start = 0.0, time.perf_counter()
    for _ in range(policy_steps):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(idle)
        elapsed += time.perf_counter() - t0
        vehicles.append(len(env.unwrapped.road.vehicles))
        if terminated or truncated:
            episodes += 1
            env.reset()
    best = max(best, policy_steps / elapsed)
    best_with_resets = max(best_with_resets, policy_steps / (time.perf_counter() - start))
print(json.dumps({
    "env": "intersection-v0", "highway_env_version": getattr(highway_env, "__version__", None),
    "gymnasium_version": gymnasium.__version__, "action": "IDLE", "action_index": idle,
    "action_space": str(env.action_space), "simulation_frequency": cfg["simulation_frequency"],
    "policy_frequency": cfg["policy_frequency"], "frames_per_policy_step": frames,
    "policy_steps": policy_steps, "repeats": repeats, "episodes_ended": episodes,
    "policy_steps_per_s": round(best, 1), "sim_steps_per_s": round(best * frames, 1),
    "sim_steps_per_s_with_resets": round(best_with_resets * frames, 1),
    "vehicles_at_end": vehicles[-1], "vehicles_mean": round(sum(vehicles) / len(vehicles), 1),
    "render_mode": env.unwrapped.render_mode, "viewer_created": env.unwrapped.viewer is not None,
}))
"""


def highway_python() -> Path | None:
    """The venv's Python with highway-env installed (created on first use), or None if that fails."""
    python = HIGHWAY_VENV / "bin" / "python"
    if python.exists() and subprocess.run([python, "-c", "import highway_env"], capture_output=True).returncode == 0:
        return python
    print(f"setting up {HIGHWAY_VENV} (once) ...", flush=True)
    try:
        subprocess.run([sys.executable, "-m", "venv", HIGHWAY_VENV], check=True, capture_output=True, text=True)
        subprocess.run([python, "-m", "pip", "install", "-q", "highway-env"], check=True, capture_output=True,
                       text=True)
    except subprocess.CalledProcessError as exc:
        print(f"highway-env unavailable (no network?): {' '.join(map(str, exc.cmd))} failed:\n{exc.stderr.strip()}")
        return None
    return python


def measure_highway(sim_steps: int, repeats: int) -> dict | None:
    python = highway_python()
    if python is None:
        return None
    proc = subprocess.run([python, "-c", HIGHWAY_PROGRAM, str(sim_steps), str(repeats)], capture_output=True,
                          text=True, env={**os.environ, "PYTHONWARNINGS": "ignore"})
    if proc.returncode != 0:
        print(f"highway-env measurement failed:\n{proc.stderr.strip()}")
        return None
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="sim steps per measurement (both simulators)")
    parser.add_argument("--vehicles", type=int, nargs="+", default=[0, 20, 40, 60])
    parser.add_argument("--town", default="town03")
    parser.add_argument("--repeats", type=int, default=3, help="take the best of this many runs")
    parser.add_argument("--out", type=Path, default=HERE / "results" / "world_speed.json")
    args = parser.parse_args(argv)

    # highway-env is measured before and after ours and its better run counts, so a load change during
    # the run does not favour our side.
    highway_runs = [measure_highway(args.steps, args.repeats)]
    ours = []
    for vehicles in args.vehicles:
        runs = [measure_world_speed(town=args.town, vehicles=vehicles, steps=args.steps, seed=0)
                for _ in range(args.repeats)]
        ours.append(max(runs, key=lambda r: r["steps_per_s"]))
        print(f"ours: {args.town} {vehicles} vehicles: {ours[-1]['steps_per_s']} steps/s", flush=True)
    highway_runs.append(measure_highway(args.steps, args.repeats))
    measured = [h for h in highway_runs if h]
    highway = max(measured, key=lambda h: h["sim_steps_per_s"]) if measured else None
    if highway:
        highway["sim_steps_per_s_before_and_after_ours"] = [h["sim_steps_per_s"] for h in measured]
    ref = highway["sim_steps_per_s"] if highway else None

    rows = [(f"mta-rl {args.town} {r['vehicles']} vehicles", r["steps_per_s"]) for r in ours]
    rows.append((f"highway-env {HIGHWAY_ENV_ID}", ref))
    print(f"\n{'simulator':<36} {'sim steps/s':>12} {'ratio to highway-env':>21}")
    for name, speed in rows:
        speed_s = f"{speed:.1f}" if speed is not None else "n/a"
        ratio_s = f"{speed / ref:.2f}x" if speed is not None and ref else "n/a"
        print(f"{name:<36} {speed_s:>12} {ratio_s:>21}")
    if highway:
        print(f"\nhighway-env: {highway['simulation_frequency']} Hz sim / {highway['policy_frequency']} Hz policy "
              f"= {highway['frames_per_policy_step']} frames per env.step, {highway['policy_steps_per_s']} "
              f"policy steps/s ({highway['sim_steps_per_s_with_resets']} sim steps/s counting resets), "
              f"{highway['vehicles_at_end']} vehicles at the end "
              f"(mean {highway['vehicles_mean']})")

    for r in ours:
        r["ratio_to_highway_env"] = round(r["steps_per_s"] / ref, 2) if ref else None
    write_result(args.out, {"town": args.town, "steps": args.steps, "repeats": args.repeats, "ours": ours,
                            "highway_env": highway},
                 benchmark="world_speed",
                 reference=f"highway-env {HIGHWAY_ENV_ID} (IDLE action, render_mode=None) in its own venv, same run, "
                           "best of the same repeats; sim steps/s = policy steps/s x frames per policy step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
