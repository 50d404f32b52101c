"""Provenance stamp of the code: the package version plus, in a git checkout, the commit and a dirty mark.

``code_version()`` is what every sidecar, manifest and mcap log records, e.g. ``0.1.0+g1310793cf79d``
or ``0.1.0+g1310793cf79d-dirty`` (tracked files modified); outside a checkout (an installed wheel)
it is the package version alone. Computed once per process: git is asked at most once.
"""

from __future__ import annotations

import subprocess
from functools import cache
from importlib import metadata
from pathlib import Path

DISTRIBUTION = "mta-rl"
FALLBACK_VERSION = "0.1.0"  # pyproject.toml's version, for a source tree that is not installed
SHA_DIGITS = 12


def package_version() -> str:
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return FALLBACK_VERSION


def _git(root: Path, *args: str) -> str | None:
    try:
        result = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10,
                                check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return result.stdout.strip() if result.returncode == 0 else None


def git_stamp(source_root: Path) -> str | None:
    """``g<sha>`` (+ ``-dirty``) when ``source_root`` is the top level of a git work tree, else None.

    Only the project's own checkout counts: a package installed somewhere inside another
    repository must not be stamped with that repository's commit.
    """
    top = _git(source_root, "rev-parse", "--show-toplevel")
    if top is None or Path(top).resolve() != Path(source_root).resolve():
        return None
    sha = _git(source_root, "rev-parse", "HEAD")
    if not sha:
        return None
    status = _git(source_root, "status", "--porcelain", "--untracked-files=no")
    return f"g{sha[:SHA_DIGITS]}" + ("-dirty" if status else "")


@cache
def code_version() -> str:
    """``<package version>+<git stamp>`` in a checkout of this project, else the package version."""
    stamp = git_stamp(Path(__file__).resolve().parent.parent)
    return f"{package_version()}+{stamp}" if stamp else package_version()
