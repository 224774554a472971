"""What the limbs needed, against the linear actuator of Table A1 (Actuonix L16, 150:1).

Every run reports peak limb speed against the rated 8 mm/s, peak actuator force against the
200 N maximum lifting force, and the stroke used (max d - min d of each limb) against the
actuator's stroke; the limb lengths themselves are also compared with the actuator's length
range [max_length - stroke, max_length]. The paper's flapping needs about 20 times the rated
speed; runs still proceed and the report says so (``feasible`` False and a warning).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bauv_cli.config.schema import Actuator

#: A sample counts as saturated when |d_dot| or |F| is at least this fraction of the rating:
#: enforced limbs settle on the rating through the limb loop (docs/model.md,
#: "Enforced actuators (issue 20, item 4)"); unlimited ones (report) pass it.
SATURATION_LEVEL = 0.95
#: With ``enforce`` the commanded limb rates stay within the rating and the limbs follow them
#: through the limb loop, which does not know the fin's water load: the achieved speed may
#: pass the rating by the loop's tracking error. Up to this fraction over the rating the
#: speed check passes (measured: at most 0.04 % over; docs/model.md).
ENFORCED_SPEED_TOLERANCE = 1e-3


@dataclass(frozen=True)
class ActuatorReport:
    """Limb demands of a run against Table A1.

    Parameters
    ----------
    model
        Actuator name.
    peak_speed, peak_force, stroke_used
        Per limb: max |d_dot| [m/s], max |F| [N], max d - min d [m].
    min_length, max_length
        Per limb: shortest and longest d_i [m].
    rated_speed, rated_force, stroke, length_range
        Table A1: max speed [m/s], max lifting force [N], stroke [m], (retracted, extended)
        length [m].
    speed_ratio, force_ratio, stroke_ratio
        Worst limb's demand over the rating [-].
    speed_ok, force_ok, stroke_ok, length_ok
        Each check (length_ok: every d_i within the actuator's length range).
    feasible
        speed_ok and force_ok and stroke_ok and length_ok.
    warnings
        Human-readable messages, one per failed check and limb.
    actuators
        ``"report"`` (limbs unlimited) or ``"enforce"`` (limbs saturated at the ratings).
    speed_saturated_fraction, force_saturated_fraction
        Per limb: fraction of the samples at or above :data:`SATURATION_LEVEL` of the rated
        speed / force [-] (with ``report``: the time the rating would have saturated the limb).
    speed_saturated_time, force_saturated_time
        Per limb: the same as time [s] (samples times the sample period), or None when the
        sample period is not known.
    """

    model: str
    peak_speed: tuple[float, float, float]
    peak_force: tuple[float, float, float]
    stroke_used: tuple[float, float, float]
    min_length: tuple[float, float, float]
    max_length: tuple[float, float, float]
    rated_speed: float
    rated_force: float
    stroke: float
    length_range: tuple[float, float]
    speed_ratio: float
    force_ratio: float
    stroke_ratio: float
    speed_ok: bool
    force_ok: bool
    stroke_ok: bool
    length_ok: bool
    feasible: bool
    warnings: tuple[str, ...]
    actuators: str = "report"
    speed_saturated_fraction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    force_saturated_fraction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    speed_saturated_time: tuple[float, float, float] | None = None
    force_saturated_time: tuple[float, float, float] | None = None

    def as_dict(self) -> dict[str, Any]:
        """Plain values for the ``actuator`` block of result files."""
        return {
            "model": self.model,
            "feasible": self.feasible,
            "peak_limb_speed": max(self.peak_speed),
            "peak_limb_force": max(self.peak_force),
            "peak_speed": list(self.peak_speed),
            "peak_force": list(self.peak_force),
            "stroke_used": list(self.stroke_used),
            "min_length": list(self.min_length),
            "max_length": list(self.max_length),
            "rated_speed": self.rated_speed,
            "rated_force": self.rated_force,
            "stroke": self.stroke,
            "length_range": list(self.length_range),
            "speed_ratio": self.speed_ratio,
            "force_ratio": self.force_ratio,
            "stroke_ratio": self.stroke_ratio,
            "speed_ok": self.speed_ok,
            "force_ok": self.force_ok,
            "stroke_ok": self.stroke_ok,
            "length_ok": self.length_ok,
            "warnings": list(self.warnings),
            "actuators": self.actuators,
            "speed_saturated_time": _listed(self.speed_saturated_time),
            "speed_saturated_fraction": list(self.speed_saturated_fraction),
            "force_saturated_time": _listed(self.force_saturated_time),
            "force_saturated_fraction": list(self.force_saturated_fraction),
        }


def _listed(values: tuple[float, ...] | None) -> list[float] | None:
    return None if values is None else list(values)


def _saturated_fractions(values: np.ndarray, rating: float) -> tuple[float, float, float]:
    """Per limb, the fraction of samples with |value| >= SATURATION_LEVEL * rating."""
    at_rating = np.abs(values) >= SATURATION_LEVEL * rating
    fractions = at_rating.mean(axis=0)
    return (float(fractions[0]), float(fractions[1]), float(fractions[2]))


def _per_limb(values: np.ndarray, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] == 0:
        raise ValueError(f"actuator check: {name} must be an (n, 3) array with n >= 1 samples")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"actuator check: {name} contains non-finite values")
    return array


def _length_span(shortest: float, longest: float) -> str:
    """``spans 182.4-205.9 mm``, or ``stays at 193.6 mm`` for a length that does not change."""
    low, high = f"{shortest * 1e3:.1f}", f"{longest * 1e3:.1f}"
    return f"stays at {low} mm" if low == high else f"spans {low}-{high} mm"


def _limb_warnings(
    actuator: Actuator, peak_speed: np.ndarray, peak_force: np.ndarray, used: np.ndarray,
    d_min: np.ndarray, d_max: np.ndarray, speed_limit: float,
) -> list[str]:  # fmt: skip
    """One line per limb and rating it exceeds (speed beyond ``speed_limit`` x the rating)."""
    lo, hi = actuator.max_length - actuator.stroke, actuator.max_length
    warnings: list[str] = []
    for i in range(3):
        limb = i + 1
        if peak_speed[i] > speed_limit * actuator.max_speed:
            warnings.append(
                f"limb {limb} needs {peak_speed[i]:.3g} m/s, "
                f"{peak_speed[i] / actuator.max_speed:.1f}x the rated {actuator.max_speed:.3g} m/s"
            )
        if peak_force[i] > actuator.max_force:
            warnings.append(
                f"limb {limb} needs {peak_force[i]:.3g} N, "
                f"{peak_force[i] / actuator.max_force:.2f}x the rated {actuator.max_force:.3g} N"
            )
        if used[i] > actuator.stroke:
            warnings.append(
                f"limb {limb} uses a stroke of {used[i] * 1e3:.1f} mm, more than the "
                f"actuator's {actuator.stroke * 1e3:.1f} mm"
            )
        if d_min[i] < lo or d_max[i] > hi:
            warnings.append(f"limb {limb} {_length_span(d_min[i], d_max[i])}, outside the "
                            f"actuator's length range {lo * 1e3:.1f}-{hi * 1e3:.1f} mm")  # fmt: skip
    return warnings


def actuator_check(
    actuator: Actuator,
    limb_speeds: np.ndarray,
    limb_forces: np.ndarray,
    limb_lengths: np.ndarray,
    *,
    sample_period: float | None = None,
    actuators: str = "report",
) -> ActuatorReport:
    """Compare sampled limb speeds [m/s], forces [N] and lengths [m] ((n, 3) each) with Table A1.

    ``sample_period`` [s] (the output interval) gives the saturated times in seconds;
    ``actuators`` names the run's setting (``report`` or ``enforce``) in the report.
    """
    speeds = _per_limb(limb_speeds, "limb_speeds")
    forces = _per_limb(limb_forces, "limb_forces")
    lengths = _per_limb(limb_lengths, "limb_lengths")
    peak_speed = np.max(np.abs(speeds), axis=0)
    peak_force = np.max(np.abs(forces), axis=0)
    d_min, d_max = lengths.min(axis=0), lengths.max(axis=0)
    used = d_max - d_min
    lo, hi = actuator.max_length - actuator.stroke, actuator.max_length
    speed_limit = 1.0 + ENFORCED_SPEED_TOLERANCE if actuators == "enforce" else 1.0
    warnings = _limb_warnings(actuator, peak_speed, peak_force, used, d_min, d_max, speed_limit)
    speed_ratio = float(peak_speed.max() / actuator.max_speed)
    force_ratio = float(peak_force.max() / actuator.max_force)
    stroke_ratio = float(used.max() / actuator.stroke)
    speed_ok, force_ok, stroke_ok = speed_ratio <= speed_limit, force_ratio <= 1.0, stroke_ratio <= 1.0
    length_ok = bool(np.all(d_min >= lo) and np.all(d_max <= hi))

    def _t(a: np.ndarray) -> tuple[float, float, float]:
        return (float(a[0]), float(a[1]), float(a[2]))

    speed_fraction = _saturated_fractions(speeds, actuator.max_speed)
    force_fraction = _saturated_fractions(forces, actuator.max_force)
    samples = speeds.shape[0]

    def _seconds(fraction: tuple[float, float, float]) -> tuple[float, float, float] | None:
        if sample_period is None:
            return None
        return _t(np.asarray(fraction) * samples * sample_period)

    return ActuatorReport(
        model=actuator.model,
        peak_speed=_t(peak_speed),
        peak_force=_t(peak_force),
        stroke_used=_t(used),
        min_length=_t(d_min),
        max_length=_t(d_max),
        rated_speed=actuator.max_speed,
        rated_force=actuator.max_force,
        stroke=actuator.stroke,
        length_range=(lo, hi),
        speed_ratio=speed_ratio,
        force_ratio=force_ratio,
        stroke_ratio=stroke_ratio,
        speed_ok=speed_ok,
        force_ok=force_ok,
        stroke_ok=stroke_ok,
        length_ok=length_ok,
        feasible=bool(speed_ok and force_ok and stroke_ok and length_ok),
        warnings=tuple(warnings),
        actuators=actuators,
        speed_saturated_fraction=speed_fraction,
        force_saturated_fraction=force_fraction,
        speed_saturated_time=_seconds(speed_fraction),
        force_saturated_time=_seconds(force_fraction),
    )


def speed_margin_text(report: ActuatorReport) -> str:
    """One line for a visible warning, e.g. "limbs need 19.4x the rated actuator speed"."""
    if report.feasible:
        return f"the {report.model} actuators can do this run"
    parts = []
    if not report.speed_ok:
        parts.append(f"{report.speed_ratio:.1f}x the rated speed")
    if not report.force_ok:
        parts.append(f"{report.force_ratio:.2f}x the rated force")
    if not report.stroke_ok:
        parts.append(f"{report.stroke_ratio:.2f}x the stroke")
    if not report.length_ok:
        parts.append("lengths outside the actuator's range")
    text = ", ".join(parts)
    return f"the limbs need {text} of the {report.model} (Table A1); the run proceeds anyway"
