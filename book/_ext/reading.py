"""The book's reading layout: static/reading.css and static/reading.js on every page (what each changes, and
why, is in the file)."""
from pathlib import Path

STATIC = Path(__file__).resolve().parent / "static"


def _add_static(app, config):
    config.html_static_path.append(str(STATIC))


def setup(app):
    app.connect("config-inited", _add_static)
    app.add_css_file("reading.css")
    app.add_js_file("reading.js", type="module")
    return {"parallel_read_safe": True, "parallel_write_safe": True}
