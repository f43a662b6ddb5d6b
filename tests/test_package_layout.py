"""The harness's import graph (DESIGN.md §2): subpackages one way down, no import circle.

Built from the source with :mod:`ast` (every ``import`` and ``from ... import``, also those inside
functions), so a new import that points up a layer or closes a circle fails here.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "python_harness" / "orbiflex"

#: Top-level parts of the package, lowest first: a module may import only from its own part or lower ones.
LAYERS = ("errors", "config", "fmu", "simulation", "control", "sweep", "studies", "benchmark", "cli", "__main__")


def _module_name(path):
    parts = ["orbiflex", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules():
    return {_module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def _imports(name, path, modules):
    """The orbiflex modules ``name`` imports."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name.startswith("orbiflex"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.startswith("orbiflex"):
                target = node.module
            else:
                continue
            submodules = [f"{target}.{alias.name}" for alias in node.names if f"{target}.{alias.name}" in modules]
            found.update(submodules or [target])
    return {module for module in found if module in modules and module != name}


def _graph():
    modules = _modules()
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def _layer(module):
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 else len(LAYERS)


def test_the_graph_sees_the_imports():
    """The parser finds known edges (a graph without them would pass the checks below vacuously)."""
    graph = _graph()
    assert "orbiflex.control.metrics" in graph["orbiflex.sweep.codesign"]
    assert "orbiflex.fmu.model_description" in graph["orbiflex.fmu.info"]
    assert "orbiflex.config" in graph["orbiflex.fmu.build"]
    assert "orbiflex.studies.common" in graph["orbiflex.studies.mss_slew"]


def test_every_import_goes_down_or_stays_in_its_subpackage():
    graph = _graph()
    upward = [f"{module} -> {imported}" for module, imports in graph.items() if module != "orbiflex"
              for imported in imports if _layer(imported) > _layer(module)]
    assert not upward, "imports pointing up a layer (" + " > ".join(LAYERS) + "):\n" + "\n".join(upward)


def test_the_import_graph_has_no_circle():
    graph = _graph()
    state = {}

    def visit(module, path):
        state[module] = "open"
        for imported in sorted(graph[module]):
            if state.get(imported) == "open":
                pytest.fail("import circle: " + " -> ".join(path[path.index(imported):] + [imported]))
            if imported not in state:
                visit(imported, path + [imported])
        state[module] = "done"

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
