"""Transmission of the fin load through the 3UCU-1S mechanism (Eqs. 20-27, 30-31).

The moving platform and the fin are one rigid body (the "moving part") that rotates about the
pivot {O_M}, the restrictive limb's joint. Its Newton-Euler equations about the pivot, with the
hull taken as the reference frame ("{O_B} will be considered as the inertial coordinate
system", Section 2.3.2), give the joint moment that the three actuated limbs must supply:

    sum_i r_i x (F_i n_i) + C = I_P omega_dot + omega x I_P omega - M_fin,   r_i = B_i - O_M,

with F_i the force of actuator i along n_AB (Eq. 21; positive pushes the platform from A_i
towards B_i), I_P the assembly's inertia about the pivot and C the couple of the restrictive
joint. Two joint models:

* ``spherical``: the paper's 1S joint, C = 0, a 3 x 3 system J^T F = M. The paper's geometry
  makes J singular at every pose symmetric about the x-z plane, including the sideways rest
  pose, so this raises :class:`SimulationError` in sideways mode.
* ``cardan`` (default, twist locked): the restrictive joint also holds the twist about z_M
  (gamma is set by the swimming mode), C = tau c along c = u_x x u_y; the limbs supply the two
  other components, with the minimum-norm limb forces. Regular over the whole workspace.

Each actuator rod slides in its housing and turns with its limb; its mass is lumped at the
platform joint B_i, so the rods are point masses of the moving assembly (platform + fin +
rods) and F_i is the actuator force itself (the housing, massless, is a two-force member).
The restrictive limb carries the rest of the load: F_R = M a_com - F_fin - sum F_i n_i (the
paper folds it into the lambda_k of Eq. 31). The vehicle receives the reactions: -F_i n_i at
A_i from each actuator, -F_R at O_M and -C. Their sum and moments about the centre of
buoyancy (Eqs. 24-27, reaction signs explicit; r_A x F = r_B x F along a limb line) are the
propulsion wrench.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bauv_cli.config.schema import Vehicle
from bauv_cli.propulsion.mechanism import (
    SINGULARITY_CONDITION,
    MechanismPose,
    check_regular,
    cross,
    gram_condition,
    mechanism_geometry,
    singular_pose_error,
    solve2,
)

SPHERICAL = "spherical"
CARDAN = "cardan"
#: Models of the restrictive joint (docs/model.md, "Propulsion: transmission ...").
JOINT_MODELS = (SPHERICAL, CARDAN)


@dataclass(frozen=True)
class MovingBody:
    """Mass properties of the moving assembly: platform + fin + the actuator rods at B_i.

    Parameters
    ----------
    mass
        M = m_t + 3 m_rod [kg].
    com
        Centre of mass in {O_M} axes, from the pivot [m].
    inertia_pivot
        Inertia about the pivot in {O_M} axes (3 x 3, symmetric) [kg m^2].
    fin_mass, rod_mass
        m_t (``mechanism.moving_mass``) and m_rod (``mechanism.limb_mass``) [kg].
    """

    mass: float
    com: np.ndarray
    inertia_pivot: np.ndarray
    fin_mass: float
    rod_mass: float


def moving_body_from_parameters(
    mass: float,
    com_distance: float,
    inertia_com: tuple[float, float, float] | np.ndarray,
    rod_mass: float = 0.0,
    rod_points: np.ndarray | None = None,
) -> MovingBody:
    """Build the moving assembly (SI units).

    Parameters
    ----------
    mass, com_distance, inertia_com
        Platform + fin: m_t [kg], its centre of mass at c z_M [m], its principal inertia about
        that centre in {O_M} axes [kg m^2] (parallel-axis shift to the pivot).
    rod_mass
        m_rod of each actuator rod [kg], lumped at the joints ``rod_points``.
    rod_points
        Rows B_i in {O_M} [m] (``MechanismGeometry.joints_platform``); needed if rod_mass > 0.
    """
    inertia = np.asarray(inertia_com, dtype=float)
    values = (mass, com_distance, rod_mass, *inertia.ravel())
    if not all(math.isfinite(v) and v >= 0.0 for v in values) or inertia.shape != (3,):
        raise ValueError(
            "moving part: mass, com_distance, rod_mass and the 3 principal inertias must be "
            f"finite and >= 0 (got {mass!r}, {com_distance!r}, {rod_mass!r}, {inertia!r})"
        )
    shift = mass * com_distance**2
    total_inertia = np.diag(inertia + np.array([shift, shift, 0.0]))
    first_moment = np.array([0.0, 0.0, mass * com_distance])
    total_mass = float(mass)
    if rod_mass > 0.0:
        if rod_points is None:
            raise ValueError("moving part: rods with mass need their joint positions B_i")
        points = np.asarray(rod_points, dtype=float)
        for b in points:  # point masses: m (|b|^2 I - b b^T)
            total_inertia += rod_mass * (float(b @ b) * np.eye(3) - np.outer(b, b))
        first_moment += rod_mass * points.sum(axis=0)
        total_mass += rod_mass * len(points)
    com = first_moment / total_mass if total_mass > 0.0 else np.zeros(3)
    return MovingBody(
        mass=total_mass,
        com=com,
        inertia_pivot=total_inertia,
        fin_mass=float(mass),
        rod_mass=float(rod_mass),
    )


def moving_body(vehicle: Vehicle) -> MovingBody:
    """Moving assembly of a vehicle (``mechanism.moving_*`` and ``mechanism.limb_mass``)."""
    mech = vehicle.mechanism
    return moving_body_from_parameters(
        mech.moving_mass, mech.moving_com_distance, mech.moving_inertia, mech.limb_mass,
        mechanism_geometry(vehicle).joints_platform,
    )  # fmt: skip


def inertia_in_body(inertia: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """R I R^T: an inertia in {O_M} axes turned to body axes [kg m^2]."""
    return rotation @ inertia @ rotation.T


def required_joint_moment(
    body: MovingBody,
    pose: MechanismPose,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    fin_moment: np.ndarray,
) -> np.ndarray:
    """Moment the mechanism must apply about the pivot [N m], body axes.

    Euler's equation about the fixed point {O_M}: I_P omega_dot + omega x I_P omega - M_fin,
    I_P the moving assembly's inertia about the pivot.
    """
    inertia = inertia_in_body(body.inertia_pivot, pose.rotation)
    return inertia @ omega_dot + cross(omega, inertia @ omega) - fin_moment


def limb_forces_spherical(pose: MechanismPose, moment: np.ndarray) -> np.ndarray:
    """Actuator forces [N] from J^T F = moment (spherical joint, Eqs. 20, 26-27).

    Raises
    ------
    SimulationError
        The limb Jacobian's condition number exceeds ``SINGULARITY_CONDITION``.
    """
    check_regular(pose.jacobian, pose, "limb Jacobian of the spherical joint")
    return np.linalg.solve(pose.jacobian.T, moment)


def limb_forces_cardan(
    pose: MechanismPose, axes: np.ndarray, moment: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-norm actuator forces [N] and the joint's twist couple [N m], twist-locked joint.

    The limbs supply the components of ``moment`` along the free axes u_x, u_y (rows 0, 1 of
    ``axes``): G F = U^T moment with G = (J U)^T (2 x 3); of all such F the smallest,
    F = G^T (G G^T)^-1 U^T moment. The joint supplies the rest, C = moment - J^T F, along
    c = u_x x u_y.

    Raises
    ------
    SimulationError
        cond(J U) exceeds ``SINGULARITY_CONDITION``.
    """
    g = axes[:2] @ pose.jacobian.T  # rows u_k^T J^T
    ggt = g @ g.T
    _check_cardan(ggt, pose)
    rhs = axes[:2] @ moment
    forces = g.T @ solve2(ggt, rhs)
    couple = moment - pose.jacobian.T @ forces
    return forces, couple


def _check_cardan(ggt: np.ndarray, pose: MechanismPose) -> None:
    """Condition number of J U from the 2 x 2 Gram matrix G G^T (closed-form eigenvalues)."""
    cond = gram_condition(float(ggt[0, 0]), float(ggt[0, 1]), float(ggt[1, 1]))
    if not cond <= SINGULARITY_CONDITION:
        raise singular_pose_error(pose.angles, "twist-locked limb Jacobian J U", cond)


def com_acceleration(
    body: MovingBody, pose: MechanismPose, omega: np.ndarray, omega_dot: np.ndarray
) -> np.ndarray:
    """Acceleration of the moving assembly's centre of mass relative to the hull [m/s^2].

    a = omega_dot x r_c + omega x (omega x r_c), r_c = R com (the pivot is fixed to the hull).
    """
    r_c = pose.rotation @ body.com
    return cross(omega_dot, r_c) + cross(omega, cross(omega, r_c))


def restrictive_force(
    body: MovingBody,
    pose: MechanismPose,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    fin_force: np.ndarray,
    limb_forces: np.ndarray,
) -> np.ndarray:
    """Force of the restrictive limb on the moving assembly at {O_M} [N], body axes.

    Newton: F_R = M a_com - F_fin - sum_i F_i n_i.
    """
    return (
        body.mass * com_acceleration(body, pose, omega, omega_dot) - fin_force - limb_forces @ pose.directions
    )


def joint_couple(
    body: MovingBody,
    pose: MechanismPose,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    fin_moment: np.ndarray,
    limb_forces: np.ndarray,
) -> np.ndarray:
    """Couple of the restrictive joint on the moving assembly [N m], from Euler about the pivot.

    C = I_P omega_dot + omega x I_P omega - M_fin - J^T F: zero for a spherical joint whose
    limb forces solve the 3 x 3 system, along c for the twist-locked joint.
    """
    required = required_joint_moment(body, pose, omega, omega_dot, fin_moment)
    return required - pose.jacobian.T @ limb_forces


def vehicle_wrench(
    pose: MechanismPose,
    pivot: np.ndarray,
    limb_forces: np.ndarray,
    restrictive: np.ndarray,
    couple: np.ndarray,
) -> np.ndarray:
    """Propulsion wrench on the vehicle about the centre of buoyancy, (X, Y, Z, K, M, N).

    Eqs. 24-27 with the reactions explicit: the vehicle receives -F_i n_i from actuator i
    (its line passes through A_i and B_i, so r_A x F = r_B x F), -F_R at {O_M}, and -C.

    Parameters
    ----------
    pose
        Mechanism configuration.
    pivot
        {O_M} in the body frame [m].
    limb_forces
        F_i along n_i [N] (positive pushes the platform from A_i to B_i).
    restrictive
        F_R, the restrictive limb's force on the moving assembly [N].
    couple
        C, the restrictive joint's couple on the moving assembly [N m].

    Returns
    -------
    numpy.ndarray
        6-vector [N, N m].
    """
    limb = limb_forces[:, None] * pose.directions  # force of each actuator on the platform
    force = -limb.sum(axis=0) - restrictive
    moment = -cross(pose.joints_platform, limb).sum(axis=0) - cross(pivot, restrictive)
    return np.concatenate((force, moment - couple))


@dataclass(frozen=True)
class LimbLoads:
    """Loads in the mechanism at one instant (body axes).

    Parameters
    ----------
    limb_forces
        F_i, force of each actuator along n_AB [N] (positive pushes A -> B).
    restrictive_force
        F_R at {O_M} on the moving assembly [N].
    joint_couple
        C of the restrictive joint on the moving assembly [N m].
    wrench
        Propulsion wrench on the vehicle about the CB (X, Y, Z, K, M, N) [N, N m].
    """

    limb_forces: np.ndarray
    restrictive_force: np.ndarray
    joint_couple: np.ndarray
    wrench: np.ndarray


def inverse_dynamics(
    body: MovingBody,
    pose: MechanismPose,
    pivot: np.ndarray,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    fin_force: np.ndarray,
    fin_moment: np.ndarray,
    *,
    joint: str = CARDAN,
    axes: np.ndarray | None = None,
) -> LimbLoads:
    """Limb forces and vehicle wrench for a prescribed motion of the moving assembly.

    Parameters
    ----------
    body, pose, pivot
        Moving assembly, configuration and {O_M} (body frame) [m].
    omega, omega_dot
        Angular velocity and acceleration of the platform relative to the hull [rad/s,
        rad/s^2], body axes.
    fin_force, fin_moment
        Water load on the fin: force [N] and moment about the pivot [N m], body axes.
    joint
        ``"cardan"`` (twist locked, default) or ``"spherical"``.
    axes
        Rows u_x, u_y, c of the twist-locked joint (``twist_locked_axes``); cardan only.
    """
    moment = required_joint_moment(body, pose, omega, omega_dot, fin_moment)
    if joint == SPHERICAL:
        forces = limb_forces_spherical(pose, moment)
    elif joint == CARDAN:
        if axes is None:
            raise ValueError("inverse_dynamics: the twist-locked joint needs its axes")
        forces, _ = limb_forces_cardan(pose, axes, moment)
    else:
        raise ValueError(f"joint model {joint!r} is unknown; use one of {', '.join(JOINT_MODELS)}")
    return loads_from_limb_forces(body, pose, pivot, omega, omega_dot, fin_force, fin_moment, forces)


def loads_from_limb_forces(
    body: MovingBody,
    pose: MechanismPose,
    pivot: np.ndarray,
    omega: np.ndarray,
    omega_dot: np.ndarray,
    fin_force: np.ndarray,
    fin_moment: np.ndarray,
    limb_forces: np.ndarray,
) -> LimbLoads:
    """Complete :class:`LimbLoads` from known actuator forces F_i [N].

    The restrictive limb's force and couple follow from the moving assembly's Newton-Euler
    equations, then the vehicle wrench.
    """
    restrictive = restrictive_force(body, pose, omega, omega_dot, fin_force, limb_forces)
    couple = joint_couple(body, pose, omega, omega_dot, fin_moment, limb_forces)
    wrench = vehicle_wrench(pose, pivot, limb_forces, restrictive, couple)
    return LimbLoads(np.asarray(limb_forces, dtype=float), restrictive, couple, wrench)
