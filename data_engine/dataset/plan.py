"""The deterministic plan of a generation: episode specs and which worker writes them into which shard.

Its own module so that the generator and the mcap writer / exporter both use ``EpisodeSpec``
without importing each other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from data_engine.dataset.config import GenerateConfig
from data_engine.dataset.schema import shard_name


@dataclass(frozen=True)
class EpisodeSpec:
    episode: int  # global episode id of the generation
    town: str
    vehicles: int
    seed: int


@dataclass(frozen=True)
class ShardSpec:
    name: str
    worker: int
    index: int
    episodes: tuple[EpisodeSpec, ...]


def plan_shards(config: GenerateConfig) -> list[ShardSpec]:
    """Deterministic plan: episode -> (slice, worker) round robin -> shards of episodes_per_shard."""
    seeds = np.random.SeedSequence(config.seed).generate_state(config.episodes, dtype=np.uint32)
    episodes = [EpisodeSpec(e, config.towns[e % len(config.towns)], config.vehicles[(e // len(config.towns))
                                                                                 % len(config.vehicles)],
                            int(seeds[e])) for e in range(config.episodes)]
    mine = [ep for ep in episodes if ep.episode % config.num_shards == config.shard_index]
    shards = []
    for w in range(config.workers):
        worker_id = config.shard_index * config.workers + w
        eps = mine[w:: config.workers]
        for k in range(0, len(eps), config.episodes_per_shard):
            index = k // config.episodes_per_shard
            shards.append(ShardSpec(shard_name(worker_id, index), worker_id, index,
                                    tuple(eps[k: k + config.episodes_per_shard])))
    return shards
