"""The one error type for bad input, and its one-line rendering."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path


class InputError(Exception):
    """A file or value given by the user is unusable.

    Parameters
    ----------
    file
        The file at fault, or ``None`` when the input did not come from a file.
    field
        Dotted path of the offending field (``hull.d``), or ``""`` for the whole file.
    message
        What is wrong, in words a user can act on (for several problems: the first, and how
        many more there are).
    problems
        Every problem as ``(field, message)`` when the input has more than one (``bauv
        validate`` prints them all, one a line); empty for a single problem.
    """

    def __init__(
        self, file: str | Path | None, field: str, message: str, problems: Sequence[tuple[str, str]] = ()
    ) -> None:
        self.file = str(file) if file is not None else None
        self.field = field
        self.message = message
        self.problems = tuple(problems)
        super().__init__(self.one_line())

    def one_line(self) -> str:
        """Render as ``FILE: field.path: message`` (parts that are absent are left out)."""
        parts = [p for p in (self.file, self.field) if p]
        return ": ".join([*parts, self.message])

    def lines(self) -> list[str]:
        """Every problem on its own line (``FILE: field.path: message``); one line for one problem."""
        if not self.problems:
            return [self.one_line()]
        return [InputError(self.file, field, message).one_line() for field, message in self.problems]

    def in_file(self, file: str | Path | None) -> InputError:
        """The same problems, attributed to ``file``."""
        return InputError(file, self.field, self.message, self.problems)


class SimulationError(Exception):
    """A run cannot go on: diverged state, kinematic singularity, infeasible command."""
