"""SAC training on DrivingEnv (stable-baselines3), resumable, with the paper's Table II as the defaults.

Run directory ``DIR``:

- ``config.json``: the resolved :class:`TrainConfig` (env config included) and library versions;
- ``progress.csv``: one row per finished episode (timesteps, reward, each reward term summed over
  the episode, length, distance, route completion, routes completed, termination reason);
- ``tb/``: TensorBoard (SB3's ``train/*`` losses plus ``episode/*``, ``reward/*``, ``termination/*``);
- ``checkpoints/step_<N>/``: ``model.zip``, ``replay_buffer.pkl``, ``state.json`` (RNG states and
  counters), written to a temporary folder and renamed, so an interrupted run leaves its last
  complete checkpoint loadable; ``checkpoints/latest`` names it (the last ``keep_checkpoints`` are kept);
- ``reward_curve.png`` (like the paper's Fig. 4) and ``final.zip``.

``--resume`` loads the latest checkpoint (model, replay buffer, step count, torch / numpy /
python RNG states) and continues to ``steps``; only bookkeeping (``steps``, ``checkpoint_every``,
``keep_checkpoints``, ``keep_models_every``, ``out``, ``device``, threads, progress bar) may differ
from the saved config, anything else is an error naming the fields. Episodes running at the
checkpoint are not part of it: the envs start fresh episodes, seeded from (seed, step), on resume.

N workers run the env in ``SubprocVecEnv`` processes; SAC then takes N gradient steps per vector
step (``train_freq=1, gradient_steps=N``), keeping one update per env step as in the paper.
``train_freq=K`` keeps that ratio in bursts: K vector steps, then K x N gradient steps. SBX runs a
burst as one jitted ``fori_loop`` over one sampled batch of K x N x batch_size transitions, so the
per-call cost (dispatch, replay sampling) is paid once per burst: 1.2-1.6x the env steps/s at K=8
here (BENCHMARKS.md); the policy then acts with parameters up to K-1 updates old.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import pickle
import random
import shutil
import time
from collections import Counter, deque
from dataclasses import asdict, dataclass, field
from functools import cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

from data_engine.config_cli import option
from data_engine.config_io import DictConfig
from data_engine.jsonio import write_json
from policy.env import DrivingEnv, EnvConfig, Termination
from policy.reward import TERM_NAMES

logger = logging.getLogger(__name__)

RESUMABLE_FIELDS = frozenset({"out", "steps", "checkpoint_every", "keep_checkpoints", "keep_models_every",
                              "progress_bar", "device",
                              "torch_threads"})  # run bookkeeping, not what is learned
CSV_COLUMNS = ("timesteps", "episode", "env", "reward", *(f"reward_{t}" for t in TERM_NAMES), "length",
               "distance_m", "route_completion", "routes_completed", "termination", "wall_s")


class ResumeError(ValueError):
    """``--resume`` against a run that cannot be continued with this config."""


@dataclass(frozen=True)
class TrainConfig(DictConfig):  # from_dict: config_io.config_from_dict (unknown keys an error, JSON lists -> tuples)
    """SAC hyper-parameters (paper Table II defaults; the rest SB3's defaults) and run settings."""

    # help / cli: the mtarl-policy train options (data_engine.config_cli derives them from these fields)
    env: EnvConfig = field(default_factory=EnvConfig)
    out: str = option("runs/policy/sac", "run directory")
    steps: int = option(1_000_000, "total env steps (all workers)")
    workers: int = option(1, "env processes (SubprocVecEnv); N updates per vector step")
    train_freq: int = option(1, "vector steps between update bursts of train_freq x workers gradient steps "
                                "(one update per env step either way; 8 is 1.2-1.6x faster with sbx)")
    seed: int = option(0, "seed of SAC and of the workers' episodes")
    learning_rate: float = option(3e-4, "Adam learning rate", cli="--lr")
    buffer_size: int = option(400_000, "replay buffer transitions")
    learning_starts: int = option(50_000, "env steps of random actions before the first update")
    batch_size: int = option(256, "transitions per gradient step")
    gamma: float = option(0.99, "discount")
    tau: float = option(0.005, "target network soft-update coefficient")
    net_arch: tuple[int, ...] = option((256, 256), "hidden layer widths, comma separated", sep=",")
    ent_coef: str = option("auto", "SAC entropy coefficient: auto, auto_INIT or a number")
    checkpoint_every: int = option(50_000, "env steps between checkpoints")
    keep_checkpoints: int = option(2, "periodic checkpoints kept on disk")
    # Checkpoints carry the replay buffer (~400k transitions), so only the last few stay; a model that gets
    # evaluated must outlive them for its figures to stay reproducible (records carry its sha256).
    keep_models_every: int | None = option(None, "also keep the model (no buffer) of every checkpoint at a multiple "
                                                 "of N steps as models/step_<N>.zip (not given: none)")
    device: str = option("cpu", "torch device of SAC")
    # small MLPs on CPU: more intra-op threads only add synchronisation
    torch_threads: int = option(1, "torch intra-op threads")
    # "auto": SBX (the SB3 maintainers' JAX SAC, 1.98x SB3's env steps/s here, see BENCHMARKS.md) when the
    # optional package sbx-rl is installed and imports, else SB3; the resolved name is what config.json records.
    backend: Literal["auto", "sb3", "sbx"] = option(
        "auto", "auto: sbx (JAX, ~2x faster) when sbx-rl is installed and imports, else sb3 (PyTorch)")
    progress_bar: bool = option(True, "progress bar (--no-progress: none)", cli="--progress")

    def __post_init__(self) -> None:
        for name in ("steps", "workers", "train_freq", "buffer_size", "batch_size", "checkpoint_every",
                     "keep_checkpoints", "torch_threads"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 1:
                raise ValueError(f"TrainConfig.{name} must be an integer >= 1, got {value!r}")
        if self.keep_models_every is not None and (isinstance(self.keep_models_every, bool) or not isinstance(
                self.keep_models_every, int) or self.keep_models_every < 1
                or self.keep_models_every % self.checkpoint_every):
            raise ValueError(f"TrainConfig.keep_models_every must be a multiple of checkpoint_every "
                             f"({self.checkpoint_every}) or None, got {self.keep_models_every!r}")
        if not isinstance(self.learning_starts, int) or self.learning_starts < 0:
            raise ValueError(f"TrainConfig.learning_starts must be an integer >= 0, got {self.learning_starts!r}")
        if not 0 < self.learning_rate < 1:
            raise ValueError(f"TrainConfig.learning_rate must be in (0, 1), got {self.learning_rate}")
        if not 0 < self.gamma <= 1 or not 0 < self.tau <= 1:
            raise ValueError(f"TrainConfig.gamma and tau must be in (0, 1], got {self.gamma}, {self.tau}")
        if not self.net_arch or any(not isinstance(n, int) or n < 1 for n in self.net_arch):
            raise ValueError(f"TrainConfig.net_arch must be positive layer widths, got {self.net_arch!r}")
        if not isinstance(self.ent_coef, str) or not (self.ent_coef.startswith("auto") or _is_number(self.ent_coef)):
            raise ValueError(f"TrainConfig.ent_coef must be 'auto', 'auto_INIT' or a number, got {self.ent_coef!r}")
        if self.backend not in ("auto", "sb3", "sbx"):
            raise ValueError(f"TrainConfig.backend must be 'auto', 'sb3' or 'sbx', got {self.backend!r}")
        if self.backend == "auto":
            object.__setattr__(self, "backend", "sbx" if sbx_available() else "sb3")

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["net_arch"] = list(self.net_arch)  # as config.json holds it, so a resume compares like with like
        return data


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def config_differences(saved: dict[str, Any], current: dict[str, Any], prefix: str = "") -> list[str]:
    """Dotted names of the fields whose values differ (nested dicts compared field by field)."""
    out = []
    for key in sorted(set(saved) | set(current)):
        a, b = saved.get(key), current.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            out += config_differences(a, b, f"{prefix}{key}.")
        elif a != b:
            out.append(f"{prefix}{key} ({a!r} in the run, {b!r} now)")
    return out


# ---------------------------------------------------------------------- envs
def _make_env(cfg: EnvConfig):
    def thunk():
        import torch

        torch.set_num_threads(1)
        return DrivingEnv(cfg)

    return thunk


def make_vec_env(cfg: TrainConfig, reset_seed: int):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    # Worker k gets EnvConfig.seed = base + k, so every worker draws its own episode seeds.
    envs = [_make_env(_with_seed(cfg.env, reset_seed + 7919 * k)) for k in range(cfg.workers)]
    # forkserver (SB3's default): forking a process that already runs torch / TensorBoard threads can deadlock.
    vec = SubprocVecEnv(envs, start_method="forkserver") if cfg.workers > 1 else DummyVecEnv(envs)
    vec.seed(reset_seed)
    return vec


def _with_seed(env_cfg: EnvConfig, seed: int) -> EnvConfig:
    data = env_cfg.to_dict()
    data["seed"] = int(seed) % (2**31 - 1)
    return EnvConfig.from_dict(data)


# ---------------------------------------------------------------------- checkpoints
def _rng_state() -> dict[str, Any]:
    import torch

    # SB3 samples its replay buffer from numpy's global generator, hence the legacy state.
    return {"torch": torch.get_rng_state(), "numpy": np.random.get_state(),  # noqa: NPY002
            "python": random.getstate()}


def _restore_rng(state: dict[str, Any]) -> None:
    import torch

    torch.set_rng_state(state["torch"])
    np.random.set_state(state["numpy"])  # noqa: NPY002
    random.setstate(state["python"])


def save_checkpoint(model, out: Path, episodes: int, keep: int, keep_models_every: int | None = None) -> Path:
    """Atomic: everything goes to ``step_<N>.tmp`` first, then one rename, then the ``latest`` pointer; at a
    multiple of ``keep_models_every`` steps the model alone is also copied to ``models/step_<N>.zip``."""
    ckpt_dir = out / "checkpoints"
    ckpt_dir.mkdir(parents=True, exist_ok=True)
    name = f"step_{model.num_timesteps:09d}"
    tmp = ckpt_dir / f"{name}.tmp"
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir()
    model.save(tmp / "model.zip")
    model.save_replay_buffer(tmp / "replay_buffer.pkl")
    with open(tmp / "rng.pkl", "wb") as fh:
        pickle.dump(_rng_state(), fh)
    (tmp / "state.json").write_text(json.dumps({"num_timesteps": model.num_timesteps, "episodes": episodes,
                                                "n_updates": int(model._n_updates)}))
    final = ckpt_dir / name
    if final.exists():
        shutil.rmtree(final)
    os.replace(tmp, final)
    pointer = ckpt_dir / "latest.tmp"
    pointer.write_text(name)
    os.replace(pointer, ckpt_dir / "latest")
    if keep_models_every and model.num_timesteps % keep_models_every == 0:
        models = out / "models"
        models.mkdir(exist_ok=True)
        shutil.copyfile(final / "model.zip", models / f"{name}.zip.tmp")
        os.replace(models / f"{name}.zip.tmp", models / f"{name}.zip")
    for old in sorted(p for p in ckpt_dir.glob("step_*") if p.is_dir() and not p.name.endswith(".tmp"))[:-keep]:
        shutil.rmtree(old, ignore_errors=True)
    return final


def latest_checkpoint(out: Path) -> Path | None:
    pointer = out / "checkpoints" / "latest"
    if not pointer.is_file():
        return None
    path = out / "checkpoints" / pointer.read_text().strip()
    return path if (path / "model.zip").is_file() and (path / "state.json").is_file() else None


# ---------------------------------------------------------------------- logging callback
def _callback_class():
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeLogger(BaseCallback):
        """Per-episode CSV + TensorBoard rows, periodic checkpoints, the progress bar."""

        def __init__(self, cfg: TrainConfig, out: Path, episodes: int, start_wall: float) -> None:
            super().__init__()
            self.cfg = cfg
            self.out = out
            self.episodes = episodes
            self.start_wall = start_wall
            self.recent: deque[str] = deque(maxlen=100)
            self._next_ckpt = 0
            self._bar = None
            self._writer = None

        def _on_training_start(self) -> None:
            from torch.utils.tensorboard import SummaryWriter
            from tqdm import tqdm

            n = self.training_env.num_envs
            self.sums = np.zeros((n, len(TERM_NAMES) + 1))
            self.lengths = np.zeros(n, dtype=np.int64)
            every = self.cfg.checkpoint_every
            self._next_ckpt = (self.num_timesteps // every + 1) * every
            self._csv_new = not (self.out / "progress.csv").exists()
            self._csv = open(self.out / "progress.csv", "a", newline="")  # closed at training end
            self._rows = csv.DictWriter(self._csv, fieldnames=CSV_COLUMNS)
            if self._csv_new:
                self._rows.writeheader()
            self._writer = SummaryWriter(str(self.out / "tb"))
            if self.cfg.progress_bar:
                self._bar = tqdm(total=self.cfg.steps, initial=self.num_timesteps, unit="step", desc="SAC",
                                 dynamic_ncols=True)

        def _on_step(self) -> bool:
            infos = self.locals["infos"]
            dones = self.locals["dones"]
            rewards = self.locals["rewards"]
            for i, info in enumerate(infos):
                self.sums[i, 0] += float(rewards[i])
                for k, term in enumerate(TERM_NAMES):
                    self.sums[i, k + 1] += float(info.get(f"reward_{term}", 0.0))
                self.lengths[i] += 1
                if dones[i]:
                    self._episode_end(i, info)
            if self._bar is not None and self.n_calls % 20 == 0:
                self._bar.n = min(self.num_timesteps, self.cfg.steps)
                self._bar.refresh()
            if self.num_timesteps >= self._next_ckpt:
                save_checkpoint(self.model, self.out, self.episodes, self.cfg.keep_checkpoints,
                                self.cfg.keep_models_every)
                self._next_ckpt += self.cfg.checkpoint_every
                self._csv.flush()
                plot_reward_curves({"SAC": self.out / "progress.csv"}, self.out / "reward_curve.png")
            return True

        def _episode_end(self, i: int, info: dict[str, Any]) -> None:
            self.episodes += 1
            reason = info.get("termination") or (Termination.TIME_CAP.value if info.get("TimeLimit.truncated")
                                                 else "unknown")
            row = {"timesteps": self.num_timesteps, "episode": self.episodes, "env": i,
                   "reward": round(float(self.sums[i, 0]), 4), "length": int(self.lengths[i]),
                   "distance_m": round(float(info.get("distance_m", 0.0)), 3),
                   "route_completion": round(float(info.get("route_completion", 0.0)), 4),
                   "routes_completed": int(info.get("routes_completed", 0)), "termination": reason,
                   "wall_s": round(time.time() - self.start_wall, 1)}
            for k, term in enumerate(TERM_NAMES):
                row[f"reward_{term}"] = round(float(self.sums[i, k + 1]), 4)
            self._rows.writerow(row)
            self.recent.append(reason)
            step = self.num_timesteps
            w = self._writer
            w.add_scalar("episode/reward", row["reward"], step)
            w.add_scalar("episode/length", row["length"], step)
            w.add_scalar("episode/distance_m", row["distance_m"], step)
            w.add_scalar("episode/route_completion", row["route_completion"], step)
            w.add_scalar("episode/routes_completed", row["routes_completed"], step)
            for term in TERM_NAMES:
                w.add_scalar(f"reward/{term}", row[f"reward_{term}"], step)
            counts = Counter(self.recent)
            for t in Termination:
                w.add_scalar(f"termination/{t.value}", counts.get(t.value, 0) / len(self.recent), step)
            self.sums[i] = 0.0
            self.lengths[i] = 0

        def _on_training_end(self) -> None:
            if self._bar is not None:
                self._bar.n = self.num_timesteps
                self._bar.close()
            if self._writer is not None:
                self._writer.close()
            self._csv.close()

    return EpisodeLogger


# ---------------------------------------------------------------------- training
def _versions(backend: str) -> dict[str, str]:
    """The code that trains: mta-rl's version + git SHA (``-dirty`` for local edits) and the libraries."""
    import gymnasium
    import stable_baselines3
    import torch

    from data_engine.version import code_version

    out = {"mtarl": code_version(), "stable_baselines3": stable_baselines3.__version__,
           "gymnasium": gymnasium.__version__, "torch": torch.__version__, "numpy": np.__version__}
    if backend == "sbx":
        import jax
        import sbx

        out |= {"sbx": sbx.__version__, "jax": jax.__version__}
    return out


def _truncate_progress(path: Path, max_timesteps: int) -> None:
    """Drop CSV rows logged after the checkpoint we resume from (they are replayed, not continued)."""
    if not path.is_file():
        return
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    kept = [r for r in rows if int(r["timesteps"]) <= max_timesteps]
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        writer.writerows(kept)
    os.replace(tmp, path)


def saved_config(out: Path) -> dict[str, Any] | None:
    """The ``config`` of the run in ``out`` as its config.json holds it (``TrainConfig.to_dict``), or None."""
    path = Path(out) / "config.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())["config"]
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise ResumeError(f"{path}: not a run config ({exc})") from exc


def check_resume(cfg: TrainConfig) -> tuple[Path, dict[str, Any]]:
    """(checkpoint dir, saved state) of the run in ``cfg.out``; ResumeError if it cannot be continued."""
    out = Path(cfg.out)
    saved = saved_config(out)
    if saved is None:
        raise ResumeError(f"{out}: nothing to resume (no config.json)")
    current = cfg.to_dict()
    diffs = [d for d in config_differences(saved, current) if d.split(" ")[0] not in RESUMABLE_FIELDS]
    if diffs:
        raise ResumeError(f"{out}: --resume with a different config: {'; '.join(diffs)}")
    ckpt = latest_checkpoint(out)
    if ckpt is None:
        raise ResumeError(f"{out}: no complete checkpoint to resume from (checkpoints/latest missing)")
    return ckpt, json.loads((ckpt / "state.json").read_text())


@cache
def sbx_available() -> bool:
    """sbx-rl is installed *and* imports (a broken JAX install must not make ``--backend auto`` fail later).

    Imported only when present (then JAX loads once, ~1 s); cached for the process.
    """
    import importlib
    import importlib.util

    if importlib.util.find_spec("sbx") is None:
        return False
    try:
        importlib.import_module("sbx")
    except Exception as exc:  # an ImportError, or whatever JAX / flax raise at import on a broken install
        logger.warning("sbx-rl is installed but does not import (%s: %s); --backend auto uses sb3",
                       type(exc).__name__, exc)
        return False
    return True


def sac_class(backend: str):
    """The SAC implementation of a backend: SB3's (PyTorch) or SBX's (JAX, same API, buffers and callbacks)."""
    if backend == "sbx":
        try:
            from sbx import SAC
        except ImportError as exc:
            raise ValueError("backend 'sbx' needs the optional package sbx-rl (pip install sbx-rl)") from exc
        return SAC
    from stable_baselines3 import SAC

    return SAC


def train(cfg: TrainConfig, resume: bool = False) -> Path:
    """Train (or continue) a SAC run; returns ``DIR/final.zip``."""
    import torch
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.utils import set_random_seed

    out = Path(cfg.out)
    torch.set_num_threads(cfg.torch_threads)
    SAC = sac_class(cfg.backend)
    if resume:
        ckpt, state = check_resume(cfg)
        done = int(state["num_timesteps"])
        episodes = int(state["episodes"])
        _truncate_progress(out / "progress.csv", done)
        vec = make_vec_env(cfg, cfg.seed + done)
        model = SAC.load(ckpt / "model.zip", env=vec, device=cfg.device if cfg.backend == "sb3" else "auto")
        model.load_replay_buffer(ckpt / "replay_buffer.pkl")
        with open(ckpt / "rng.pkl", "rb") as fh:
            _restore_rng(pickle.load(fh))
        logger.info("resuming %s at step %d (%d episodes)", out, done, episodes)
    else:
        if (out / "config.json").exists() and latest_checkpoint(out) is not None:
            raise ResumeError(f"{out}: a run exists here; pass --resume to continue it or choose another --out")
        out.mkdir(parents=True, exist_ok=True)
        for stale in ("progress.csv",):
            (out / stale).unlink(missing_ok=True)
        set_random_seed(cfg.seed)
        vec = make_vec_env(cfg, cfg.seed)
        device = cfg.device if cfg.backend == "sb3" else "auto"  # SBX places arrays with JAX
        model = SAC("MlpPolicy", vec, learning_rate=cfg.learning_rate, buffer_size=cfg.buffer_size,
                    learning_starts=cfg.learning_starts, batch_size=cfg.batch_size, gamma=cfg.gamma, tau=cfg.tau,
                    train_freq=cfg.train_freq, gradient_steps=cfg.train_freq * cfg.workers, ent_coef=cfg.ent_coef,
                    policy_kwargs={"net_arch": list(cfg.net_arch)}, seed=cfg.seed, device=device, verbose=0)
        done, episodes = 0, 0
    versions = _versions(cfg.backend)
    saved = {"config": cfg.to_dict(), "versions": versions, "resumed_at": done if resume else None, "resumes": []}
    if resume:  # keep the versions the run started with; each resume adds the code it continued with
        previous = json.loads((out / "config.json").read_text())
        saved["versions"] = previous.get("versions", versions)
        saved["resumes"] = [*previous.get("resumes", []), {"at_step": done, "versions": versions}]
    write_json(out / "config.json", saved)
    model.set_logger(configure(str(out / "tb"), ["tensorboard"]))
    callback = _callback_class()(cfg, out, episodes, time.time())
    try:
        remaining = max(cfg.steps - done, 0)
        if remaining:
            model.learn(total_timesteps=remaining, callback=callback, reset_num_timesteps=not resume,
                        log_interval=10**9, progress_bar=False)
        save_checkpoint(model, out, callback.episodes, cfg.keep_checkpoints, cfg.keep_models_every)
        tmp = out / "final.tmp.zip"
        model.save(tmp)
        os.replace(tmp, out / "final.zip")
        plot_reward_curves({"SAC": out / "progress.csv"}, out / "reward_curve.png")
    finally:
        vec.close()
    return out / "final.zip"


# ---------------------------------------------------------------------- plots
@dataclass(frozen=True)
class PlotConfig(DictConfig):
    """``mtarl-policy plot``: reward curves of several runs in one figure (help / cli: its options).

    ``runs`` is ``LABEL=RUN_DIR`` entries; on the command line it is the repeatable ``--run`` (an append
    option, which data_engine.config_cli does not derive), so it has ``cli=None``.
    """

    out: str = option(help="PNG path")
    runs: tuple[str, ...] = option((), "LABEL=RUN_DIR entries", cli=None)
    window: int = option(20, "rolling-mean window (episodes)")

    def __post_init__(self) -> None:
        if not self.runs:
            raise ValueError("PlotConfig.runs: give at least one LABEL=RUN_DIR (--run)")
        for item in self.runs:
            if not item.partition("=")[1] or not item.partition("=")[0]:
                raise ValueError(f"PlotConfig.runs: {item!r} is not LABEL=RUN_DIR")
        if isinstance(self.window, bool) or not isinstance(self.window, int) or self.window < 1:
            raise ValueError(f"PlotConfig.window must be an integer >= 1, got {self.window!r}")


def plot_runs(config: PlotConfig) -> Path | None:
    """:func:`plot_reward_curves` of ``config.runs``; FileNotFoundError names a run directory without progress.csv."""
    runs = {}
    for item in config.runs:
        label, _, path = item.partition("=")
        csv_path = Path(path) / "progress.csv"
        if not csv_path.is_file():
            raise FileNotFoundError(f"{csv_path}: no progress.csv in that run directory")
        runs[label] = csv_path
    return plot_reward_curves(runs, Path(config.out), window=config.window)


def plot_reward_curves(runs: dict[str, Path], path: Path, window: int = 20) -> Path | None:
    """Episode reward vs env steps (rolling mean and band), one line per run, like the paper's Fig. 4."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=120)
    drawn = 0
    for label, csv_path in runs.items():
        csv_path = Path(csv_path)
        if not csv_path.is_file():
            continue
        df = pd.read_csv(csv_path)
        if df.empty:
            continue
        roll = df["reward"].rolling(window, min_periods=1)
        mean, std = roll.mean(), roll.std().fillna(0.0)
        ax.plot(df["timesteps"], mean, label=label, lw=1.5)
        ax.fill_between(df["timesteps"], mean - std, mean + std, alpha=0.2)
        drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel("environment steps")
    ax.set_ylabel(f"episode reward (rolling mean of {window})")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)
    return path
