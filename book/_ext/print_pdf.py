"""The single-page HTML that `make pdf` prints (tools/pdf.py): what myst-nb's HTML leaves out for it.

myst-nb renders a hidden code cell (``hide-input``) as a ``<details>`` toggle, for the ``html`` builder
only: the ``singlehtml`` builder stops on the unknown node. In the printed book such a cell's source is
left out altogether (a page cannot be expanded on paper), its output stays.
"""
from docutils import nodes
from myst_nb.sphinx_ import HideCodeCellNode


def _skip(self, node):
    raise nodes.SkipNode


def setup(app):
    app.add_node(HideCodeCellNode, override=True, singlehtml=(_skip, None))
    return {"parallel_read_safe": True, "parallel_write_safe": True}
