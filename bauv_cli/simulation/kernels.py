"""Compiled swimming right-hand side and RK4 driver (numba, no I/O).

``swim_rhs_kernel`` is dx/dt of the free-swimming vehicle: one propulsion step
(:mod:`bauv_cli.propulsion.step_kernels`) and one plant evaluation
(:mod:`bauv_cli.dynamics.kernels`), plus the optional path length ds/dt = |d(x, y, z)/dt|
(Eq. 54). ``advance_kernel`` takes up to ``n_chunk`` classical RK4 steps, exactly as
:func:`bauv_cli.simulation.integrator.rk4_step` does, checks every new state (finite and
inside its bounds, the hull not out of the water), writes the output samples that fall strictly
inside the chunk and stops early after a step on which a watched waypoint distance crosses its
radius or starts to grow (the closest approach). Events,
decisions, errors and I/O stay in Python between chunks (:mod:`bauv_cli.simulation.compiled`).
``captive_advance_kernel`` and ``captive_outputs_kernel`` run the propulsion alone at a held
vehicle velocity (the captive or towed sweep, the stability criterion's cycle means), the same
RK4 steps and samples as :func:`~bauv_cli.simulation.integrator.simulate` over its rates.

The RK4 step calls the right-hand side from one site, and numba inlines it there
(``inline="always"``), with the plant's rates (``vehicle_rates_inlined``, the same function):
a call passes every array as seven machine words, and the four calls a step made cost as much
as their arithmetic (``perf annotate``: the step's time was its argument pushes).
"""

from __future__ import annotations

import math

import numpy as np

# status codes: one table for every kernel
from bauv_cli.config.nomenclature import SWIM_OUTPUT_NAMES as SWIM_OUTPUT_NAMES  # the names alone
from bauv_cli.dynamics.borrow import borrowed
from bauv_cli.dynamics.jit import njit  # numba's, deferred (or the ahead-of-time core)
from bauv_cli.dynamics.kernel_status import NOT_FINITE as NOT_FINITE
from bauv_cli.dynamics.kernel_status import OUT_OF_BOUNDS as OUT_OF_BOUNDS
from bauv_cli.dynamics.kernel_status import SURFACED as SURFACED
from bauv_cli.dynamics.kernels import (
    KERNEL_OPTIONS,
    P_BPV,
    P_BUOYANCY,
    P_RMAX,
    P_XMAX,
    P_XMIN,
    slice_sums_kernel,
    vehicle_rates_inlined,
)
from bauv_cli.propulsion.kernels import (
    M_PIVOT,
    R_BETA,
    R_BETA_D,
    R_FIN_AXIS,
    R_FORCES,
    R_GAMMA,
    R_LENGTHS,
    R_LENGTHS_D,
    R_RATES,
    R_SPEEDS,
    R_WRENCH,
    RESULT_SIZE,
)  # fmt: skip
from bauv_cli.propulsion.step_kernels import WORK_SIZE, propulsion_kernel

#: Watch kinds (a watch row: kind, x_d, y_d, z_d, radius, g before the chunk).
WATCH_OFF, WATCH_WITHIN, WATCH_CLOSEST = 0, 1, 2
N_OUTPUTS = len(SWIM_OUTPUT_NAMES)
#: |g| below which a watched crossing is left to Python's own evaluation [m].
WATCH_MARGIN = 1e-9


@njit(**KERNEL_OPTIONS, inline="always")
def swim_rhs_kernel(
    plant, slices, mech, fin, gen, current, n_p, path, energy, t, x, out, scratch, status, info
):
    """dx/dt of the swimming vehicle into ``out`` (Eqs. 7-9, 50 with the propulsion wrench).

    ``current``: the water's motion (the state's nu is relative to the water, as the fin load
    needs it); ``n_p``: propulsion states after the vehicle's 12 (4 pd, 0 ideal); ``path``: a
    path-length state follows them; ``energy``: then the positive and the net limb work,
    d/dt = sum_i max(F_i d_dot_i, 0) and sum_i F_i d_dot_i (the limbs' forces and speeds of
    this evaluation). ``scratch``: the propulsion's result and work buffers and
    six zeros (the fin load's vehicle acceleration, left out). The plant's lateral added mass
    and its cross terms follow the step's platform angle gamma (``res[R_GAMMA]``): exactly
    Table A2-A4's when sin(gamma) = 0 (docs/model.md, "Dorsoventral physics").
    """
    res, work, still = scratch
    propulsion_kernel(mech, fin, gen, t, x[12 : 12 + n_p], x[6:12], still, res, work, status, info)
    if status[0] != 0:
        return
    sin_gamma = math.sin(res[R_GAMMA])  # the flapping plane turns the lateral terms
    plane = sin_gamma * sin_gamma
    vehicle_rates_inlined(plant, slices, x, res[R_WRENCH : R_WRENCH + 6], current, plane, out, status, info)
    for i in range(n_p):
        out[12 + i] = res[i]
    if path:
        out[12 + n_p] = math.sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2])
    if energy:
        k = 12 + n_p + (1 if path else 0)
        positive, net = limb_powers(res)
        out[k], out[k + 1] = positive, net


@njit(**KERNEL_OPTIONS)
def limb_powers(res):
    """(sum_i max(F_i d_dot_i, 0), sum_i F_i d_dot_i) of a propulsion result [W]."""
    positive, net = 0.0, 0.0
    for i in range(3):
        power = res[R_FORCES + i] * res[R_SPEEDS + i]
        net += power
        if power > 0.0:
            positive += power
    return positive, net


@njit(**KERNEL_OPTIONS)
def _limb_row(res, row):
    """The first 20 sampled outputs (beta, its rate, the wrench, the limbs) of a propulsion result."""
    row[0], row[1] = res[R_BETA], res[R_BETA_D]
    for i in range(6):
        row[2 + i] = res[R_WRENCH + i]
    for i in range(3):
        row[8 + i] = res[R_LENGTHS + i]
        row[11 + i] = res[R_SPEEDS + i]
        row[14 + i] = res[R_FORCES + i]
        row[17 + i] = res[R_LENGTHS_D + i]


@njit(**KERNEL_OPTIONS)
def swim_outputs_kernel(mech, fin, gen, n_p, t, x, row, scratch, status, info):
    """The 22 sampled outputs at (t, x) into ``row`` (SWIM_OUTPUT_NAMES order)."""
    res, work, still = scratch
    propulsion_kernel(mech, fin, gen, t, x[12 : 12 + n_p], x[6:12], still, res, work, status, info)
    if status[0] != 0:
        return
    _limb_row(res, row)
    # axial flow at the fin: -(v_r + omega_b x r_P) . e (controller.fin_axial_flow)
    px, py, pz = mech[M_PIVOT], mech[M_PIVOT + 1], mech[M_PIVOT + 2]
    vx, vy, vz, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    ex, ey, ez = res[R_FIN_AXIS], res[R_FIN_AXIS + 1], res[R_FIN_AXIS + 2]
    row[20] = -((vx + q * pz - r * py) * ex + (vy + r * px - p * pz) * ey + (vz + p * py - q * px) * ez)
    row[21] = res[R_GAMMA]


@njit(**KERNEL_OPTIONS)
def _check_state(x, bounds, status, info):
    """NOT_FINITE or OUT_OF_BOUNDS for the first state that is either (integrator order)."""
    for i in range(x.shape[0]):
        value = x[i]
        if not math.isfinite(value):
            status[0], status[1] = NOT_FINITE, i
            info[0] = value
            return
        if abs(value) > bounds[i]:
            status[0], status[1] = OUT_OF_BOUNDS, i
            info[0] = value
            return


@njit(**KERNEL_OPTIONS)
def rk4_step_kernel(
    plant, slices, mech, fin, gen, current, n_p, path, energy, t, h, x, x_prev, stages, scratch, status, info
):
    """One classical RK4 step of size ``h`` from (t, x), in place (x_prev: the state before).

    The same stages and combination as :func:`~bauv_cli.simulation.integrator.rk4_step`;
    ``stages`` (5, n) holds k1..k4 and the stage state, ``scratch`` the buffers of
    :func:`swim_rhs_kernel`.
    """
    k1, k2, k3, k4, stage = stages[0], stages[1], stages[2], stages[3], stages[4]
    n = x.shape[0]
    half = 0.5 * h
    for j in range(4):  # k1 at (t, x); k2, k3 at t + h/2; k4 at t + h: one call site (inlined)
        if j == 0:
            stage_time = t
            for i in range(n):
                stage[i] = x[i]
        else:
            factor = half if j < 3 else h
            stage_time = t + factor
            previous = stages[j - 1]
            for i in range(n):
                stage[i] = x[i] + factor * previous[i]
        swim_rhs_kernel(
            plant, slices, mech, fin, gen, current, n_p, path, energy, stage_time, stage, stages[j],
            scratch, status, info,
        )  # fmt: skip
        if status[0] != 0:
            return
    scale = h / 6.0
    for i in range(n):
        x_prev[i] = x[i]
        x[i] = x[i] + scale * (k1[i] + k4[i] + 2.0 * (k2[i] + k3[i]))


@njit(**KERNEL_OPTIONS)
def _watch_crossed(watch, x):
    """Update each watched g and say whether one may have fired on this step.

    A row of ``watch``: kind, x_d, y_d, z_d, radius, g before. WATCH_WITHIN: g = E_d - r
    falling through zero; WATCH_CLOSEST: g = E_d growing (both within WATCH_MARGIN, so that
    the caller's own evaluation decides).
    """
    crossed = False
    for k in range(watch.shape[0]):
        kind = watch[k, 0]
        if kind == WATCH_OFF:
            continue
        dx, dy, dz = watch[k, 1] - x[0], watch[k, 2] - x[1], watch[k, 3] - x[2]
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        if kind == WATCH_WITHIN:
            g = distance - watch[k, 4]
            crossed = crossed or (watch[k, 5] > -WATCH_MARGIN and g <= WATCH_MARGIN)
        else:
            g = distance
            crossed = crossed or g > watch[k, 5] - WATCH_MARGIN
        watch[k, 5] = g
    return crossed


@njit(**KERNEL_OPTIONS)
def _check_submerged(plant, slices, x, min_fraction, status, info):
    """SURFACED when less than ``min_fraction`` of the hull volume is under water."""
    if min_fraction <= 0.0:
        return
    st, ct = math.sin(x[4]), math.cos(x[4])
    highest = max(plant[P_XMIN] * st, plant[P_XMAX] * st)
    if x[2] - highest >= plant[P_RMAX] * ct:
        return  # every slice submerged
    volume = slice_sums_kernel(slices, x[2], st, ct)[0]
    fraction = plant[P_BPV] * volume / plant[P_BUOYANCY]
    if fraction < min_fraction:
        status[0] = SURFACED
        info[0] = fraction


@njit(**KERNEL_OPTIONS)
def advance_kernel(
    plant, slices, mech, fin, gen, current, n_p, path, energy, x, x_prev, clock, watch, bounds,
    min_fraction, times, samples, outputs, count, stages, scratch, status, info,
):  # fmt: skip
    """Up to ``clock[3]`` RK4 steps from ``x`` (updated in place); returns (steps, count).

    ``clock``: t_start, dt, first step index, steps in the chunk, full steps, remainder,
    duration, steps of the run, steps per output sample. ``watch``: rows of
    :func:`_watch_crossed` (g updated to g after the last step); a step on which one may have
    fired ends the chunk. ``bounds``: |x_i| <= bounds[i]; ``min_fraction``: the smallest
    submerged fraction of the hull volume accepted (0: unchecked). Samples strictly inside
    the chunk are written at ``count`` onwards; the chunk's last step is left to the caller.
    ``stages`` (5, n) and ``scratch`` (the result, work and six-zero buffers of
    :func:`swim_rhs_kernel`): the caller's work arrays. Every array the steps use goes
    through a :func:`~bauv_cli.dynamics.borrow.borrowed` view (no reference counting in the
    steps; the caller owns them all through the call; ``clock`` is read once, here).
    """
    plant, slices, mech, fin, gen, current = (
        borrowed(plant), borrowed(slices), borrowed(mech), borrowed(fin), borrowed(gen),
        borrowed(current),
    )  # fmt: skip
    x, x_prev, watch, bounds = borrowed(x), borrowed(x_prev), borrowed(watch), borrowed(bounds)
    times, samples, outputs = borrowed(times), borrowed(samples), borrowed(outputs)
    stages, status, info = borrowed(stages), borrowed(status), borrowed(info)
    scratch = (borrowed(scratch[0]), borrowed(scratch[1]), borrowed(scratch[2]))
    t_start, dt = clock[0], clock[1]
    first, n_chunk, n_full = int(clock[2]), int(clock[3]), int(clock[4])
    remainder, duration, n_steps, every = clock[5], clock[6], int(clock[7]), int(clock[8])
    for j in range(n_chunk):
        step = first + j
        h = dt if step < n_full else remainder
        t_end = t_start + (step + 1) * dt if step < n_full else t_start + duration
        rk4_step_kernel(
            plant, slices, mech, fin, gen, current, n_p, path, energy, t_start + step * dt, h, x,
            x_prev, stages, scratch, status, info,
        )  # fmt: skip
        if status[0] != 0:
            return j, count
        _check_state(x, bounds, status, info)
        if status[0] == 0:
            _check_submerged(plant, slices, x, min_fraction, status, info)
        if status[0] != 0 or _watch_crossed(watch, x) or j == n_chunk - 1:
            return j + 1, count
        if (step + 1) % every == 0 or step + 1 == n_steps:
            times[count] = t_end
            samples[count, :] = x
            swim_outputs_kernel(mech, fin, gen, n_p, t_end, x, outputs[count], scratch, status, info)
            if status[0] != 0:
                return j + 1, count
            count += 1
    return n_chunk, count


# -- the captive or towed vehicle: the propulsion alone at a fixed vehicle velocity ------------
# One level of kernels above propulsion_kernel (each level of calls re-optimises the inlined
# propulsion step when it is compiled: a first sweep compiles in seconds less this way).


@njit(**KERNEL_OPTIONS)
def _captive_row(mech, res, x, row):
    """The :data:`SWIM_OUTPUT_NAMES` row of a propulsion result ``res`` at the held state ``x``.

    :func:`swim_outputs_kernel`'s values, the fin's axial flow summed in the Python path's
    order: -((nu_1 + omega x r_P) . e) with numpy (``fin_axial_flow``), the cross product's
    terms first, then a dot product accumulated from +0.0 (a captive fin's exact zero flow
    reads -0, as before).
    """
    _limb_row(res, row)
    px, py, pz = mech[M_PIVOT], mech[M_PIVOT + 1], mech[M_PIVOT + 2]
    p, q, r = x[9], x[10], x[11]
    vx, vy, vz = x[6] + (q * pz - r * py), x[7] + (r * px - p * pz), x[8] + (p * py - q * px)
    dot = 0.0
    dot += vx * res[R_FIN_AXIS]
    dot += vy * res[R_FIN_AXIS + 1]
    dot += vz * res[R_FIN_AXIS + 2]
    row[20] = -dot
    row[21] = res[R_GAMMA]


@njit(**KERNEL_OPTIONS)
def captive_advance_kernel(mech, fin, gen, x, clock, times, outputs, count, status, info):
    """Up to ``clock[3]`` captive RK4 steps from ``x`` (in place); returns (steps, count).

    ``x``: the 12 vehicle states (held; nu = x[6:12] relative to the water) and the propulsion
    states, stepped with the stages and combination of
    :func:`~bauv_cli.simulation.integrator.rk4_step` on the propulsion state alone. ``clock``
    as :func:`advance_kernel`'s. After each step the propulsion states must be finite
    (NOT_FINITE, ``status[1]``: the propulsion state's index); the output samples
    (:func:`_captive_row`) of the steps that end on the output grid or the run are written at
    ``count`` onwards, the chunk's last step included (a failed sample: its status with
    ``status[1]`` = 1; the run's first sample, at t_start, is :func:`captive_outputs_kernel`'s).
    """
    t_start, dt = clock[0], clock[1]
    first, n_chunk, n_full = int(clock[2]), int(clock[3]), int(clock[4])
    remainder, duration, n_steps, every = clock[5], clock[6], int(clock[7]), int(clock[8])
    n_p = x.shape[0] - 12
    rates, stage = np.zeros((4, n_p)), np.zeros(n_p)
    res, work, still = np.empty(RESULT_SIZE), np.zeros(WORK_SIZE), np.zeros(6)
    nu, xp = x[6:12], x[12:]
    for j in range(n_chunk):
        step = first + j
        h = dt if step < n_full else remainder
        t = t_start + step * dt
        half = 0.5 * h
        for k in range(4):  # k1 at (t, x); k2, k3 at t + h/2; k4 at t + h
            factor = 0.0 if k == 0 else (half if k < 3 else h)
            for i in range(n_p):
                stage[i] = xp[i] if k == 0 else xp[i] + factor * rates[k - 1, i]
            propulsion_kernel(
                mech, fin, gen, t + factor if k else t, stage, nu, still, res, work, status, info
            )
            if status[0] != 0:
                return j, count
            for i in range(n_p):
                rates[k, i] = res[R_RATES + i]
        scale = h / 6.0
        for i in range(n_p):
            xp[i] = xp[i] + scale * (rates[0, i] + rates[3, i] + 2.0 * (rates[1, i] + rates[2, i]))
        for i in range(n_p):
            if not math.isfinite(xp[i]):
                status[0], status[1] = NOT_FINITE, i
                info[0] = xp[i]
                return j + 1, count
        if (step + 1) % every == 0 or step + 1 == n_steps:
            t_end = t_start + (step + 1) * dt if step < n_full else t_start + duration
            times[count] = t_end
            propulsion_kernel(mech, fin, gen, t_end, xp, nu, still, res, work, status, info)
            if status[0] != 0:
                status[1] = 1  # the sample failed, not the step
                return j + 1, count
            _captive_row(mech, res, x, outputs[count])
            count += 1
    return n_chunk, count


@njit(**KERNEL_OPTIONS)
def captive_outputs_kernel(mech, fin, gen, x, times, outputs, wrenches_only, status, info):
    """The outputs at each of ``times`` of the propulsion at the fixed state ``x``; returns count.

    ``x``: as :func:`captive_advance_kernel`'s (the ideal controller: no propulsion state).
    ``wrenches_only``: write the 6 wrench components alone (``outputs`` (n, 6)), else the
    :data:`SWIM_OUTPUT_NAMES` row (``outputs`` (n, N_OUTPUTS), :func:`_captive_row`). Stops at
    the first failing time (its index is the count returned).
    """
    res, work, still = np.empty(RESULT_SIZE), np.zeros(WORK_SIZE), np.zeros(6)
    nu, xp = x[6:12], x[12:]
    for k in range(times.shape[0]):
        propulsion_kernel(mech, fin, gen, times[k], xp, nu, still, res, work, status, info)
        if status[0] != 0:
            return k
        if wrenches_only:
            for i in range(6):
                outputs[k, i] = res[R_WRENCH + i]
        else:
            _captive_row(mech, res, x, outputs[k])
    return times.shape[0]
