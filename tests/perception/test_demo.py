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
    assert set(summary["positives"]) == {"red_light", "stop_sign", "hazard_stop"}
    metrics = json.loads((out / "report" / "metrics.json").read_text())
    assert metrics["meta"]["towns"] == ["town01"]
    assert (out / "report" / "report.md").read_text().startswith("# Perception report")
    assert json.loads((out / "config.json").read_text())["steps"] == 3


def test_demo_config_rejects_bad_sizes(tmp_path):
    with pytest.raises(ValueError, match="steps"):
        PerceptionDemoConfig(out=str(tmp_path), steps=0)


SUMMARY = {"train_frames": 10, "steps": 2, "train_seconds": 1.0, "checkpoint": "run/best.pt",
           "report": "report/report.md", "iou": {"red_light": 12.5, "stop_sign": 0.0, "hazard_stop": None},
           "positives": {"red_light": 4, "stop_sign": 0, "hazard_stop": 0}}


def test_demo_cli_options_are_the_config_fields_and_the_config_reloads(monkeypatch):
    import perception.demo as demo_module
    from perception.cli import main

    seen = []
    monkeypatch.setattr(demo_module, "run_perception_demo", lambda config: seen.append(config) or SUMMARY)
    assert main(["demo", "--out", "o", "--steps", "5", "--frames-per-episode", "9", "--batch-size", "2", "--tiny"]) == 0
    assert main(["demo"]) == 0
    assert seen == [PerceptionDemoConfig(out="o", steps=5, frames_per_episode=9, batch_size=2, tiny=True),
                    PerceptionDemoConfig(out="out/demo/perception")]
    assert PerceptionDemoConfig.from_dict(json.loads(json.dumps(seen[0].to_dict()))) == seen[0]
    assert main(["demo", "--steps", "0"]) == 2  # the config's own check, reported as a usage error


def test_demo_cli_prints_no_positives_instead_of_a_zero(monkeypatch, capsys):
    import perception.demo as demo_module
    from perception.cli import main

    monkeypatch.setattr(demo_module, "run_perception_demo", lambda config: SUMMARY)
    assert main(["demo", "--out", "unused"]) == 0
    out = capsys.readouterr().out
    assert "red_light 12.5" in out and "stop_sign n/a (no positives)" in out and "report/report.md" in out
