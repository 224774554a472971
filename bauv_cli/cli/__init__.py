"""The ``bauv`` command line: parse, call, print. No physics here.

:mod:`bauv_cli.cli.app` holds the application and ``main``; :mod:`bauv_cli.cli.common` the
consoles, options and helpers every command shares; one module per command (family):
:mod:`.coeffs`, :mod:`.sweep`, :mod:`.openloop`, :mod:`.mission`, :mod:`.calibrate`,
:mod:`.campaign`, :mod:`.tools` (validate, report, warm), :mod:`.plot`.
"""

import gc

#: The cyclic collector's thresholds of a ``bauv`` process (Python's defaults: 700, 10, 10).
COLLECTOR_THRESHOLDS = (10_000, 20, 20)

# A command is a short process that builds many objects at once (the schemas, the tables): at
# Python's default thresholds the collector ran 130 times in a `bauv mission paper-table5`,
# 0.08-0.2 s of CPU; these give 9 (docs/model.md, "Start-up"). Left alone when already tuned.
if gc.get_threshold() == (700, 10, 10):
    gc.set_threshold(*COLLECTOR_THRESHOLDS)

from bauv_cli.cli.app import app, main  # noqa: E402 - after the collector's thresholds

__all__ = ["app", "main"]
