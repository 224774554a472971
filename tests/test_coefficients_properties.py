"""Coefficient dependencies, overrides, lift terms, and closed forms."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.nomenclature import COEFFICIENT_NAMES
from tests.helpers import vehicle_with

ALL = set(COEFFICIENT_NAMES)
FIN_ADDED_MASS = {
    "Y_vdot",
    "Z_wdot",
    "M_wdot",
    "Z_qdot",
    "N_vdot",
    "Y_rdot",
    "N_rdot",
    "M_qdot",
    "K_pdot",
    "X_vr",
    "X_wq",
    "X_qq",
    "X_rr",
    "Y_wp",
    "Y_pq",
    "Z_vp",
    "Z_rp",
    "M_uq",
    "M_vp",
    "M_uw",
    "M_rp",
    "N_ur",
    "N_uv",
    "N_wp",
    "N_pq",
}
CROSSFLOW_DRAG = {"Y_vv", "Z_ww", "M_qq", "N_rr"}
BODY_LIFT = {"Y_uv", "Z_uw", "M_uw", "N_uv"}

#: (section, field) -> the coefficients that must change when only that input changes.
DEPENDS = {
    ("hydrodynamics", "hf"): FIN_ADDED_MASS,
    ("environment", "rho"): ALL - {"K_pp"},
    ("hull", "d"): ALL - {"K_pdot", "K_pp", "X_uu"},
    ("hydrodynamics", "C_d"): {"X_uu"},
    ("hydrodynamics", "A_f"): {"X_uu"},
    ("hydrodynamics", "c_beta"): BODY_LIFT,
    ("hydrodynamics", "x_pr"): {"M_uw", "N_uv"},
    ("hydrodynamics", "c_dc"): CROSSFLOW_DRAG,
    ("hydrodynamics", "c_df"): CROSSFLOW_DRAG,
    ("hydrodynamics", "delta_fin"): CROSSFLOW_DRAG,
    ("hydrodynamics", "x_fin"): {"M_qq", "N_rr"},
    ("hydrodynamics", "beta_B"): {"X_udot", "Y_ur", "Z_uq", "M_uw", "N_uv"},
    ("hydrodynamics", "K_pp"): {"K_pp"},
}


@settings(max_examples=20, deadline=None)
@given(
    key=st.sampled_from(sorted(DEPENDS)),
    factor=st.floats(min_value=0.99, max_value=1.01).filter(lambda f: abs(f - 1.0) > 1e-3),
)
def test_one_input_changes_exactly_its_dependents(vehicle, key, factor):
    section, field = key
    base = compute_coefficients(vehicle).values
    old = getattr(getattr(vehicle, section), field)
    changed_vehicle = vehicle_with(vehicle, **{section: {field: old * factor}})
    new = compute_coefficients(changed_vehicle).values
    changed = {n for n in COEFFICIENT_NAMES if not math.isclose(new[n], base[n], rel_tol=1e-12)}
    assert changed == DEPENDS[key]


def test_override_replaces_value_and_is_reported(vehicle):
    v = vehicle_with(vehicle, hydrodynamics={"overrides": {"N_rr": -0.5}})
    c = compute_coefficients(v)
    assert c.values["N_rr"] == -0.5
    assert c.computed["N_rr"] == pytest.approx(-0.3925, rel=1e-3)
    assert c.overridden == ("N_rr",)
    assert c.values["M_qq"] == c.computed["M_qq"]


def test_added_mass_override_feeds_the_cross_terms(vehicle):
    v = vehicle_with(vehicle, hydrodynamics={"overrides": {"Y_vdot": -10.0}})
    c = compute_coefficients(v).values
    assert c["X_vr"] == 10.0 and c["Z_vp"] == -10.0
    assert c["N_uv"] == pytest.approx(-10.0 - c["X_udot"] + 1.15413, abs=1e-4)


def test_fin_lift_zero_without_span_and_closed_form_with_it(vehicle):
    base = compute_coefficients(vehicle)
    assert all(v == 0.0 for k, v in base.lift.items() if k.endswith("f"))
    span, area, rho, x_fin = 0.1, 9.0322e-3, 1030.0, 0.16
    v = vehicle_with(vehicle, hydrodynamics={"S_fin": span})
    c = compute_coefficients(v)
    aspect = 2.0 * span**2 / area  # Eq. 45
    c_l = 1.0 / (1.0 / (1.8 * math.pi) + 1.0 / (math.pi * aspect))  # Eq. 44
    y_uvf = -0.5 * rho * c_l * area  # Eq. 43
    assert c.values["Y_uv"] == pytest.approx(base.values["Y_uv"] + y_uvf, rel=1e-12)
    assert c.values["N_ur"] == pytest.approx(base.values["N_ur"] + y_uvf * x_fin**2, rel=1e-12)
    assert c.values["M_uq"] == pytest.approx(base.values["M_uq"] + y_uvf * x_fin**2, rel=1e-12)
    # the fin lift damps yaw: it makes N_ur more negative
    assert c.values["N_ur"] < base.values["N_ur"]


def test_axial_added_mass_closed_form(vehicle):
    # Eq. 35 with rho: -(4 beta_B pi / 3) rho (d/2)^3
    expected = -(4 * 0.2780 * math.pi / 3) * 1030.0 * (0.1143 / 2) ** 3
    assert compute_coefficients(vehicle).values["X_udot"] == pytest.approx(expected, rel=1e-12)


def test_body_lift_closed_form(vehicle):
    lift = -0.5 * 1030.0 * 0.1143**2 * 0.9692  # Eq. 42
    c = compute_coefficients(vehicle)
    assert c.values["Y_uv"] == pytest.approx(lift, rel=1e-12)
    assert c.lift["M_uwl"] == pytest.approx(0.1770 * lift, rel=1e-12)
