from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from data_engine.dataset.generate import generate, tiny_config

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


@pytest.mark.slow
def test_explore_dataset_notebook_runs_on_a_tiny_dataset(tmp_path, monkeypatch):
    out = tmp_path / "gen"
    generate(tiny_config(str(out), towns=("procedural:1",), episodes=1, frames_per_episode=6, vehicles=(3,)))
    monkeypatch.setenv("MTARL_DATASET", str(out))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")  # figures as outputs
    nb = nbformat.read(NOTEBOOKS / "01_explore_dataset.ipynb", as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any("frames" in "".join(o.get("text", "")) for o in outputs)
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) >= 3
