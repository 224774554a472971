"""User text in rich output: printed literally, with control characters made visible."""

from __future__ import annotations

from rich.markup import escape


def visible(text: object) -> str:
    """``text`` with its control characters (ANSI escapes, newlines, NUL) shown as escapes."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def literal(text: object) -> str:
    """``text`` safe for a rich renderable that interprets markup (titles, cells).

    Markup such as ``[/bold]`` is escaped so that it prints as typed, and control characters
    (ANSI escapes, newlines, NUL) are shown as Python escapes (an ESC as the four characters
    backslash, x, 1, b) instead of acting on the terminal.
    """
    return escape(visible(text))
