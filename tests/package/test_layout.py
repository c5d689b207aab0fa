"""The package's shape: rooms by model, what each may import, no cycles, no private names across modules,
and no name imported from a module unless that module exports it."""

import ast
import importlib
from pathlib import Path

import pytest

import flexpanel

PACKAGE = Path(flexpanel.__file__).parent

#: Which rooms (subpackages) each room may import; every room may import flexpanel._checks.
ALLOWED = {
    "data": set(),
    "backbone": {"data"},
    "paper_fk": set(),
    "equilibrium": {"data", "backbone"},
    "prbm": set(),
    "studies": {"data", "backbone", "paper_fk", "equilibrium", "prbm"},
    "report": {"data", "backbone", "paper_fk", "equilibrium", "prbm", "studies"},
    "viz": {"data", "prbm", "backbone"},
}


def module_name(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path):
    """(imported module, imported names) of every intra-package import of a file, resolved to absolute names."""
    tree = ast.parse(path.read_text())
    package = module_name(path) if path.name == "__init__.py" else module_name(path).rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package.split(".")
            base = base[: len(base) - node.level + 1]
            target = ".".join(base + ([node.module] if node.module else []))
            found.append((target, [alias.name for alias in node.names]))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("flexpanel"):
            found.append((node.module, [alias.name for alias in node.names]))
    return found


MODULES = {module_name(path): path for path in PACKAGE.rglob("*.py")}


def graph():
    edges = {}
    for name, path in MODULES.items():
        targets = set()
        for target, names in imports(path):
            for imported in names:  # "from . import printed" imports a module
                if f"{target}.{imported}" in MODULES:
                    targets.add(f"{target}.{imported}")
            targets.add(target)
        edges[name] = {t for t in targets if t in MODULES and t != name}
    return edges


def test_no_private_name_crosses_a_module():
    offenders = [(name, target, imported) for name, path in MODULES.items() for target, names in imports(path)
                 for imported in names if imported.startswith("_")]
    assert offenders == []


def test_rooms_import_only_what_they_may():
    offenders = []
    for name, targets in graph().items():
        room = name.split(".")[1] if name.count(".") >= 1 else None
        for target in targets:
            other = target.split(".")[1] if target.count(".") >= 1 else None
            if room in ALLOWED and other in ALLOWED and other != room and other not in ALLOWED[room]:
                offenders.append((name, target))
    assert offenders == []


def test_the_import_graph_has_no_cycles():
    edges = {name: {t for t in targets if not (MODULES[t].name == "__init__.py" and name.startswith(t + "."))}
             for name, targets in graph().items()}  # a module importing its own package's __init__ is Python's order
    state, cycles = {}, []

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(edges[node]):
            if state.get(nxt) == "open":
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node, [node])
    assert cycles == []


@pytest.mark.parametrize("room", sorted(ALLOWED))
def test_every_room_says_what_it_is_and_what_it_may_import(room):
    doc = ast.get_docstring(ast.parse((PACKAGE / room / "__init__.py").read_text()))
    assert doc and "May import" in doc


@pytest.mark.parametrize("room", sorted(ALLOWED))
def test_every_room_names_each_of_its_modules(room):
    doc = ast.get_docstring(ast.parse((PACKAGE / room / "__init__.py").read_text()))
    modules = {path.stem for path in (PACKAGE / room).glob("*.py") if path.name != "__init__.py"}
    assert {name for name in modules if f":mod:`.{name}`" not in doc} == set()


def test_every_imported_name_is_exported_by_its_module():
    """A name imported from a module of the package is in that module's ``__all__``: its public API or, for the
    modules of a room, the internal API its docstring lists (a module without ``__all__`` exports nothing)."""
    offenders = []
    for name, path in MODULES.items():
        for target, names in imports(path):
            if target not in MODULES:
                continue
            exported = getattr(importlib.import_module(target), "__all__", ())
            offenders += [(name, target, imported) for imported in names
                          if f"{target}.{imported}" not in MODULES and imported not in exported]
    assert offenders == []


def test_every_module_of_the_equilibrium_room_lists_its_api():
    for name, path in MODULES.items():
        if name.startswith("flexpanel.equilibrium.") and path.name != "__init__.py":
            module = importlib.import_module(name)
            assert getattr(module, "__all__", None), name
            doc = ast.get_docstring(ast.parse(path.read_text()))
            assert doc, name
