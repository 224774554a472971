"""Borrowed array views (bauv_cli.dynamics.borrow): the same array, without reference counting."""

from __future__ import annotations

import numpy as np
import pytest

from bauv_cli.dynamics.borrow import borrowed, borrowed_intrinsic


def test_borrowed_is_the_identity_in_python():
    values = np.zeros(3)
    assert borrowed(values) is values


def test_a_borrowed_view_reads_and_writes_the_same_memory_in_compiled_code():
    numba = pytest.importorskip("numba")
    view = borrowed_intrinsic()

    @numba.njit
    def touch(array):
        seen = view(array)
        seen[1, 2] = 7.0
        return seen.shape[0], seen.shape[1], seen.strides[0], seen.strides[1], seen[3, 1]

    owner = np.arange(24.0).reshape(4, 6)
    base = owner[:, ::2]  # a strided view: shape and strides are kept
    assert touch(base) == (4, 3, 48, 16, 20.0)
    assert base[1, 2] == 7.0 and owner[1, 4] == 7.0  # written through to the owner
    read_only = np.arange(4.0)
    read_only.flags.writeable = False

    @numba.njit
    def total(array):
        return view(array).sum()

    assert total(read_only) == 6.0  # a read-only array's view stays read-only (its type kept)


def test_the_run_loop_refuses_a_state_its_buffers_were_not_made_for():
    from bauv_cli.config import load_vehicle
    from bauv_cli.simulation.swim import build_swim_model, compiled_swim

    swim = compiled_swim(build_swim_model(load_vehicle()))
    n = swim.n_states
    clock, watch = np.zeros(9), np.zeros((4, 6))
    sampled = (np.zeros(2), np.zeros((2, n)), np.zeros((2, 22)))
    with pytest.raises(ValueError, match=f"a state of shape \\({n + 1},\\) for a vehicle of {n} states"):
        swim.advance(np.zeros(n + 1), np.zeros(n + 1), None, clock, watch, np.ones(n + 1), (), sampled, 0)
