"""The layers of DESIGN.md, read from the source (AST), not from what happens to be imported.

- The library (``wec_gym``) never imports the packages built on it (``agents``,
  ``training``), not even lazily inside a function: their ``wec-gym`` subcommands come
  in through the ``wec_gym.commands`` entry points.
- No module imports a private name (``from x import _y``) from another module; the
  tests, which may exercise private helpers, are not checked.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LIBRARY = "wec_gym"
APPLICATIONS = ("agents", "training")
CHECKED = (LIBRARY, *APPLICATIONS, "benchmarks")


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _absolute(node: ast.ImportFrom, path: Path) -> str:
    """The module an ``from ... import`` statement reads from, as an absolute name."""
    if node.level == 0:
        return node.module or ""
    package = _module_name(path).split(".")
    if path.name != "__init__.py":
        package.pop()
    base = package[: len(package) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def _imported_modules(tree: ast.AST, path: Path) -> Iterator[tuple[int, str]]:
    """Every module that ``tree`` imports, at module level or inside a function."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            yield node.lineno, _absolute(node, path)
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute | ast.Name)
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            yield node.lineno, node.args[0].value


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _private_imports(tree: ast.AST, path: Path) -> Iterator[str]:
    own = _module_name(path)
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            continue
        source = _absolute(node, path)
        if source == own:
            continue
        for alias in node.names:
            if _is_private(alias.name):
                yield f"{path.relative_to(ROOT)}:{node.lineno}: {alias.name} from {source}"


def test_the_checks_see_the_modules():
    for package in CHECKED:
        assert _modules(package), package
    assert (
        _absolute(
            ast.parse("from ..physics import x").body[0],  # type: ignore[arg-type]
            ROOT / "wec_gym" / "envs" / "env.py",
        )
        == "wec_gym.physics"
    )
    assert (
        _absolute(
            ast.parse("from .checks import x").body[0],  # type: ignore[arg-type]
            ROOT / "wec_gym" / "physics" / "__init__.py",
        )
        == "wec_gym.physics.checks"
    )


def test_the_library_does_not_import_the_applications():
    upward = []
    for path in _modules(LIBRARY):
        tree = ast.parse(path.read_text(), filename=str(path))
        upward += [
            f"{path.relative_to(ROOT)}:{line}: imports {module}"
            for line, module in _imported_modules(tree, path)
            if module.split(".")[0] in APPLICATIONS
        ]
    assert not upward, "the library imports the applications:\n" + "\n".join(upward)


def test_no_private_name_is_imported_from_another_module():
    found = []
    for package in CHECKED:
        for path in _modules(package):
            found += _private_imports(ast.parse(path.read_text(), filename=str(path)), path)
    assert not found, "private names imported from another module:\n" + "\n".join(found)


def test_a_private_import_and_an_upward_import_are_caught():
    path = ROOT / "wec_gym" / "envs" / "env.py"
    tree = ast.parse(
        "from ..physics.checks import _hidden, public as _alias\n"
        "from . import __version__\n"
        "def f():\n"
        "    import training.train\n"
        "    importlib.import_module('agents.suite')\n"
    )
    assert [m.split(": ", 1)[1] for m in _private_imports(tree, path)] == [
        "_hidden from wec_gym.physics.checks"
    ]
    modules = [module for _, module in _imported_modules(tree, path)]
    assert "training.train" in modules and "agents.suite" in modules
