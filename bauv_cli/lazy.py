"""Lazy re-exports of a package's names (PEP 562), shared by the package roots.

``__getattr__, __dir__ = lazy_exports(globals(), {"name": "module", ...})`` in a package's
``__init__`` imports each name's module only when the name is first asked for, so importing a
light module of the package (``bauv_cli.config.errors``) does not build the heavy ones.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(
    namespace: dict[str, Any], names: Mapping[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module-level ``__getattr__`` and ``__dir__`` of a package with lazy ``names``.

    ``namespace``: the package's ``globals()``; ``names``: each re-exported name and the module
    it comes from. A name, once imported, is stored in the namespace.
    """

    def get_attribute(name: str) -> Any:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {namespace['__name__']!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def listing() -> list[str]:
        return sorted({*namespace, *names})

    return get_attribute, listing
