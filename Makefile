# The README's two commands: `make book` and `make test`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: book test chromium mathjax lab student clean

# MathJax, served by the book itself (book/_ext/offline.py copies it into the build): from the npm
# registry into a git-ignored folder, never committed. Needs npm (Node.js).
MATHJAX_VERSION := 3.2.2
MATHJAX := $(VENV)/npm/node_modules/mathjax/es5/tex-chtml.js

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[test,book]"
	touch $@

# Every notebook executed (see _config.yml); a cell error or any Sphinx warning fails the build.
book: $(STAMP) $(MATHJAX)
	rm -rf _build/html _build/.doctrees
	$(VENV)/bin/jupyter-book build . --warningiserror --nitpick --keep-going

mathjax: $(MATHJAX)
$(MATHJAX): Makefile
	@command -v npm >/dev/null || { echo "make: npm (Node.js) is needed to install MathJax for the book"; exit 1; }
	npm install --no-save --no-audit --no-fund --prefix $(VENV)/npm mathjax@$(MATHJAX_VERSION)
	touch $@

# The Chromium the browser tests drive: tools/chromium.py finds one, or installs one (Playwright, or apt as
# root), and prints its path. Looked up on every run, before the book, so that a missing one fails in seconds.
chromium: $(STAMP)
	$(PY) tools/chromium.py > $(VENV)/chromium

# All tests, including the book build (above) and the headless-Chromium check of its pages.
test: chromium book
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
