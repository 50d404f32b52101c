"""``make demo``, policy part: train a small SAC for a few minutes on a procedural town, then drive it.

The same :func:`policy.train.train` as ``mtarl-policy train`` (small network and buffer, short
warm-up, ground-truth observations, no traffic) on ``procedural``, then SAC, CAL's rule-based
controller, the privileged expert and random actions on the same seeded episodes. What to expect
after 5000 steps (~1 min here): SAC drives along its route (tens of metres, random actions: ~5 m),
well short of the rule agent and the expert, and it has not yet learned to stop for lights (the
paper trains 2M steps; the episode reward is still rising at 10k, see ``sac/reward_curve.png``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.jsonio import write_json
from policy.env import DrivingEnv, EnvConfig
from policy.quick_eval import run_episodes, summarise
from policy.train import TrainConfig, train

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PolicyDemoConfig(DictConfig):
    """``mtarl-policy demo`` (help / cli: its options, derived by data_engine.config_cli)."""

    out: str = option(help="output directory (the SAC run in OUT/sac, the comparison in OUT/policy_demo.json)")
    steps: int = option(5000, "SAC training env steps (~1 min on 2 cores)")
    learning_starts: int = option(300, "env steps of random actions before the first update (< steps)")
    episodes: int = option(3, "seeded evaluation episodes per agent")
    episode_steps: int = option(200, "control steps per episode (training and evaluation)")
    seed: int = option(0, "seed of SAC and of the evaluation episodes")

    def __post_init__(self) -> None:
        for name in ("steps", "episodes", "episode_steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"PolicyDemoConfig.{name} must be >= 1, got {getattr(self, name)}")
        if not 0 <= self.learning_starts < self.steps:
            raise ValueError(f"PolicyDemoConfig.learning_starts must be in [0, steps), got {self.learning_starts}")


def run_policy_demo(config: PolicyDemoConfig) -> dict[str, Any]:
    out = Path(config.out)
    env_cfg = EnvConfig(town="procedural", num_vehicles=0, pedestrians=False, route_min_length=150.0,
                        replan_min_length=100.0, max_episode_steps=config.episode_steps)
    run_dir = out / "sac"
    if run_dir.exists() and (run_dir / "final.zip").exists():
        logger.info("%s: reusing the trained demo policy", run_dir)
        final = run_dir / "final.zip"
    else:
        final = train(TrainConfig(env=env_cfg, out=str(run_dir), steps=config.steps,
                                  learning_starts=config.learning_starts, buffer_size=max(config.steps, 1000),
                                  batch_size=64, net_arch=(64, 64), learning_rate=1e-3,
                                  checkpoint_every=max(config.steps // 3, 1), seed=config.seed))
    env = DrivingEnv(env_cfg)
    seeds = [10_000 + config.seed + k for k in range(config.episodes)]
    agents = {"sac": f"sac:{final}", "rule": "rule", "expert": "expert", "random": "random"}
    results = {name: summarise(run_episodes(env, spec, seeds, config.episode_steps)) for name, spec in agents.items()}
    summary = {"config": config.to_dict(), "env": env_cfg.to_dict(), "seeds": seeds, "agents": results,
               "reward_curve": str(run_dir / "reward_curve.png"), "policy": str(final)}
    write_json(out / "policy_demo.json", summary)
    return summary
