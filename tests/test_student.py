"""tools/student.py, `make student`: the chapters as plain Jupyter notebooks, without (student) and with
(teacher) the solutions. Static: the notebooks are written to a tmp folder and read, not executed."""
import ast
import json
import re
from pathlib import Path

import nbformat
import pytest

import student  # tools/student.py (pytest's pythonpath)

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = student.chapters()
# What plain Jupyter would show as raw text: a directive's fence, a role, a label line, a labelled equation.
MYST = re.compile(r"^(`{3,}|:{3,})\{[\w-]+\}|\{(numref|ref|eq|term|cite|doc)\}`|^\([\w-]+\)=\s*$|^\$\$ \(",
                  re.M)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("course")
    student.write(out)
    return out


def _cells(path):
    return json.loads(Path(path).read_text())["cells"]


def _text(cell):
    return "".join(cell["source"])


def _solution_code(path):
    """The source's code cells that stand between a solution-start and its solution-end."""
    inside, found = False, []
    for cell in _cells(path):
        text = _text(cell)
        if cell["cell_type"] == "markdown":
            for fence in re.findall(r"\{(solution-start|solution-end)\}", text):
                inside = fence == "solution-start"
        elif inside and not text.lstrip().startswith("# Claim check"):  # claim checks leave both versions
            found.append(text)
    return found


def test_make_student_writes_both_versions():
    assert "student:" in (ROOT / "Makefile").read_text() and "tools/student.py" in (ROOT / "Makefile").read_text()


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_no_myst_left_as_raw_text(written, path):
    for version in ("student", "teacher"):
        notebook = nbformat.read(written / version / path.name, as_version=4)
        nbformat.validate(notebook)
        for cell in notebook.cells:
            raw = MYST.findall(cell.source) if cell.cell_type == "markdown" else \
                re.findall(r"\{\{?(?:numref|ref|eq|term|cite)\}?\}`", cell.source)
            assert not raw, f"{version}/{path.name}: {raw} in {cell.source[:120]!r}"
            assert not re.search(r"\b(Fig\.|Exercise) \?", cell.source), f"{version}/{path.name}: unresolved"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_the_student_gets_every_exercise_and_no_solution(written, path):
    source = "\n".join(_text(c) for c in _cells(path) if c["cell_type"] == "markdown")
    exercises = len(re.findall(r"^`{3,}\{exercise\}", source, flags=re.M))
    solutions = _solution_code(path)
    assert exercises and solutions, path.name
    for version, keeps in (("student", False), ("teacher", True)):
        cells = _cells(written / version / path.name)
        text = "\n".join(_text(c) for c in cells)
        numbered = re.findall(rf"\*\*Exercise {int(path.name[:2])}\.(\d+)\*\*", text)
        assert numbered == [str(k) for k in range(1, exercises + 1)], (version, numbered)
        code = [_text(c) for c in cells if c["cell_type"] == "code"]
        assert all((s in code) == keeps for s in solutions), f"{version}/{path.name}: solutions kept={not keeps}"
        assert ("Solution to Exercise" in text) == keeps, version
    answers = [c for c in _cells(written / "student" / path.name)
               if c["cell_type"] == "code" and _text(c).startswith("# Exercise ")]
    assert len(answers) == exercises, f"{path.name}: an answer cell per exercise"


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_claim_checks_are_left_out(written, path):
    for version in ("student", "teacher"):
        code = [_text(c) for c in _cells(written / version / path.name) if c["cell_type"] == "code"]
        assert not [c for c in code if c.lstrip().startswith("# Claim check")], version


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_the_student_version_runs_without_the_solutions(written, path):
    # Nothing after a removed solution uses a name only that solution defined.
    def names(source, kind):
        tree = ast.parse("\n".join("pass" if line.lstrip().startswith(("%", "!")) else line
                                   for line in source.splitlines()))
        return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, kind)}

    kept = [_text(c) for c in _cells(written / "student" / path.name) if c["cell_type"] == "code"]
    defined_only_in_solutions = set().union(*(names(s, ast.Store) for s in _solution_code(path)))
    defined_only_in_solutions -= set().union(*(names(s, ast.Store) for s in kept))
    used = set().union(*(names(s, ast.Load) for s in kept))
    assert not used & defined_only_in_solutions, f"{path.name}: {used & defined_only_in_solutions}"


def test_references_resolve_to_numbers_and_notebooks(written):
    first = "\n".join(_text(c) for c in _cells(written / "student" / "01_sources.ipynb"))
    assert "\\tag{1.1}" in first and "eq. (1.1)" in first, "equations numbered and referenced"
    assert re.search(r"\*Fig\. 1\.1\.\* \S", first), "each figure followed by its numbered caption"
    assert "(Karel 2013)" in first, "citations as author and year"
    assert "](02_detectors.ipynb)" in first, "a chapter reference links to that chapter's notebook"
    url = student.published_url()
    assert url == "https://pilsencube.github.io/optical-attitude-book/"
    everything = "\n".join(_text(c) for p in CHAPTERS for c in _cells(written / "student" / p.name))
    assert "](../book/" not in everything and ".md)" not in everything, "links to the book's pages are absolute"
