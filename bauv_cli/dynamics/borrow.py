"""Borrowed array views for the compiled run loop: no reference counting inside a step.

numba counts references to every array a compiled function holds: each call of a kernel with
array arguments, each slice and each unpacked tuple of arrays adds an atomic increment and a
decrement of the array's reference count (numba's runtime, NRT), and numba's pruning pass leaves
most of them where a function branches (every kernel checks its status and returns early).
Measured with ``perf`` on the paper's Table 4 mission (the installed ahead-of-time core):
``NRT_incref`` and ``NRT_decref`` were 24 % of the whole run's time, a third of the kernels'.

:func:`borrowed` gives a view of an array that owns no reference (numba's array structure with
its ``meminfo`` and ``parent`` left empty): the runtime skips an empty ``meminfo`` with one
comparison, so every kernel called with such views, and every slice of them, counts nothing.
The entry kernel of a run (:func:`~bauv_cli.simulation.kernels.advance_kernel`) borrows all its
arrays once a chunk; the arithmetic does not change (the runs are bit for bit the same).

The rule that keeps this safe: a borrowed view must not outlive its owner. Only arguments of
the entry kernel are borrowed (their owners, the caller's arrays, live through the call), never
an array the kernel allocates itself (numba frees it after its last use by name, which may come
before the view's last use).

In Python (a kernel's ``py_func``, or before numba is loaded) :func:`borrowed` is the identity;
:func:`borrowed_intrinsic` builds the numba form, which :mod:`bauv_cli.dynamics.jit` puts in
the kernel modules' globals when it makes numba's dispatchers. It uses numba's public extension
API (``numba.extending.intrinsic`` and the target context's array helpers).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any


def borrowed(array: Any) -> Any:
    """``array`` itself (in compiled code: a view of it that holds no reference).

    Parameters
    ----------
    array
        A numpy array that outlives every use of the view.
    """
    return array


@lru_cache(maxsize=1)
def borrowed_intrinsic() -> Any:
    """The numba intrinsic that compiled kernels call for :func:`borrowed` (made once)."""
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def borrowed_view(typingctx: Any, array: Any) -> Any:
        """A view of ``array`` with the same data, shape and strides and no meminfo or parent."""
        if not isinstance(array, types.Array):
            return None

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            source = context.make_array(array)(context, builder, value=args[0])
            view = context.make_array(array)(context, builder)
            context.populate_array(
                view, data=source.data, shape=source.shape, strides=source.strides,
                itemsize=source.itemsize, meminfo=None, parent=None,
            )  # fmt: skip
            return view._getvalue()

        return array(array), codegen

    return borrowed_view
