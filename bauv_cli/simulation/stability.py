"""Linearised sway-yaw (directional) stability of the cruising vehicle, with and without the fin.

For straight cruise at speed U the linear sway-yaw equations (Fossen 2011, Section 7.1, the
"linear ship steering equations"; Abkowitz's stability criterion) are

    (m - Y_vdot) v_dot + (m x_g - Y_rdot) r_dot = Y_v v + (Y_r - m U) r
    (m x_g - N_vdot) v_dot + (I_z - N_rdot) r_dot = N_v v + (N_r - m x_g U) r

and with a positive-definite mass matrix the straight course is stable exactly when

    C = Y_v (N_r - m x_g U) - N_v (Y_r - m U) > 0.

The hull's derivatives are those of Table A3 at u = U (the Munk terms of Eq. 41 included):
Y_v = Y_uv U, Y_r = Y_ur U, N_v = N_uv U, N_r = N_ur U; the crossflow drag of Eq. 48 is
quadratic and adds nothing at v = r = 0. The fin's are the central differences of its
cycle-mean wrench (full-range 2 Hz flapping, exact tracking) in v and r at u = U.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.plant import PlantModel, build_plant
from bauv_cli.propulsion.controller import IDEAL, PropulsionModel, build_propulsion_model, propulsion_step
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case

#: Samples per flapping period of the cycle mean, and the velocity step of the differences.
SAMPLES_PER_PERIOD = 200
STEP = 1e-3


@dataclass(frozen=True)
class SwayYawStability:
    """Linear sway-yaw derivatives at speed U and the stability criterion C (SI).

    ``Y_v`` [kg/s], ``Y_r`` [kg m/s], ``N_v`` [kg m/s], ``N_r`` [kg m^2/s]; ``C_hull`` and
    ``C`` [kg^2 m^2/s^2] without and with the fin; C > 0 is directionally stable.
    """

    speed: float
    hull: tuple[float, float, float, float]
    fin: tuple[float, float, float, float]
    C_hull: float
    C: float

    def as_dict(self) -> dict[str, object]:
        """Plain mapping for result files."""
        return asdict(self)


def _mean_fin_wrench(
    model: PropulsionModel, speed: float, v: float, r: float, frequency: float
) -> np.ndarray:
    params = flapping_case("sideways", "full", frequency)
    generator = FlappingGenerator.start(params)
    nu = np.array([speed, v, 0.0, 0.0, 0.0, r])
    times = np.arange(SAMPLES_PER_PERIOD) / (SAMPLES_PER_PERIOD * params.frequency)
    return np.mean([propulsion_step(model, t, np.zeros(0), nu, generator).wrench for t in times], 0)


def criterion(mass: float, x_g: float, speed: float, derivatives: tuple[float, float, float, float]) -> float:
    """C = Y_v (N_r - m x_g U) - N_v (Y_r - m U) of derivatives (Y_v, Y_r, N_v, N_r)."""
    y_v, y_r, n_v, n_r = derivatives
    return y_v * (n_r - mass * x_g * speed) - n_v * (y_r - mass * speed)


def sway_yaw_stability(
    vehicle: Vehicle, speed: float, *, plant: PlantModel | None = None, frequency: float = 2.0
) -> SwayYawStability:
    """The criterion C of the hull alone and of hull plus fin at cruise ``speed`` [m/s].

    ``plant``: the vehicle's :func:`~bauv_cli.dynamics.plant.build_plant` if the caller has it
    already (it does not depend on the caudal fin, so one plant serves every speed and fin).
    ``frequency``: of the full-range flapping the fin's derivatives are taken under [Hz].
    """
    if plant is None:
        plant = build_plant(vehicle)
    c = plant.coefficients
    hull = (c["Y_uv"] * speed, c["Y_ur"] * speed, c["N_uv"] * speed, c["N_ur"] * speed)
    propulsion = build_propulsion_model(vehicle, CaudalFinLoad(fin_load_model(vehicle)), controller=IDEAL)
    dv = _mean_fin_wrench(propulsion, speed, STEP, 0.0, frequency) - _mean_fin_wrench(
        propulsion, speed, -STEP, 0.0, frequency
    )
    dr = _mean_fin_wrench(propulsion, speed, 0.0, STEP, frequency) - _mean_fin_wrench(
        propulsion, speed, 0.0, -STEP, frequency
    )
    fin = (dv[1] / (2 * STEP), dr[1] / (2 * STEP), dv[5] / (2 * STEP), dr[5] / (2 * STEP))
    total = tuple(h + f for h, f in zip(hull, fin, strict=True))
    m, x_g = plant.mass, plant.r_g[0]
    return SwayYawStability(
        speed=speed, hull=hull, fin=tuple(float(f) for f in fin),
        C_hull=criterion(m, x_g, speed, hull), C=criterion(m, x_g, speed, total),
    )  # fmt: skip
