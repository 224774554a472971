"""Free surface: submerged volume against quasi-Monte Carlo, buoyancy, rise and settle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.hydrostatics import fully_submerged, hull_slices, submerged_part
from bauv_cli.dynamics.matrices import restoring_force
from bauv_cli.dynamics.plant import build_plant, submerged_buoyancy, vehicle_forces
from bauv_cli.hull import hull_geometry, mass_properties
from bauv_cli.simulation import open_loop_rhs, simulate
from tests.dynamics_support import monte_carlo_submerged, rotation

POSES = [  # (z [m], phi, theta [rad])
    (0.0, 0.0, 0.0),
    (0.03, 0.3, -0.1),
    (0.01, -0.8, 0.25),
    (-0.02, 1.2, 0.05),
    (0.05, 0.0, 0.15),
    (0.0, 0.2, -0.4),
]


@pytest.mark.parametrize(("z", "phi", "theta"), POSES)
def test_submerged_volume_and_centroid_match_monte_carlo(vehicle, z, phi, theta) -> None:
    """The slice geometry (d = h / cos theta along n = (sin phi, cos phi)) vs 2^20 points."""
    slices = hull_slices(vehicle)
    hull_volume = hull_geometry(vehicle.hull).volume
    volume, centroid = monte_carlo_submerged(vehicle, z, phi, theta, psi=0.7)
    part = submerged_part(slices, z, phi, theta)
    assert abs(part.volume - volume) < 1e-3 * hull_volume
    np.testing.assert_allclose(part.centroid, centroid, atol=5e-4)


@pytest.mark.parametrize(("z", "phi", "theta"), POSES)
def test_restoring_wrench_at_the_surface_matches_monte_carlo(vehicle, z, phi, theta) -> None:
    """Plant force and moment at rest: W e at r_g plus B V_sub / V_hull up through
    CB + (c_sub - c_full), with V_sub and c_sub from the Monte Carlo integration."""
    model = build_plant(vehicle)
    psi = -0.4
    volume, centroid = monte_carlo_submerged(vehicle, z, phi, theta, psi)
    geometry = hull_geometry(vehicle.hull)
    c_full = np.array([vehicle.mass.cb[0] - geometry.volume_centroid, 0.0, 0.0])
    down = rotation(phi, theta, psi).T @ np.array([0.0, 0.0, 1.0])
    buoyancy = vehicle.mass.B * volume / geometry.volume
    r_g = np.array(mass_properties(vehicle).r_g)
    force = (vehicle.mass.W - buoyancy) * down
    moment = np.cross(r_g, vehicle.mass.W * down) + np.cross(centroid - c_full, -buoyancy * down)
    plant = np.array(vehicle_forces(model, np.array([0.0, 0.0, z, phi, theta, psi]), np.zeros(6)))
    np.testing.assert_allclose(plant[:3], force, atol=1e-3 * vehicle.mass.B)
    np.testing.assert_allclose(plant[3:], moment, atol=5e-4 * vehicle.mass.B)


def test_slice_quadrature_reproduces_the_hull_volume(vehicle) -> None:
    slices = hull_slices(vehicle)
    geometry = hull_geometry(vehicle.hull)
    assert slices.volume == pytest.approx(geometry.volume, rel=1e-5)
    assert slices.centroid_x == pytest.approx(vehicle.mass.cb[0] - geometry.volume_centroid, abs=1e-6)


def test_fully_submerged_hull_carries_b_at_the_cb_and_the_fast_path_is_continuous(vehicle) -> None:
    model = build_plant(vehicle)
    props = mass_properties(vehicle)
    nu = np.zeros(6)
    for phi, theta in ((0.0, 0.0), (0.4, -0.3), (-1.0, 0.6)):
        eta = np.array([0.0, 0.0, 3.0, phi, theta, 0.2])
        expected = restoring_force(vehicle.mass.W, vehicle.mass.B, props.r_g, (0, 0, 0), phi, theta)
        np.testing.assert_allclose(vehicle_forces(model, eta, nu), expected, atol=1e-12)
        # at the depth where the cheap bound switches to the slices, the two paths agree
        slices = model.slices
        st, ct = math.sin(theta), math.cos(theta)
        bound = max(slices.x_min * st, slices.x_max * st) + slices.radius_max * ct
        above = np.array([0.0, 0.0, bound - 1e-12, phi, theta, 0.2])
        below = np.array([0.0, 0.0, bound + 1e-12, phi, theta, 0.2])
        assert not fully_submerged(slices, above[2], st, ct)
        assert fully_submerged(slices, below[2], st, ct)
        np.testing.assert_allclose(
            vehicle_forces(model, above, nu), vehicle_forces(model, below, nu), atol=1e-8
        )


def test_a_hull_out_of_the_water_feels_only_its_weight(vehicle) -> None:
    model = build_plant(vehicle)
    eta = np.array([0.0, 0.0, -0.5, 0.0, 0.0, 0.0])
    assert submerged_buoyancy(model, eta) == 0.0
    forces = vehicle_forces(model, eta, np.zeros(6))
    np.testing.assert_allclose(forces, [0, 0, vehicle.mass.W, 0, 0, 0], atol=1e-12)


def test_surface_radiation_damping_only_dissipates(vehicle) -> None:
    with_damping = build_plant(vehicle)
    without = build_plant(vehicle, surface_radiation_damping=False)
    rng = np.random.default_rng(11)
    powers = []
    for _ in range(50):
        eta = np.array([0.0, 0.0, rng.uniform(-0.04, 0.08), *rng.uniform(-0.5, 0.5, 3)])
        nu = rng.uniform(-0.5, 0.5, 6)
        extra = np.subtract(vehicle_forces(with_damping, eta, nu), vehicle_forces(without, eta, nu))
        powers.append(float(nu @ extra))
    assert max(powers) <= 1e-12 and min(powers) < -1e-3
    deep = np.array([0.0, 0.0, 1.0, 0.1, 0.1, 0.0])
    nu = np.full(6, 0.3)
    assert vehicle_forces(with_damping, deep, nu) == vehicle_forces(without, deep, nu)


def test_released_below_the_surface_it_rises_and_floats_with_b_submerged_equal_w(vehicle) -> None:
    model = build_plant(vehicle)
    x0 = np.zeros(12)
    x0[2] = 1.0  # 1 m deep, at rest, level
    result = simulate(open_loop_rhs(model, np.zeros(6)), x0, SimulationSettings(duration=30.0))
    z = result.state("z")
    radius = model.slices.radius_max
    assert np.min(z[result.time < 5.0]) < radius  # reached the surface within 5 s
    late = result.time >= 20.0
    weight = vehicle.mass.W
    buoyancy = np.array([submerged_buoyancy(model, state[:6]) for state in result.states[late]])
    assert np.max(np.abs(buoyancy / weight - 1.0)) < 0.01
    assert np.all((z[late] > 0.0) & (z[late] < radius))  # piercing the surface: floating
    assert np.max(np.abs(result.states[late][:, 8:12])) < 0.01  # w, p, q, r settled
    # independent check of the final flotation: volume and centroid by Monte Carlo
    final = result.final_state
    hull_volume = hull_geometry(vehicle.hull).volume
    volume, centroid = monte_carlo_submerged(vehicle, final[2], final[3], final[4], final[5])
    assert vehicle.mass.B * volume / hull_volume == pytest.approx(weight, rel=0.01)
    # moment balance: the buoyancy point is (horizontally) above the CG, within 1 mm
    r_b = centroid - np.array([model.slices.centroid_x, 0.0, 0.0])
    earth = rotation(*final[3:6])
    offset = earth @ (r_b - np.array(mass_properties(vehicle).r_g))
    assert np.hypot(offset[0], offset[1]) < 1e-3


def test_vehicle_file_switches_the_radiation_damping(vehicle) -> None:
    from tests.helpers import vehicle_with

    off = vehicle_with(vehicle, hydrodynamics={"surface_radiation_damping": False})
    assert build_plant(off).radiation_coefficient == 0.0
    assert build_plant(vehicle).radiation_coefficient > 0.0
    assert build_plant(off, surface_radiation_damping=True).radiation_coefficient > 0.0


@pytest.mark.parametrize("phi_deg", [30.0, 90.0, 150.0, 179.0])
@pytest.mark.parametrize("z", [0.0, 0.02, 5.0])
def test_roll_moment_is_the_weights_alone_at_any_roll(vehicle, z, phi_deg) -> None:
    """Every hull section is a circle, so buoyancy (wet or not) acts through the axis: at rest
    with theta = 0 the roll moment is the weight's, K = -z_g W sin(phi), at any roll angle."""
    model = build_plant(vehicle)
    phi = math.radians(phi_deg)
    plant = vehicle_forces(model, np.array([0.0, 0.0, z, phi, 0.0, 0.3]), np.zeros(6))
    z_g, weight = 0.05, 39.24  # Table 1: CG 50 mm below the CB; W
    assert plant[3] == pytest.approx(-z_g * weight * math.sin(phi), rel=1e-9, abs=1e-12)
