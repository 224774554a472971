"""Write docs/results.md: the paper's Set 2 and Set 3 beside bauv's, every difference explained.

Run from the checkout (a few minutes; it flies every shipped mission with both guidance laws):

    python scripts/make_results.py

The numbers come from the library (the same functions ``bauv mission`` and ``bauv openloop``
call) on the built-in vehicle; the prose around them is fixed here, so a change of the model
that contradicts it shows up in the diff of docs/results.md.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, builtin_scenarios, load_mission, load_scenario
from bauv_cli.guidance.mission import run_mission
from bauv_cli.metrics.legs import PAPER_TABLE4_ARRIVAL, PAPER_TABLE5, leg_table
from bauv_cli.simulation.openloop import run_open_loop

OUT = Path(__file__).resolve().parent.parent / "docs" / "results.md"
MISSIONS = ("paper-table4", "paper-table5", "square")
LAWS = ("paper", "proportional")


def fly(vehicle, name: str, **guidance):
    mission = load_mission(builtin_missions()[name])
    if guidance:
        mission = mission.model_copy(update={"guidance": mission.guidance.model_copy(update=guidance)})
    run = run_mission(vehicle, mission)
    return run, leg_table(run)


def fmt(value, digits=2):
    return "–" if value is None else f"{value:.{digits}f}"


def paper_table(run, table) -> str:
    lines = [
        "| leg | I_D m (paper) | R_D m (paper) | E_rel % (paper) | E_d m (paper) | arrival s |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for leg, row in zip(table.legs, PAPER_TABLE5, strict=False):
        lines.append(
            f"| {leg.index} | {leg.ideal_distance:.4f} ({row[2]:.4f}) | {leg.real_distance:.4f} "
            f"({row[3]:.4f}) | {fmt(leg.efficiency)} ({row[4]:.2f}) | {leg.accuracy:.4f} "
            f"({row[5]:.4f}) | {fmt(leg.arrival_time, 1)} |"
        )
    paper_mean = np.mean([row[4] for row in PAPER_TABLE5[: len(table.legs)]])
    lines.append(f"| mean | | | {fmt(table.average_efficiency)} ({paper_mean:.2f}) | | |")
    return "\n".join(lines)


def laws_table(results) -> str:
    lines = [
        "| mission | law | reached | E_rel per leg % | mean E_rel % | arrivals s | R_D total m |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for (name, law), (run, table) in results.items():
        per_leg = ", ".join(fmt(leg.efficiency, 1) for leg in table.legs)
        arrivals = ", ".join(fmt(leg.arrival_time, 1) for leg in table.legs)
        total = sum(leg.real_distance for leg in table.legs)
        lines.append(
            f"| {name} | {law} | {'yes' if run.reached else 'no'} | {per_leg} | "
            f"{fmt(table.average_efficiency, 1)} | {arrivals} | {total:.2f} |"
        )
    return "\n".join(lines)


def period_table(vehicle) -> str:
    """The paper law at longer update periods, and with the paper's literal rules (e alone)."""
    variants = (
        ("0.5 s (shipped)", {}), ("1 s", {"update_period": 1.0}), ("2 s", {"update_period": 2.0}),
        ("2 s, e alone, no approach rule", {"update_period": 2.0, "lead_time": 0.0,
                                             "approach_distance": 0.0, "sharp_turn_deg": 0.0}),
    )  # fmt: skip
    lines = [
        "| update period | mission | reached | E_rel per leg % | arrivals s |",
        "| --- | --- | --- | --- | --- |",
    ]
    for label, changes in variants:
        for name in MISSIONS:
            run, table = fly(vehicle, name, **changes)
            per_leg = ", ".join(fmt(leg.efficiency, 1) for leg in table.legs)
            arrivals = ", ".join(fmt(leg.arrival_time, 1) for leg in table.legs)
            status = "yes" if run.reached else f"no ({len(run.arrivals)} of {len(run.waypoints)})"
            lines.append(f"| {label} | {name} | {status} | {per_leg} | {arrivals} |")
    return "\n".join(lines)


def open_loop_rows(vehicle) -> str:
    lines = [
        "| scenario | final x, y m | final ψ ° | distance m | mean speed m/s | ψ drift ° |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for name in ("sideways", "dorsoventral"):
        run = run_open_loop(vehicle, load_scenario(builtin_scenarios()[name]))
        r = run.result
        xyz = r.states[:, :3]
        distance = float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1)))
        psi = np.unwrap(r.state("psi"))
        lines.append(
            f"| {name} | {r.final_state[0]:.2f}, {r.final_state[1]:.2f} | "
            f"{math.degrees(r.final_state[5]):.1f} | {distance:.2f} | {distance / r.final_time:.3f} "
            f"| {math.degrees(psi[-1] - psi[0]):.1f} |"
        )
    return "\n".join(lines)


def main() -> None:
    vehicle = load_vehicle()
    results = {(name, law): fly(vehicle, name, law=law) for name in MISSIONS for law in LAWS}
    t4_run, t4 = results[("paper-table4", "paper")]
    t5_run, t5 = results[("paper-table5", "paper")]
    _, sampled = fly(vehicle, "paper-table5", arrival_check_period=0.25)
    (leg4,) = t4.legs
    text = f"""# Results: the paper's Set 2 and Set 3 beside bauv's

Generated by `python scripts/make_results.py` on the built-in vehicle with the shipped
guidance (`bauv mission paper-table5` prints the same table). The model decisions behind
these numbers are in [model.md](model.md); the fin calibration in
[calibration.md](calibration.md).

## Table 4 (one waypoint)

{paper_table(t4_run, t4)}

Arrival at {leg4.arrival_time:.1f} s against the paper's {PAPER_TABLE4_ARRIVAL:g} s (Figure 19).
The efficiency is the paper's within a point: the 158° turn at the start costs the same path
for a turning radius of about a metre. R_D differs by
{100 * (leg4.real_distance / 19.2415 - 1):+.1f} %.

## Table 5 (four waypoints)

{paper_table(t5_run, t5)}

- **Legs 1 and 3** (turns of 158° and 143° at the departure) come within about 1 and 6
  points of the paper: their loss is the turn, and the calibrated turning radius sets it.
- **Legs 2 and 4** (turns of about 40°) are flown almost straight here (E_rel near 100 %,
  above the paper's 82–85 %). The paper's vehicle wandered on them: its if-then rules updated
  every 2 s with bang-bang bias; ours predict the heading error one lead time ahead (model.md,
  "Guidance"), which removes that wandering. E_rel can pass 100 %: I_D runs to the waypoint's
  centre while the leg ends on the 0.2 m circle.
- **E_d.** Detected at every integration step with an interpolated crossing, E_d is 0.2000 m
  on every leg by construction. Checked only every 0.25 s (`guidance.arrival_check_period:
  0.25`), the same mission gives E_d = {", ".join(f"{leg.accuracy:.3f}" for leg in sampled.legs)}
  m (mean {sampled.average_accuracy:.4f} m), the paper's spread (0.073–0.185 m, mean
  0.1327 m): the paper's check was sampled, at about that period. E_d after the coast (the
  "final position" of Section 2.6.2 taken literally) is
  {fmt(t5.legs[-1].accuracy_after_coast, 3)} m for the last leg: the vehicle glides on for
  {t5_run.coast_time:g} s with the fin off, so the paper's numbers are E_d at the switch.

## Both guidance laws on the three missions

{laws_table(results)}

`paper` is the if-then rule set of Figure 10 (dead-band, half-span bias at 3.5 Hz, open the
distance to a target inside the turning circle); `proportional` biases the fin in proportion
to the heading error with yaw-rate damping, at the cruise frequency (model.md, "Guidance").

## Why the update period is 0.5 s

{period_table(vehicle)}

The paper updates every 2 s. Of the periods measured, 0.5 s is the longest whose runs meet
the bands of the missions issue (Table 4: E_rel 75–95 %, arrival 18–54 s; Table 5: every leg
at 70 % or more, mean 80–95 %): at 1 s and 2 s every waypoint is still reached, but legs loop
once round their waypoint before arriving (E_rel 45–65 %). The rules act on the heading error
predicted one lead time ahead, tighten the dead-band on the approach and turn gently for small
errors (model.md, "Guidance"); the last rows switch all three off: the paper's literal rules
at 2 s orbit the waypoints and never reach them within max_time.

## Set 2 (Figures 14 and 16), open loop

{open_loop_rows(vehicle)}

The paper's Figure 14 shows the sideways swim circling. The calibrated vehicle swims straight:
the fin's lateral reaction (the tail shedding its added mass, slender-body theory) makes the
straight course stable at the cruise (model.md, "Directional stability"), and a fin weak
enough to let the hull's Munk moment win cannot steer it to the waypoints of Set 3 (the towed
calibration of the previous release did exactly that: 0.35 m/s, then spinning in place). Set 3
is the quantitative target, so the circles of Figure 14 are not reproduced; with the fin's
virtual mass reduced below the stability boundary of the calibration landscape the sideways
swim circles (s = 0.04 m: a 42 m circle at 0.52 m/s; L_f = 0.12 m, s = 0.05 m: 1.9 m,
calibration.md). The dorsoventral swim loses its heading and turns: with the fin plate
horizontal, nothing opposes the hull's Munk moment in yaw.
"""
    OUT.write_text(text, encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
