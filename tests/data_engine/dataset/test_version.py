"""The provenance stamp: package version + git commit (+ dirty mark) of the project's checkout."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import data_engine
from data_engine.version import code_version, git_stamp, package_version


def _git(root: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(root), "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          capture_output=True, text=True, check=True).stdout.strip()


def test_git_stamp_names_the_commit_and_marks_modified_tracked_files(tmp_path: Path) -> None:
    repo = tmp_path / "repo"
    repo.mkdir()
    assert git_stamp(repo) is None  # not a checkout
    _git(repo, "init", "-q")
    (repo / "a.py").write_text("x = 1\n")
    _git(repo, "add", "a.py")
    _git(repo, "commit", "-qm", "one")
    sha = _git(repo, "rev-parse", "HEAD")
    assert git_stamp(repo) == f"g{sha[:12]}"
    (repo / "untracked.txt").write_text("scratch")  # untracked files do not make the code dirty
    assert git_stamp(repo) == f"g{sha[:12]}"
    (repo / "a.py").write_text("x = 2\n")
    assert git_stamp(repo) == f"g{sha[:12]}-dirty"
    (repo / "pkg").mkdir()
    assert git_stamp(repo / "pkg") is None  # inside another project's repository: no stamp


def test_code_version_is_the_package_version_plus_the_stamp() -> None:
    version = code_version()
    assert data_engine.__version__ == package_version() and re.fullmatch(r"\d+\.\d+\.\d+\S*", package_version())
    root = Path(data_engine.__file__).resolve().parent.parent
    stamp = git_stamp(root)
    assert version == (f"{package_version()}+{stamp}" if stamp else package_version())
    assert code_version() is version  # computed once
