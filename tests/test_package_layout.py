"""The package's layout: data flows one way through the subpackages (docs/architecture.md).

geometry -> hydro -> appendages -> seakeeping -> workflow -> plots -> cli: a module may import the
shared base (errors, progress, the compiled core) and modules of its own or an earlier subpackage, never a
later one, and never the package facade (``striptheory/__init__``). Imports inside functions count
too: a lazy import that reaches up is still a dependency the wrong way. Module imports must also
form no cycle, within a subpackage as well.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "striptheory"
ORDER = ("geometry", "hydro", "appendages", "seakeeping", "workflow", "plots", "cli")
BASE = ("striptheory.errors", "striptheory._core", "striptheory.progress")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imported(path: Path) -> set[str]:
    """Every striptheory module a file imports (``from a import b`` counts b when it is a module)."""
    known = modules()
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("striptheory")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("striptheory"):
            for a in node.names:
                full = f"{node.module}.{a.name}"
                out.add(full if full in known or full in BASE else node.module)
    return out


def rank(name: str) -> int | None:
    """Position of a module's subpackage in ORDER; None for the shared base and the facade."""
    parts = name.split(".")
    if name == "striptheory.__main__":   # `python -m striptheory`: the command line's entry
        return ORDER.index("cli")
    if len(parts) < 2 or name in BASE:
        return None
    return ORDER.index(parts[1]) if parts[1] in ORDER else None


def test_every_module_belongs_to_a_subpackage_or_the_shared_base():
    stray = [n for n in modules() if n != "striptheory" and n not in BASE and rank(n) is None]
    assert not stray, f"modules outside the domain subpackages {ORDER}: {stray}"


@pytest.mark.parametrize("name", sorted(n for n in modules() if rank(n) is not None))
def test_module_imports_only_its_own_or_earlier_subpackages(name):
    own = rank(name)
    wrong = sorted(m for m in imported(modules()[name])
                   if m == "striptheory" or (rank(m) is not None and rank(m) > own))
    assert not wrong, f"{name} ({ORDER[own]}) imports later subpackages or the facade: {wrong}"


def test_the_shared_base_imports_nothing_of_the_package():
    for name in BASE:
        path = modules().get(name)
        if path is not None:  # _core is compiled
            assert not imported(path), f"{name} imports {sorted(imported(path))}"


def test_module_imports_form_no_cycle():
    graph = {n: {m for m in imported(p) if m in modules() and m != n} for n, p in modules().items()
             if n != "striptheory"}
    state: dict[str, int] = {}

    def visit(node, trail):
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                cycle = trail[trail.index(nxt):] + [nxt] if nxt in trail else [node, nxt]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = 2

    for start in sorted(graph):
        if start not in state:
            visit(start, [start])


def test_the_checks_see_a_module_that_reaches_up(tmp_path):
    # the checker itself must catch a wrong-way import (lazy, inside a function)
    bad = tmp_path / "bad.py"
    bad.write_text("def f():\n    from striptheory.workflow.case import Case\n    return Case\n")
    assert "striptheory.workflow.case" in imported(bad)
    assert rank("striptheory.workflow.case") > rank("striptheory.hydro.motions")
