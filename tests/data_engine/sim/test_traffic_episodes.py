"""Regression episodes of the expert evaluation grid that background traffic left unfinished.

Each one is the exact evaluation episode (shipped route file, episode seed, density), driven by the
privileged expert through the real env, as ``mtarl-eval run --agent expert`` does; before the fix named
in each case the expert stood in a background-traffic hold-up until the time cap.
"""

from __future__ import annotations

import pytest

from evaluation.config import EvalConfig
from evaluation.routes import load_routes, shipped_route_file
from evaluation.runner import make_env
from policy.agents import load_agent


def _drive(town: str, route_id: str, density: int, seed: int, cap: int) -> tuple[str, int, int]:
    routes = load_routes(shipped_route_file(town))
    k = [s.route_id for s in routes.specs].index(route_id)
    env = make_env(EvalConfig(agent="expert"), routes.town, density, cap)
    agent = load_agent("expert", env)
    obs, info = env.reset(seed=seed, options={"route": routes.routes[k]})
    agent.reset(seed)
    for step in range(1, cap + 1):
        obs, _, terminated, truncated, info = env.step(agent.act(obs, info))
        if terminated or truncated:
            return str(info["termination"]), step, env.world.traffic.red_light_crossings
    return "time_cap", cap, env.world.traffic.red_light_crossings


@pytest.mark.parametrize(("town", "route_id", "density", "seed", "cap"), [
    # A car standing on a Town03 junction-1469 connector it held waited for a merging connector, i.e. for
    # itself; the ego yielded to it 1535 steps (fix: own reservations do not block).
    ("town03", "town03_00", 20, 384264051, 2544),
    # A permissive left turn at Town02 junction 242 facing a steady oncoming stream never went; the ego
    # queued behind it 1103 steps (fix: a request starved for TrafficConfig.starvation_wait s has priority).
    ("town02", "town02_03", 60, 510908054, 1633),
    # Cars entered junction 298 behind a creeping queue on -6_0 and stood in it ~30 s; queues closed a ring
    # round the block and the ego stood 1300 steps (fix: the keep-clear rule, traffic.keep_clear).
    ("town02", "town02_01", 60, 1316577962, 1605),
])
def test_expert_finishes_episodes_background_traffic_used_to_block(town, route_id, density, seed, cap):
    termination, steps, red = _drive(town, route_id, density, seed, cap)
    assert termination == "route_completed", f"{town}/{route_id}/{density} seed {seed}: {termination} at {steps}"
    assert red == 0
