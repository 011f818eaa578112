"""Write the chapters as plain Jupyter notebooks: student/ without the solutions, teacher/ with them.

`make student` runs this. The book's chapters are MyST notebooks: exercises, solutions and admonitions
are directives, cross-references are roles ({numref}, {ref}, {eq}, {term}, {cite}), and labels sit
above headings and equations. Plain Jupyter and Colab show all of that as raw text, so each chapter is
rewritten in plain Markdown: an exercise becomes a bold "Exercise 3.2 (title)" paragraph, an admonition
a quotation, a figure reference "Fig. 3.4" (each figure cell is followed by its numbered caption), an
equation reference "(3.1)" (the equation carries a \\tag), a citation "(Karel 2013)", a glossary term its
text, a chapter reference a link to that chapter's notebook, and a link to another page of the book a
link to the published book. The student's version leaves out every solution (from its
``solution-start`` to its ``solution-end``, code cells included); both leave out the book's hidden claim
checks (code cells that begin with ``# Claim check``), which only guard the prose at build time.

Usage: python tools/student.py [--out DIR]  (writes DIR/student and DIR/teacher; DIR defaults to the
repository's root).
"""
import argparse
import copy
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
CHAPTER = re.compile(r"^(\d\d)_\w+\.ipynb$")

FENCE = re.compile(r"^(`{3,}|:{3,})\{([\w-]+)\}\s*(.*)$")
OPTION = re.compile(r"^:([\w-]+):\s*(.*)$")
TARGET = re.compile(r"^\(([\w-]+)\)=\s*$")
HEADING = re.compile(r"^#+\s+(.*)$")
ROLE = re.compile(r"\{(numref|ref|eq|term|cite|doc)\}`([^`]*)`")
CODE_ROLE = re.compile(r"\{\{?(numref|ref|eq|term|cite)\}?\}`([^`]*)`")
EQUATION_LABEL = re.compile(r"^\$\$\s*\(([\w-]+)\)\s*$")
CLAIM_CHECK = "# Claim check"


def published_url():
    """The published book's address, from _config.yml's repository (github.com/OWNER/REPO)."""
    text = (ROOT / "_config.yml").read_text()
    owner, repo = re.search(r"^\s+url:\s*https://github\.com/([^/\s]+)/([^/\s]+?)/?\s*$", text, re.M).groups()
    return f"https://{owner}.github.io/{repo}/"


def bibliography_labels(path=ROOT / "book" / "references.bib"):
    """Citation key -> "Author Year" (one author, "A and B", or "A et al."), as the book cites."""
    labels = {}
    for entry in re.split(r"\n(?=@)", path.read_text()):
        key = re.match(r"@\w+\{([^,]+),", entry.strip())
        if not key:
            continue
        field = lambda name: re.search(rf"\b{name}\s*=\s*\{{(.*?)\}},?\s*\n", entry, re.S)  # noqa: E731
        authors = field("author")
        names = []
        for person in re.split(r"\s+and\s+", authors.group(1)) if authors else []:
            person = person.strip()
            last = person.split(",")[0] if "," in person else person.split()[-1]
            names.append(last.replace("{", "").replace("}", "").strip())
        who = (names[0] if len(names) == 1 else " and ".join(names) if len(names) == 2
               else f"{names[0]} et al." if names else key.group(1))
        year = field("year")
        labels[key.group(1)] = f"{who} {year.group(1) if year else ''}".strip()
    return labels


def _source(cell):
    return "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]


def _directives(text):
    """The opening fences of the directives in a Markdown text: (name, argument, option lines) in order."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        match = FENCE.match(line)
        if match:
            yield match.group(2), match.group(3), lines[i + 1:]


class Book:
    """What every chapter's cross-references resolve to: labels, titles and numbers across the chapters."""

    def __init__(self, paths):
        self.url = published_url()
        self.cite = bibliography_labels()
        self.titles = {}  # label -> (text, notebook file or None)
        self.numbers = {}  # label -> "3.2" (figures, equations, exercises)
        self.kind = {}  # label -> "Fig." | "Exercise" | "equation"
        for path in paths:
            chapter = int(CHAPTER.match(path.name).group(1))
            cells = json.loads(path.read_text())["cells"]
            figures = equations = exercises = 0
            for cell in cells:
                source = _source(cell)
                if cell["cell_type"] == "code":
                    name = cell.get("metadata", {}).get("mystnb", {}).get("figure", {}).get("name")
                    if name:
                        figures += 1
                        self.numbers[name], self.kind[name] = f"{chapter}.{figures}", "Fig."
                    continue
                lines = source.splitlines()
                for i, line in enumerate(lines):
                    target = TARGET.match(line)
                    if target:
                        heading = next((HEADING.match(x) for x in lines[i + 1:] if x.strip()), None)
                        if heading:
                            self.titles[target.group(1)] = (heading.group(1).strip(), path.name)
                    label = EQUATION_LABEL.match(line)
                    if label:
                        equations += 1
                        self.numbers[label.group(1)] = f"{chapter}.{equations}"
                        self.kind[label.group(1)] = "equation"
                for name, _, rest in _directives(source):
                    if name == "exercise":
                        exercises += 1
                        label = next((OPTION.match(x).group(2) for x in rest[:4]
                                      if OPTION.match(x) and OPTION.match(x).group(1) == "label"), None)
                        if label:
                            self.numbers[label], self.kind[label] = f"{chapter}.{exercises}", "Exercise"

    def role(self, name, text):
        """One role as plain Markdown."""
        shown, target = text, text
        explicit = re.match(r"^(.*?)\s*<([^<>]+)>$", text, re.S)
        if explicit:
            shown, target = explicit.groups()
        if name == "term":
            return shown
        if name == "cite":
            return "(" + "; ".join(self.cite.get(key.strip(), key.strip()) for key in target.split(",")) + ")"
        if name == "eq":
            return f"({self.numbers.get(target, target)})"
        if name == "numref":
            number = self.numbers.get(target, "?")
            if explicit:
                return shown.replace("%s", number).replace("{number}", number)
            return f"{self.kind.get(target, 'Fig.')} {number}"
        if name == "doc":
            return f"[{shown}]({self.url}{target.strip('/').replace('.md', '')}.html)"
        # ref: a chapter or a section of a chapter (a notebook here), or a page of the published book.
        if target in self.numbers:
            return f"{self.kind[target]} {self.numbers[target]}" if not explicit else shown
        title, notebook = self.titles.get(target, (None, None))
        if notebook:
            return f"[{shown if explicit else title}]({notebook})"
        page = {"run": "book/run.html", "glossary": "book/glossary.html", "teaching": "book/teaching.html"}
        if target.startswith("erratum-"):
            return f"[{shown}]({self.url}book/errata.html#{target})"
        if target in page:
            return f"[{shown if explicit else target.capitalize()}]({self.url}{page[target]})"
        return shown

    def inline(self, text):
        """Roles and links to the book's other pages, in running text."""
        text = ROLE.sub(lambda m: self.role(m.group(1), m.group(2)), text)
        text = re.sub(r"\]\((?:\.\./)?book/([\w-]+)\.md(#[\w-]+)?\)",
                      lambda m: f"]({self.url}book/{m.group(1)}.html{m.group(2) or ''})", text)
        return re.sub(r"\]\((?:\.\./notebooks/)?(\w+\.ipynb)(#[\w-]+)?\)",
                      lambda m: f"]({m.group(1)}{m.group(2) or ''})", text)


class Chapter:
    """One chapter's cells rewritten; ``with_solutions`` keeps the solutions (the teacher's version)."""

    def __init__(self, book, path, with_solutions):
        self.book, self.path, self.with_solutions = book, path, with_solutions
        self.chapter = int(CHAPTER.match(path.name).group(1))
        self.exercises = 0
        self.in_solution = False
        self.answer_due = False  # the student's version: an empty code cell for the answer, after the exercise

    def markdown(self, text):
        """A Markdown cell's text in plain Markdown (directives and labels resolved); '' if nothing is left."""
        out, lines, i = [], text.splitlines(), 0
        while i < len(lines):
            line = lines[i]
            fence = FENCE.match(line)
            if fence:
                marker, name, argument = fence.groups()
                end = next((j for j in range(i + 1, len(lines)) if lines[j].strip() == marker), len(lines))
                body = lines[i + 1:end]
                options = {}
                while body and OPTION.match(body[0]):
                    key, value = OPTION.match(body[0]).groups()
                    options[key] = value
                    body = body[1:]
                i = end + 1
                if name == "solution-start":
                    self.in_solution = True
                    self.answer_due = not self.with_solutions
                    if self.with_solutions:
                        label = argument.strip()
                        out.append(f"**Solution to Exercise {self.book.numbers.get(label, label)}**")
                    continue
                if name == "solution-end":
                    self.in_solution = False
                    if self.with_solutions:
                        out.append("---")
                    continue
                if self.in_solution and not self.with_solutions:
                    continue
                out.append(self.directive(name, argument, body))
                continue
            i += 1
            if self.in_solution and not self.with_solutions:
                continue
            if TARGET.match(line):
                continue
            label = EQUATION_LABEL.match(line)
            if label:
                out.append(f"\\tag{{{self.book.numbers.get(label.group(1), label.group(1))}}}")
                out.append("$$")
                continue
            out.append(self.book.inline(line))
        return "\n".join(out).strip("\n")

    def directive(self, name, argument, body):
        inner = self.markdown_block(body)
        if name == "exercise":
            self.exercises += 1
            title = f" ({self.book.inline(argument)})" if argument.strip() else ""
            return f"**Exercise {self.chapter}.{self.exercises}**{title}\n\n{inner}"
        if name == "solution":
            return f"**Solution**\n\n{inner}" if self.with_solutions else ""
        if name == "math":
            return f"$$\n{inner}\n$$"
        title = self.book.inline(argument).strip() or name.replace("-", " ").capitalize()
        quoted = "\n".join(f"> {x}" if x else ">" for x in inner.splitlines())
        return f"> **{title}**\n>\n{quoted}"

    def markdown_block(self, lines):
        """The body of a directive: converted on its own, without touching the solution gate."""
        saved, self.in_solution = self.in_solution, False
        try:
            return self.markdown("\n".join(lines))
        finally:
            self.in_solution = saved

    def cells(self, cells):
        out = []
        for cell in cells:
            source = _source(cell)
            if cell["cell_type"] == "code":
                if self.in_solution and not self.with_solutions:
                    continue
                if source.lstrip().startswith(CLAIM_CHECK):
                    continue
                code = copy.deepcopy(cell)
                code["outputs"], code["execution_count"] = [], None
                # A Markdown(...) output that writes a role ("{ref}`...`", "{{ref}}`...`" in an f-string).
                code["source"] = CODE_ROLE.sub(lambda m: self.book.role(m.group(1), m.group(2)), source)
                out.append(code)
                figure = cell.get("metadata", {}).get("mystnb", {}).get("figure", {})
                if figure.get("name"):
                    caption = self.book.inline(figure.get("caption", ""))
                    number = self.book.numbers[figure["name"]]
                    out.append(_markdown_cell(f"*Fig. {number}.* {caption}", cell.get("id")))
                continue
            text = self.markdown(source)
            if text:
                converted = copy.deepcopy(cell)
                converted["source"] = text
                out.append(converted)
            if self.answer_due:
                self.answer_due = False
                out.append({"cell_type": "code", "execution_count": None, "id": f"{cell.get('id', 'x')}-answer",
                            "metadata": {}, "outputs": [],
                            "source": f"# Exercise {self.chapter}.{self.exercises}: your answer\n"})
        return out


def _markdown_cell(text, near_id):
    return {"cell_type": "markdown", "id": f"{near_id or 'fig'}-caption", "metadata": {}, "source": text}


def chapters():
    return sorted(p for p in NOTEBOOKS.glob("*.ipynb") if CHAPTER.match(p.name))


def write(out_dir=ROOT):
    """Write out_dir/student/*.ipynb (no solutions) and out_dir/teacher/*.ipynb (with them); their paths."""
    paths = chapters()
    book = Book(paths)
    written = []
    for folder, with_solutions in (("student", False), ("teacher", True)):
        target = Path(out_dir) / folder
        target.mkdir(parents=True, exist_ok=True)
        for path in paths:
            notebook = json.loads(path.read_text())
            notebook["cells"] = Chapter(book, path, with_solutions).cells(notebook["cells"])
            for cell in notebook["cells"]:
                if isinstance(cell["source"], str):
                    cell["source"] = cell["source"].splitlines(keepends=True)
            (target / path.name).write_text(json.dumps(notebook, indent=1, ensure_ascii=False) + "\n")
            written.append(target / path.name)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT), help="folder to write student/ and teacher/ into")
    args = parser.parse_args(argv)
    for path in write(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
