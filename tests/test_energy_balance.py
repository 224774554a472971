"""The energy balance of the whole system (issue 20, item 2), with no mechanism-loss term.

A 10 s cruise of the paper's vehicle from rest (sideways, full range, 2 Hz), sampled at every
RK4 step (250 Hz), the integrals by the trapezoid rule over those samples:

* hull: integral tau . nu dt = change of (1/2) nu^T (M_RB + M_A) nu - integral nu . (tau_hydro
  + g(eta) + tau_radiation) dt (C_RB does no work). Closes to 1.2e-4 of the hull's work.
* mechanism, as the model writes it (the moving part turns about the pivot in hull axes):
  integral sum_i F_i d_dot_i dt = change of (1/2) omega^T I_P omega - integral M_fin . omega dt
  (the joint's constraint couple does no work on the free axes). Closes to 2e-5.
* whole system, in the earth frame: limb work = change of the vehicle's and the moving part's
  kinetic energy + the work against the hull's hydrodynamic, hydrostatic and radiation forces
  + the work the fin does on the water, -integral (F_fin . v_P + M_fin . (omega_b + omega)) dt.
  It does NOT close to round-off: the residual is 1.4 % of the limb work, and it is exactly
  the difference between the power the propulsion wrench puts into the hull, tau . nu, and
  the fin load's power in the hull's own motion, F_fin . v_P + M_fin . omega_b: the mechanism's
  dynamics leave out the hull's motion (the moving part's inertia in the moving hull frame and
  the fin's added mass from the vehicle's acceleration, docs/model.md "Energy and power").
* the fin: its work on the water = the change of E = (1/2) integral m_v w^2 dsigma + the wake's
  integral (1/2) m_v w_TE^2 (-u) dt + the plate drag's integral k integral |w|^3 dsigma dt, to
  1e-4, for the fin load evaluated with the vehicle's acceleration; the run's load leaves that
  term out and does 6 % more work on the water.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.loading import load_vehicle
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.matrices import hydrodynamic_force
from bauv_cli.dynamics.reference import reference_radiation_force, reference_restoring_force
from bauv_cli.metrics.energy import hull_power, limb_power
from bauv_cli.propulsion.controller import reference_step
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case
from bauv_cli.propulsion.mechanism import mechanism_pose, platform_angular_velocity
from bauv_cli.propulsion.transmission import inertia_in_body
from bauv_cli.simulation.swim import build_swim_model, run_swim, swim_rhs

#: Stated tolerances, as fractions of the limb work (hull: of the hull's work).
HULL_TOLERANCE = 1e-3
MECHANISM_TOLERANCE = 1e-3
#: The whole system's residual is the mechanism's frame term (module docstring), 1.4 %.
WHOLE_SYSTEM_TOLERANCE = 0.02
#: The fin's power split (Lighthill's energy balance, docs/model.md F-checks), of the fin's work.
FIN_SPLIT_TOLERANCE = 1e-3
#: Points of the span quadrature of the plate's energy and drag dissipation.
SPAN_POINTS = 401


def _integral(t: np.ndarray, y: np.ndarray) -> float:
    return float(np.trapezoid(y, t))


@pytest.fixture(scope="module")
def balance():
    model = build_swim_model(load_vehicle(None))
    law = flapping_case("sideways", "full", 2.0)
    settings = SimulationSettings(duration=10.0, output_rate=250.0)
    run = run_swim(
        model, [1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2], np.zeros(6), [(0.0, law)], settings, energy=True
    )
    t, x = run.time, run.states
    eta, nu = x[:, :6], x[:, 6:12]
    plant, propulsion = model.plant, model.propulsion
    coefficients, mass = plant.plane_coefficients(0.0), plant.plane_mass_matrix(0.0)
    generator = FlappingGenerator.start(law, 0.0)
    geometry, pivot = propulsion.geometry, np.asarray(propulsion.geometry.pivot)
    fin = propulsion.fin_load.model
    span = np.linspace(fin.root, fin.length, SPAN_POINTS)
    rates = swim_rhs(model)
    rows = []
    for k in range(len(t)):
        alpha, beta_m, alpha_dot, beta_m_dot = x[k, 12:16]
        omega = platform_angular_velocity(
            geometry, np.array([alpha, beta_m, 0.0]), np.array([alpha_dot, beta_m_dot, 0.0])
        )  # sideways: gamma = 0, constant
        pose = mechanism_pose(geometry, alpha, beta_m, 0.0)
        inertia = inertia_in_body(propulsion.body.inertia_pivot, pose.rotation)
        step = reference_step(propulsion, float(t[k]), x[k, 12:16], nu[k], generator)
        force, moment = step["fin_force"], step["fin_moment"]
        v, w = nu[k, :3], nu[k, 3:]
        e, n = pose.rotation[:, 2], pose.rotation[:, 0]  # the fin load's axes (fin axis, plate normal)
        pivot_velocity, spin = nu[k, :3] + np.cross(nu[k, 3:], pivot), nu[k, 3:] + omega
        normal = pivot_velocity @ n + span * (spin @ np.cross(e, n))  # w(sigma), F2
        axial = pivot_velocity @ e
        nu_dot = rates(float(t[k]), x[k, :16], generator)[6:12]
        full = reference_step(propulsion, float(t[k]), x[k, 12:16], nu[k], generator, nu_dot)
        split = (
            0.5 * fin.virtual_mass * np.trapezoid(normal**2, span),  # E
            0.5 * fin.virtual_mass * normal[-1] ** 2 * (-axial),  # the wake's
            fin.drag_per_length * np.trapezoid(np.abs(normal) ** 3, span),  # the plate drag's
            full["fin_force"] @ pivot_velocity + full["fin_moment"] @ spin,  # with the hull's acceleration
        )
        rows.append((
            0.5 * nu[k] @ mass @ nu[k], 0.5 * omega @ inertia @ omega,
            nu[k] @ hydrodynamic_force(coefficients, nu[k]), nu[k] @ reference_restoring_force(plant, eta[k]),
            nu[k] @ reference_radiation_force(plant, eta[k], nu[k]), moment @ omega,
            force @ (v + np.cross(w, pivot)) + moment @ (w + omega),
            force @ (v + np.cross(w, pivot)) + moment @ w, *split,
        ))  # fmt: skip
    c = np.array(rows)
    integral = lambda y: _integral(t, y)  # noqa: E731
    return {
        "mass": mass, "limb": integral(limb_power(run)), "limb_state": float(run.state("limb_work_net")[-1]),
        "hull_in": integral(hull_power(run)), "ke_hull": c[-1, 0] - c[0, 0], "ke_moving": c[-1, 1] - c[0, 1],
        "hydro": integral(c[:, 2]), "static": integral(c[:, 3]), "radiation": integral(c[:, 4]),
        "fin_relative": integral(c[:, 5]), "fin_on_fin": integral(c[:, 6]),
        "fin_in_hull_motion": integral(c[:, 7]), "fin_energy": c[-1, 8] - c[0, 8],
        "wake": integral(c[:, 9]), "plate_drag": integral(c[:, 10]), "fin_on_fin_full": integral(c[:, 11]),
    }  # fmt: skip


def test_the_mass_matrix_is_symmetric(balance):
    """(1/2) nu^T M nu is the kinetic energy of M nu_dot only for a symmetric M."""
    np.testing.assert_array_equal(balance["mass"], balance["mass"].T)


def test_the_sampled_limb_work_is_the_integrated_one(balance):
    assert balance["limb"] == pytest.approx(balance["limb_state"], rel=1e-3)
    assert balance["limb"] > 5.0  # joules of work, far above the tolerances


def test_the_hull_balance_closes(balance):
    b = balance
    external = b["hydro"] + b["static"] + b["radiation"]
    residual = b["hull_in"] - (b["ke_hull"] - external)
    assert b["hull_in"] > 1.0 and b["hydro"] < 0.0 and b["radiation"] < 0.0  # drag and radiation take
    assert abs(residual) < HULL_TOLERANCE * b["hull_in"], residual


def test_the_mechanism_balance_closes_with_no_loss_term(balance):
    b = balance
    residual = b["limb"] - (b["ke_moving"] - b["fin_relative"])
    assert abs(residual) < MECHANISM_TOLERANCE * b["limb"], residual


def test_the_whole_system_balance_and_its_residual(balance):
    b = balance
    hull_external = b["hydro"] + b["static"] + b["radiation"]
    fin_on_water = -b["fin_on_fin"]
    residual = b["limb"] - (b["ke_hull"] + b["ke_moving"] - hull_external + fin_on_water)
    assert fin_on_water > 0.5 * b["limb"]  # the fin's water takes most of the limb work
    assert abs(residual) < WHOLE_SYSTEM_TOLERANCE * b["limb"], residual
    # the residual is the frame term: tau . nu against the fin load's power in the hull's motion
    frame_term = b["fin_in_hull_motion"] - b["hull_in"]
    assert residual == pytest.approx(frame_term, abs=MECHANISM_TOLERANCE * b["limb"])
    assert abs(residual) > 1e-3 * b["limb"]  # it is there: reported, not hidden


def test_the_fins_work_splits_into_wake_and_plate_drag(balance):
    """Lighthill's balance: the fin's work on the water = change of E + the wake's + the drag's.

    It holds for the fin load with the vehicle's acceleration in it (F6's a_O); the run's own
    load leaves that added-mass term out (docs/model.md), and its work differs by 6 %.
    """
    b = balance
    on_water = -b["fin_on_fin_full"]
    split = b["fin_energy"] + b["wake"] + b["plate_drag"]
    assert b["wake"] > 0.0 and b["plate_drag"] > 0.0
    assert abs(on_water - split) < FIN_SPLIT_TOLERANCE * on_water, (on_water, split)
    assert b["plate_drag"] > b["wake"]  # the plate drag takes the larger share at 2 Hz
    left_out = -b["fin_on_fin"] - on_water  # what the vehicle-acceleration term would change
    assert 0.03 * on_water < left_out < 0.1 * on_water
