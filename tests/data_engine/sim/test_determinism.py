"""Same seed + same actions -> the same world bits in any process (red team R3).

A closed-loop drive (the expert's executed controls plus seeded noise, float32 like a policy's
actions) is recorded in one subprocess; the recorded actions are replayed open loop in a second
subprocess with a different allocation history (odd-sized arrays allocated and kept, one-thread
BLAS / OpenMP settings, another hash seed) and in this process; every step's state hash must match.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[3]
TOWN, VEHICLES, SEED, CONTROL_STEPS = "procedural:3", 25, 7, 300


def _world():
    from data_engine.sim.traffic import TrafficConfig
    from data_engine.sim.world import World, WorldConfig

    # Pedestrians on, at a high rate, so walkers take part in what is hashed.
    world = World.from_config(WorldConfig(town=TOWN, traffic=TrafficConfig(num_vehicles=VEHICLES),
                                          pedestrian_crossings_per_minute=6.0, ambient_pedestrians_per_minute=6.0))
    world.reset(SEED)
    return world


def _step(world, action: np.ndarray) -> list[str]:
    from data_engine.sim.vehicle import EgoControl

    control = EgoControl(float(action[0]), float(action[1]))
    hashes = []
    for _ in range(world.config.control_interval):
        world.step(control)
        hashes.append(world.state_hash())
    return hashes


def record(path: Path) -> None:
    from data_engine.expert import ExpertConfig, ExpertDriver

    world = _world()
    expert = ExpertDriver(world, ExpertConfig(replan=True))
    expert.reset(np.random.default_rng(SEED))
    noise = np.random.default_rng(SEED + 1)
    actions, hashes = [], []
    for _ in range(CONTROL_STEPS):
        executed = expert.act(0.1)[1]
        action = np.clip(np.array([executed.steer, executed.long]) + noise.normal(0.0, 0.15, 2), -1, 1)
        actions.append(action.astype(np.float32))
        hashes.extend(_step(world, actions[-1]))
    np.savez(path, actions=np.array(actions), hashes=np.array(hashes))


def replay(actions: np.ndarray) -> list[str]:
    world = _world()
    hashes = []
    for action in actions:
        hashes.extend(_step(world, action))
    return hashes


def _perturb_allocations() -> list:
    keep = []
    for k in range(1, 300):
        block = np.empty(k * 7 + 3)
        if k % 3 == 0:
            keep.append(block)
        if k % 5 == 0:
            keep.append(bytearray(k * 13 + 1))
    return keep


def _run(*args: str, env: dict[str, str] | None = None) -> None:
    full_env = {**os.environ, "PYTHONPATH": str(REPO), **(env or {})}
    subprocess.run([sys.executable, __file__, *args], check=True, cwd=REPO, env=full_env, timeout=300)


def test_recorded_actions_replay_to_the_same_bits_in_another_process(tmp_path):
    recorded = tmp_path / "recorded.npz"
    _run("record", str(recorded))
    replayed = tmp_path / "replayed.npz"
    _run("replay", str(recorded), str(replayed), env={"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                                                      "OPENBLAS_NUM_THREADS": "1", "PYTHONHASHSEED": "123"})
    ref = np.load(recorded)
    other = np.load(replayed)["hashes"]
    here = replay(ref["actions"])
    n = len(ref["hashes"])
    assert n >= CONTROL_STEPS and len(set(ref["hashes"].tolist())) > n // 2  # the world moved
    first = next((k for k in range(n) if other[k] != ref["hashes"][k]), None)
    assert first is None, f"another process differs from sim step {first + 1}"
    assert here == ref["hashes"].tolist()


if __name__ == "__main__":
    mode = sys.argv[1]
    if mode == "record":
        record(Path(sys.argv[2]))
    else:
        _kept = _perturb_allocations()
        np.savez(sys.argv[3], hashes=np.array(replay(np.load(sys.argv[2])["actions"])))
