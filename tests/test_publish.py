"""The book is published (GitHub Pages workflow) and launchable (Binder, Colab) from one repository URL."""
import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / ".github" / "workflows" / "pages.yml"


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "_config.yml").read_text())


@pytest.fixture(scope="module")
def workflow():
    return yaml.safe_load(WORKFLOW.read_text())


def _steps(workflow):
    return [step for job in workflow["jobs"].values() for step in job.get("steps", [])]


def _uses(workflow):
    return [step["uses"].split("@")[0] for step in _steps(workflow) if "uses" in step]


def test_pages_workflow_builds_on_push_to_main(workflow):
    triggers = workflow.get("on", workflow.get(True))  # YAML 1.1 reads a bare `on` as True
    assert "main" in triggers["push"]["branches"]
    runs = [step.get("run", "") for step in _steps(workflow)]
    assert any(re.search(r"(^|\s)make book(\s|$)", run) for run in runs), f"no step runs `make book`: {runs}"
    setup_python = next(s for s in _steps(workflow) if s.get("uses", "").startswith("actions/setup-python@"))
    assert str(setup_python["with"]["python-version"]) == "3.11"
    assert "actions/setup-node" in _uses(workflow), "make book needs npm (MathJax)"


def test_pages_workflow_deploys_the_built_html(workflow):
    uses = _uses(workflow)
    for action in ("actions/configure-pages", "actions/upload-pages-artifact", "actions/deploy-pages"):
        assert action in uses, f"{action} not used: {uses}"
    upload = next(s for s in _steps(workflow) if s.get("uses", "").startswith("actions/upload-pages-artifact@"))
    assert upload["with"]["path"].rstrip("/") == "_build/html"
    assert workflow["permissions"]["pages"] == "write" and workflow["permissions"]["id-token"] == "write"
    assert workflow["concurrency"]["group"]


def test_readme_names_the_repository_of_config(config):
    url = config["repository"]["url"].rstrip("/")
    branch = config["repository"]["branch"]
    owner, name = re.fullmatch(r"https://github\.com/([^/]+)/([^/]+)", url).groups()
    readme = (ROOT / "README.md").read_text()
    named = set()
    for pattern in (r"https://github\.com/([\w.-]+)/([\w.-]+)",
                    r"https://mybinder\.org/v2/gh/([\w.-]+)/([\w.-]+)/([\w.-]+)",
                    r"https://colab\.research\.google\.com/github/([\w.-]+)/([\w.-]+)/blob/([\w.-]+)",
                    r"https://([\w-]+)\.github\.io/([\w.-]+)"):
        for match in re.finditer(pattern, readme):
            named.add(match.group(0))
            assert (match.group(1), match.group(2).rstrip(".")) == (owner, name), \
                f"README's {match.group(0)} is not {url} of _config.yml"
            if match.lastindex == 3:
                assert match.group(3) == branch, f"README's {match.group(0)}: branch is not {branch}"
    assert f"{url} " in readme or f"{url})" in readme or f"{url}\n" in readme, f"README does not name {url}"
    assert any("mybinder.org" in u for u in named) and any("colab" in u for u in named), named


def test_launch_buttons_use_the_repository(config):
    assert config["launch_buttons"]["binderhub_url"] and config["launch_buttons"]["colab_url"]
    assert config["repository"]["url"].startswith("https://github.com/")


def test_binder_has_python_311_and_installs_the_package():
    assert (ROOT / "binder" / "runtime.txt").read_text().strip() == "python-3.11"
    post_build = (ROOT / "binder" / "postBuild").read_text()
    assert post_build.startswith("#!") and re.search(r"pip install .*-e \"?\.\[book\]", post_build)
    assert (ROOT / "binder" / "postBuild").stat().st_mode & 0o111, "postBuild is not executable"


def test_notebooks_and_pages_name_the_repository_of_config(config):
    """The Colab install cells (pip install from git+https://github.com/...) name the same repository."""
    url = config["repository"]["url"].rstrip("/")
    sources = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted((ROOT / "book").glob("*.md"))
    others = {(path.relative_to(ROOT).as_posix(), m.group(0)) for path in sources
              for m in re.finditer(r"git\+(https://github\.com/[\w.-]+/[\w-]+(?:\.[\w-]+)*)", path.read_text())
              if m.group(1).removesuffix(".git") != url}  # links to other projects' repositories are fine
    assert not others, f"installs from a repository other than _config.yml's {url}: {sorted(others)}"


def _pyproject():
    import tomllib

    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_licences_are_named_and_shipped():
    project = _pyproject()["project"]
    assert project["license"] == "BSD-3-Clause AND CC-BY-4.0"
    for name in project["license-files"]:
        assert (ROOT / name).is_file(), name
    assert "Redistribution and use in source and binary forms" in (ROOT / "LICENSE").read_text()
    assert "Attribution 4.0 International" in (ROOT / "LICENSE-CONTENT").read_text()
    footer = re.search(r"extra_footer: \|\n((?:    .*\n)+)", (ROOT / "_config.yml").read_text()).group(1)
    assert "CC BY 4.0" in footer and "BSD 3-Clause" in footer


def test_the_version_is_set_once_and_followed():
    from importlib import metadata

    import pilsencube

    version = _pyproject()["project"]["version"]
    assert pilsencube.__version__ == metadata.version("pilsencube") == version
    assert not re.search(r'__version__ = "\d+\.\d+', (ROOT / "pkg" / "pilsencube" / "__init__.py").read_text())
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["version"] == version and citation["cff-version"] == "1.2.0"
    assert citation["repository-code"] == yaml.safe_load((ROOT / "_config.yml").read_text())["repository"]["url"]
    assert any(r["type"] == "thesis" and r["year"] == 2013 for r in citation["references"])
    assert re.search(rf"^## {re.escape(version)}\b", (ROOT / "CHANGELOG.md").read_text(), flags=re.M)
    for page in ("README.md", "book/intro.md"):
        text = (ROOT / page).read_text()
        assert "CITATION.cff" in text and "CC BY 4.0" in text, page


def _make(*args):
    import subprocess

    return subprocess.run(["make", "-n", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout


def test_make_test_lints_and_checks_the_distributions():
    plan = _make("-W", "pyproject.toml", "test")  # as if the project changed: every step of make test
    assert "ruff check" in plan and "-m build" in plan and "twine check --strict" in plan


def test_the_book_is_built_again_only_when_a_source_changed():
    # make test runs right after a build of the book (its own, or make book's): nothing changed since.
    assert (ROOT / "_build" / "html" / ".built").is_file(), "no passing build: run make book"
    assert "jupyter-book build" not in _make("book"), "make book would execute the notebooks again"
    for source in ("notebooks/01_sources.ipynb", "book/intro.md", "pkg/pilsencube/scene.py", "_config.yml"):
        assert "jupyter-book build" in _make("-W", source, "book"), f"a change to {source} would not rebuild"


def test_pages_workflow_publishes_the_pdf_beside_the_html(workflow):
    runs = [step.get("run", "") for step in _steps(workflow)]
    assert any(re.search(r"(^|\s)make pdf(\s|$)", run) for run in runs), "no step runs `make pdf`"
    assert "_build/html/pilsencube-book.pdf" in (ROOT / "Makefile").read_text()
    assert "href=\"../pilsencube-book.pdf\"" in (ROOT / "book" / "intro.md").read_text()


def test_readme_names_every_make_target_a_reader_runs():
    readme = (ROOT / "README.md").read_text()
    for target in ("make book", "make test", "make pdf", "make student", "make lab"):
        assert target in readme, f"the README does not say what `{target}` does"
