"""Shared bits of the benchmark scripts: machine description and result files.

Every script writes one JSON through :func:`write_result`: the run header (date, git SHA, code version,
command, machine, load average before and after), ``benchmark`` (the script's name), ``reference`` (what
the figures are a ratio against, measured in the same run) and the script's own figures. ``tables.py``
turns these files into the BENCHMARKS.md tables.
"""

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


def load_average() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def run_header() -> dict[str, Any]:
    """Date, git SHA, code version, command line, machine and load of this run (recorded with every result)."""
    from data_engine import code_version

    return {"date": datetime.now().isoformat(timespec="seconds"),
            "git_sha": git_sha(),
            "code_version": code_version(),
            "load_average_1_5_15min": load_average(),
            "command": " ".join(shlex.quote(a) for a in [sys.executable, *sys.argv]),
            "machine": {"processor": platform.processor() or cpu_model(), "machine": platform.machine(),
                        "cpu_count": os.cpu_count(), "platform": platform.platform(),
                        "python": platform.python_version()}}


# Load average and HEAD when the script module was imported: the "before" of the run (the header adds the
# "after"). Others commit to this checkout while a benchmark runs: the SHA of the code measured is the one at start.
LOAD_AT_START = load_average()
GIT_SHA_AT_START = git_sha()


def write_result(path: str | Path, payload: dict[str, Any], *, benchmark: str, reference: str) -> Path:
    """Write ``run header | benchmark | reference | payload`` as JSON (temp file then rename: never half-written).

    ``reference`` names what the payload's ratios are measured against in the same run (one sentence).
    """
    if not reference.strip():
        raise ValueError(f"{benchmark}: reference must name what the figures are a ratio against")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    header = run_header()
    header["load_average_at_start_1_5_15min"] = LOAD_AT_START
    header["load_average_at_end_1_5_15min"] = header.pop("load_average_1_5_15min")
    if header["git_sha"] != GIT_SHA_AT_START:
        header["git_sha_at_end"], header["git_sha"] = header["git_sha"], GIT_SHA_AT_START
    record = {**header, "benchmark": benchmark, "reference": reference, **payload}
    tmp = out.with_name(out.name + ".partial")
    tmp.write_text(json.dumps(record, indent=2) + "\n")
    os.replace(tmp, out)
    print(f"wrote {out}")
    return out


REPORT_PROVENANCE_KEYS = ("checkpoint_sha256", "data_fingerprint", "git_sha")


def report_provenance(report: str | Path) -> dict[str, Any]:
    """What produced a perception report's figures (its ``metrics.json`` keys ``REPORT_PROVENANCE_KEYS``; None for
    a key it lacks, all None without a metrics.json): the reference of an analysis of its predictions."""
    path = Path(report) / "metrics.json"
    metrics = json.loads(path.read_text()) if path.is_file() else {}
    return {k: metrics.get(k) for k in REPORT_PROVENANCE_KEYS}
