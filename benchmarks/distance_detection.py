"""Ranged or missed: the distance heads of a benchmarked perception checkpoint, from its ``predictions.parquet``.

    .venv/bin/python benchmarks/distance_detection.py reports/perception-v4-lane10-signal64-sb32-heldout

writes ``<report>/distance_detection.json`` (per distance affordance and 5 m bin of the true distance: n, MAE,
median error, the share read as absent, the median prediction, the MAE of the frames not read as absent;
:func:`perception.breakdown.distance_detection`), its markdown table on stdout and
``<report>/distance_detection.png`` (share read as absent by the true distance, one line per affordance). Reports
benchmarked since 2026-12-25 have the same table in their ``report.md``; this reads older ones without their
checkpoint. The figures come from the report's own frames, so the reference of the result is the report itself:
its ``metrics.json`` provenance (checkpoint sha256, data fingerprint, git SHA) is copied into the JSON.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks._common import report_provenance, write_result
from data_engine.affordances import LOOKAHEAD_DISTANCE
from perception.breakdown import ABSENT_MARGIN, detection_markdown, distance_detection
from perception.predictions import affordance_matrices, read_predictions
from perception.report import plot_detection


def detection_of_report(report: Path) -> dict[str, Any]:
    """:func:`distance_detection` of the report's predictions, with the report's provenance."""
    frame = read_predictions(report)
    true, pred = affordance_matrices(frame)
    return {"report": str(report), "frames": len(frame), "absent_margin_m": ABSENT_MARGIN,
            "lookahead_m": LOOKAHEAD_DISTANCE, "report_provenance": report_provenance(report),
            "by_distance": distance_detection(true, pred)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report", type=Path, help="a perception report directory with predictions.parquet")
    args = parser.parse_args(argv)
    try:
        result = detection_of_report(args.report)
    except (FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    write_result(args.report / "distance_detection.json", result, benchmark="distance_detection",
                 reference="the report's own frames and predictions (report_provenance names the checkpoint)")
    plot_detection(args.report / "distance_detection.png", result["by_distance"], args.report.name)
    print("\n".join(detection_markdown(result["by_distance"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
