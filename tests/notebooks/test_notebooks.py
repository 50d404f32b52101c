from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from data_engine.dataset.generate import generate, tiny_config

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"


def _run_notebook(name: str, tmp_path: Path) -> list[dict]:
    """Execute ``notebooks/<name>`` in ``tmp_path`` with figures as outputs; the code cells' outputs (none an error)."""
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")  # figures as outputs
        client = NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
        client.execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    return outputs


@pytest.mark.slow
def test_explore_dataset_notebook_runs_on_a_tiny_dataset(tmp_path, monkeypatch):
    out = tmp_path / "gen"
    generate(tiny_config(str(out), towns=("procedural:1",), episodes=1, frames_per_episode=6, vehicles=(3,)))
    monkeypatch.setenv("MTARL_DATASET", str(out))
    outputs = _run_notebook("01_explore_dataset.ipynb", tmp_path)
    assert any("frames" in "".join(o.get("text", "")) for o in outputs)
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) >= 3


@pytest.mark.slow
def test_perception_results_notebook_runs_on_a_tiny_run(tmp_path, monkeypatch):
    from perception.config import BEVConfig
    from perception.evaluate import benchmark
    from perception.train import TrainConfig, train

    data = tmp_path / "gen"
    generate(tiny_config(str(data), towns=("procedural:1",), episodes=1, frames_per_episode=8, vehicles=(3,)))
    overrides = {"image_height": 32, "image_width": 128, "bev": BEVConfig(size=64, target_radius_px=2),
                 "img_anchors": (1, 4), "lidar_anchors": (2, 2)}
    run = tmp_path / "run"
    train(TrainConfig(data=(str(data),), out=str(run), train_towns=("procedural:1",), val_fraction=0.0, epochs=1,
                      max_steps=3, batch_size=4, model_overrides=overrides))
    report = tmp_path / "report"
    benchmark(run / "last.pt", [str(data)], report)
    monkeypatch.setenv("MTARL_RUN", str(run))
    monkeypatch.setenv("MTARL_REPORT", str(report))
    outputs = _run_notebook("02_perception_results.ipynb", tmp_path)
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) >= 4


@pytest.mark.slow
def test_driving_results_notebook_runs_on_a_tiny_evaluation(tmp_path, monkeypatch):
    from evaluation.config import EvalConfig
    from evaluation.routes import make_routes
    from evaluation.runner import run

    routes = tmp_path / "routes.json"
    make_routes("procedural:3", count=2, seed=0, out=routes, target_length=60.0)
    out = tmp_path / "eval"
    run(EvalConfig(out=str(out), towns=(), routes=(str(routes),), densities=(2, 4), repeats=2, time_cap_base_s=10.0,
                   time_cap_min_speed_mps=4.0), progress=False)
    monkeypatch.setenv("MTARL_EVAL", str(out))
    outputs = _run_notebook("03_driving_results.ipynb", tmp_path)
    assert any("8 episodes of expert" in "".join(o.get("text", "")) for o in outputs)
    assert sum(1 for o in outputs if "image/png" in o.get("data", {})) >= 4
