"""The status codes of the compiled kernels, in one table (0: fine).

Every kernel (plant, propulsion, integrator driver) writes its status into ``status[0]`` and
what the error needs into ``info``; Python turns a non-zero code into the reference path's
:class:`~bauv_cli.config.errors.SimulationError` (``propulsion.packing.propulsion_kernel_error``,
``simulation.compiled``). The codes live in the lowest kernel layer so that every kernel
module can import them; numba reads them as compile-time constants.
"""

from __future__ import annotations

#: The run goes on.
OK = 0
#: |cos(theta)| below the Euler-angle singularity (plant; info: theta).
PITCH_SINGULARITY = 1
#: The platform left its workspace (propulsion; info: t, alpha, beta_M).
WORKSPACE = 2
#: The twist-locked limb Jacobian is singular (propulsion; info: alpha, beta_M, gamma, condition).
SINGULAR_POSE = 3
#: The moving part's 2 x 2 plant is singular (propulsion; info: determinant).
SINGULAR_SYSTEM = 4
#: A limb of (near) zero length (propulsion; info: d, alpha, beta_M, gamma).
DEGENERATE_LIMB = 5
#: The fin load is not finite (propulsion).
FIN_LOAD_NOT_FINITE = 6
#: A state is not finite (integrator; status[1]: state index, info[0]: value).
NOT_FINITE = 7
#: A state is outside its bound (integrator; status[1]: state index, info[0]: value).
OUT_OF_BOUNDS = 8
#: The vehicle left the water (integrator; info[0]: submerged fraction of the hull volume).
SURFACED = 9

#: Code -> name, for messages and the test that the codes are distinct.
KERNEL_STATUS = {
    OK: "OK",
    PITCH_SINGULARITY: "PITCH_SINGULARITY",
    WORKSPACE: "WORKSPACE",
    SINGULAR_POSE: "SINGULAR_POSE",
    SINGULAR_SYSTEM: "SINGULAR_SYSTEM",
    DEGENERATE_LIMB: "DEGENERATE_LIMB",
    FIN_LOAD_NOT_FINITE: "FIN_LOAD_NOT_FINITE",
    NOT_FINITE: "NOT_FINITE",
    OUT_OF_BOUNDS: "OUT_OF_BOUNDS",
    SURFACED: "SURFACED",
}
