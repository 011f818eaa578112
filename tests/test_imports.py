"""The package's layers: no import cycle, no function-level import inside the package, views on top.

Reads the source with ``ast`` (nothing is imported), so an import hidden in a function counts too.
"""
import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "pkg" / "pilsencube"
VIEWS = {"pilsencube.plotting", "pilsencube.orbit_plots", "pilsencube.widgets", "pilsencube.web"}


def _module_name(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def _imports(name, path):
    """(imported module, line, at module level?) for every import of a pilsencube module in ``path``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    top_level = {id(node) for node in tree.body}
    found = []
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                targets.append(sub if sub in MODULES else base)
        elif isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        for target in targets:
            if target in MODULES:
                found.append((target, node.lineno, id(node) in top_level))
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def test_the_walk_sees_the_package():
    assert {"pilsencube", "pilsencube.scene", "pilsencube.attitude.vector"} <= set(MODULES)
    assert ("pilsencube.scene", True) in {(t, top) for t, _, top in GRAPH["pilsencube.quantize"]}


def test_no_function_level_import_inside_the_package():
    nested = [f"{name}:{line} imports {target}"
              for name, edges in GRAPH.items() for target, line, top in edges if not top]
    assert not nested, "function-level imports of package modules (hoist them): " + "; ".join(nested)


def test_no_import_cycle():
    state, stack, cycles = {}, [], []

    def visit(name):
        state[name] = "open"
        stack.append(name)
        for target, _, _ in GRAPH[name]:
            if state.get(target) == "open":
                cycles.append(" -> ".join(stack[stack.index(target):] + [target]))
            elif target not in state:
                visit(target)
        stack.pop()
        state[name] = "done"

    for name in sorted(GRAPH):
        if name not in state:
            visit(name)
    assert not cycles, "import cycles: " + "; ".join(cycles)


def test_views_sit_on_top():
    # Nothing imports plotting, widgets or web, except widgets drawing with plotting.
    allowed = {("pilsencube.widgets", "pilsencube.plotting")}
    wrong = [f"{name} imports {target}" for name, edges in GRAPH.items() for target, _, _ in edges
             if target in VIEWS and (name, target) not in allowed]
    assert not wrong, "; ".join(wrong)
