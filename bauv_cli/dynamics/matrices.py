"""The matrices and force vectors of the equations of motion, Eqs. 32-49 (reference forms).

The equations of motion are written with every force on the right-hand side
(docs/model.md, "Dynamics")::

    (M_RB + M_A) nu_dot = -C_RB(nu) nu + tau_hydro(nu) + g_restoring(eta) + tau

* ``M_RB`` and ``C_RB``: rigid body about the centre of buoyancy (body origin), Eq. 33
  (Fossen 2011, Eq. 3.44 and Theorem 3.2 / Eq. 3.46, with the inertia taken about the origin).
* ``M_A``: added mass, Eq. 39, ``M_A = -[derivatives]``.
* ``tau_hydro``: Prestero's (2001) right-hand-side form of the added-mass cross terms and lift
  (Table A3, Eq. 41) and of the quadratic drag (Table A4), with the coefficients' own signs
  (negative "force on the vehicle" derivatives). This is Eqs. 40 and 47 moved to the right-hand
  side with D's sign fixed: Eq. 32 with Eq. 47 as printed (negative coefficients on the left)
  would make drag accelerate the vehicle.
* ``g_restoring``: Fossen's restoring forces (= minus Eq. 49, whose K and N rows have sign
  slips in the x/y terms).

These array functions are the readable reference used by tests and documentation; the plant
(:mod:`bauv_cli.dynamics.plant`) evaluates the same expressions in a compiled kernel
(:mod:`bauv_cli.dynamics.kernels`), which the tests hold to :mod:`bauv_cli.dynamics.reference`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np


def skew(a: Sequence[float] | np.ndarray) -> np.ndarray:
    """Cross-product matrix S(a) with S(a) b = a x b (3 x 3)."""
    a1, a2, a3 = (float(value) for value in a)
    return np.array([[0.0, -a3, a2], [a3, 0.0, -a1], [-a2, a1, 0.0]])


def rigid_body_mass_matrix(mass: float, r_g: Sequence[float], inertia: Sequence[float]) -> np.ndarray:
    """M_RB of Eq. 33 / Eq. 39 about the body origin (the CB) [kg, kg m, kg m^2] (6 x 6).

    ``[[m I, -m S(r_g)], [m S(r_g), diag(I_xx, I_yy, I_zz)]]`` (Fossen 2011, Eq. 3.44).

    Parameters
    ----------
    mass
        m [kg].
    r_g
        Centre of gravity in the body frame [m].
    inertia
        Diagonal inertia about the body origin [kg m^2].
    """
    out = np.zeros((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[:3, 3:] = -mass * skew(r_g)
    out[3:, :3] = mass * skew(r_g)
    out[3:, 3:] = np.diag(np.asarray(inertia, dtype=float))
    return out


def added_mass_matrix(coefficients: Mapping[str, float]) -> np.ndarray:
    """M_A, the added-mass part of Eq. 39 [kg, kg m, kg m^2] (6 x 6).

    ``M_A = -[[X_udot, 0, 0, 0, 0, 0], [0, Y_vdot, 0, 0, 0, Y_rdot],
    [0, 0, Z_wdot, 0, Z_qdot, 0], [0, 0, 0, K_pdot, 0, 0], [0, 0, M_wdot, 0, M_qdot, 0],
    [0, N_vdot, 0, 0, 0, N_rdot]]``; symmetric when Y_rdot = N_vdot and Z_qdot = M_wdot
    (Eq. 38's relations).
    """
    c = coefficients
    out = np.zeros((6, 6))
    out[0, 0] = -c["X_udot"]
    out[1, 1], out[1, 5] = -c["Y_vdot"], -c["Y_rdot"]
    out[2, 2], out[2, 4] = -c["Z_wdot"], -c["Z_qdot"]
    out[3, 3] = -c["K_pdot"]
    out[4, 2], out[4, 4] = -c["M_wdot"], -c["M_qdot"]
    out[5, 1], out[5, 5] = -c["N_vdot"], -c["N_rdot"]
    return out


def rigid_body_coriolis_force(
    mass: float,
    r_g: Sequence[float],
    inertia: Sequence[float],
    nu: Sequence[float] | np.ndarray,
) -> np.ndarray:
    """-C_RB(nu) nu: the velocity terms of Eq. 33 moved to the right-hand side [N, N m] (6,).

    Eq. 33 reads ``X = m[u_dot - v r + w q - x_g (q^2 + r^2) + y_g (p q - r_dot)
    + z_g (p r + q_dot)]`` and so on; the acceleration terms form M_RB, the rest is returned
    here with its sign reversed.
    """
    m = mass
    x_g, y_g, z_g = (float(value) for value in r_g)
    i_xx, i_yy, i_zz = (float(value) for value in inertia)
    u, v, w, p, q, r = (float(value) for value in nu)
    a_u = -v * r + w * q  # velocity terms of (u_dot - v r + w q)
    a_v = -w * p + u * r
    a_w = -u * q + v * p
    return -np.array(
        [
            m * (a_u - x_g * (q * q + r * r) + y_g * p * q + z_g * p * r),
            m * (a_v - y_g * (p * p + r * r) + z_g * q * r + x_g * q * p),
            m * (a_w - z_g * (p * p + q * q) + x_g * r * p + y_g * r * q),
            (i_zz - i_yy) * q * r + m * (y_g * a_w - z_g * a_v),
            (i_xx - i_zz) * p * r + m * (z_g * a_u - x_g * a_w),
            (i_yy - i_xx) * p * q + m * (x_g * a_v - y_g * a_u),
        ]
    )


def coriolis_matrix_from_mass(mass_matrix: np.ndarray, nu: Sequence[float]) -> np.ndarray:
    """Fossen's Coriolis-centripetal matrix of a symmetric 6 x 6 mass matrix (2011, Eq. 3.46).

    ``C(nu) = [[0, -S(M11 nu1 + M12 nu2)], [-S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)]]``.
    Applied to M_A it gives C_A(nu) (Fossen 2011, Eq. 6.43); ``-C_A(nu) nu`` is the
    added-mass force of the paper's Eq. 34 (Kirchhoff's equations). Used to check Table A3's
    right-hand-side terms.
    """
    m = np.asarray(mass_matrix, dtype=float)
    nu = np.asarray(nu, dtype=float)
    linear = m[:3, :3] @ nu[:3] + m[:3, 3:] @ nu[3:]
    angular = m[3:, :3] @ nu[:3] + m[3:, 3:] @ nu[3:]
    out = np.zeros((6, 6))
    out[:3, 3:] = -skew(linear)
    out[3:, :3] = -skew(linear)
    out[3:, 3:] = -skew(angular)
    return out


def hydrodynamic_force(coefficients: Mapping[str, float], nu: Sequence[float]) -> np.ndarray:
    """tau_hydro(nu): added-mass cross terms, lift and quadratic drag [N, N m] (6,).

    Prestero's right-hand-side form with Tables A3 and A4 (Eqs. 34, 41-48)::

        X = X_uu u|u| + X_vr v r + X_wq w q + X_qq q^2 + X_rr r^2
        Y = Y_vv v|v| + Y_ur u r + Y_uv u v + Y_wp w p + Y_pq p q
        Z = Z_ww w|w| + Z_uq u q + Z_uw u w + Z_vp v p + Z_rp r p
        K = K_pp p|p|
        M = M_qq q|q| + M_uq u q + M_uw u w + M_vp v p + M_rp r p
        N = N_rr r|r| + N_ur u r + N_uv u v + N_wp w p + N_pq p q
    """
    c = coefficients
    u, v, w, p, q, r = (float(value) for value in nu)
    return np.array(
        [
            c["X_uu"] * u * abs(u)
            + c["X_vr"] * v * r
            + c["X_wq"] * w * q
            + c["X_qq"] * q * q
            + c["X_rr"] * r * r,
            c["Y_vv"] * v * abs(v)
            + c["Y_ur"] * u * r
            + c["Y_uv"] * u * v
            + c["Y_wp"] * w * p
            + c["Y_pq"] * p * q,
            c["Z_ww"] * w * abs(w)
            + c["Z_uq"] * u * q
            + c["Z_uw"] * u * w
            + c["Z_vp"] * v * p
            + c["Z_rp"] * r * p,
            c["K_pp"] * p * abs(p),
            c["M_qq"] * q * abs(q)
            + c["M_uq"] * u * q
            + c["M_uw"] * u * w
            + c["M_vp"] * v * p
            + c["M_rp"] * r * p,
            c["N_rr"] * r * abs(r)
            + c["N_ur"] * u * r
            + c["N_uv"] * u * v
            + c["N_wp"] * w * p
            + c["N_pq"] * p * q,
        ]
    )


def damping_matrix(coefficients: Mapping[str, float], nu: Sequence[float]) -> np.ndarray:
    """D(nu) of Eq. 47 with the sign that makes ``D(nu) nu`` a left-hand-side term (6 x 6).

    ``D = -diag(X_uu |u|, Y_vv |v|, Z_ww |w|, K_pp |p|, M_qq |q|, N_rr |r|)``: positive
    semi-definite for the negative drag coefficients of Table A4 (Fossen's convention). Eq. 47
    prints the diagonal without the minus sign, which on the left of Eq. 32 would make drag
    accelerate the vehicle.
    """
    c = coefficients
    names = ("X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr")
    return -np.diag([c[name] * abs(float(value)) for name, value in zip(names, nu, strict=True)])


def restoring_force(
    weight: float,
    buoyancy: float,
    r_g: Sequence[float],
    r_b: Sequence[float],
    phi: float,
    theta: float,
) -> np.ndarray:
    """Restoring forces on the right-hand side, -g(eta) of Fossen (2011, Eqs. 4.5-4.6) [N, N m] (6,).

    The weight acts down at r_g, the buoyancy up at r_b (body frame). With
    e = (-sin theta, cos theta sin phi, cos theta cos phi), the earth's down direction in the
    body frame (third row of J1), the result is ``[(W - B) e, r_g x W e - r_b x B e]``.
    Equal to minus Eq. 49 except for the x/y terms of the K and N rows, where Eq. 49 has
    sign slips (they vanish for the paper's vehicle, x_g = y_g = x_b = y_b = 0).
    """
    e = np.array([-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi)])
    force = (weight - buoyancy) * e
    moment = weight * np.cross(np.asarray(r_g, float), e) - buoyancy * np.cross(np.asarray(r_b, float), e)
    return np.concatenate([force, moment])
