"""Data plans: the generations a perception experiment needs, as a file (``perception/plans/*.json``).

A plan lists generations (towns, episodes, seed, densities, frames per episode) in two roles:
``pool`` generations are split by episode into train / val / test (stratified by town, see
``perception/split.py``); ``zero_shot`` generations are towns never trained on. ``mtarl-perception
plan PLAN --data DIR`` prints the ``mtarl-data generate`` commands; with ``--run`` it runs them
one after another (each with ``--resume``: an interrupted plan continues where it stopped, across
sessions; a finished generation is skipped) and then writes ``DIR/split.json``.

A plan may ``"extends": "other-plan.json"`` (a path relative to the plan file): its generations are the
other plan's plus its own, in the same data root, and its split (``DIR/split-<name>.json``) keeps every
episode of the other plan's split in its subset and ranks only the new episodes (per town, among
themselves). So a checkpoint trained on the base split can be fine-tuned on the extended one without a
test episode of the base leaking into training (e.g. on-policy data, ``data_engine.drivers``).
"""

from __future__ import annotations

import json
import logging
import shlex
import subprocess
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from data_engine.config_io import config_from_dict
from data_engine.drivers import DriverConfig
from data_engine.expert import ExpertConfig
from perception.split import SplitConfig

logger = logging.getLogger(__name__)
PLAN_FORMAT = "mtarl-perception-plan/1"
ROLES = ("pool", "zero_shot")


@dataclass(frozen=True)
class Generation:
    name: str  # output directory under the data root
    towns: tuple[str, ...]
    episodes: int
    seed: int
    role: str = "pool"
    vehicles: tuple[int, ...] = (20, 40, 60)
    frames_per_episode: int = 100
    pedestrian_rate: float = 2.0
    weather: str = "random"
    episodes_per_shard: int = 10
    workers: int = 2
    # ExpertConfig overrides of this generation (e.g. {"offset_rate": 0.4}), passed as --expert KEY=VALUE
    expert: dict[str, Any] = field(default_factory=dict)
    # DriverConfig overrides (data_engine.drivers: on-policy data, e.g. the rule agent on a perception
    # checkpoint with the expert as safety driver), passed as --driver KEY=VALUE; {}: the expert drives
    driver: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.name or "/" in self.name:
            raise ValueError(f"Generation.name must be a plain directory name, got {self.name!r}")
        if self.role not in ROLES:
            raise ValueError(f"Generation {self.name}: role must be one of {ROLES}, got {self.role!r}")
        if not self.towns:
            raise ValueError(f"Generation {self.name}: towns must not be empty")
        for key in ("episodes", "frames_per_episode", "episodes_per_shard", "workers"):
            if getattr(self, key) < 1:
                raise ValueError(f"Generation {self.name}: {key} must be >= 1, got {getattr(self, key)}")
        config_from_dict(ExpertConfig, self.expert, where=f"Generation {self.name}: expert")  # fail early
        config_from_dict(DriverConfig, self.driver, where=f"Generation {self.name}: driver")

    def _expert_pairs(self) -> list[str]:
        return [f"{key}={json.dumps(value)}" for key, value in sorted(self.expert.items())]

    def _driver_pairs(self) -> list[str]:
        return [f"{key}={json.dumps(value)}" for key, value in sorted(self.driver.items())]

    @property
    def frames(self) -> int:
        return self.episodes * self.frames_per_episode

    def command(self, data_root: Path, binary: str = "mtarl-data", extra: tuple[str, ...] = ()) -> list[str]:
        """The ``mtarl-data generate`` call (``binary`` may be several words, e.g. ``python -m data_engine.cli``)."""
        return [*shlex.split(binary), "generate", "--town", *self.towns,
                "--episodes", str(self.episodes), "--frames-per-episode", str(self.frames_per_episode),
                "--vehicles", *map(str, self.vehicles), "--pedestrian-rate", f"{self.pedestrian_rate:g}",
                "--weather", self.weather, "--workers", str(self.workers),
                "--episodes-per-shard", str(self.episodes_per_shard), "--seed", str(self.seed),
                "--out", str(Path(data_root) / self.name), "--resume",
                *(arg for pair in self._expert_pairs() for arg in ("--expert", pair)),
                *(arg for pair in self._driver_pairs() for arg in ("--driver", pair)), *extra]

    def is_complete(self, data_root: Path) -> bool:
        """manifest.json lists every planned frame (the data engine rewrites it after each shard)."""
        manifest = Path(data_root) / self.name / "manifest.json"
        if not manifest.is_file():
            return False
        try:
            return int(json.loads(manifest.read_text()).get("frames", -1)) == self.frames
        except (ValueError, json.JSONDecodeError):
            return False


@dataclass(frozen=True)
class DataPlan:
    name: str
    description: str
    generations: tuple[Generation, ...]
    split: SplitConfig = field(default_factory=SplitConfig)
    min_frames: int = 0
    base: DataPlan | None = None  # the plan this one extends (its generations come first in ``generations``)

    def __post_init__(self) -> None:
        if self.base is not None and self.generations[:len(self.base.generations)] != self.base.generations:
            raise ValueError(f"DataPlan {self.name}: an extending plan's generations must start with its base's")
        names = [g.name for g in self.generations]
        if len(set(names)) != len(names):
            raise ValueError(f"DataPlan {self.name}: generation names must be unique, got {names}")
        seeds = [g.seed for g in self.generations]
        if len(set(seeds)) != len(seeds):
            raise ValueError(f"DataPlan {self.name}: generation seeds must be unique (else episodes repeat)")
        overlap = set(self.pool_towns) & set(self.zero_shot_towns)
        if overlap:
            raise ValueError(f"DataPlan {self.name}: zero-shot towns {sorted(overlap)} are also in the pool")
        if self.pool_frames < self.min_frames:
            raise ValueError(f"DataPlan {self.name}: {self.pool_frames} pool frames, min_frames is {self.min_frames}")

    @property
    def pool_towns(self) -> list[str]:
        return sorted({t for g in self.generations if g.role == "pool" for t in g.towns})

    @property
    def zero_shot_towns(self) -> list[str]:
        return sorted({t for g in self.generations if g.role == "zero_shot" for t in g.towns})

    @property
    def pool_frames(self) -> int:
        return sum(g.frames for g in self.generations if g.role == "pool")

    @property
    def split_file(self) -> str:
        """The split's file name in the data root: ``split.json``, or ``split-<name>.json`` for an extension."""
        return "split.json" if self.base is None else f"split-{self.name}.json"

    @property
    def own_generations(self) -> tuple[Generation, ...]:
        return self.generations[len(self.base.generations):] if self.base is not None else self.generations

    def split_config(self) -> SplitConfig:
        return SplitConfig(val_fraction=self.split.val_fraction, test_fraction=self.split.test_fraction,
                           zero_shot_towns=tuple(self.zero_shot_towns), salt=self.split.salt)

    def to_dict(self) -> dict[str, Any]:
        own = {"format": PLAN_FORMAT} | asdict(self)
        own.pop("base")
        if self.base is not None:  # the generations are listed whole; the base is named by its name
            own["extends"] = self.base.name
        return own

    @staticmethod
    def from_dict(data: dict[str, Any], source: str = "plan", base: DataPlan | None = None) -> DataPlan:
        if data.get("format") != PLAN_FORMAT:
            raise ValueError(f"{source}: field 'format' must be {PLAN_FORMAT!r}")
        try:
            generations = tuple(Generation(**(g | {"towns": tuple(g["towns"]),
                                                   "vehicles": tuple(g.get("vehicles", (20, 40, 60)))}))
                                for g in data["generations"])
            split = SplitConfig.from_dict(data.get("split", {}))
            if base is not None:
                generations = base.generations + generations
                if "split" not in data:
                    split = base.split
            return DataPlan(name=data["name"], description=data.get("description", ""), generations=generations,
                            split=split, min_frames=int(data.get("min_frames", 0)), base=base)
        except (KeyError, TypeError) as exc:
            raise ValueError(f"{source}: bad plan ({exc})") from exc


def load_plan(path: str | Path) -> DataPlan:
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError as exc:
        raise FileNotFoundError(f"{path}: plan not found") from exc
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc
    base = None
    if isinstance(data, dict) and data.get("extends"):
        base = load_plan(path.parent / str(data.pop("extends")))
    return DataPlan.from_dict(data, str(path), base=base)


def run_plan(plan: DataPlan, data_root: Path, binary: str = "mtarl-data", dry_run: bool = False,
             extra: tuple[str, ...] = ()) -> list[list[str]]:
    """Run (or with ``dry_run`` only list) the generations not yet complete, then write ``split.json``.

    ``extra``: further ``generate`` flags (``--tiny`` for smoke tests). Returns the commands run / to run.
    """
    data_root = Path(data_root)
    if plan.base is not None and not dry_run:  # checked before anything is generated
        base_path = data_root / plan.base.split_file
        if not base_path.is_file():
            raise FileNotFoundError(f"{base_path}: the split of the base plan {plan.base.name!r} is missing (run that "
                                    "plan first)")
    todo = [g for g in plan.generations if not g.is_complete(data_root)]
    commands = [g.command(data_root, binary, extra) for g in todo]
    if dry_run:
        return commands
    for generation, command in zip(todo, commands, strict=True):
        logger.info("plan %s: %s (%d frames)", plan.name, generation.name, generation.frames)
        subprocess.run(command, check=True)
    from perception.split import load_split, make_split, stamp_generations, write_split

    keep, base_entry = None, {}
    if plan.base is not None:  # the base's episodes keep their subsets (see the module docstring)
        base_split = load_split(base_path)
        keep = base_split.subsets
        base_entry = {"base_split": {"file": plan.base.split_file, "sha256": base_split.sha256}}
    split = make_split([data_root / g.name for g in plan.generations], plan.split_config(), keep=keep) | {
        "plan": plan.to_dict()} | base_entry
    target = data_root / plan.split_file
    unchanged = False
    if target.is_file():  # keep the file (and so its sha256, which runs record) when nothing changed
        old = json.loads(target.read_text())
        fresh = json.loads(json.dumps(split))  # the form it has on disk (tuples -> lists)
        unchanged = all(old.get(k) == fresh[k] for k in ("episodes", "config", "data_fingerprint"))
        if not unchanged:
            logger.warning("%s: the data changed; writing a new split (runs record the sha256 of the one they "
                           "used)", target)
    if not unchanged:
        write_split(split, target)
    # The dataset names its split: every generation's manifest.json carries it (also when it was kept).
    # An extension stamps only its own generations: the base's keep naming the base split, which holds them alike.
    stamp_generations(target, [data_root / g.name for g in plan.own_generations])
    return commands


def shell_lines(commands: list[list[str]]) -> list[str]:
    return [" ".join(shlex.quote(c) for c in command) for command in commands]
