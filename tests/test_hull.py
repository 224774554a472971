"""Hull profile (Eqs. 1-3) against closed forms and the paper-notes' checked values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.hull import hull_geometry, mass_properties


def _analytic_volume(h) -> float:
    """Section-by-section closed forms, independent of the quadrature code."""
    r0 = h.d / 2
    xi0 = (h.a_off - h.a) / h.a  # Eq. 1 with n = 2: r^2 = r0^2 (1 - xi^2)
    nose = math.pi * r0**2 * (-h.a * (xi0 - xi0**3 / 3))
    mid = math.pi * r0**2 * h.b
    k3, k2, k1 = h.tail_cubic
    poly = np.polynomial.Polynomial([r0, k1, k2, k3])
    tail_int = (poly**2).integ()
    tail = math.pi * (tail_int(h.c) - tail_int(0.0))
    # the peduncle runs from ac to l (0.05 mm longer than e for the paper's numbers); beyond
    # x_p = c_o the clipped square root leaves a cylinder of radius p_off
    c_o, p = h.c_o, h.p_off
    e = min(h.l - h.tail_end, c_o)
    beyond = math.pi * p**2 * max(h.l - h.tail_end - c_o, 0.0)
    root_int = 0.5 * (e * math.sqrt(max(c_o**2 - e**2, 0)) + c_o**2 * math.asin(min(e / c_o, 1)))
    peduncle = math.pi * (p**2 * e + 2 * p * root_int + c_o**2 * e - e**3 / 3)
    return nose + mid + tail + peduncle + beyond


def test_volume_matches_closed_forms(vehicle):
    # 1e-8: the peduncle integrand has a square-root endpoint singularity at x_p = c_o, where
    # adaptive quadrature converges to ~1e-9 relative
    assert hull_geometry(vehicle.hull).volume == pytest.approx(_analytic_volume(vehicle.hull), rel=1e-8)
    # paper-notes: about 5.80e-3 m^3, 58.6 N of buoyancy in seawater
    assert hull_geometry(vehicle.hull).volume == pytest.approx(5.80e-3, rel=2e-3)


def test_profile_checked_values(vehicle):
    h = vehicle.hull
    assert float(h.radius(0.0)) == pytest.approx(0.0155, abs=1e-4)  # nose flat (camera)
    assert float(h.radius(h.l)) == pytest.approx(h.p_off, abs=1e-12)  # peduncle end
    xt = np.linspace(0, h.c, 20001)
    r_tail = h.radius(h.midbody_end + xt)
    i_max = int(np.argmax(r_tail))
    assert xt[i_max] == pytest.approx(0.039, abs=2e-3)
    assert r_tail[i_max] == pytest.approx(0.0617, abs=2e-4)
    interior = xt > 0.1
    i_min = int(np.argmin(np.where(interior, r_tail, np.inf)))
    assert xt[i_min] == pytest.approx(0.1945, abs=2e-3)
    assert r_tail[i_min] == pytest.approx(0.0410, abs=2e-4)


def test_profile_is_finite_and_continuous(vehicle):
    h = vehicle.hull
    s = np.linspace(-0.01, h.l + 0.01, 100001)
    r = h.radius(s)
    assert np.all(np.isfinite(r)) and np.all(r >= 0.0)
    for joint in h.joints[1:-1]:
        left, right = h.radius(np.array([joint - 1e-9, joint + 1e-9]))
        assert abs(left - right) < 1e-3
    assert np.all(r[(s < 0) | (s > h.l + 1e-9)] == 0.0)


def test_radius_robust_to_rounding_at_the_ends(vehicle):
    h = vehicle.hull
    # an aft end a hair beyond c_o would be a negative square root without clipping
    r = h.radius(np.array([h.l, h.l - 1e-15, h.tail_end + h.c_o * (1 + 1e-14)]))
    assert np.all(np.isfinite(r))


def test_projected_area_of_the_cylinder_part(vehicle):
    geometry = hull_geometry(vehicle.hull)
    assert geometry.projected_area > vehicle.hull.d * vehicle.hull.b
    assert geometry.projected_area < 2 * geometry.max_radius * vehicle.hull.l


def test_estimated_inertia_is_physical(vehicle):
    props = mass_properties(vehicle)
    i_xx, i_yy, i_zz = props.inertia
    assert props.mass == pytest.approx(4.0)
    assert props.r_g == pytest.approx((0.0, 0.0, 0.05))
    # parallel axis: I_xx about the CB exceeds m z_g^2, so M_RB is positive definite
    assert i_xx > props.mass * 0.05**2
    assert i_yy - i_zz == pytest.approx(props.mass * 0.05**2, rel=1e-9)
    # a slender body: I_yy of the order of m l^2 / 12 (solid cylinder of the same length)
    assert 0.5 < i_yy / (props.mass * vehicle.hull.l**2 / 12) < 1.5


def test_wetted_area_against_a_fine_polyline(vehicle):
    """Surface of revolution of a 200001-point polyline of the profile (independent method)."""
    h = vehicle.hull
    s = np.linspace(0.0, h.l, 200001)
    r = h.radius(s)
    # conical frustum areas pi (r1 + r2) * slant, ends excluded; the segments that straddle a
    # section joint are left out: the profile may step there by up to 1 mm (0.08 mm at the
    # tail-peduncle joint of the paper's hull), a ring the integral of the profile ignores
    frustums = np.pi * (r[1:] + r[:-1]) * np.hypot(np.diff(s), np.diff(r))
    straddle = np.zeros(frustums.shape, dtype=bool)
    for joint in h.joints[1:-1]:
        straddle |= (s[:-1] < joint) & (s[1:] > joint)
    area = float(np.sum(frustums[~straddle]))
    assert hull_geometry(h).wetted_area == pytest.approx(area, rel=1e-5)
