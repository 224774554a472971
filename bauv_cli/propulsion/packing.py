"""Pack the validated propulsion objects into the compiled kernels' constant arrays.

Once per run (the mechanism, the moving assembly, the gains and the fin) and once per change
of the flapping generator (an event). Offsets: :mod:`bauv_cli.propulsion.kernels`.
"""

from __future__ import annotations

import numpy as np

from bauv_cli.propulsion.fin_load import CaudalFinLoad, FinLoadModel
from bauv_cli.propulsion.flapping import FlappingGenerator, FlappingLaw, beta_sign, mode_gamma
from bauv_cli.propulsion.kernels import (
    F_DRAG,
    F_LENGTH,
    F_M0,
    F_M1,
    F_M2,
    F_MV,
    F_PIVOT,
    F_ROOT,
    FIN_SIZE,
    LAW,
    M_BASE,
    M_COM,
    M_FEEDFORWARD,
    M_IDEAL,
    M_INERTIA,
    M_KP,
    M_KV,
    M_MASS,
    M_PIVOT,
    M_PLATFORM,
    M_ROT,
    MECH_SIZE,
    SEGMENT_COLUMNS,
    TRANSITION,
)  # fmt: skip
from bauv_cli.propulsion.transmission import CARDAN


def _frozen(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def pack_fin(model: FinLoadModel) -> np.ndarray:
    """The fin-load constants (F1, F3, F8) as the kernels read them (FIN_SIZE,)."""
    fin = np.zeros(FIN_SIZE)
    fin[F_MV], fin[F_LENGTH], fin[F_ROOT] = model.virtual_mass, model.length, model.root
    fin[F_DRAG], fin[F_M0], fin[F_M1], fin[F_M2] = model.drag_per_length, model.m0, model.m1, model.m2
    fin[F_PIVOT : F_PIVOT + 3] = model.pivot
    return _frozen(fin)


def compilable(model: object) -> bool:
    """Whether the compiled kernels can run this propulsion model.

    They carry the LAEBT fin load (:class:`CaudalFinLoad`) and the twist-locked pivot; a
    hand-made fin load (tests) or the spherical joint runs on the reference path.
    """
    return isinstance(model.fin_load, CaudalFinLoad) and model.joint == CARDAN


def pack_mechanism(model: object) -> np.ndarray:
    """Mechanism, moving assembly, gains and controller of a PropulsionModel (MECH_SIZE,)."""
    geometry, body = model.geometry, model.body
    mech = np.zeros(MECH_SIZE)
    mech[M_ROT : M_ROT + 9] = geometry.rotation_fixed.ravel()
    mech[M_PIVOT : M_PIVOT + 3] = geometry.pivot
    mech[M_PLATFORM : M_PLATFORM + 6] = geometry.joints_platform[:, :2].ravel()
    mech[M_BASE : M_BASE + 9] = geometry.joints_base.ravel()
    mech[M_INERTIA : M_INERTIA + 6] = body.inertia_xyz
    mech[M_COM : M_COM + 3] = body.com
    mech[M_MASS], mech[M_KP], mech[M_KV] = body.mass, model.kp, model.kv
    mech[M_IDEAL] = 0.0 if model.n_states else 1.0
    mech[M_FEEDFORWARD] = 1.0 if model.feedforward_fin_load else 0.0
    return _frozen(mech)


def pack_generator(generator: FlappingGenerator) -> np.ndarray:
    """The generator's segments, one row each in :data:`SEGMENT_COLUMNS` order."""
    table = np.zeros((len(generator.segments), len(SEGMENT_COLUMNS)))
    for row, segment in zip(table, generator.segments, strict=True):
        row[1] = segment.t0
        if isinstance(segment, FlappingLaw):
            p = segment.params
            row[0], row[2], row[3], row[4], row[5] = LAW, p.amplitude, p.omega, p.phase, p.bias
            row[6], row[7] = mode_gamma(segment.mode), beta_sign(segment.mode)
        else:
            row[0], row[6], row[8] = TRANSITION, mode_gamma(segment.mode_from), mode_gamma(segment.mode_to)
            row[7], row[9] = beta_sign(segment.mode_to), segment.duration
    return _frozen(table)
