# Jupyter Book 1.x configuration. Every notebook is executed on every build; any error fails it.
title: "PilsenCUBE: optical attitude determination"
author: The PilsenCUBE book developers
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [".venv", "_build", "student", "teacher", ".pytest_cache", ".git", ".ci", "**.ipynb_checkpoints", "README.md", "tests", "pkg", "benchmarks"]

execute:
  execute_notebooks: force
  timeout: 900
  allow_errors: false
  stderr_output: remove-warn

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence, deflist]

bibtex_bibfiles:
  - book/references.bib

# Where the book's source lives: the launch buttons open its notebooks with live kernels.
repository:
  url: https://github.com/pilsencube/optical-attitude-book
  branch: main

launch_buttons:
  notebook_interface: classic
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com

html:
  favicon: book/favicon.png
  use_repository_button: false
  use_issues_button: false
  home_page_in_navbar: true
  # On every page: the licences (tests/test_publish.py checks them against pyproject.toml).
  extra_footer: |
    <p>Text and figures: <a href="https://creativecommons.org/licenses/by/4.0/">CC BY 4.0</a>.
    Code: BSD 3-Clause. Cite with the repository's CITATION.cff.</p>

sphinx:
  # autodoc + numpydoc: the API reference (book/api/) from the package's numpydoc docstrings.
  extra_extensions: [sphinx_exercise, sphinx_togglebutton, sphinx.ext.autodoc, numpydoc]
  local_extensions:
    unique_scripts: book/_ext
    offline: book/_ext  # MathJax from the book itself; no widget state, no CDN links (see its docstring)
    reading: book/_ext  # book/_ext/static/reading.css: code fits the column, inline code wraps on phones
    author_year_bibliography: book/_ext  # author-year labels in the reference list (book/references.md)
    print_pdf: book/_ext  # the single-page HTML that make pdf prints: hidden code cells left out
  config:
    html_extra_path: ["book/_extra"]  # favicon.ico at the root, for pages without a <link rel=icon>
    html_context:
      default_mode: light
    bibtex_reference_style: author_year
    nb_execution_raise_on_error: true
    nb_render_markdown_format: myst  # tables in Markdown outputs
    nb_execution_show_tb: true
    html_show_copyright: false
    suppress_warnings: ["mystnb.unknown_mime_type"]
    numpydoc_show_class_members: false  # a class's methods are documented once, under it
    numpydoc_class_members_toctree: false
    add_module_names: false
    html_use_index: false  # no genindex page: the API reference's pages and the search are the index
    autodoc_member_order: bysource
    # The book builds offline: numpy's, scipy's, ... inventories cannot be fetched, so references to their
    # objects in the docstrings' types stay plain text; every pilsencube reference must resolve.
    nitpick_ignore_regex:
      - ["py:.*", "(numpy|scipy|matplotlib|skyfield|sgp4|IPython|ipywidgets)([.].*)?"]
