"""Built-in towns (CARLA Town01-03 as SUMO nets, shipped as package data) and ``--town`` resolution.

``netgen07`` is a SUMO net that is not a CARLA town (SUMO's own netgenerate, random layout; how it was made:
``maps/README-Netgen07.txt``): the perception plan's zero-shot test town for "any SUMO net".
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from data_engine.sim.road_network import RoadNetwork
from data_engine.sim.sumo_net import NetworkLoadError, load_sumo_network

BUILTIN_TOWNS = {"town01": "Town01.net.xml", "town02": "Town02.net.xml", "town03": "Town03.net.xml",
                 "netgen07": "Netgen07.net.xml"}
PROCEDURAL_PREFIX = "procedural"


def builtin_town_path(name: str) -> Path:
    return Path(str(resources.files("data_engine") / "maps" / BUILTIN_TOWNS[name]))


def town_label(town: str) -> str:
    """Short name for a ``--town`` value (built-in name, 'procedural[:seed]' or a net path)."""
    key = town.lower()
    if key in BUILTIN_TOWNS or key.startswith(PROCEDURAL_PREFIX):
        return key
    return Path(town).name.removesuffix(".net.xml").removesuffix(".xml")


@functools.lru_cache(maxsize=16)
def _load_cached(path: str, name: str) -> RoadNetwork:
    return load_sumo_network(path, name=name)


def load_town(town: str) -> RoadNetwork:
    """Load a built-in town, ``procedural`` / ``procedural:<seed>``, or any SUMO ``.net.xml`` by path.

    Networks are immutable after build, so they are cached per path.
    """
    key = town.lower()
    if key in BUILTIN_TOWNS:
        return _load_cached(str(builtin_town_path(key)), key)
    if key.startswith(PROCEDURAL_PREFIX):
        from data_engine.sim.procedural import ProceduralTownConfig, generate_town

        _, _, seed_text = key.partition(":")
        try:
            seed = int(seed_text) if seed_text else 0
        except ValueError as exc:
            raise NetworkLoadError(f"--town {town!r}: expected 'procedural' or 'procedural:<integer seed>'") from exc
        return generate_town(ProceduralTownConfig(seed=seed, name=f"procedural:{seed}"))
    path = Path(town).expanduser()
    if not path.exists():
        names = ", ".join(sorted(BUILTIN_TOWNS))
        raise NetworkLoadError(f"{town}: no such built-in town ({names}, procedural[:seed]) or file")
    return _load_cached(str(path.resolve()), town_label(town))
