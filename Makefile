# The README's two commands: `make book` and `make test`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: book pdf poppler test chromium mathjax lint dist lab student clean

# MathJax, served by the book itself (book/_ext/offline.py copies it into the build): from the npm
# registry into a git-ignored folder, never committed. Needs npm (Node.js).
MATHJAX_VERSION := 3.2.2
MATHJAX := $(VENV)/npm/node_modules/mathjax/es5/tex-chtml.js

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[test,book]"
	touch $@

# Every notebook executed (see _config.yml); a cell error or any Sphinx warning fails the build. The stamp is
# written only after a build that passed, and is older than any source of the book (a notebook, a page, the
# package, the configuration): `make test` right after `make book` does not execute the notebooks again.
BOOK_STAMP   := _build/html/.built
BOOK_SOURCES := $(shell find notebooks book pkg -type f -not -path '*/__pycache__/*' -not -path '*.egg-info/*' \
                  -not -path '*/.ipynb_checkpoints/*') _config.yml _toc.yml
book: $(BOOK_STAMP)
$(BOOK_STAMP): $(STAMP) $(MATHJAX) $(BOOK_SOURCES)
	rm -rf _build/html _build/.doctrees
	$(VENV)/bin/jupyter-book build . --warningiserror --nitpick --keep-going
	touch $@

# The book as one PDF (tools/pdf.py): the single-page HTML build, from the same executed notebooks as the HTML
# (its doctrees: nothing runs again), printed by Chromium; pdftotext (poppler-utils) finds each chapter's page.
PDF := _build/pdf/book.pdf
pdf: $(PDF)
$(PDF): $(BOOK_STAMP) tools/pdf.py | chromium poppler
	$(VENV)/bin/jupyter-book build . --builder singlehtml --warningiserror --keep-going
	CHROMIUM="$$(cat $(VENV)/chromium)" $(PY) tools/pdf.py
	cp $(PDF) _build/html/pilsencube-book.pdf  # published beside the HTML; the intro links to it

# poppler-utils (pdftotext, pdftoppm): from Debian when missing, as root (CI); otherwise say how to get it.
poppler:
	@command -v pdftotext >/dev/null || { [ "$$(id -u)" = 0 ] && apt-get update -qq && \
	  apt-get install -y -qq poppler-utils >/dev/null; } || { echo "make: pdftotext is needed: apt-get install poppler-utils"; exit 1; }

# The linter (its settings are pyproject.toml's [tool.ruff]).
lint: $(STAMP)
	$(VENV)/bin/ruff check .

# The wheel and the sdist, built as a user's pip would (an isolated environment) and checked by twine.
dist: $(STAMP)
	rm -rf _build/dist
	mkdir -p _build && $(PY) -m build --outdir _build/dist . > _build/dist.log 2>&1 || { cat _build/dist.log; exit 1; }
	$(VENV)/bin/twine check --strict _build/dist/*

mathjax: $(MATHJAX)
$(MATHJAX): Makefile
	@command -v npm >/dev/null || { echo "make: npm (Node.js) is needed to install MathJax for the book"; exit 1; }
	npm install --no-save --no-audit --no-fund --prefix $(VENV)/npm mathjax@$(MATHJAX_VERSION)
	touch $@

# The Chromium the browser tests drive: tools/chromium.py finds one, or installs one (Playwright, or apt as
# root), and prints its path. Looked up on every run, before the book, so that a missing one fails in seconds.
chromium: $(STAMP)
	$(PY) tools/chromium.py > $(VENV)/chromium

# All tests, including the book build (above) and the headless-Chromium check of its pages, the linter and
# the package's distributions.
test: chromium lint dist book pdf
	CHROMIUM="$$(cat $(VENV)/chromium)" $(PY) -m pytest -q

# The chapters as plain Jupyter notebooks (no MyST left as raw text) for a course: student/ without the
# solutions, teacher/ with them (tools/student.py).
student: $(STAMP)
	$(PY) tools/student.py

lab: $(STAMP)
	$(PY) -m pip install -q jupyterlab
	$(VENV)/bin/jupyter lab notebooks

clean:
	rm -rf _build student teacher
