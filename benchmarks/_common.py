"""Shared bits of the benchmark scripts: machine description and result files."""

from __future__ import annotations

import json
import os
import platform
import shlex
import subprocess
import sys
from datetime import datetime
from pathlib import Path
from typing import Any


def cpu_model() -> str:
    """CPU name from /proc/cpuinfo (platform.processor() is empty on most Linux systems)."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return ""
    return next((line.split(":", 1)[1].strip() for line in lines if line.startswith("model name")), "")


def git_sha() -> str:
    """Full HEAD commit of this checkout ("unknown" outside git); ``run_header``'s code_version adds the dirty mark."""
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], cwd=Path(__file__).resolve().parents[1],
                              capture_output=True, text=True, check=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def run_header() -> dict[str, Any]:
    """Date, code version (git SHA), command line, machine and load of this run (recorded with every result)."""
    from data_engine import code_version

    return {"date": datetime.now().isoformat(timespec="seconds"),
            "code_version": code_version(),
            "load_average_1_5_15min": [round(v, 2) for v in os.getloadavg()],
            "command": " ".join(shlex.quote(a) for a in [sys.executable, *sys.argv]),
            "machine": {"processor": platform.processor() or cpu_model(), "machine": platform.machine(),
                        "cpu_count": os.cpu_count(), "platform": platform.platform(),
                        "python": platform.python_version()}}


def write_result(path: str | Path, payload: dict[str, Any]) -> Path:
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(run_header() | payload, indent=2))
    print(f"wrote {out}")
    return out
