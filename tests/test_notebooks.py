"""The chapters as a reader gets them: launchable, readable code, nothing but calls into the package.

Static checks of notebooks/*.ipynb (no execution: `make book` executes them).
"""
import ast
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
CHAPTERS = [nb for nb in NOTEBOOKS if re.match(r"\d\d_", nb.name)]
# A notebook listed here fails these checks, strictly, until its fix lands (none is listed today).
NOT_YET = {}
LAUNCHABLE = [pytest.param(nb, marks=pytest.mark.xfail(strict=True, reason=NOT_YET[nb.name]))
              if nb.name in NOT_YET else nb for nb in NOTEBOOKS]
MAX_LINE = 88


def _repository_url():
    text = (ROOT / "_config.yml").read_text()
    match = re.search(r"^repository:\s*\n\s+url:\s*(\S+)", text, flags=re.M)
    assert match, "_config.yml has no repository.url"
    return match.group(1)


def _cells(path, kind=None):
    cells = json.loads(path.read_text())["cells"]
    return [c for c in cells if kind is None or c["cell_type"] == kind]


def _source(cell):
    return "".join(cell["source"])


def _python(source):
    """The cell as Python: an IPython magic (%pip, !cmd) becomes `pass`, indented as it was."""
    return "\n".join(line[:len(line) - len(line.lstrip())] + "pass" if line.lstrip().startswith(("%", "!"))
                     else line for line in source.splitlines())


def test_chapters_are_numbered_consecutively():
    numbers = [int(nb.name[:2]) for nb in CHAPTERS]
    assert numbers == list(range(1, len(numbers) + 1)), [nb.name for nb in CHAPTERS]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_without_outputs(path):
    for cell in _cells(path, "code"):
        assert not cell.get("outputs") and cell.get("execution_count") is None, _source(cell)[:60]


@pytest.mark.parametrize("path", LAUNCHABLE, ids=lambda p: p.name)
def test_first_code_cell_installs_the_package_on_colab_only(path):
    first = _cells(path, "code")[0]
    source = _source(first)
    tags = first.get("metadata", {}).get("tags", [])
    assert {"remove-input", "hide-input", "remove-cell"} & set(tags), f"{path.name}: install cell shown"
    assert 'if "google.colab" in sys.modules:' in source, f"{path.name}: first code cell is not the install cell"
    pip = [line.strip() for line in source.splitlines() if "%pip install" in line]
    assert len(pip) == 1, f"{path.name}: expected one %pip install line"
    assert f'"pilsencube @ git+{_repository_url()}"' in source, f"{path.name}: not _config.yml's repository"
    assert "[book]" not in source and "jupyter-book" not in source, "install the package, not the toolchain"
    # Outside Colab the cell does nothing: every statement is the import or the guarded install.
    tree = ast.parse(_python(source))
    assert [type(node).__name__ for node in tree.body] == ["Import", "If"], ast.dump(tree)[:200]


@pytest.mark.parametrize("path", LAUNCHABLE, ids=lambda p: p.name)
def test_code_lines_fit(path):
    long = [(i, line) for i, cell in enumerate(_cells(path))
            if cell["cell_type"] == "code"
            for line in _source(cell).splitlines() if len(line) > MAX_LINE]
    assert not long, f"{path.name}: code lines over {MAX_LINE} characters: {long[:3]}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_cells_hold_calls_not_definitions(path):
    for cell in _cells(path, "code"):
        source = _source(cell)
        tree = ast.parse(_python(source))
        defs = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))]
        assert not defs, f"{path.name}: a def/class in a cell (it belongs in the package): {source[:80]}"
        assert "sys.path" not in source, f"{path.name}: sys.path in a cell"
        assert not re.search(r"\b(os\.chdir|__file__|Path\.cwd|getcwd)\b", source), \
            f"{path.name}: a cell depends on the working directory"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_opens_with_goals_and_ends_with_takeaways(path):
    markdown = [_source(c) for c in _cells(path, "markdown")]
    assert re.match(r"\(ch-[a-z-]+\)=\n# ", markdown[0]), f"{path.name}: no chapter label and title"
    assert "Learning goals" in markdown[0] and "Prerequisites" in markdown[0], path.name
    assert "## Key takeaways" in markdown[-1], f"{path.name}: does not end with key takeaways"


# An exercise's title opens with its difficulty; an open-ended one says so after it.
DIFFICULTY = re.compile(r"^(Basic|Intermediate|Advanced)(, open-ended)? · \S")


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_exercises_have_solutions(path):
    text = "\n".join(_source(c) for c in _cells(path, "markdown"))
    labels = re.findall(r"```\{exercise\}[^\n]*\n:label: (\S+)", text)
    assert len(labels) >= 5, f"{path.name}: {len(labels)} exercises"
    for label in labels:
        assert re.search(r"```\{solution(-start)?\} " + re.escape(label) + r"\n:class: dropdown", text), \
            f"{path.name}: exercise {label} has no dropdown solution"
    assert text.count("{solution-start}") == text.count("{solution-end}"), f"{path.name}: unbalanced gates"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_figures_are_captioned_named_and_described(path):
    for cell in _cells(path, "code"):
        source = _source(cell)
        meta = cell.get("metadata", {}).get("mystnb", {})
        draws = re.search(r"^(plotting\.(?!book_style)\w+\(|explorer\.figure$)", source, flags=re.M)
        if not draws:
            continue
        figure = meta.get("figure", {})
        assert figure.get("name", "").startswith("fig-"), f"{path.name}: unnamed figure {source[:60]}"
        assert len(figure.get("caption", "")) > 40, f"{path.name}: {figure.get('name')}: no real caption"
        assert "Look" in figure["caption"], f"{figure['name']}: the caption should say what to look at"
        assert len(meta.get("image", {}).get("alt", "")) > 40, f"{figure['name']}: no alt text"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_references_are_links(path):
    text = "\n".join(_source(c) for c in _cells(path, "markdown"))
    prose = re.sub(r"\{(numref|ref|eq|term|cite)\}`[^`]*`", "", text)
    # "thesis ch. 5", "thesis fig. 5.2", "thesis eq. (3.1)" name the thesis; bare ones must be links.
    bare = re.findall(r"(?<!thesis )(?<!thesis's )\b(chapter \d|fig\. ?\d|eq\. ?\(?\d)", prose, flags=re.I)
    assert not bare, f"{path.name}: unlinked references {bare}"
    for match in re.finditer(r"\berrata\b", prose):
        window = prose[max(0, match.start() - 2):match.end() + 30]
        assert "errata.md" in window or window.startswith("[") , f"{path.name}: errata mention without a link"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_exercises_are_labelled_by_difficulty_and_one_is_open_ended(path):
    text = "\n".join(_source(c) for c in _cells(path, "markdown"))
    titles = re.findall(r"^`{3,}\{exercise\} ?(.*)$", text, flags=re.M)
    unlabelled = [t for t in titles if not DIFFICULTY.match(t)]
    assert not unlabelled, f"{path.name}: exercises without a difficulty label: {unlabelled}"
    levels = {DIFFICULTY.match(t).group(1) for t in titles}
    assert len(levels) >= 2, f"{path.name}: every exercise at one level ({levels})"
    assert any(DIFFICULTY.match(t).group(2) for t in titles), f"{path.name}: no open-ended exercise"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_claims_about_results_are_checked_in_hidden_cells(path):
    # A sentence about computed numbers ("beats", "most", "flat") is asserted on them in a hidden cell, so
    # that the build fails when a change makes it false. Such a cell is removed from the page, and asserts.
    checks = [c for c in _cells(path, "code") if _source(c).lstrip().startswith("# Claim check")]
    assert checks, f"{path.name}: no claim check"
    for cell in checks:
        assert "remove-cell" in cell.get("metadata", {}).get("tags", []), f"{path.name}: a claim check is shown"
        tree = ast.parse(_python(_source(cell)))
        assert any(isinstance(n, ast.Assert) for n in ast.walk(tree)), f"{path.name}: {_source(cell)[:80]}"
