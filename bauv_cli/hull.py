"""Hull geometry of Eqs. 1-3: the radius profile, its integrals and mass-property estimates.

Positions along the hull are ``s`` [m] aft of the nose tip (Table 1); the body frame's
``x = x_cb - s`` is forward of the centre of buoyancy. The profile itself is
:meth:`bauv_cli.config.schema.Hull.radius` (one implementation, shared with the validators).
All integrals are adaptive Gauss-Legendre quadrature section by section
(:func:`adaptive_gauss_legendre`), so the joints of the piecewise profile are break points and
never fall inside an interval.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from bauv_cli.config.schema import Hull, Vehicle

#: Relative tolerance of the hull quadratures.
QUAD_RTOL = 1e-10
#: Nodes of the Gauss-Legendre rule that each quadrature interval uses.
QUAD_NODES = 16
#: Deepest bisection of a quadrature interval (2^-40 of a section: far below any feature).
QUAD_MAX_DEPTH = 40
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(QUAD_NODES)


#: An integrand over positions s [m from the nose tip], evaluated on arrays of them.
Integrand = Callable[[np.ndarray], np.ndarray]


def _gauss_legendre(integrand: Integrand, start: float, end: float) -> float:
    half, middle = 0.5 * (end - start), 0.5 * (end + start)
    return half * float(np.dot(_WEIGHTS, integrand(middle + half * _NODES)))


def adaptive_gauss_legendre(integrand: Integrand, start: float, end: float, rtol: float = QUAD_RTOL) -> float:
    """Integral of ``integrand`` over [start, end] to the relative tolerance ``rtol``.

    A 16-point Gauss-Legendre rule on the interval is compared with the same rule on its two
    halves; where they differ by more than the interval's share of ``rtol`` times the whole
    integral, the halves are refined in turn (exact for polynomials of degree 31 on each
    piece; endpoint singularities of the slope, such as the nose tip's, take a few more
    bisections). numpy only: the hull's integrals need no scipy at start-up.
    """
    whole = _gauss_legendre(integrand, start, end)
    scale = max(abs(whole), 1e-300)
    length = end - start
    total = 0.0
    pending = [(start, end, whole, 0)]
    while pending:
        a, b, coarse, depth = pending.pop()
        middle = 0.5 * (a + b)
        left, right = _gauss_legendre(integrand, a, middle), _gauss_legendre(integrand, middle, b)
        if abs(left + right - coarse) <= rtol * scale * (b - a) / length or depth >= QUAD_MAX_DEPTH:
            total += left + right
        else:
            pending.extend(((a, middle, left, depth + 1), (middle, b, right, depth + 1)))
    return total


def integrate_sections(integrand: Integrand, breaks: list[float] | tuple[float, ...]) -> float:
    """Integrate ``integrand(s)`` over consecutive intervals of ``breaks`` [m from the nose].

    ``integrand`` takes and returns arrays (one call per 16 nodes).

    Each interval is integrated on its own, so discontinuities of the integrand (section
    joints, fin-section ends) must be among ``breaks``.
    """
    total = 0.0
    for start, end in itertools.pairwise(breaks):
        if end > start:
            total += adaptive_gauss_legendre(integrand, start, end)
    return total


def section_breaks(hull: Hull, extra: list[float] | tuple[float, ...] = ()) -> list[float]:
    """Sorted break points: the hull joints plus ``extra`` points inside [0, l] [m]."""
    # the peduncle circle of Eq. 3 reaches radius p_off at x_p = c_o, which may lie just
    # before l (0.05 mm for the paper's numbers): a kink that quadrature must not straddle
    kink = hull.tail_end + hull.c_o
    points = {*hull.joints, *(p for p in (*extra, kink) if 0.0 < p < hull.l)}
    return sorted(points)


def radius_slope(hull: Hull, s: np.ndarray | float) -> np.ndarray:
    """dr/ds of the profile [-], analytic within each section (used for the wetted area).

    Vectorised like :meth:`~bauv_cli.config.schema.Hull.radius`.
    """
    s = np.asarray(s, dtype=float)
    d2 = 0.5 * hull.d
    xi = (s + hull.a_off - hull.a) / hull.a
    base = np.maximum(1.0 - xi * xi, 1e-300)
    nose = d2 * (1.0 / hull.n) * base ** (1.0 / hull.n - 1.0) * (-2.0 * xi / hull.a)
    xt = s - hull.midbody_end
    k3, k2, k1 = hull.tail_cubic
    tail = (3.0 * k3 * xt + 2.0 * k2) * xt + k1
    xp = s - hull.tail_end
    peduncle = -xp / np.sqrt(np.maximum(hull.c_o**2 - xp * xp, 1e-12 * hull.c_o**2))
    return np.select(
        [s < hull.nose_end, s < hull.midbody_end, s < hull.tail_end], [nose, 0.0, tail], peduncle
    )


def peduncle_wetted_area(hull: Hull) -> float:
    """Surface area of the peduncle (Eq. 3) in closed form [m^2].

    With x_p = c_o sin t the arc length element is c_o dt, so the area is
    2 pi c_o (p_off t_e + c_o sin t_e), t_e = asin(e / c_o); this avoids the integrable
    1/sqrt singularity of the slope at the aft end.
    """
    t_end = float(np.arcsin(min(hull.e / hull.c_o, 1.0)))
    return float(2.0 * np.pi * hull.c_o * (hull.p_off * t_end + hull.c_o * np.sin(t_end)))


@dataclass(frozen=True)
class HullGeometry:
    """Integral properties of the hull profile.

    Attributes
    ----------
    length
        Total length l [m].
    max_radius
        Largest radius of the profile [m].
    volume
        Enclosed volume pi ∫ r^2 ds [m^3].
    projected_area
        Side (planform) projected area ∫ 2 r ds [m^2].
    wetted_area
        Surface area 2 pi ∫ r sqrt(1 + r'^2) ds, ends excluded [m^2].
    frontal_area
        pi r_max^2 [m^2].
    volume_centroid
        Centroid of the volume, in m from the nose tip.
    """

    length: float
    max_radius: float
    volume: float
    projected_area: float
    wetted_area: float
    frontal_area: float
    volume_centroid: float


def hull_geometry(hull: Hull) -> HullGeometry:
    """Compute the :class:`HullGeometry` of a hull (Eqs. 1-3 integrated section by section)."""
    breaks = section_breaks(hull)
    r = hull.radius
    volume = integrate_sections(lambda s: np.pi * r(s) ** 2, breaks)
    first_moment = integrate_sections(lambda s: np.pi * r(s) ** 2 * s, breaks)
    projected = integrate_sections(lambda s: 2.0 * r(s), breaks)
    wetted = integrate_sections(
        lambda s: 2.0 * np.pi * r(s) * np.sqrt(1.0 + radius_slope(hull, s) ** 2),
        [p for p in breaks if p <= hull.tail_end],
    ) + peduncle_wetted_area(hull)
    wetted = float(wetted)
    samples = np.linspace(0.0, hull.l, 20001)
    r_max = float(np.max(hull.radius(samples)))
    return HullGeometry(
        length=hull.l,
        max_radius=r_max,
        volume=volume,
        projected_area=projected,
        wetted_area=wetted,
        frontal_area=np.pi * r_max**2,
        volume_centroid=first_moment / volume,
    )


@dataclass(frozen=True)
class MassProperties:
    """Rigid-body mass properties in the body frame (origin at the centre of buoyancy).

    Attributes
    ----------
    mass
        m = W / g [kg].
    r_g
        Centre of gravity in the body frame (x fwd, y stbd, z down) [m].
    inertia
        Diagonal inertia (I_xx, I_yy, I_zz) about the body-frame origin [kg m^2].
    estimated
        True when the inertia was estimated from the hull, False when the file gave it.
    """

    mass: float
    r_g: tuple[float, float, float]
    inertia: tuple[float, float, float]
    estimated: bool


def estimated_inertia_about_cg(hull: Hull, mass: float) -> tuple[float, float, float]:
    """Inertia of a uniform solid of revolution of the hull profile, scaled to ``mass``.

    The moments are taken about the solid's own centroid (on the axis) [kg m^2]::

        I_xx = rho_m ∫ (pi/2) r^4 ds
        I_yy = I_zz = rho_m ∫ pi r^2 (r^2/4 + (s - s_c)^2) ds,  rho_m = mass / volume
    """
    geometry = hull_geometry(hull)
    density = mass / geometry.volume
    s_c = geometry.volume_centroid
    breaks = section_breaks(hull)
    r = hull.radius
    i_xx = density * integrate_sections(lambda s: 0.5 * np.pi * r(s) ** 4, breaks)
    i_yy = density * integrate_sections(
        lambda s: np.pi * r(s) ** 2 * (0.25 * r(s) ** 2 + (s - s_c) ** 2), breaks
    )
    return (i_xx, i_yy, i_yy)


def mass_properties(vehicle: Vehicle) -> MassProperties:
    """Mass, centre of gravity and inertia about the centre of buoyancy.

    Without ``mass.inertia`` in the file the inertia is :func:`estimated_inertia_about_cg`
    transported to the centre of buoyancy by the parallel-axis theorem with the offset
    r_g = (x_g, y_g, z_g): I_xx += m (y_g^2 + z_g^2), and so on. The paper's tensor is
    diagonal (Section 2.5.2), which holds exactly when x_g = y_g = 0 as in Table 1.
    """
    m = vehicle.mass_kg
    r_g = vehicle.to_body(vehicle.mass.cg)
    if vehicle.mass.inertia is not None:
        return MassProperties(m, tuple(float(v) for v in r_g), vehicle.mass.inertia, False)
    i_xx, i_yy, i_zz = estimated_inertia_about_cg(vehicle.hull, m)
    x_g, y_g, z_g = r_g
    inertia = (
        float(i_xx + m * (y_g**2 + z_g**2)),
        float(i_yy + m * (x_g**2 + z_g**2)),
        float(i_zz + m * (x_g**2 + y_g**2)),
    )
    return MassProperties(m, tuple(float(v) for v in r_g), inertia, True)
