"""What a run would refuse, checked before it starts (``bauv validate`` and every command).

A vehicle file can be valid field by field and still unable to fly: a mass matrix that is not
positive definite (overridden added masses), a mechanism that is singular in its flapping range
(joint angles), or limb gains too fast for the step. Each of these would stop every run, some
only after the progress bar has started; :func:`check_runnable` raises the same
:class:`~bauv_cli.config.errors.InputError` at once, naming the field to change.
"""

from __future__ import annotations

from bauv_cli.config.errors import InputError
from bauv_cli.config.schema import Vehicle
from bauv_cli.config.settings import DEFAULT_DT
from bauv_cli.dynamics.plant import PlantModel, build_plant
from bauv_cli.propulsion.controller import PD, build_propulsion_model, no_fin_load
from bauv_cli.propulsion.mechanism import mechanism_geometry, mechanism_pose
from bauv_cli.propulsion.workspace import flapping_workspace_problem
from bauv_cli.simulation.swim import check_step


def check_runnable(vehicle: Vehicle, dt: float | None = DEFAULT_DT, controller: str = PD) -> PlantModel:
    """Refuse a vehicle that no run could fly at step ``dt`` with ``controller``.

    ``bauv validate`` checks a vehicle file at the smallest step a file may set (MIN_DT: gains
    no step can resolve are an error) and warns when the default step cannot resolve them
    (:func:`vehicle_advisories`); a scenario or mission is checked at its own
    ``simulation.dt``. ``dt=None`` leaves out the step check.

    Returns
    -------
    PlantModel
        The vehicle's plant, built for the mass-matrix check: a run passes it on
        (``plant=``) so that the plant is built once per command.

    Raises
    ------
    InputError
        Without a file (the caller adds it): ``hydrodynamics.overrides`` (mass matrix not
        positive definite), ``mechanism`` (singular in the flapping range), ``mechanism.kp`` or
        ``mechanism.kv`` (too fast for ``dt``).
    """
    plant = build_plant(vehicle)
    problem = flapping_workspace_problem(mechanism_geometry(vehicle))
    if problem is not None:
        raise InputError(None, "mechanism", problem)
    if dt is not None:
        check_step(build_propulsion_model(vehicle, no_fin_load, controller=controller), dt)
    return plant


def vehicle_advisories(vehicle: Vehicle) -> list[str]:
    """What is legal but worth knowing about a vehicle (printed by ``bauv validate``)."""
    notes: list[str] = []
    z_g = vehicle.mass.cg[2] - vehicle.mass.cb[2]
    if z_g < 0.0:
        notes.append(
            f"the CG is {-z_g * 1e3:.1f} mm above the CB (z_g = {z_g:.4g} m): the vehicle is "
            "hydrostatically unstable in roll and pitch"
        )
    elif z_g == 0.0:
        notes.append("the CG is at the CB's depth (z_g = 0): no hydrostatic roll or pitch stiffness")
    try:
        check_step(build_propulsion_model(vehicle, no_fin_load), DEFAULT_DT)
    except InputError as exc:
        notes.append(
            f"{exc.field}: every run at the default step dt = {DEFAULT_DT:g} s refuses this "
            "vehicle (sweep, calibrate, and scenarios or missions without simulation.dt): "
            f"{exc.message}"
        )
    rest = _rest_limb_note(vehicle)
    if rest:
        notes.append(rest)
    if vehicle.mass.W > vehicle.mass.B:
        notes.append(
            f"W = {vehicle.mass.W:g} N exceeds B = {vehicle.mass.B:g} N: the vehicle sinks when the fin stops"
        )
    return notes


def _rest_limb_note(vehicle: Vehicle) -> str | None:
    """The limbs' lengths with the fin at rest (alpha = beta = gamma = 0) against the actuator's range.

    A warning, not an error: the paper's own limbs (182-206 mm) are shorter than the L16's
    208-348 mm (docs/model.md, "Actuator check"), and the built-in vehicle must keep working.
    """
    lengths = mechanism_pose(mechanism_geometry(vehicle), 0.0, 0.0, 0.0).lengths
    actuator = vehicle.actuator
    low, high = actuator.max_length - actuator.stroke, actuator.max_length
    if float(lengths.min()) >= low and float(lengths.max()) <= high:
        return None
    shortest, longest = 1e3 * float(lengths.min()), 1e3 * float(lengths.max())
    return (
        f"mechanism: with the fin at rest the limbs are {shortest:.1f}-{longest:.1f} mm long, outside "
        f"the actuator's range {1e3 * low:.1f}-{1e3 * high:.1f} mm (actuator.max_length, actuator.stroke)"
    )
