"""The ``bauv`` command line: parse, call, print. No physics here.

One module per command family: :mod:`bauv_cli.cli.app` holds the application, the shared
options and helpers and the coefficient, sweep, open-loop and calibration commands;
:mod:`bauv_cli.cli.tools` validate, report and warm; :mod:`bauv_cli.cli.mission` the
waypoint missions; :mod:`bauv_cli.cli.plot` the figures of a result directory;
:mod:`bauv_cli.cli.campaign` the campaigns.
"""

from bauv_cli.cli import campaign as _campaign  # noqa: F401 - registers ``bauv campaign``
from bauv_cli.cli import mission as _mission  # noqa: F401 - registers ``bauv mission``
from bauv_cli.cli import plot as _plot  # noqa: F401 - registers ``bauv plot``
from bauv_cli.cli import tools as _tools  # noqa: F401 - registers ``validate``, ``report``, ``warm``
from bauv_cli.cli.app import app, main

__all__ = ["app", "main"]
