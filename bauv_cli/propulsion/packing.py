"""Pack the validated propulsion objects into the compiled kernels' constant arrays.

Once per run (the mechanism, the moving assembly, the gains and the fin). The flapping
generator packs itself, beside its definition (:func:`~bauv_cli.propulsion.flapping.pack_generator`,
re-exported here), once per change (an event). Offsets: :mod:`bauv_cli.propulsion.kernels`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.fin_load import NOT_FINITE_MESSAGE, CaudalFinLoad
from bauv_cli.propulsion.flapping import FlappingGenerator, pack_generator
from bauv_cli.propulsion.kernels import (
    DEGENERATE_LIMB,
    FIN_LOAD_NOT_FINITE,
    M_BASE,
    M_COM,
    M_ENFORCE,
    M_FEEDFORWARD,
    M_IDEAL,
    M_INERTIA,
    M_KP,
    M_KV,
    M_MASS,
    M_MAX_FORCE,
    M_MAX_SPEED,
    M_PIVOT,
    M_PLATFORM,
    M_ROT,
    MECH_SIZE,
    RESULT_SIZE,
    SINGULAR_POSE,
    SINGULAR_SYSTEM,
    WORKSPACE,
)  # fmt: skip
from bauv_cli.propulsion.mechanism import (
    degenerate_limb_error,
    singular_pose_error,
    singular_system_error,
    workspace_error,
)
from bauv_cli.propulsion.step_kernels import WORK_SIZE, propulsion_kernel
from bauv_cli.propulsion.transmission import CARDAN

#: ``simulation.actuators`` value that saturates the limbs (PropulsionModel.actuators).
ENFORCE = "enforce"

__all__ = [
    "compilable",
    "kernel_step",
    "pack_generator",
    "pack_mechanism",
    "propulsion_kernel_error",
]


def _frozen(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def compilable(model: Any) -> bool:
    """Whether the compiled kernels can run this propulsion model.

    They carry the LAEBT fin load (:class:`CaudalFinLoad`) and the twist-locked pivot; a
    hand-made fin load (tests) or the spherical joint runs on the reference path.
    """
    return isinstance(model.fin_load, CaudalFinLoad) and model.joint == CARDAN


def pack_mechanism(model: Any) -> np.ndarray:
    """Mechanism, moving assembly, gains and controller of a PropulsionModel (MECH_SIZE,)."""
    geometry, body = model.geometry, model.body
    mech = np.zeros(MECH_SIZE)
    mech[M_ROT : M_ROT + 9] = geometry.rotation_fixed.ravel()
    mech[M_PIVOT : M_PIVOT + 3] = geometry.pivot
    mech[M_PLATFORM : M_PLATFORM + 6] = geometry.joints_platform[:, :2].ravel()
    mech[M_BASE : M_BASE + 9] = geometry.joints_base.ravel()
    i = body.inertia_pivot
    mech[M_INERTIA : M_INERTIA + 6] = (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])
    mech[M_COM : M_COM + 3] = body.com
    mech[M_MASS], mech[M_KP], mech[M_KV] = body.mass, model.kp, model.kv
    mech[M_IDEAL] = 0.0 if model.n_states else 1.0
    mech[M_FEEDFORWARD] = 1.0 if model.feedforward_fin_load else 0.0
    if model.actuators == ENFORCE:
        mech[M_ENFORCE], mech[M_MAX_SPEED], mech[M_MAX_FORCE] = 1.0, model.max_speed, model.max_force
    return _frozen(mech)


def propulsion_kernel_error(status: np.ndarray, info: np.ndarray) -> SimulationError | None:
    """The error of a propulsion kernel's status, worded as the reference path words it."""
    code = int(status[0])
    if code == WORKSPACE:
        return workspace_error(float(info[0]), float(info[1]), float(info[2]))
    if code == SINGULAR_POSE:
        angles = (float(info[0]), float(info[1]), float(info[2]))
        return singular_pose_error(angles, "twist-locked limb Jacobian J U", float(info[3]))
    if code == SINGULAR_SYSTEM:
        return singular_system_error(float(info[0]))
    if code == DEGENERATE_LIMB:
        return degenerate_limb_error(float(info[0]), float(info[1]), float(info[2]), float(info[3]))
    if code == FIN_LOAD_NOT_FINITE:
        return SimulationError(NOT_FINITE_MESSAGE)
    return None


def kernel_step(
    model: Any,
    t: float,
    state: Any,
    nu: Any,
    generator: FlappingGenerator,
    nu_dot: Any = None,
) -> np.ndarray:
    """One propulsion evaluation by the compiled kernel (RESULT_SIZE,), for Python callers.

    Raises
    ------
    SimulationError
        Singular pose, platform outside its workspace, or a non-finite fin load.
    """
    res, work = np.empty(RESULT_SIZE), np.zeros(WORK_SIZE)
    status, info = np.zeros(2, np.int64), np.zeros(4)
    xp = np.zeros(4)
    if model.n_states:
        xp[:] = state
    rates = np.zeros(6) if nu_dot is None else np.asarray(nu_dot, dtype=float)
    propulsion_kernel(
        model.packed, model.fin_load.model.packed, generator.packed, float(t), xp,
        np.asarray(nu, dtype=float), rates, res, work, status, info,
    )  # fmt: skip
    if status[0] != 0:
        error = propulsion_kernel_error(status, info)
        raise error if error is not None else SimulationError(f"propulsion kernel status {status[0]}")
    return res
