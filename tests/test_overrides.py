"""One validated override (config.overrides.replaced): the whole file re-validated, never a copy past it."""

from __future__ import annotations

import pytest

from bauv_cli.config import Vehicle
from bauv_cli.config.errors import InputError
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.overrides import replaced
from bauv_cli.simulation.calibration import with_fin


def test_a_replaced_field_is_set_and_the_original_is_unchanged(vehicle):
    changed = replaced(vehicle, {"fin.span": 0.08, "mass.W": 39.0})
    assert changed.fin.span == 0.08 and changed.mass.W == 39.0
    assert vehicle.fin.span != 0.08 and vehicle.mass.W != 39.0
    assert isinstance(changed, Vehicle)


def test_a_fin_shorter_than_its_root_is_refused_as_the_file_would_be(vehicle):
    # before: with_fin copied the fin past Vehicle's cross-field checks, so this was accepted
    data = vehicle.model_dump()
    data["fin"] = {**data["fin"], "length": 0.01}
    with pytest.raises(ValueError):
        Vehicle.model_validate(data)
    with pytest.raises(InputError) as refused:
        with_fin(vehicle, length=0.01)
    assert "fin" in refused.value.one_line()


def test_an_unknown_path_names_the_path(vehicle):
    with pytest.raises(InputError) as refused:
        replaced(vehicle, {"fin.spam": 1.0})
    assert refused.value.field == "fin.spam"
    assert "'spam' is not part of" in refused.value.message


def test_a_mission_override_is_validated_by_the_mission_schema():
    mission = load_mission(builtin_missions()["square"])
    assert replaced(mission, {"guidance.law": "proportional"}).guidance.law == "proportional"
    with pytest.raises(InputError):
        replaced(mission, {"guidance.law": "no-such-law"})
    with pytest.raises(InputError):
        replaced(mission, {"guidance.radius": -1.0})
    start = replaced(mission, {"initial_state.attitude_deg.2": 45.0})
    assert start.initial_state.attitude_deg[2] == 45.0
