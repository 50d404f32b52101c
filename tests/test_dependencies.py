"""Every third-party module the packages and the tests import is declared in pyproject.toml (issue 9).

A module only reached through another package's dependencies (e.g. pyarrow through lerobot) breaks
when that package drops it, so it must be named directly: in ``dependencies`` or an extra.
"""

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIRST_PARTY = {"data_engine", "perception", "policy", "evaluation", "tests"}


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_every_imported_third_party_module_is_declared():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"].values()
    requirements = [*project["dependencies"], *(r for extra in extras for r in extra)]
    declared = {_norm(re.split(r"[\s\[<>=!~;]", r, maxsplit=1)[0]) for r in requirements}
    distributions = packages_distributions()
    undeclared: dict[str, set[str]] = {}
    for package in sorted(FIRST_PARTY):
        for path in (ROOT / package).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(), str(path))):
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    names = []
                for top in {name.split(".")[0] for name in names} - FIRST_PARTY - set(sys.stdlib_module_names):
                    if top in distributions and not {_norm(d) for d in distributions[top]} & declared:
                        undeclared.setdefault(top, set()).add(str(path.relative_to(ROOT)))
    assert "psutil" in declared  # tests/data_engine/dataset/test_generate.py
    assert undeclared == {}, f"imported but not declared in pyproject.toml: {undeclared}"
