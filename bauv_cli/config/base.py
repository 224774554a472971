"""Base of every file schema: strict numbers, no unknown keys, immutable models.

Numbers in files must be numbers: ``"2"`` (a string) or ``true`` (YAML's boolean) are refused
where a number is expected, instead of being coerced to 2.0 or 1.0; integers are accepted as
reals. Booleans must be ``true`` or ``false``.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Strict, StrictBool

#: A real number in a file: an int or a float, never a string or a boolean.
Real = Annotated[float, Strict()]
#: A flag in a file: ``true`` or ``false`` only.
Flag = StrictBool


class FileModel(BaseModel):
    """A section of an input file: unknown keys are errors, values are finite and frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True, allow_inf_nan=False)
