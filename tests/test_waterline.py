"""The waterline sums of the compiled kernel against the acos form (issue 23, item 4).

:func:`~bauv_cli.dynamics.kernels.slice_sums_kernel` takes A/r^2 from a polynomial asin
(:func:`~bauv_cli.dynamics.kernels.asin_kernel`); the expected values here come from
``math.asin``/``math.acos`` and from the exact reference
:func:`~bauv_cli.dynamics.hydrostatics.slice_sums`, never from the kernel.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bauv_cli.dynamics import kernels
from bauv_cli.dynamics.hydrostatics import hull_slices, slice_sums
from bauv_cli.dynamics.kernels import ASIN_ERROR_BOUND, SHAPE_ERROR_BOUND, SLICE_ROWS

#: A dense grid of d/r over [-1, 1]: uniform, random, crowded at the ends and at the
#: reduction's switch |d/r| = 1/2.
_ENDS = 1.0 - np.logspace(-17, 0, 4001)
GRID = np.concatenate(
    (
        np.linspace(-1.0, 1.0, 200_001), np.random.default_rng(23).uniform(-1.0, 1.0, 100_000),
        _ENDS, -_ENDS, 0.5 + np.linspace(-1e-9, 1e-9, 2001), -0.5 + np.linspace(-1e-9, 1e-9, 2001),
        [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, np.nextafter(0.5, 0.0), np.nextafter(0.5, 1.0), 5e-324],
    )
)  # fmt: skip
#: u = 2^-53 and gamma_n = n u / (1 - n u): a sum of n floats in any order is within
#: gamma_{n-1} sum |terms| of the exact sum (Higham, Accuracy and Stability, Eq. 4.4).
UNIT = 2.0**-53


def gamma(n: int) -> float:
    """Higham's gamma_n."""
    return n * UNIT / (1.0 - n * UNIT)


def kernel_rows(ratios: np.ndarray) -> np.ndarray:
    """The kernel's scratch rows (A/r^2, chord, root) at d/r = ``ratios``.

    One column per ratio with 1/r = d/r, x/r = 0, so that z = 1, theta = 0 gives d/r exactly.
    """
    table = np.zeros((SLICE_ROWS, ratios.size))
    table[0] = ratios
    kernels.slice_sums_kernel(table, 1.0, 0.0, 1.0)
    return table[kernels.S_SHAPE :]


def test_asin_polynomial_within_its_bound_of_math_asin() -> None:
    """math.asin is within 1 ulp (2.2e-16 below pi/2) of asin: the test allows that on top."""
    points = GRID[::3]
    ours = np.array([kernels.asin_kernel(float(x)) for x in points])
    expected = np.array([math.asin(x) for x in points])
    assert np.max(np.abs(ours - expected)) <= ASIN_ERROR_BOUND + 2.0**-52
    assert kernels.asin_kernel(1.0) == math.pi / 2 and kernels.asin_kernel(-1.0) == -math.pi / 2
    assert kernels.asin_kernel(0.0) == 0.0 and math.copysign(1.0, kernels.asin_kernel(-0.0)) == -1.0


def test_section_area_within_the_stated_bound_of_the_acos_form() -> None:
    """A/r^2 within SHAPE_ERROR_BOUND of pi - acos(d) + d sqrt(1 - d^2) (today's float64 form);
    the chord and its root (hence the moment and the beams) are today's bit for bit."""
    shape, chord, root = kernel_rows(GRID)
    expected_chord = 1.0 - GRID * GRID
    expected_root = np.sqrt(expected_chord)
    acos_form = np.array([math.pi - math.acos(x) for x in GRID]) + GRID * expected_root
    assert np.max(np.abs(shape - acos_form)) <= SHAPE_ERROR_BOUND
    np.testing.assert_array_equal(chord, expected_chord)
    np.testing.assert_array_equal(root, expected_root)
    np.testing.assert_array_equal(kernel_rows(np.array([2.0, -3.0]))[0], [math.pi, 0.0])  # clamped


@pytest.fixture(scope="module")
def slices(vehicle):
    """The paper hull's slices and the kernel's table of them."""
    hull = hull_slices(vehicle)
    table = kernels.slice_work_table(kernels.pack_plant(*_dummy_plant(hull))[1])
    return hull, table


def _dummy_plant(hull):
    """pack_plant's arguments with only the slices that matter here."""
    return (0.0,) * 7, (0.0,) * 26, 0.0, 0.0, np.eye(6), np.eye(6), hull, 1.0, 0.0


@settings(max_examples=200, deadline=None)
@given(z=st.floats(-0.08, 0.08), theta=st.floats(-1.2, 1.2))
def test_slice_sums_within_the_bound_of_the_reference(slices, z, theta) -> None:
    """Kernel sums against hydrostatics.slice_sums (acos, numpy's summation order).

    Per term the shapes differ by SHAPE_ERROR_BOUND plus numpy's arccos against math.acos
    (1 ulp, 4.4e-16), the products by 2 u |term| (the kernel's (w chord) root against
    w (chord root)); each side's sum of n = 48 terms is within gamma_47 sum |terms| of the
    exact one. So |dV| <= (SHAPE_ERROR_BOUND + 4.4e-16) sum |w r^2| + (2 gamma_47 + 2 u) sum
    |w r^2 A/r^2|, with A/r^2 <= pi, and alike for the other five (chord, root: 1).
    """
    hull, table = slices
    st_, ct = math.sin(theta), math.cos(theta)
    ours = kernels.slice_sums_kernel(table, z, st_, ct)
    reference = slice_sums(hull, z, st_, ct)
    n = hull.x.size
    order = 2.0 * gamma(n - 1) + 2.0 * UNIT
    weights = (
        (hull.area_weights[0], math.pi), (hull.area_weights[1], math.pi), (hull.moment_weights, 1.0),
        (hull.beam_weights[0], 1.0), (hull.beam_weights[1], 1.0), (hull.beam_weights[2], 1.0),
    )  # fmt: skip
    for (w, largest), a, b in zip(weights, ours, reference, strict=True):
        shape_error = SHAPE_ERROR_BOUND + 4.4e-16 if largest == math.pi else 0.0
        bound = shape_error * np.sum(np.abs(w)) + order * largest * np.sum(np.abs(w))
        assert abs(a - b) <= bound


def test_the_packed_table_is_a_read_only_template(slices) -> None:
    """Runs write their own copy; the packed constants stay as they were packed."""
    hull, table = slices
    template = kernels.pack_plant(*_dummy_plant(hull))[1]
    assert not template.flags.writeable and table.flags.writeable
    assert table.shape == (SLICE_ROWS, hull.x.size)
    np.testing.assert_array_equal(template[:8], table[:8])
    np.testing.assert_array_equal(template[1], hull.x_over_radius)
