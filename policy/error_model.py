"""A perception error model fitted from a benchmark's ``predictions.parquet``, for ``noisy`` observations.

The ``noisy`` source lets SAC train at world speed: ground-truth affordances pass through the
errors a real checkpoint makes, with the temporal correlation seen in recorded sequences.

- **Flags** (``red_light``, ``stop_sign``, ``hazard_stop``): for each true class a two-state Markov
  chain over "the prediction is wrong": ``enter`` = P(wrong now | right before), ``stay`` =
  P(wrong now | wrong before), fitted from consecutive frames of the same episode with the same
  true class. ``rate`` is the false-positive (true 0) / false-negative (true 1) rate. A class change
  starts the chain fresh at its stationary rate. The chains are also fitted per bin of the flag's
  true distance (``FLAG_DISTANCE``: the light's, the stop sign's, the nearer of vehicle and
  pedestrian; bins ``FLAG_EDGES``), because a network misses a red light mostly far away (the main
  perception run: IoU 92 % within 20 m, 47 % at 20-30 m); a bin with fewer than ``min_frames``
  frames (or pairs) uses its class's pooled chain. Files without ``flags_by_distance`` sample the
  pooled chains.
- **Continuous affordances**: residual ``pred - true`` binned by the true value (distances in 5 m
  bins plus a bin for "nothing within D"; lateral distance and relative angle by signed value);
  each bin keeps mean, std and the lag-1 autocorrelation of the standardised residual. Sampling is
  AR(1): ``z_t = rho z_{t-1} + sqrt(1 - rho^2) e_t``, ``residual = mean_b + std_b z_t``, so errors
  persist for several frames like a real detector's.
- Rates are converted to the 10 Hz control rate when the benchmark frames are ``fps`` apart
  (``rho_10 = rho^(fps/10)``, and the flag chains' second eigenvalue likewise, keeping the
  stationary rate).

The JSON holds the affordance spec it was fitted for; loading it under another spec fails.
"""

from __future__ import annotations

import bisect
import json
import logging
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from data_engine.affordances import (
    AFFORDANCE_INDEX,
    AFFORDANCE_NAMES,
    AFFORDANCES,
    CATEGORICAL_NAMES,
    LOOKAHEAD_DISTANCE,
    REGRESSION_NAMES,
    spec_as_dict,
)
from data_engine.config_cli import option
from data_engine.config_io import DictConfig

logger = logging.getLogger(__name__)

FORMAT = "mtarl-error-model-1"
CONTROL_HZ = 10.0
_D = LOOKAHEAD_DISTANCE
DEFAULT_EDGES: dict[str, list[float]] = {
    "lateral_distance": [-math.inf, -1.0, -0.5, -0.2, 0.2, 0.5, 1.0, math.inf],
    "relative_angle": [-math.inf, -0.3, -0.1, -0.03, 0.03, 0.1, 0.3, math.inf],
    **{name: [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, _D - 1e-3, math.inf]
       for name in ("vehicle_distance", "traffic_light_distance", "stop_sign_distance", "pedestrian_distance")},
}


# The distance a flag's error depends on (hazard: the nearer of the two) and its bins, m.
FLAG_DISTANCE: dict[str, tuple[str, ...]] = {"red_light": ("traffic_light_distance",),
                                             "stop_sign": ("stop_sign_distance",),
                                             "hazard_stop": ("vehicle_distance", "pedestrian_distance")}
FLAG_EDGES: list[float] = [0.0, 10.0, 20.0, _D - 1e-3, math.inf]


def flag_distance(name: str, values: Any) -> Any:
    """The true distance a flag's error is binned by, from physical values (a table's ``true.*`` columns
    as a mapping of arrays, or one affordance vector in spec order)."""
    if isinstance(values, np.ndarray) and values.ndim == 1:
        return min(float(values[AFFORDANCE_INDEX[d]]) for d in FLAG_DISTANCE[name])
    return np.min(np.stack([np.asarray(values[d], dtype=np.float64) for d in FLAG_DISTANCE[name]]), axis=0)


class ErrorModelError(ValueError):
    """An error-model file or a predictions table that cannot be used."""


@dataclass(frozen=True)
class FitErrorModelConfig(DictConfig):
    """``mtarl-policy fit-error-model`` (help / cli: its options, derived by data_engine.config_cli)."""

    predictions: str = option(help="predictions.parquet of a perception benchmark (or its report directory)")
    out: str = option(help="error-model JSON (put it next to the checkpoint)")
    fps: float | None = option(None, "frame rate of frame_index (None: the table's fps column, else 10)")

    def __post_init__(self) -> None:
        if self.fps is not None and not (math.isfinite(self.fps) and self.fps > 0):
            raise ValueError(f"FitErrorModelConfig.fps must be a number > 0 or None, got {self.fps!r}")


def fit_error_model(config: FitErrorModelConfig) -> tuple[ErrorModel, Path]:
    """Fit from ``config.predictions`` and save to ``config.out`` (atomic); (model, path written)."""
    model = ErrorModel.fit_parquet(Path(config.predictions), fps=config.fps)
    return model, model.save(Path(config.out))


def _to_10hz_eigen(lam: float, fps: float) -> float:
    return lam ** (fps / CONTROL_HZ) if lam > 0 else lam


@dataclass(frozen=True)
class FlagError:
    rate: float  # P(wrong) for this true class: false-positive (true 0) or false-negative (true 1) rate
    enter: float  # P(wrong_t | right_{t-1})
    stay: float  # P(wrong_t | wrong_{t-1})
    frames: int
    pairs: int


@dataclass(frozen=True)
class ResidualBin:
    lo: float
    hi: float
    mean: float
    std: float
    rho: float
    frames: int


def _fit_chain(wrong: np.ndarray, pairs: np.ndarray, fps: float, min_pairs: int) -> tuple[float, float, int]:
    """(enter, stay) at 10 Hz of the "prediction is wrong" chain; ``pairs`` is (2, P): wrong before, wrong now."""
    rate = float(wrong.mean()) if len(wrong) else 0.0
    n_pairs = pairs.shape[1]
    if n_pairs < min_pairs:
        return rate, rate, n_pairs  # too few consecutive frames: independent flips at the rate
    before, now = pairs[0], pairs[1]
    enter = float(now[~before].mean()) if (~before).any() else rate
    stay = float(now[before].mean()) if before.any() else rate
    lam = stay - enter  # second eigenvalue of the 2-state chain
    pi = enter / (1.0 - lam) if lam < 1.0 else rate  # stationary P(wrong)
    lam10 = _to_10hz_eigen(lam, fps)
    return float(pi * (1.0 - lam10)), float(pi + (1.0 - pi) * lam10), n_pairs


def _flag_chain(wrong: np.ndarray, mask: np.ndarray, same_episode: np.ndarray, fps: float,
                min_pairs: int) -> FlagError:
    """The "prediction is wrong" chain of the frames in ``mask`` (pairs: consecutive frames both in it)."""
    pair = same_episode.copy()
    pair[1:] &= mask[1:] & mask[:-1]
    idx = np.nonzero(pair)[0]
    enter, stay, n_pairs = _fit_chain(wrong[mask], np.stack([wrong[idx - 1], wrong[idx]]), fps, min_pairs)
    return FlagError(rate=float(wrong[mask].mean()) if mask.any() else 0.0, enter=enter, stay=stay,
                     frames=int(mask.sum()), pairs=int(n_pairs))


class ErrorModel:
    def __init__(self, flags: dict[str, dict[int, FlagError]], residuals: dict[str, list[ResidualBin]],
                 meta: dict[str, Any] | None = None,
                 flags_by_distance: dict[str, dict[int, list[FlagError]]] | None = None) -> None:
        missing = [n for n in CATEGORICAL_NAMES if n not in flags] + [n for n in REGRESSION_NAMES if n not in residuals]
        if missing:
            raise ErrorModelError(f"error model lacks affordance(s) {missing}")
        self.flags = flags
        self.residuals = residuals
        self.meta = meta or {}
        # per flag and true class: one chain per FLAG_EDGES bin (None: the pooled chains only)
        self.flags_by_distance = flags_by_distance

    # ------------------------------------------------------------------ fitting
    @classmethod
    def fit(cls, table: Any, fps: float | None = None, min_frames: int = 20, min_pairs: int = 20,
            source: str = "") -> ErrorModel:
        """Fit from a predictions table (pandas DataFrame with the CONTRACTS.md columns).

        ``fps``: frame rate of ``frame_index`` (the benchmark's recorded rate); None takes the table's
        ``fps`` column (perception benchmarks record at 2 Hz by default) and falls back to 10 Hz. Only
        frames with consecutive ``frame_index`` in the same episode count as pairs.
        """
        needed = ["episode_id", "frame_index"] + [f"{p}.{n}" for n in AFFORDANCE_NAMES for p in ("true", "pred")]
        absent = [c for c in needed if c not in table.columns]
        if absent:
            raise ErrorModelError(f"{source or 'predictions'}: missing column(s) {absent} "
                                  "(expected episode_id, frame_index, true.<name>, pred.<name>)")
        if len(table) == 0:
            raise ErrorModelError(f"{source or 'predictions'}: no rows")
        fps_values: list[float] = []
        if fps is None:
            if "fps" in table.columns:
                counts = table["fps"].astype(float).value_counts()
                fps_values = sorted(float(v) for v in counts.index)
                fps = float(counts.index[0])  # the most common rate (benchmarks use one)
                if len(counts) > 1:
                    logger.warning("%s: several frame rates %s; fitting at %g fps", source, fps_values, fps)
            else:
                fps = CONTROL_HZ
        if not fps > 0:
            raise ErrorModelError(f"fps must be > 0, got {fps}")
        df = table.sort_values(["episode_id", "frame_index"], kind="stable").reset_index(drop=True)
        episode = df["episode_id"].astype(str).to_numpy()
        frame = df["frame_index"].to_numpy(np.int64)
        same_episode = np.zeros(len(df), dtype=bool)  # row t is the frame right after row t-1, same episode
        same_episode[1:] = (episode[1:] == episode[:-1]) & (frame[1:] == frame[:-1] + 1)
        flags: dict[str, dict[int, FlagError]] = {}
        by_distance: dict[str, dict[int, list[FlagError]]] = {}
        truth_columns = {d: df[f"true.{d}"] for names in FLAG_DISTANCE.values() for d in names}
        for name in CATEGORICAL_NAMES:
            true = np.rint(df[f"true.{name}"].to_numpy(np.float64)).astype(int)
            pred = np.rint(df[f"pred.{name}"].to_numpy(np.float64)).astype(int)
            wrong = pred != true
            distance_bin = np.clip(np.searchsorted(FLAG_EDGES, flag_distance(name, truth_columns), side="right") - 1,
                                   0, len(FLAG_EDGES) - 2)
            per_class, per_bin = {}, {}
            for c in (0, 1):
                pooled = per_class[c] = _flag_chain(wrong, true == c, same_episode, fps, min_pairs)
                bins = []
                for k in range(len(FLAG_EDGES) - 1):
                    fitted = _flag_chain(wrong, (true == c) & (distance_bin == k), same_episode, fps, min_pairs)
                    bins.append(fitted if fitted.frames >= min_frames and fitted.pairs >= min_pairs else
                                FlagError(rate=pooled.rate, enter=pooled.enter, stay=pooled.stay,
                                          frames=fitted.frames, pairs=fitted.pairs))
                per_bin[c] = bins
            flags[name] = per_class
            by_distance[name] = per_bin
        residuals: dict[str, list[ResidualBin]] = {}
        for name in REGRESSION_NAMES:
            true = df[f"true.{name}"].to_numpy(np.float64)
            res = df[f"pred.{name}"].to_numpy(np.float64) - true
            edges = DEFAULT_EDGES[name]
            b = np.clip(np.searchsorted(edges, true, side="right") - 1, 0, len(edges) - 2)
            g_mean, g_std = float(res.mean()), float(max(res.std(), 1e-6))
            means, stds = np.full(len(edges) - 1, g_mean), np.full(len(edges) - 1, g_std)
            counts = np.bincount(b, minlength=len(edges) - 1)
            for k in range(len(edges) - 1):
                if counts[k] >= min_frames:
                    means[k] = res[b == k].mean()
                    stds[k] = max(res[b == k].std(), 1e-6)
            z = (res - means[b]) / stds[b]
            pair = same_episode & np.concatenate([[False], b[1:] == b[:-1]])
            idx = np.nonzero(pair)[0]
            overall = _corr(z[idx - 1], z[idx]) if len(idx) >= min_pairs else 0.0
            bins = []
            for k in range(len(edges) - 1):
                sel = idx[b[idx] == k]
                rho = _corr(z[sel - 1], z[sel]) if len(sel) >= min_pairs else overall
                rho = min(max(rho, -0.99), 0.99)
                bins.append(ResidualBin(lo=edges[k], hi=edges[k + 1], mean=float(means[k]), std=float(stds[k]),
                                        rho=float(_to_10hz_eigen(rho, fps)), frames=int(counts[k])))
            residuals[name] = bins
        meta = {"source": source, "frames": len(df), "episodes": len(set(episode)), "fps": float(fps),
                "fps_values": fps_values, "pairs": int(same_episode.sum()),
                "towns": sorted(set(df["town"].astype(str))) if "town" in df.columns else []}
        return cls(flags, residuals, meta, by_distance)

    @classmethod
    def fit_parquet(cls, path: Path, fps: float | None = None) -> ErrorModel:
        """From ``predictions.parquet`` or the benchmark report directory that holds it."""
        import pandas as pd

        path = Path(path)
        if path.is_dir():
            path = path / "predictions.parquet"
        if not path.is_file():
            raise ErrorModelError(f"{path}: predictions file not found")
        try:
            table = pd.read_parquet(path)
        except Exception as exc:  # pyarrow raises several types for a bad file
            raise ErrorModelError(f"{path}: not a readable parquet file ({exc})") from exc
        return cls.fit(table, fps=fps, source=str(path))

    # ------------------------------------------------------------------ JSON
    def to_dict(self) -> dict[str, Any]:
        def num(x: float) -> float | str:
            return x if math.isfinite(x) else ("inf" if x > 0 else "-inf")

        data = {
            "format": FORMAT,
            "spec": spec_as_dict(),
            "meta": self.meta,
            "flags": {n: {str(c): vars(e) for c, e in per.items()} for n, per in self.flags.items()},
            "residuals": {n: [{**vars(b), "lo": num(b.lo), "hi": num(b.hi)} for b in bins]
                          for n, bins in self.residuals.items()},
        }
        if self.flags_by_distance is not None:
            data["flags_by_distance"] = {
                "edges": [num(x) for x in FLAG_EDGES], "distance": {n: list(d) for n, d in FLAG_DISTANCE.items()},
                **{n: {str(c): [vars(e) for e in bins] for c, bins in per.items()}
                   for n, per in self.flags_by_distance.items()}}
        return data

    def save(self, path: Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(self.to_dict(), indent=1))
        os.replace(tmp, path)
        return path

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "error model") -> ErrorModel:
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise ErrorModelError(f"{source}: not an mta-rl error model (format {FORMAT!r} expected)")
        if data.get("spec") != json.loads(json.dumps(spec_as_dict())):
            theirs = [f.get("name") for f in (data.get("spec") or {}).get("fields", [])]
            raise ErrorModelError(f"{source}: fitted for another affordance spec (fields {theirs}, this code has "
                                  f"{list(AFFORDANCE_NAMES)} with its scales); refit it with "
                                  "`mtarl-policy fit-error-model`")
        try:
            flags = {n: {int(c): FlagError(**e) for c, e in per.items()} for n, per in data["flags"].items()}
            residuals = {n: [ResidualBin(**{**b, "lo": float(b["lo"]), "hi": float(b["hi"])}) for b in bins]
                         for n, bins in data["residuals"].items()}
            by_distance = None
            if "flags_by_distance" in data:
                raw = data["flags_by_distance"]
                if [float(x) for x in raw["edges"]] != FLAG_EDGES or raw["distance"] != {
                        n: list(d) for n, d in FLAG_DISTANCE.items()}:
                    raise ErrorModelError(f"{source}: flags_by_distance has other bins ({raw['edges']}) than this "
                                          f"code ({FLAG_EDGES}); refit it with `mtarl-policy fit-error-model`")
                by_distance = {n: {int(c): [FlagError(**e) for e in bins] for c, bins in raw[n].items()}
                               for n in CATEGORICAL_NAMES}
        except (KeyError, TypeError, ValueError) as exc:
            raise ErrorModelError(f"{source}: malformed error model ({exc})") from exc
        return cls(flags, residuals, data.get("meta"), by_distance)

    @classmethod
    def load(cls, path: Path) -> ErrorModel:
        path = Path(path)
        if not path.is_file():
            raise ErrorModelError(f"{path}: error model file not found")
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise ErrorModelError(f"{path}: not JSON ({exc})") from exc
        return cls.from_dict(data, str(path))

    def sampler(self, rng: np.random.Generator) -> ErrorSampler:
        return ErrorSampler(self, rng)

    def summary(self) -> dict[str, Any]:
        """Flip rates and residual spreads, for reports."""
        return {
            **{f"{n}.false_positive_rate": self.flags[n][0].rate for n in CATEGORICAL_NAMES},
            **{f"{n}.false_negative_rate": self.flags[n][1].rate for n in CATEGORICAL_NAMES},
            **{f"{n}.mean_abs_std": float(np.mean([b.std for b in self.residuals[n]])) for n in REGRESSION_NAMES},
        }


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    if len(a) < 2 or a.std() < 1e-9 or b.std() < 1e-9:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


_RANGES = {f.name: ((-math.inf, math.inf) if f.symmetric else (0.0, f.scale)) for f in AFFORDANCES
           if f.kind == "regression"}


class ErrorSampler:
    """Per-episode noise state: applies the model to a stream of ground-truth affordance vectors."""

    def __init__(self, model: ErrorModel, rng: np.random.Generator) -> None:
        self.model = model
        self.rng = rng
        self._z = {n: float(rng.standard_normal()) for n in REGRESSION_NAMES}
        self._flag_state: dict[str, tuple[int, bool] | None] = dict.fromkeys(CATEGORICAL_NAMES)
        self._edges = {n: np.array([b.lo for b in model.residuals[n]][1:]) for n in REGRESSION_NAMES}

    def apply(self, truth: np.ndarray, speed: float = 0.0) -> np.ndarray:
        """9 physical ground-truth values (spec order) -> 9 noisy physical values."""
        out = np.array(truth, dtype=np.float64, copy=True)
        rng = self.rng
        for name in REGRESSION_NAMES:
            k = AFFORDANCE_INDEX[name]
            b = self.model.residuals[name][int(np.searchsorted(self._edges[name], truth[k], side="right"))]
            z = b.rho * self._z[name] + math.sqrt(max(1.0 - b.rho * b.rho, 0.0)) * float(rng.standard_normal())
            self._z[name] = z
            lo, hi = _RANGES[name]
            out[k] = min(max(truth[k] + b.mean + b.std * z, lo), hi)
        by_distance = self.model.flags_by_distance
        for name in CATEGORICAL_NAMES:
            k = AFFORDANCE_INDEX[name]
            c = round(float(truth[k]))
            if by_distance is None:
                e = self.model.flags[name][c]
            else:  # a change of bin keeps the chain's state (the same object, seen from elsewhere)
                d = bisect.bisect_right(FLAG_EDGES, flag_distance(name, truth)) - 1  # per step: no array
                e = by_distance[name][c][min(max(d, 0), len(FLAG_EDGES) - 2)]
            prev = self._flag_state[name]
            u = float(rng.random())
            if prev is None or prev[0] != c:
                wrong = u < e.rate
            else:
                wrong = u < (e.stay if prev[1] else e.enter)
            self._flag_state[name] = (c, wrong)
            out[k] = float(c ^ int(wrong))
        return out
