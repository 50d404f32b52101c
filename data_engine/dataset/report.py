"""Collecting validation problems: each names the file it is in and what was expected."""

from __future__ import annotations

import json
import logging
import re
from dataclasses import dataclass, field
from pathlib import Path

logger = logging.getLogger(__name__)


@dataclass
class ValidationReport:
    """Problems make a dataset invalid; warnings (unfinished shards) do not."""

    problems: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    truncated: bool = False  # stopped early at max_problems: there may be more

    @property
    def ok(self) -> bool:
        return not self.problems


class ProblemLimit(Exception):
    """Raised by the collector once max_problems is reached, to stop all checks at once."""


class Collector:
    """Accumulates problems; raising at the limit keeps every check free of 'are we done' tests."""

    def __init__(self, max_problems: int) -> None:
        self.report = ValidationReport()
        self.max_problems = max_problems

    def problem(self, path: Path, message: str) -> None:
        self.report.problems.append(f"{path}: {message}")
        if len(self.report.problems) >= self.max_problems:
            self.report.truncated = True
            raise ProblemLimit

    def warning(self, path: Path, message: str) -> None:
        self.report.warnings.append(f"{path}: {message}")
        logger.warning("%s: %s", path, message)


def load_json(path: Path, col: Collector) -> dict | None:
    try:
        value = json.loads(path.read_text())
    except FileNotFoundError:
        col.problem(path, "missing")
        return None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        col.problem(path, f"not readable JSON ({exc})")
        return None
    if not isinstance(value, dict):
        col.problem(path, f"expected a JSON object, got {type(value).__name__}")
        return None
    return value


def short_error(exc: BaseException) -> str:
    text = re.sub(r"\s+", " ", str(exc)).strip()
    text = text[:200] + "..." if len(text) > 200 else text
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__
