"""The ``bauv`` command line: parse, call, print. No physics here.

:mod:`bauv_cli.cli.app` holds the application and ``main``; :mod:`bauv_cli.cli.common` the
consoles, options and helpers every command shares; one module per command (family):
:mod:`.coeffs`, :mod:`.sweep`, :mod:`.openloop`, :mod:`.mission`, :mod:`.calibrate`,
:mod:`.campaign`, :mod:`.tools` (validate, report, warm), :mod:`.plot`.
"""

from bauv_cli.cli.app import app, main

__all__ = ["app", "main"]
