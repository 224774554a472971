"""The structure (issue 16): no import cycle, no long function, a thin CLI, no dead affine path."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).parent.parent / "bauv_cli"
#: Longest function allowed anywhere in the package (lines, signature and docstring included).
MAX_FUNCTION_LINES = 80
#: Longest ``bauv`` command function (lines, its typer options and help text included).
MAX_COMMAND_LINES = 60


def _modules() -> dict[str, Path]:
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found[name] = path
    return found


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """Every module of the package that ``name`` imports, inside functions included."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name in modules)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            for alias in node.names:
                full = f"{base}.{alias.name}"
                found.add(full if full in modules else base)
    return {module for module in found if module in modules and module != name}


def test_no_import_cycle_between_modules_counting_imports_inside_functions():
    modules = _modules()
    graph = {name: _imports(name, path, modules) for name, path in modules.items()}
    state: dict[str, int] = {}  # 1 on the current path, 2 done
    cycles = []

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for child in sorted(graph[node]):
            if state.get(child) == 1:
                cycles.append([*path[path.index(child) :], child])
            elif child not in state:
                visit(child, [*path, child])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, cycles


def _functions():
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                yield path, node, node.end_lineno - node.lineno + 1


def test_no_function_is_longer_than_80_lines():
    long = [
        (str(path.relative_to(PACKAGE)), node.name, n)
        for path, node, n in _functions()
        if n > MAX_FUNCTION_LINES
    ]
    assert not long, long


def test_the_cli_is_thin_app_py_under_300_lines_and_commands_under_60():
    cli = PACKAGE / "cli"
    assert len((cli / "app.py").read_text().splitlines()) <= 300
    from bauv_cli.cli.app import app

    commands = {command.callback.__name__ for command in app.registered_commands}
    assert {
        "coeffs",
        "sweep",
        "openloop",
        "mission",
        "calibrate",
        "campaign",
        "validate",
        "report",
    } <= commands
    long = [
        (path.name, node.name, n)
        for path, node, n in _functions()
        if path.parent == cli and node.name in commands and n > MAX_COMMAND_LINES
    ]
    assert not long, long


def test_the_affine_fin_load_path_is_gone():
    names = ("FinLoadAffine", "caudal_fin_load_affine", "AffineFinLoad", "_transpose", "events_named")
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text()
        assert not [name for name in names if name in text], path
    assert not (PACKAGE / "propulsion" / "calibration.py").exists()  # the towed one: tests only
