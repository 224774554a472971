"""Write the tables of what the shipped campaign found into docs/campaigns.md.

Run from the checkout, after flying the campaign (about half a minute on two cores):

    bauv campaign missions/campaign-guidance.yaml
    python scripts/campaign_table.py [outputs/campaign/campaign-guidance]

It reads campaign.json (the per-axis summaries and the two-axis maps that ``bauv campaign``
writes) and replaces the part of docs/campaigns.md between the markers
``<!-- campaign-guidance: begin -->`` and ``<!-- campaign-guidance: end -->``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "campaigns.md"
BEGIN, END = "<!-- campaign-guidance: begin -->", "<!-- campaign-guidance: end -->"
DEADBAND, PERIOD, HEADING = (
    "mission.guidance.deadband_deg",
    "mission.guidance.update_period",
    "mission.initial_state.attitude_deg.2",
)


def _cell(mean: float | None, rate: float | None) -> str:
    if mean is None:
        return "–"
    return f"{mean:.1f}" if rate == 1.0 else f"{mean:.1f} ({100 * rate:.0f} %)"


def map_table(document: dict) -> list[str]:
    """Mean E_rel over dead-band (rows) x update period (columns), the three headings pooled."""
    found = next(m for m in document["maps"] if m["x"] == DEADBAND and m["y"] == PERIOD)
    periods = found["y_values"]
    lines = [
        "| dead-band ° \\ update period s | " + " | ".join(f"{p:g}" for p in periods) + " |",
        "| --- |" + " ---: |" * len(periods),
    ]
    for i, deadband in enumerate(found["x_values"]):
        cells = [_cell(found["mean"][j][i], found["success_rate"][j][i]) for j in range(len(periods))]
        lines.append(f"| {deadband:g} | " + " | ".join(cells) + " |")
    return lines


def axis_lines(document: dict, path: str, label: str) -> list[str]:
    """One axis: per value, runs, reached share and mean E_rel with its 95 % interval."""
    lines = [f"| {label} | runs | reached | mean E_rel % (95 % interval) |", "| ---: | ---: | ---: | ---: |"]
    for point in document["axes"][path]["points"]:
        low, high = point["mean_ci"] or (point["mean"], point["mean"])
        lines.append(
            f"| {point['value']:g} | {point['runs']} | {point['reached']} | {point['mean']:.1f} "
            f"({low:.1f}–{high:.1f}) |"
        )
    return lines


def section(document: dict) -> str:
    """The generated part of docs/campaigns.md."""
    counts, speed = document["counts"], document["throughput"]
    lines = [
        BEGIN,
        "",
        f"{counts['total']} missions: {counts['reached']} reached the waypoint, {counts['unreached']} ran "
        f"out of `max_time` (200 s), {counts['failed']} failed. Flown in {speed['wall_time']:.1f} s on "
        f"{speed['workers']} workers ({speed['runs_per_second']:.2f} missions/s, "
        f"{speed['sim_seconds_per_wall_second']:.0f} simulated s per wall s).",
        "",
        "Mean E_rel [%] of the reached runs over the three start headings; in brackets the share",
        "of the runs that reached the waypoint where it is not all of them:",
        "",
        *map_table(document),
        "",
        *axis_lines(document, HEADING, "start heading °"),
        "",
        *axis_lines(document, PERIOD, "update period s"),
        "",
        *axis_lines(document, DEADBAND, "dead-band °"),
        "",
        END,
    ]
    return "\n".join(lines)


def main() -> None:
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "outputs" / "campaign" / "campaign-guidance"
    document = json.loads((folder / "campaign.json").read_text())
    text = DOC.read_text()
    start, end = text.index(BEGIN), text.index(END) + len(END)
    DOC.write_text(text[:start] + section(document) + text[end:])
    print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
