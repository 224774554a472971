"""Issue 17, item 3: the guidance's vehicle-dependent defaults come from the vehicle's trial."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from bauv_cli.config.loading import builtin_missions, load_mission, load_vehicle
from bauv_cli.config.mission import Mission
from bauv_cli.config.overrides import replaced
from bauv_cli.config.scaling import scale_vehicle
from bauv_cli.guidance import characteristics
from bauv_cli.guidance.characteristics import VehicleCharacteristics, vehicle_characteristics
from bauv_cli.guidance.maneuver import ManeuverSettings, run_trial
from bauv_cli.guidance.mission import guidance_settings, run_mission
from bauv_cli.io.mission import guidance_block
from bauv_cli.metrics.legs import leg_table

VEHICLE_FIELDS = (
    "turn_radius", "lead_time", "approach_distance", "cruise_frequency", "turn_frequency", "lookahead",
)  # fmt: skip
FAKE = VehicleCharacteristics(
    hull_length=0.6446, cruise_frequency=2.0, turn_frequency=3.5, approach_speed=0.75,
    steady_radius=0.5, steady_yaw_rate=0.4, time_to_90=5.3534, tactical_diameter=1.0,
)  # fmt: skip


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache directory and an empty in-memory cache."""
    monkeypatch.setenv("BAUV_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(characteristics, "_MEMORY", {})
    return tmp_path / "cache"


@pytest.fixture
def counted(cache, monkeypatch):
    """The trial replaced by FAKE, counting its calls."""
    calls = []

    def measure(vehicle):
        calls.append(vehicle.name)
        return FAKE

    monkeypatch.setattr(characteristics, "measure_characteristics", measure)
    return calls


def _empty_guidance_mission() -> Mission:
    return load_mission(builtin_missions()["paper-table4"])  # guidance: {}


def test_the_defaults_follow_the_vehicles_turning_circle(cache):
    vehicle = load_vehicle()
    length = vehicle.hull.l
    cruise, turn = 2.0 * math.sqrt(0.6446 / length), 3.5 * math.sqrt(0.6446 / length)
    figures = run_trial(
        vehicle, ManeuverSettings("turning-circle", frequency=cruise, turn_frequency=turn).resolved(vehicle)
    ).figures
    settings = guidance_settings(vehicle, _empty_guidance_mission())
    assert settings.turn_radius == pytest.approx(figures["steady_radius"], rel=5e-3)
    assert settings.lead_time == pytest.approx(1.0 * figures["time_to_90"] / 2.6767, rel=5e-3)
    assert settings.approach_distance == pytest.approx(9.0 * figures["steady_radius"], rel=5e-3)
    assert (settings.cruise_frequency, settings.turn_frequency) == pytest.approx((2.0, 3.5))
    assert dict(settings.sources) == dict.fromkeys(VEHICLE_FIELDS, "vehicle")
    assert settings.turn_radius < 0.8  # not the 1.0 m tuned by hand


def test_the_frequencies_are_froude_scaled_for_another_vehicle(counted):
    small = scale_vehicle(load_vehicle(), 0.55)
    cruise, turn = characteristics.trial_frequencies(small)
    assert cruise == pytest.approx(2.0 / math.sqrt(0.55), rel=1e-5)
    assert turn == pytest.approx(3.5 / math.sqrt(0.55), rel=1e-5)


def test_the_rules_applied_to_given_characteristics(counted):
    settings = guidance_settings(load_vehicle(), _empty_guidance_mission())
    assert settings.turn_radius == 0.5
    assert settings.lead_time == pytest.approx(2.0)  # time_to_90 twice the paper vehicle's
    assert settings.approach_distance == pytest.approx(4.5)  # 9 x 0.5 m
    assert len(counted) == 1


def test_the_trial_runs_once_per_vehicle_content(counted, cache, monkeypatch):
    vehicle = load_vehicle()
    assert vehicle_characteristics(vehicle) == FAKE
    assert vehicle_characteristics(vehicle) == FAKE
    assert len(counted) == 1
    monkeypatch.setattr(characteristics, "_MEMORY", {})  # a new process, or a Dask worker
    assert vehicle_characteristics(load_vehicle()) == FAKE
    assert len(counted) == 1  # read from the cache directory
    assert len(list(cache.glob("characteristics-*.txt"))) == 1
    other = replaced(vehicle, {"fin.span": vehicle.fin.span * 0.9})
    vehicle_characteristics(other)
    assert len(counted) == 2
    assert len(list(cache.glob("characteristics-*.txt"))) == 2


def test_the_key_is_the_content_and_the_package_version(monkeypatch):
    vehicle = load_vehicle()
    key = characteristics.cache_key(vehicle)
    assert characteristics.cache_key(load_vehicle()) == key
    assert characteristics.cache_key(replaced(vehicle, {"fin.span": vehicle.fin.span * 0.9})) != key
    monkeypatch.setattr(characteristics, "__version__", "99.0")
    assert characteristics.cache_key(vehicle) != key


def test_a_damaged_cache_file_is_ignored_and_recomputed(counted, cache, monkeypatch):
    vehicle = load_vehicle()
    vehicle_characteristics(vehicle)
    (path,) = cache.glob("characteristics-*.txt")
    path.write_text("steady_radius = not a number\n")
    monkeypatch.setattr(characteristics, "_MEMORY", {})
    assert vehicle_characteristics(vehicle) == FAKE
    assert len(counted) == 2
    assert "not a number" not in path.read_text()  # rewritten


def test_an_unwritable_cache_falls_back_to_memory(counted, tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("BAUV_CACHE_DIR", str(blocker / "cache"))  # under a file: cannot be made
    vehicle = load_vehicle()
    assert vehicle_characteristics(vehicle) == FAKE
    assert vehicle_characteristics(vehicle) == FAKE
    assert len(counted) == 1


def test_the_cache_directory_order(monkeypatch, tmp_path):
    monkeypatch.setenv("BAUV_CACHE_DIR", str(tmp_path / "a"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "b"))
    assert characteristics.cache_directory() == tmp_path / "a"
    monkeypatch.delenv("BAUV_CACHE_DIR")
    assert characteristics.cache_directory() == tmp_path / "b" / "bauv"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert characteristics.cache_directory() == tmp_path / "home" / ".cache" / "bauv"


def test_a_missions_own_values_win_and_the_summary_says_where_each_came_from(counted):
    mission = replaced(
        _empty_guidance_mission(), {"guidance.turn_radius": 2.5, "guidance.cruise_frequency": 1.8}
    )
    settings = guidance_settings(load_vehicle(), mission)
    assert settings.turn_radius == 2.5 and settings.cruise_frequency == 1.8
    assert settings.approach_distance == pytest.approx(4.5)  # still the vehicle's
    block = guidance_block(SimpleNamespace(settings=settings))
    assert block["turn_radius"] == 2.5
    assert block["sources"] == {
        "turn_radius": "file", "lead_time": "vehicle", "approach_distance": "vehicle",
        "cruise_frequency": "file", "turn_frequency": "vehicle", "lookahead": "vehicle",
    }  # fmt: skip


def test_a_mission_that_writes_every_value_does_not_fly_the_trial(counted):
    pinned = {"turn_radius": 1.0, "lead_time": 1.0, "approach_distance": 3.0,
              "cruise_frequency": 2.0, "turn_frequency": 3.5, "lookahead": 3.0}  # fmt: skip
    mission = replaced(_empty_guidance_mission(), {f"guidance.{k}": v for k, v in pinned.items()})
    settings = guidance_settings(load_vehicle(), mission)
    assert counted == []
    assert {name: getattr(settings, name) for name in pinned} == pinned
    assert dict(settings.sources) == dict.fromkeys(pinned, "file")


def _square_of_15_lengths(length: float) -> Mission:
    side, corners = 15 * length, [[1, 0], [1, 1], [0, 1], [0, 0]]
    return Mission.model_validate(
        {
            "name": "square-15L",
            "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
            "waypoints": [[side * x, side * y, 0.0] for x, y in corners],
            "guidance": {"radius": 0.31 * length},
            "simulation": {"max_time": 600.0, "coast_time": 5.0},
        }
    )


@pytest.mark.parametrize("k", [0.55, 2.0])
def test_vehicles_not_tuned_for_fly_the_square_with_their_own_defaults(cache, k):
    vehicle = scale_vehicle(load_vehicle(), k)
    run = run_mission(vehicle, _square_of_15_lengths(vehicle.hull.l))
    assert dict(run.settings.sources) == dict.fromkeys(VEHICLE_FIELDS, "vehicle")
    assert run.settings.turn_radius == pytest.approx(0.7634 * k, rel=0.02)  # Froude: R ~ L
    table = leg_table(run)
    assert run.reached and len(table.legs) == 4
    assert table.average_efficiency >= 80.0
    assert min(leg.efficiency for leg in table.legs) >= 60.0
