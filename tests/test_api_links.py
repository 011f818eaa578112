"""The chapters link to the API reference (book/api/): a module a chapter calls is linked from its prose.

Static: the code cells' calls of package functions and classes (``pc.simulate(``, ``orbit.triad(``,
``face_sweep(`` imported from ``pilsencube.scene``) name the modules the chapter uses; its Markdown must
hold a MyST cross-reference ({func}, {class}, {mod}, ...) to an object of each of those modules. Every
such reference must name a public object that exists, with the role of its kind; the book's
``--nitpick`` build checks the same against the API pages; this finds it in seconds, without a build.
"""
import ast
import importlib
import inspect
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
# A notebook listed here fails the module-link check, strictly, until its links land.
NOT_YET = {
}
# Called by every chapter's import cell to set up the figures: not what a chapter is about.
PLUMBING = {"book_style": ("pilsencube.plotting",)}
ROLE = re.compile(r"\{(?:py:)?(func|class|mod|meth|data|attr|obj|exc)\}`([^`]+)`")


def _cells(path, kind):
    return ["".join(c["source"]) for c in json.loads(path.read_text())["cells"] if c["cell_type"] == kind]


def _python(source):
    """The cell as Python: an IPython magic (%pip, !cmd) becomes `pass`, indented as it was."""
    return "\n".join(line[:len(line) - len(line.lstrip())] + "pass" if line.lstrip().startswith(("%", "!"))
                     else line for line in source.splitlines())


class _Imported:
    """A name imported from a module (from pilsencube.scene import face_sweep), with that module."""

    def __init__(self, obj, module):
        self.obj, self.module = obj, module


def _is_package(obj):
    return inspect.ismodule(obj) and obj.__name__.split(".")[0] == "pilsencube"


def _bindings(trees):
    """Names the code cells bind to the package's modules, functions and classes."""
    names = {}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name.split(".")[0] == "pilsencube":
                        module = importlib.import_module(alias.name)
                        names[alias.asname or alias.name.split(".")[0]] = (
                            module if alias.asname else importlib.import_module("pilsencube"))
            elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "pilsencube":
                module = importlib.import_module(node.module)
                for alias in node.names:  # a submodule (from pilsencube import orbit) or a name
                    obj = getattr(module, alias.name, None)
                    if obj is None or inspect.ismodule(obj):
                        names[alias.asname or alias.name] = importlib.import_module(f"{node.module}.{alias.name}")
                    else:
                        names[alias.asname or alias.name] = _Imported(obj, module)
            elif (isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)  # importlib.import_module
                  and isinstance(node.value.func, ast.Attribute) and node.value.func.attr == "import_module"
                  and node.value.args and isinstance(node.value.args[0], ast.Constant)
                  and str(node.value.args[0].value).startswith("pilsencube")):
                for target in node.targets:
                    if isinstance(target, ast.Name):
                        names[target.id] = importlib.import_module(node.value.args[0].value)
    return names


def _home(obj, module):
    """The module whose API page documents `obj`, reached as an attribute of `module`: that module's, but
    for the names ``import pilsencube as pc`` gives (pc.simulate), documented in their own modules."""
    if inspect.ismodule(obj):
        return obj.__name__
    return obj.__module__ if module.__name__ == "pilsencube" else module.__name__


def _callee(func, names):
    """(the package function or class a call calls, its module), if it is one: `name(`, `module.name(`."""
    chain = []
    while isinstance(func, ast.Attribute):
        chain.append(func.attr)
        func = func.value
    if not isinstance(func, ast.Name) or func.id not in names:
        return None
    obj = names[func.id]
    if isinstance(obj, _Imported):
        if chain:  # a method of an imported object (T.bpw.input_voltage_V): not a module's name
            return None
        obj, home = obj.obj, _home(obj.obj, obj.module)
    for attr in reversed(chain):
        if not _is_package(obj):  # a method of an object (det.EPD365.band_response): not a module's name
            return None
        obj, home = getattr(obj, attr), _home(getattr(obj, attr), obj)
    if _is_package(obj) or not (inspect.isfunction(obj) or inspect.isclass(obj)):
        return None
    return obj, home


def called_modules(path):
    """The package modules whose functions or classes the notebook's code cells call."""
    trees = [ast.parse(_python(source)) for source in _cells(path, "code")]
    names = _bindings(trees)
    called = set()
    for tree in trees:
        for node in ast.walk(tree):
            found = _callee(node.func, names) if isinstance(node, ast.Call) else None
            if found is not None and found[1] not in PLUMBING.get(found[0].__name__, ()):
                called.add(found[1])
    return called


def _resolve(target):
    """The object a reference target names (``pilsencube.orbit.TLEOrbit.teme_to_gcrs``) and its module."""
    parts = target.lstrip("~.").split(".")
    for cut in range(len(parts), 0, -1):
        try:
            module = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        obj, home = module, module.__name__
        for i, attr in enumerate(parts[cut:]):
            obj = getattr(obj, attr)  # AttributeError: the target does not exist
            home = _home(obj, module) if i == 0 and (inspect.isfunction(obj) or inspect.isclass(obj)) else home
        return obj, home
    raise ImportError(target)


def references(path):
    """(role, target) of every cross-reference to a Python object in the notebook's Markdown."""
    text = "\n".join(_cells(path, "markdown"))
    out = []
    for role, content in ROLE.findall(text):
        match = re.search(r"<([^>]+)>\s*$", content)
        out.append((role, (match.group(1) if match else content).strip()))
    return out


KINDS = {
    "func": lambda obj: inspect.isfunction(obj),
    "class": inspect.isclass,
    "mod": inspect.ismodule,
    "meth": lambda obj: inspect.isfunction(obj),
    "data": lambda obj: not (inspect.isfunction(obj) or inspect.isclass(obj) or inspect.ismodule(obj)),
    "attr": lambda obj: isinstance(obj, property) or not callable(obj),
    "exc": lambda obj: inspect.isclass(obj) and issubclass(obj, BaseException),
    "obj": lambda obj: True,
}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_references_name_public_objects_of_their_kind(path):
    for role, target in references(path):
        assert target.lstrip("~.").startswith("pilsencube"), f"{path.name}: {target} is not the package's"
        assert not any(part.startswith("_") for part in target.lstrip("~.").split(".")), (
            f"{path.name}: {target} is private: the API reference does not document it")
        try:
            obj, _ = _resolve(target)
        except (ImportError, AttributeError) as error:
            raise AssertionError(f"{path.name}: {{{role}}}`{target}` names nothing ({error})") from None
        if role == "attr" and "." in target:  # a property is found on its class
            owner, name = _resolve(target.rsplit(".", 1)[0])[0], target.rsplit(".", 1)[1]
            obj = inspect.getattr_static(owner, name) if inspect.isclass(owner) else obj
        assert KINDS[role](obj), f"{path.name}: {{{role}}}`{target}` is a {type(obj).__name__}"


LINKED = [pytest.param(nb, marks=pytest.mark.xfail(strict=True, reason=NOT_YET[nb.name]))
          if nb.name in NOT_YET else nb for nb in NOTEBOOKS]


@pytest.mark.parametrize("path", LINKED, ids=lambda p: p.name)
def test_every_module_a_chapter_calls_is_linked(path):
    called = called_modules(path)
    linked = {_resolve(target)[1] for _, target in references(path)}
    missing = sorted(called - linked)
    assert not missing, f"{path.name}: calls {missing} but links none of their objects (e.g. {{func}}`~module.name`)"


def test_the_parser_sees_the_calls():
    # The check itself: a chapter that calls the forward model and the plotting module is seen to.
    calls = called_modules(ROOT / "notebooks" / "01_sources.ipynb")
    assert {"pilsencube.plotting", "pilsencube.earth", "pilsencube.spectra"} <= calls, calls
    assert _resolve("pilsencube.simulate")[1] == "pilsencube.scene"
    assert _resolve("~pilsencube.orbit.TLEOrbit.teme_to_gcrs")[1] == "pilsencube.orbit"
