"""Why the paper law loses efficiency at the paper's 2 s update (issue 18, item 6).

Run from the checkout (about a minute on the built-in vehicle):

    python scripts/update_period_study.py                 # 0.5 s and 2 s, summary tables
    python scripts/update_period_study.py --log 2.0       # and every decision at 2 s
    python scripts/update_period_study.py --period 0.5 --period 1 --period 2
    python scripts/update_period_study.py --arrival-check 0.25   # arrival sampled every 0.25 s

It flies ``missions/paper-table4.yaml`` and ``missions/paper-table5.yaml`` with the ``paper``
law at each update period and logs, at every decision, the heading error e, the mean yaw rate
r of the last period, the predicted error e_p = e - T_lead r, the rule chosen and the heading
change over the period that follows (the decision's own turn). It prints markdown tables:

1. the legs (E_rel, arrival time) against the paper's Tables 4-5;
2. the turn per update of each rule against the errors it met and the dead-band;
3. the final approach: distance and error at the last decision before each arrival;
4. with ``--log``, the decision log (the limit cycle and the loops are visible in it).

The decisions are recorded by wrapping :func:`bauv_cli.guidance.mission.decide` for the
length of a run (the mission loop itself is not changed); their times and headings come from
the run's event log.
"""

from __future__ import annotations

import argparse
import math
import statistics
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

import bauv_cli.guidance.mission as mission_module
from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.overrides import replaced
from bauv_cli.guidance.characteristics import vehicle_characteristics
from bauv_cli.guidance.rules import approach_deadband, wrap_angle
from bauv_cli.metrics.legs import PAPER_TABLE4_ARRIVAL, PAPER_TABLE5, leg_table

MISSIONS = ("paper-table4", "paper-table5")


@dataclass(frozen=True)
class Decision:
    """One decision of the paper law and what followed it (angles in degrees)."""

    time: float
    leg: int
    distance: float
    error: float
    mean_yaw_rate: float
    predicted: float
    band: float
    rule: str
    turn: float  # heading change until the next decision [deg]
    hold: float  # time until the next decision [s]
    next_error: float  # heading error at the next decision [deg] (nan at the end)


def rule_name(command, settings) -> str:
    """What a decision chose: straight, open (straight, target inside the circle), gentle, sharp."""
    if command.amplitude == 0.0:
        return "off"
    if command.bias == 0.0:
        return "straight"
    side = "+" if command.bias * settings.turn_sign > 0.0 else "-"
    kind = "sharp" if command.frequency == settings.turn_frequency else "gentle"
    return f"{kind} {side}"


@contextmanager
def recorded_decisions() -> Iterator[list]:
    """Record (e, E_d, r, command) of every decision of the runs inside the block."""
    calls: list = []
    original = mission_module.decide

    def recording(settings, error, distance, mean_yaw_rate):
        command = original(settings, error, distance, mean_yaw_rate)
        calls.append((error, distance, mean_yaw_rate, command))
        return command

    mission_module.decide = recording
    try:
        yield calls
    finally:
        mission_module.decide = original


def decision_instants(run) -> list[tuple[float, float, int]]:
    """(time, psi, active leg) of every decision: the start, each update, each arrival but the last."""
    n = len(run.waypoints)
    instants = [(float(run.result.time[0]), float(run.result.state("psi")[0]), 0)]
    leg = 0
    for record in run.result.events:
        if record.name == "update":
            instants.append((record.time, float(record.state[5]), leg))
        elif record.name in ("arrival", "arrival_check") and "leg" in record.info:
            leg = int(record.info["leg"]) + 1
            if leg < n:
                instants.append((record.time, float(record.state[5]), leg))
    return instants


def fly(vehicle, name: str, period: float, arrival_check: float = 0.0):
    """Fly a shipped mission at ``period``; return the run, its leg table and its decisions."""
    changes = {"guidance.update_period": period, "guidance.arrival_check_period": arrival_check}
    mission = replaced(load_mission(builtin_missions()[name]), changes)
    with recorded_decisions() as calls:
        run = mission_module.run_mission(vehicle, mission)
    instants = decision_instants(run)
    if len(instants) != len(calls):
        raise RuntimeError(f"{len(calls)} decisions but {len(instants)} decision events")
    settings = run.settings
    decisions = []
    for i, ((error, distance, rate, command), (t, psi, leg)) in enumerate(zip(calls, instants, strict=True)):
        if i + 1 < len(instants):
            t_next, psi_next, _ = instants[i + 1]
            next_error = math.degrees(calls[i + 1][0]) if instants[i + 1][2] == leg else math.nan
        else:
            t_next, psi_next, next_error = run.result.final_time, float(run.result.state("psi")[-1]), math.nan
        predicted = wrap_angle(error - settings.lead_time * rate)
        decisions.append(
            Decision(
                time=t, leg=leg + 1, distance=distance, error=math.degrees(error),
                mean_yaw_rate=math.degrees(rate), predicted=math.degrees(predicted),
                band=math.degrees(approach_deadband(settings, distance)),
                rule=rule_name(command, settings), turn=math.degrees(psi_next - psi),
                hold=t_next - t, next_error=next_error,
            )
        )  # fmt: skip
    return run, leg_table(run), decisions


def legs_table(results) -> list[str]:
    lines = [
        "| update period | mission | E_rel per leg % (paper) | mean E_rel % (paper) | arrivals s |",
        "| --- | --- | --- | --- | --- |",
    ]
    for (period, name), (_, table, _) in results.items():
        per_leg = ", ".join(
            f"{leg.efficiency:.1f} ({row[4]:.2f})" if leg.reached else f"– ({row[4]:.2f})"
            for leg, row in zip(table.legs, PAPER_TABLE5, strict=False)
        )
        paper_mean = statistics.fmean(row[4] for row in PAPER_TABLE5[: len(table.legs)])
        arrivals = ", ".join(f"{leg.arrival_time:.1f}" for leg in table.legs if leg.reached)
        mean = f"{table.average_efficiency:.1f}" if table.average_efficiency is not None else "–"
        lines.append(f"| {period:g} s | {name} | {per_leg} | {mean} ({paper_mean:.2f}) | {arrivals} |")
    lines.append(f"\nThe paper's Table 4 mission stops its fin at {PAPER_TABLE4_ARRIVAL:g} s (Figure 19).")
    return lines


def turn_table(results, characteristics) -> list[str]:
    """Turn per update of each rule against the errors met, per period (both missions)."""
    lines = [
        "| update period | rule | decisions | median abs(e) met ° | median turn over the period ° "
        "| turn / dead-band | overshoots (e changes sign, beyond the band) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    periods = sorted({period for period, _ in results})
    for period in periods:
        decisions = [d for (p, _), (_, _, ds) in results.items() if p == period for d in ds]
        band = math.degrees(
            next(run for (p, _), (run, _, _) in results.items() if p == period).settings.deadband
        )
        full = [d for d in decisions if d.hold >= 0.999 * period and not math.isnan(d.next_error)]
        for kind in ("straight", "gentle", "sharp"):
            chosen = [d for d in full if d.rule.startswith(kind)]
            if not chosen:
                continue
            turn = statistics.median(abs(d.turn) for d in chosen)
            met = statistics.median(abs(d.error) for d in chosen)
            over = sum(1 for d in chosen if d.error * d.next_error < 0.0 and abs(d.next_error) > d.band)
            lines.append(
                f"| {period:g} s | {kind} | {len(chosen)} | {met:.1f} | {turn:.1f} "
                f"| {turn / band:.1f} | {over} of {len(chosen)} |"
            )
    rate = characteristics.steady_yaw_rate
    speed = characteristics.approach_speed
    diameter = 2.0 * characteristics.steady_radius
    lines.append("")
    lines.append(
        f"Steady turn of the half span at {characteristics.turn_frequency:g} Hz: "
        f"{math.degrees(rate):.1f} °/s, radius {characteristics.steady_radius:.3f} m; "
        f"straight at {characteristics.cruise_frequency:g} Hz: {speed:.3f} m/s."
    )
    for period in periods:
        lines.append(
            f"- {period:g} s: a sharp turn held one period turns {math.degrees(rate * period):.1f}° "
            f"(the dead-band is ±10°); one period of straight swimming flies {speed * period:.2f} m "
            f"({speed * period / diameter:.2f} turning diameters, "
            f"{speed * period / 0.2:.1f} acceptance radii)."
        )
    return lines


def side_of(rule: str) -> int:
    """+1 / -1 for a turn toward increasing / decreasing psi, 0 for straight."""
    return {"+": 1, "-": -1}.get(rule[-1], 0)


def _median(values: list[float]) -> str:
    return f"{statistics.median(values):.1f}" if values else "–"


def reversal_table(results) -> list[str]:
    """The limit cycle: turns that reverse the previous turn, and what the heading does then."""
    lines = [
        "| update period | turn decisions | reversals (turn after a turn the other way) "
        "| median turn toward the new side, 1st period ° | 2nd period ° |",
        "| --- | --- | --- | --- | --- |",
    ]
    for period in sorted({period for period, _ in results}):
        turns, first, second = 0, [], []
        for (p, _), (_, _, decisions) in results.items():
            if p != period:
                continue
            for before, now, after in zip(decisions[:-1], decisions[1:], [*decisions[2:], None], strict=True):
                side = side_of(now.rule)
                turns += side != 0
                if side == 0 or side_of(before.rule) != -side or before.leg != now.leg:
                    continue
                first.append(side * now.turn)
                if after is not None and after.leg == now.leg and side_of(after.rule) == side:
                    second.append(side * after.turn)
        lines.append(f"| {period:g} s | {turns} | {len(first)} | {_median(first)} | {_median(second)} |")
    return lines


def missed_passes(run, leg, radius: float, grow: float = 0.3, near: float = 2.0) -> list[tuple[float, float]]:
    """(time [s], closest [m]) of each pass of a leg that missed its waypoint: a local minimum
    of E_d before the arrival, inside ``near`` and outside the radius, after which E_d grows by
    more than ``grow`` before it falls again (the vehicle passed and had to go round)."""
    time = run.result.time
    keep = (run.result.output("waypoint") == leg.index) & (time < leg.arrival_time)
    t, distance = time[keep], run.result.output("E_d")[keep]
    minima = [i for i in range(1, len(distance) - 1) if distance[i - 1] > distance[i] <= distance[i + 1]]
    misses = []
    for position, i in enumerate(minima):
        end = minima[position + 1] if position + 1 < len(minima) else len(distance)
        if radius < distance[i] < near and distance[i:end].max() > distance[i] + grow:
            misses.append((float(t[i]), float(distance[i])))
    return misses


def approach_table(results) -> list[str]:
    """Missed passes of each leg, the decision that set up its first pass, and the leg's E_rel."""
    lines = [
        "| update period | mission | leg | missed passes (closest m) | the last three decisions "
        "before the first pass (E_d m: e °, e_p °, rule) | E_rel % |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for (period, name), (run, table, decisions) in results.items():
        for leg in table.legs:
            if not leg.reached:
                continue
            misses = missed_passes(run, leg, run.settings.radius)
            first_pass = misses[0][0] if misses else leg.arrival_time
            set_up = [d for d in decisions if d.leg == leg.index and d.time < first_pass][-3:]
            approach = "; ".join(
                f"{d.distance:.2f}: {d.error:.0f}, {d.predicted:.0f}, {d.rule}" for d in set_up
            )
            missed = ", ".join(f"{m:.2f}" for _, m in misses) or "none"
            lines.append(
                f"| {period:g} s | {name} | {leg.index} | {len(misses)} ({missed}) | "
                f"{approach} | {leg.efficiency:.1f} |"
            )
    return lines


def log_table(results, period: float) -> list[str]:
    lines = [
        f"Decisions at {period:g} s (Δψ: the heading change until the next decision):\n",
        "| mission | t s | leg | E_d m | e ° | r̄ °/s | e_p ° | band ° | rule | Δψ ° |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for (p, name), (_, _, decisions) in results.items():
        if p != period:
            continue
        for d in decisions:
            lines.append(
                f"| {name} | {d.time:.1f} | {d.leg} | {d.distance:.2f} | {d.error:.1f} | "
                f"{d.mean_yaw_rate:.1f} | {d.predicted:.1f} | {d.band:.1f} | {d.rule} | {d.turn:.1f} |"
            )
    return lines


#: Yaw rate of half-span flapping at the cruise frequency held 2 s, measured by this study
#: (the "gentle" rows at 2 s: a median 24 deg per 2 s) [rad/s].
GENTLE_YAW_RATE = 0.2


def candidate_rule(kind: str, sharp_yaw_rate: float):
    """A changed paper law for ``--candidates`` (identical to the shipped one when T <= T_lead)."""
    from bauv_cli.guidance import rules

    def decide(settings, error, distance, mean_yaw_rate):
        period, lead = settings.update_period, settings.lead_time
        if period <= lead:
            return rules.decide(settings, error, distance, mean_yaw_rate)
        if kind == "horizon":  # predict to the next decision, not only T_lead ahead
            settings = replace(settings, lead_time=period)
        elif kind == "sharp":  # the 3.5 Hz turn only for errors larger than its turn per update
            settings = replace(settings, sharp_turn=max(settings.sharp_turn, sharp_yaw_rate * period))
        elif kind == "predicted":
            return predicted_choice(settings, error, distance, mean_yaw_rate, sharp_yaw_rate)
        elif kind == "frequency":
            return scaled_turn(settings, error, distance, mean_yaw_rate, sharp_yaw_rate)
        return rules.decide(settings, error, distance, mean_yaw_rate)

    return decide


def predicted_choice(settings, error, distance, mean_yaw_rate, sharp_yaw_rate):
    """Of straight, gentle and sharp, the action whose heading error at the next decision is the
    smallest: e - T_lead r - side r_a (T - T_lead), the hull keeping its rate for T_lead."""
    from bauv_cli.guidance import rules

    lead, period = settings.lead_time, settings.update_period
    predicted = wrap_angle(error - lead * mean_yaw_rate)
    straight = rules.full_range(settings)
    if abs(predicted) <= approach_deadband(settings, distance):
        return straight
    if settings.turn_radius > 0.0 and rules.inside_turning_circle(distance, error, settings.turn_radius):
        return straight
    side = 1.0 if predicted > 0.0 else -1.0
    options = [
        (abs(predicted), None),
        (abs(predicted - side * GENTLE_YAW_RATE * (period - lead)), settings.cruise_frequency),
        (abs(predicted - side * sharp_yaw_rate * (period - lead)), settings.turn_frequency),
    ]
    _, frequency = min(options, key=lambda option: option[0])
    if frequency is None:
        return straight
    case = rules.POSITIVE_BIAS_CASE if side * settings.turn_sign > 0.0 else rules.NEGATIVE_BIAS_CASE
    return rules.flapping_case(rules.SIDEWAYS, case, frequency)


def scaled_turn(settings, error, distance, mean_yaw_rate, sharp_yaw_rate):
    """The shipped choice, its half span slowed so that one period turns about e_p: the yaw
    rate taken proportional to the frequency (the turning radius barely depends on it), the
    frequency in the paper's 0.5 Hz steps, at least 0.5 Hz."""
    from bauv_cli.guidance import rules

    command = rules.decide(settings, error, distance, mean_yaw_rate)
    if command.bias == 0.0:
        return command
    predicted = abs(wrap_angle(error - settings.lead_time * mean_yaw_rate))
    wanted = settings.turn_frequency * predicted / (sharp_yaw_rate * settings.update_period)
    frequency = max(0.5, round(min(command.frequency, wanted) / 0.5) * 0.5)
    return replace(command, frequency=frequency)


@contextmanager
def replaced_decide(decide) -> Iterator[None]:
    original = mission_module.decide
    mission_module.decide = decide
    try:
        yield
    finally:
        mission_module.decide = original


#: (label, candidate rule or None, guidance keys) flown by ``--candidates`` at 2 s.
CANDIDATES = (
    ("shipped rules", None, {}),
    ("horizon T instead of T_lead", "horizon", {}),
    ("sharp turn only beyond r_turn T", "sharp", {}),
    ("predicted error at the next decision", "predicted", {}),
    ("half span slowed to turn e_p in one period", "frequency", {}),
    ("tuned: dead-band 20°, sharp 60°, no approach rule", None,
     {"deadband_deg": 20.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0}),
    ("tuned, dead-band 18°", None, {"deadband_deg": 18.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0}),
    ("tuned, dead-band 22°", None, {"deadband_deg": 22.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0}),
    ("tuned, sharp 55°", None, {"deadband_deg": 20.0, "sharp_turn_deg": 55.0, "approach_distance": 0.0}),
    ("tuned, arrival sampled every 0.25 s", None,
     {"deadband_deg": 20.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0, "arrival_check_period": 0.25}),
    ("shipped rules, arrival sampled every 0.25 s", None, {"arrival_check_period": 0.25}),
    ("tuned 2: T_lead 2 s, dead-band 15°, sharp 30°", None, {"lead_time": 2.0, "deadband_deg": 15.0}),
    ("tuned 2, dead-band 17°", None, {"lead_time": 2.0, "deadband_deg": 17.0}),
    ("tuned 3: T_lead 0, dead-band 20°, sharp 60°, no approach rule", None,
     {"lead_time": 0.0, "deadband_deg": 20.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0}),
    ("tuned 3, dead-band 18°", None,
     {"lead_time": 0.0, "deadband_deg": 18.0, "sharp_turn_deg": 60.0, "approach_distance": 0.0}),
)  # fmt: skip


def candidates_table(vehicle, sharp_yaw_rate: float, period: float = 2.0) -> list[str]:
    """Changes of the paper law tried at ``period``.

    The rule changes leave the shipped law in force whenever T <= T_lead (so at 0.5 s); the
    tuned settings would be written for the 2 s update only.
    """
    lines = [
        f"| change at {period:g} s | Table 4 E_rel % | Table 4 arrival s | Table 5 E_rel per leg % "
        "| Table 5 mean % |",
        "| --- | --- | --- | --- | --- |",
    ]
    for label, kind, keys in CANDIDATES:
        tables = []
        for name in MISSIONS:
            mission = load_mission(builtin_missions()[name])
            changes = {f"guidance.{key}": value for key, value in {"update_period": period, **keys}.items()}
            mission = replaced(mission, changes)
            if kind is None:
                tables.append(leg_table(mission_module.run_mission(vehicle, mission)))
            else:
                with replaced_decide(candidate_rule(kind, sharp_yaw_rate)):
                    tables.append(leg_table(mission_module.run_mission(vehicle, mission)))
        four, five = tables
        legs = ", ".join(f"{leg.efficiency:.1f}" if leg.reached else "–" for leg in five.legs)
        lines.append(
            f"| {label} | {four.legs[0].efficiency:.1f} | {four.legs[0].arrival_time:.1f} | {legs} "
            f"| {five.average_efficiency:.1f} |"
        )
    return lines


def arc_then_line(start, heading: float, target, radius: float) -> float:
    """Shortest path from a pose to a point for a vehicle that turns at most on ``radius`` [m]:
    an arc toward the target (either side) until it points at it, then the straight line."""
    best = math.inf
    for side in (1.0, -1.0):
        angle, step = 0.0, 1e-4
        while angle < 2.0 * math.pi:
            psi = heading + side * angle
            x = start[0] + side * radius * (math.sin(psi) - math.sin(heading))
            y = start[1] - side * radius * (math.cos(psi) - math.cos(heading))
            bearing = math.atan2(target[1] - y, target[0] - x)
            if abs(wrap_angle(bearing - psi)) < 2.0 * step:
                best = min(best, radius * angle + math.hypot(target[0] - x, target[1] - y))
                break
            angle += step
    return best


def paper_radius_table(radii=(0.7634, 1.0, 1.2, 1.5, 2.0)) -> list[str]:
    """Table 4's shortest turn-limited path for several turning radii, beside the paper's R_D."""
    start, target, _, paper_real, _, _ = PAPER_TABLE5[0]
    lines = ["| turning radius m | shortest arc-then-line path m | paper's R_D m |", "| --- | --- | --- |"]
    for radius in radii:
        path = arc_then_line(start, math.radians(-90.0), target, radius)
        lines.append(f"| {radius:g} | {path:.2f} | {paper_real:.4f} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--period", type=float, action="append", help="update period [s] (repeatable)")
    parser.add_argument(
        "--log", type=float, action="append", default=[], help="print every decision at this period"
    )
    parser.add_argument("--candidates", action="store_true", help="fly the changes of the law tried at 2 s")
    parser.add_argument(
        "--arrival-check", type=float, default=0.0, help="sampled arrival check period [s] (0: every step)"
    )
    args = parser.parse_args()
    periods = args.period or [0.5, 2.0]
    vehicle = load_vehicle()
    check = args.arrival_check
    results = {(period, name): fly(vehicle, name, period, check) for period in periods for name in MISSIONS}
    characteristics = vehicle_characteristics(vehicle)
    blocks = (
        legs_table(results),
        turn_table(results, characteristics),
        reversal_table(results),
        approach_table(results),
    )
    for block in blocks:
        print("\n".join(block), end="\n\n")
    for period in args.log:
        if period not in periods:
            results.update({(period, name): fly(vehicle, name, period, check) for name in MISSIONS})
        print("\n".join(log_table(results, period)), end="\n\n")
    print("\n".join(paper_radius_table()), end="\n\n")
    if args.candidates:
        print("\n".join(candidates_table(vehicle, characteristics.steady_yaw_rate)), end="\n\n")


if __name__ == "__main__":
    main()
