"""Learning-curve tables from progress.csv: windows, the return without R_rule, bad input."""

import pytest

from policy.cli import main
from policy.progress import CurveConfig, curve_table, learning_curve, read_progress

HEADER = "timesteps,episode,reward,reward_rule,distance_m,routes_completed,termination\n"


def _csv(tmp_path, rows):
    path = tmp_path / "progress.csv"
    path.write_text(HEADER + "".join(",".join(map(str, r)) + "\n" for r in rows))
    return path


def test_windows_means_and_the_return_without_the_rule_term(tmp_path):
    path = _csv(tmp_path, [(10, 0, 100.0, -20.0, 50.0, 0, "no_progress"), (40, 1, 300.0, 20.0, 150.0, 1, "time_cap"),
                           (60, 2, -50.0, 0.0, 10.0, 0, "off_lane")])
    curve = learning_curve(read_progress(path), window=50)
    assert [(c["from_step"], c["episodes"]) for c in curve] == [(0, 2), (50, 1)]
    first = curve[0]
    assert first["mean_return"] == pytest.approx(200.0)
    assert first["mean_return_without_rule"] == pytest.approx(200.0)  # (120 + 280) / 2
    assert first["mean_distance_m"] == pytest.approx(100.0) and first["routes_per_episode"] == pytest.approx(0.5)
    assert first["terminations"] == {"no_progress": 1, "time_cap": 1}
    lines = curve_table(CurveConfig(run=str(tmp_path), window=50))
    assert len(lines) == 4 and lines[2] == "| 0-50 | 2 | 200 | 200 | 100 | 0.50 | no_progress 1, time_cap 1 |"


def test_the_cli_prints_the_table_and_names_bad_input(tmp_path, capsys):
    _csv(tmp_path, [(1_000, 0, 10.0, 1.0, 5.0, 0, "no_progress"), (1_200_000, 1, 20.0, 2.0, 6.0, 0, "time_cap")])
    assert main(["curve", "--run", str(tmp_path), "--window", "100000"]) == 0
    out = capsys.readouterr().out
    assert "| 0-100k | 1 | 10 | 9 |" in out and "| 1.2M-1.3M | 1 | 20 | 18 |" in out
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "progress.csv").write_text("timesteps,reward\n1,2\n")
    assert main(["curve", "--run", str(tmp_path / "bad")]) == 2
    assert "columns ['reward_rule'" in capsys.readouterr().err
    assert main(["curve", "--run", str(tmp_path / "nowhere")]) == 2
    with pytest.raises(ValueError, match="window"):
        CurveConfig(run=str(tmp_path), window=0)
