"""The API reference (book/api/): a page per module of the package, generated from its docstrings."""
import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import pilsencube
from test_book import HTML

ROOT = Path(__file__).resolve().parents[1]
MODULES = sorted(m.name for m in pkgutil.walk_packages(pilsencube.__path__, "pilsencube."))


def _page(module):
    return ROOT / "book" / "api" / (module.removeprefix("pilsencube.").replace(".", "-") + ".md")


@pytest.mark.parametrize("module", MODULES)
def test_every_module_has_a_page_in_the_table_of_contents(module):
    page = _page(module)
    assert page.is_file(), f"no API page for {module}"
    assert f".. automodule:: {module}\n" in page.read_text()
    toc = (ROOT / "_toc.yml").read_text()
    assert f"file: book/api/{page.stem}\n" in toc, f"{page.name} is not in _toc.yml"


def test_the_top_level_names_point_to_their_modules():
    text = (ROOT / "book" / "api" / "index.md").read_text()
    for name in pilsencube.__all__:
        obj = getattr(pilsencube, name)
        home = getattr(obj, "__module__", "pilsencube.geometry") if callable(obj) else "pilsencube.geometry"
        assert f"`{home}.{name}`" in text, f"pc.{name} is not pointed to {home}"
        assert home in MODULES and hasattr(importlib.import_module(home), name)


@pytest.mark.parametrize("module", ["pilsencube.scene", "pilsencube.attitude", "pilsencube.orbit"])
def test_built_pages_document_the_functions(module):
    html = HTML / "book" / "api" / (_page(module).stem + ".html")
    assert html.is_file(), f"{html} not built: run make book"
    text = html.read_text()
    public = [n for n, obj in vars(importlib.import_module(module)).items()
              if not n.startswith("_") and callable(obj) and getattr(obj, "__module__", "") == module]
    assert public
    missing = [n for n in public if f'id="{module}.{n}"' not in text]
    assert not missing, f"{module}: not documented on its page: {missing}"
    assert re.search(r"Parameters", text), "numpydoc sections rendered"


# A bare |x| in reStructuredText is a substitution reference: the API build stops on it ("Undefined
# substitution referenced"). Written as ``|x|`` (a literal) or abs(x) it is fine.
SUBSTITUTION = re.compile(r"(?<![|\w`])\|[^|\s`][^|\n`]*\|(?![|\w`])")


@pytest.mark.parametrize("module", MODULES)
def test_docstrings_hold_no_bare_substitution(module):
    mod = importlib.import_module(module)
    texts = [(module, mod.__doc__ or "")]
    for name, obj in vars(mod).items():
        if name.startswith("_"):  # autodoc shows public names only
            continue
        if getattr(obj, "__module__", None) == module and getattr(obj, "__doc__", None):
            texts.append((name, obj.__doc__))
            for attr, member in vars(obj).items() if isinstance(obj, type) else ():
                if not attr.startswith("_"):
                    texts.append((f"{name}.{attr}", getattr(member, "__doc__", None) or ""))
    source = (ROOT / "pkg" / Path(*module.split("."))).with_suffix(".py")
    if not source.is_file():
        source = ROOT / "pkg" / Path(*module.split(".")) / "__init__.py"
    comments = re.findall(r"^\s*#:(.*)$", source.read_text(), flags=re.M)  # autodoc shows these too
    texts += [("#: comment", c) for c in comments]
    def prose(text):  # without literals and doctest blocks (a ">>>" line and its output, up to a blank line)
        text = re.sub(r"^\s*>>>.*?(?=^\s*$|\Z)", "", text, flags=re.S | re.M)
        return re.sub(r"``.*?``", "", text, flags=re.S)

    bad = [(name, m.group(0)) for name, text in texts for m in SUBSTITUTION.finditer(prose(text))]
    assert not bad, f"{module}: bare |...| (write ``|x|``): {bad[:5]}"


@pytest.mark.parametrize("module", MODULES)
def test_module_docstrings_have_no_section_headings(module):
    # A module docstring's "Examples" or "References" heading becomes a section with a label of that name on
    # its API page, and two of them stop the build ("duplicate label"): a module says it in a sentence.
    doc = importlib.import_module(module).__doc__ or ""
    headings = re.findall(r"^\s*(\w[\w ]*)\n\s*-{3,}\s*$", doc, flags=re.M)
    assert not headings, f"{module}: section headings in the module docstring: {headings}"
