"""Shared bits of the benchmark scripts: machine description and result files."""

from __future__ import annotations

import json
import os
import platform
import shlex
import sys
from datetime import datetime
from pathlib import Path
from typing import Any


def run_header() -> dict[str, Any]:
    """Date, command line and machine of this run (recorded with every result)."""
    return {"date": datetime.now().isoformat(timespec="seconds"),
            "command": " ".join(shlex.quote(a) for a in [sys.executable, *sys.argv]),
            "machine": {"cpu_count": os.cpu_count(), "platform": platform.platform(),
                        "python": platform.python_version()}}


def write_result(path: str | Path, payload: dict[str, Any]) -> Path:
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(run_header() | payload, indent=2))
    print(f"wrote {out}")
    return out
