"""Print the book to PDF: the single-page HTML build (`jupyter-book build . --builder singlehtml`), printed by
headless Chromium (the browser the tests already use), with a table of contents that gives each chapter's
page, chapters starting on a new page, page numbers in the footer and the PDF's outline (bookmarks).

`make pdf` runs this after the single-page build. Why Chromium and not LaTeX: the figures are SVG (LaTeX
needs a converter for each), the explorers are drawn by the page's own JavaScript (Chromium runs it and
prints the picture it draws), and Chromium is installed for the tests already; TeX Live is not.

Usage: python tools/pdf.py [SINGLEHTML_DIR] [OUT_PDF]  (defaults: _build/singlehtml, _build/pdf/book.pdf)
"""
import functools
import http.server
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import chromium  # tools/chromium.py

ROOT = Path(__file__).resolve().parents[1]

# The print layout: the book's text column alone, each chapter (a top-level section) on a new page, no
# toggles or buttons; solutions stay folded (the PDF is for reading and teaching; the HTML has them).
PRINT_CSS = """
@page { size: A4; margin: 16mm 15mm 18mm 15mm; }
html { font-size: 13px; }
.bd-header, .bd-sidebar-primary, .bd-sidebar-secondary, .bd-footer, .bd-footer-article, .prev-next-area,
.header-article, .bd-header-article, #pst-back-to-top, .headerlink, .toggle-button, .copybtn,
.skip-link, .pc-scroll-hint, .search-button-field, .theme-switch-button { display: none !important; }
.bd-main, .bd-content, .bd-article-container, .bd-article { max-width: none !important; width: auto !important;
  margin: 0 !important; padding: 0 !important; }
.bd-page-width { max-width: none !important; }
body { background: white; }
.bd-article .toctree-wrapper > section { break-before: page; }
figure, img, table, .pc-explorer, .admonition { break-inside: avoid; }
h1, h2, h3 { break-after: avoid; }
.pst-scrollable-table-container, .cell_output .output { overflow: visible !important; }
.bd-article figure img { min-width: 0 !important; max-width: 100% !important; }
a { color: inherit; text-decoration: none; }
pre { white-space: pre-wrap !important; }
#jb-print-toc li a { display: inline !important; }
.pc-toc-page { color: #555; }
"""

FOOTER = ('<div style="font-size:8px; width:100%; text-align:center; color:#555;">'
          '<span class="pageNumber"></span> / <span class="totalPages"></span></div>')


def _serve(folder):
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(folder)))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def _root_page(singlehtml):
    """The single page, copied to the build's top: Jupyter Book writes it at book/intro.html with links
    relative to the top (``_static/...``), which resolve only from there."""
    redirect = (singlehtml / "index.html").read_text()
    match = re.search(r"url=([^\"']+)", redirect)
    page = singlehtml / (match.group(1) if match else "index.html")
    target = singlehtml / "book.html"
    shutil.copyfile(page, target)
    return target.name


TOC_ENTRIES = "#jb-print-toc li.toctree-l1 > a"


def _chapter_titles(page):
    """The entries of the printed table of contents, as the page shows them."""
    return page.evaluate(f"() => [...document.querySelectorAll('{TOC_ENTRIES}')].map(a => a.innerText.trim())")


def _pages_of(pdf, titles):
    """title -> the page (1-based) whose line reads just that title, in order, outside the contents' pages."""
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout
    lines = [{re.sub(r"\s+", " ", line).strip() for line in page.splitlines()} for page in text.split("\f")]
    contents = {n for n, page in enumerate(lines) if len(page & set(titles)) >= 3}
    found, start = {}, (max(contents) + 1) if contents else 0
    for title in titles:
        number = next((n for n in range(start, len(lines)) if title in lines[n]), None)
        if number is not None:
            found[title], start = number + 1, number
    return found


def print_book(singlehtml=ROOT / "_build" / "singlehtml", out=ROOT / "_build" / "pdf" / "book.pdf"):
    """Print the single-page build to ``out``; returns its path."""
    from playwright.sync_api import sync_playwright

    singlehtml, out = Path(singlehtml), Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    name = _root_page(singlehtml)
    httpd = _serve(singlehtml)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium.require(),
                                        args=["--headless", "--no-sandbox", "--disable-gpu"])
            page = browser.new_page(viewport={"width": 760, "height": 1000})
            page.goto(f"http://127.0.0.1:{httpd.server_address[1]}/{name}", wait_until="load")
            page.evaluate("""() => (window.MathJax && MathJax.startup && MathJax.startup.promise)
                                   ? MathJax.startup.promise.then(() => true) : false""")
            page.add_style_tag(content=PRINT_CSS)
            page.emulate_media(media="print")
            page.wait_for_timeout(500)
            options = dict(format="A4", print_background=True, display_header_footer=True,
                           header_template="<span></span>", footer_template=FOOTER, outline=True, tagged=True)
            titles = _chapter_titles(page)
            with tempfile.TemporaryDirectory() as tmp:
                first = Path(tmp) / "first.pdf"
                page.pdf(path=str(first), **options)
                numbers = _pages_of(first, titles)
            # The contents with each entry's page (one line each, so no page moves).
            page.evaluate("""([numbers, selector]) => {
                for (const a of document.querySelectorAll(selector)) {
                    const n = numbers[a.innerText.trim()];
                    if (n) { const s = document.createElement('span'); s.className = 'pc-toc-page';
                             s.textContent = ` · p. ${n}`; a.after(s); }
                }
            }""", [numbers, TOC_ENTRIES])
            page.pdf(path=str(out), **options)
            browser.close()
    finally:
        httpd.shutdown()
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    out = print_book(*(Path(a) for a in argv[:2]))
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
