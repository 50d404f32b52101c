import json

import pytest

from perception.demo import PerceptionDemoConfig, run_perception_demo


@pytest.mark.slow
def test_perception_demo_trains_and_writes_a_zero_shot_report(tmp_path):
    out = tmp_path / "demo"
    summary = run_perception_demo(PerceptionDemoConfig(out=str(out), train_episodes=2, test_episodes=1,
                                                       frames_per_episode=8, steps=3, batch_size=4, workers=1,
                                                       tiny=True))
    assert summary["steps"] == 3
    metrics = json.loads((out / "report" / "metrics.json").read_text())
    assert metrics["meta"]["towns"] == ["town01"]
    assert (out / "report" / "report.md").read_text().startswith("# Perception report")
    assert json.loads((out / "config.json").read_text())["steps"] == 3


def test_demo_config_rejects_bad_sizes(tmp_path):
    with pytest.raises(ValueError, match="steps"):
        PerceptionDemoConfig(out=str(tmp_path), steps=0)
