"""Browser check of the built book: every page of _build/html in headless Chromium.

`make test` builds the book first and passes the browser as $CHROMIUM (tools/chromium.py finds or installs
one); by hand, run `make book` first, and the browser is looked up the same way, without installing.
"""
import functools
import re
import http.server
import threading
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

import chromium  # tools/chromium.py (pytest's pythonpath)

HTML = Path(__file__).resolve().parents[1] / "_build" / "html"
PAGES = sorted(
    p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
    if p.relative_to(HTML).parts[0] not in ("_static", "_sources")
) if HTML.is_dir() else []
CHAPTERS = ["book/intro.html", "notebooks/01_sources.html", "notebooks/02_detectors.html", "notebooks/03_noise.html",
            "notebooks/04_principles.html", "notebooks/05_azimuth_elevation.html", "notebooks/06_limits.html",
            "notebooks/07_real_cube.html", "notebooks/08_explorer.html", "notebooks/09_orbit.html",
            "notebooks/10_earth.html",
            "notebooks/reproduction.html", "book/errata.html", "book/references.html"]


@pytest.fixture(scope="module")
def server():
    assert HTML.is_dir(), "no _build/html: run `make book` first"
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    # A missing browser is a failure with one line that says how to get one, never a skip.
    error = None
    try:
        executable = chromium.require()
    except chromium.NotFound as e:
        error = f"no Chromium for the browser tests: {e}"
    if error:  # failed outside the except: pytest then shows this line alone, with no exception chain
        pytest.fail(error, pytrace=False)
    with sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=executable,
            args=["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"],
        )
        yield b
        b.close()


def test_every_chapter_was_built():
    missing = [c for c in CHAPTERS if c not in PAGES]
    assert not missing, f"pages missing from the build: {missing}"


def _is_local(url):
    return urlparse(url).hostname in ("127.0.0.1", None, "")


def _open(browser, server, page_path, width=1280):
    """The page at `width` px, every request to another host aborted and recorded in page.external."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    page.external = []

    def route(route):
        if urlparse(route.request.url).hostname == "127.0.0.1":
            route.continue_()
        else:
            page.external.append(route.request.url)
            route.abort()

    page.route("**/*", route)
    return page


def _goto(page, url):
    """Open url and wait until MathJax (deferred) has typeset, following a redirect (index.html's meta refresh)."""
    from playwright.sync_api import Error

    page.goto(url, wait_until="load")
    for _ in range(3):
        try:
            # A meta refresh navigates after "load": wait for its target, or the checks race the navigation.
            target = page.evaluate("""() => { const m = document.querySelector('meta[http-equiv="Refresh" i]');
                                              return m ? m.content.split('url=')[1] : null; }""")
            if target:
                page.wait_for_url(f"**/{target}", wait_until="load")
            page.evaluate("""() => (window.MathJax && MathJax.startup && MathJax.startup.promise)
                                   ? MathJax.startup.promise.then(() => true) : false""")
            return
        except Error as e:
            if "context was destroyed" not in str(e):
                raise
            page.wait_for_load_state("load")


@functools.lru_cache(maxsize=None)
def _ids(path):
    """The id attributes of a built page (read from the file: no navigation needed)."""
    return set(re.findall(r"""\sid=["']([^"']+)["']""", path.read_text(encoding="utf-8", errors="replace")))


def _target_file(url_path):
    path = HTML / unquote(url_path).lstrip("/")
    return path / "index.html" if url_path.endswith("/") or path.is_dir() else path


# Raw TeX that MathJax did not render: its delimiters, or a TeX command (\frac, \mathrm, ...).
RAW_TEX = re.compile(r"\\\(|\\\)|\\\[|\\\]|\$\$|\\[A-Za-z]{2,}")
# The rendered text of the article, less what is not prose: MathJax's output, code, scripts.
PROSE_JS = """() => {
    const article = document.querySelector('article') || document.body;
    const copy = article.cloneNode(true);
    copy.querySelectorAll('mjx-container, mjx-assistive-mml, pre, code, script, style, .cell_input')
        .forEach(e => e.remove());
    document.body.appendChild(copy);  // innerText needs it laid out
    copy.style.position = 'absolute'; copy.style.left = '-99999px';
    const text = copy.innerText;
    copy.remove();
    return text;
}"""


@pytest.fixture(scope="module")
def wide_view(server, browser):
    """Each page loaded once at 1280 px for both tests that read it there: page path -> what they find.

    test_page_renders_cleanly and test_code_and_tables_fit_the_column assert on the same load (a page's
    load and MathJax typesetting is most of either test's time)."""
    return functools.lru_cache(maxsize=None)(lambda page_path: _load_wide(browser, server, page_path))


def _load_wide(browser, server, page_path):
    """The page at 1280 px: ``problems`` (test_page_renders_cleanly's), ``wide`` (code blocks that scroll
    sideways) and ``tables`` (TABLES_JS) for test_code_and_tables_fit_the_column, ``images`` (how many
    img elements) and ``body`` (the body's text) for test_chapters_have_figures."""
    page = _open(browser, server, page_path)
    errors = []

    def on_console(msg):
        if msg.type != "error":
            return
        url = (msg.location or {}).get("url", "")
        if "Failed to load resource" in msg.text and not _is_local(url):
            return  # an external request: aborted, and reported below as one
        errors.append(f"{msg.text} ({url})")

    page.on("console", on_console)
    page.on("pageerror", lambda exc: errors.append(f"page error: {exc}"))
    failed_local = []
    page.on("requestfailed", lambda req: failed_local.append(req.url) if _is_local(req.url) else None)
    _goto(page, f"{server}/{page_path}")
    page.wait_for_timeout(200)
    problems = []

    # Everything a page loads ships with the book: it works offline.
    if page.external:
        problems.append(f"requests to other hosts: {sorted(set(page.external))}")

    title = page.title()
    if not title.strip():
        problems.append("empty <title>")
    heading = page.locator("main h1, article h1, h1").first
    if heading.count():
        h1 = heading.inner_text().strip().rstrip("#").strip()
        if h1.split("\n")[0][:30] not in title:
            problems.append(f"title {title!r} does not name the page ({h1!r})")

    images = page.eval_on_selector_all("img",
                                       "els => els.map(e => [e.currentSrc || e.src, e.complete && e.naturalWidth])")
    broken = [src for src, width in images if not width]
    if broken:
        problems.append(f"images not loaded: {broken}")

    # A traceback is an error on the page, unless it is the expected output of a docstring's Example (a doctest
    # block of the API reference, showing what a bad argument raises).
    text = page.evaluate("""() => { const copy = document.body.cloneNode(true);
                                    copy.querySelectorAll('.doctest').forEach(e => e.remove());
                                    return copy.textContent; }""")
    if "Traceback (most recent call last)" in text:
        problems.append("a Python traceback is on the page")
    outputs = " ".join(page.locator(".cell_output").all_inner_texts())
    if re.search(r"\|\s*[-\u2013\u2014]+\s*\|", outputs):
        problems.append("a Markdown table was printed as text")
    if page.locator(".output.traceback, .cell_output .error").count():
        problems.append("an error output")

    # Maths: all of it typeset by MathJax, none left as TeX in the text a reader sees.
    n_math = page.locator(".math").count()
    n_typeset = page.locator("mjx-container").count()
    if n_typeset < n_math:
        problems.append(f"{n_math} maths elements, only {n_typeset} typeset by MathJax")
    mathjax = page.eval_on_selector_all("script[src*='mathjax']", "els => els.map(e => e.src)")
    if not n_math and mathjax:
        problems.append(f"no maths on the page, yet it loads {mathjax}")
    if n_math and not all(_is_local(src) for src in mathjax):
        problems.append(f"MathJax not from the book: {mathjax}")
    raw = sorted({m.group(0) for m in RAW_TEX.finditer(page.evaluate(PROSE_JS))})
    if raw:
        problems.append(f"raw TeX in the rendered text: {raw}")

    # Every link into the book leads to a page that exists, and to an id on it.
    hrefs = page.eval_on_selector_all("a[href]", "els => els.map(e => e.href)")
    for href in sorted(set(hrefs)):
        url = urlparse(href)
        if url.scheme not in ("http", "https") or url.hostname != "127.0.0.1":
            continue
        target = _target_file(url.path)
        if not target.is_file():
            problems.append(f"link to a missing page: {href}")
        elif url.fragment and unquote(url.fragment) not in _ids(target):
            problems.append(f"link to a missing anchor: {href}")

    # Figures are sized for the column: none shrunk below 75 % of its natural width at 1280 px.
    shrunk = page.eval_on_selector_all("article img", """els => els
        .filter(e => e.naturalWidth > 0 && e.offsetParent !== null)
        .map(e => [e.currentSrc || e.src, e.clientWidth, e.naturalWidth])
        .filter(([src, shown, natural]) => shown < 0.75 * natural)""")
    for src, shown, natural in shrunk:
        problems.append(f"figure shown at {shown} of its {natural} px ({100 * shown / natural:.0f} %): {src}")

    if failed_local:
        problems.append(f"local requests failed: {failed_local}")
    if errors:
        problems.append(f"console errors: {errors}")
    wide = page.eval_on_selector_all("div.cell_input pre, .highlight pre", """els => els
        .filter(e => e.offsetParent !== null && e.scrollWidth > e.clientWidth + 1)
        .map(e => [e.scrollWidth, e.clientWidth,
                   e.innerText.split('\\n').reduce((a, b) => a.length > b.length ? a : b)])""")
    tables = page.evaluate(TABLES_JS)
    body = page.inner_text("body")
    page.close()
    return {"problems": problems, "wide": wide, "tables": tables, "images": len(images), "body": body}


@pytest.mark.parametrize("page_path", PAGES)
def test_page_renders_cleanly(wide_view, page_path):
    problems = wide_view(page_path)["problems"]
    assert not problems, f"{page_path}:\n  " + "\n  ".join(problems)


# Every table of the article: its own width, the width of the box it scrolls in (the innermost one that
# clips or scrolls), that box's overflow, whether a hint line stands above the box, and any "nan" cell.
TABLES_JS = """() => {
    const article = document.querySelector('article.bd-article') || document.querySelector('article');
    if (!article) return [];  // index.html: a redirect
    const right = article.getBoundingClientRect().right - parseFloat(getComputedStyle(article).paddingRight);
    return [...article.querySelectorAll('table')].filter(t => t.offsetParent !== null).map(t => {
        let box = t.parentElement;
        while (box !== article && getComputedStyle(box).overflowX === 'visible') box = box.parentElement;
        const hint = box.previousElementSibling;
        return {head: t.innerText.slice(0, 60).replace(/\\s+/g, ' '),
                tableRight: t.getBoundingClientRect().right, columnRight: right,
                scrollWidth: box.scrollWidth, clientWidth: box.clientWidth,
                overflow: getComputedStyle(box).overflowX,
                hint: !!(hint && hint.classList.contains('pc-scroll-hint')),
                nan: [...t.querySelectorAll('td, th')].map(c => c.innerText.trim())
                        .filter(text => /\\bnan\\b/i.test(text))};
    });
}"""


@pytest.mark.parametrize("page_path", PAGES)
def test_code_and_tables_fit_the_column(wide_view, page_path):
    wide, tables = wide_view(page_path)["wide"], wide_view(page_path)["tables"]  # the load at 1280 px
    assert not wide, f"{page_path}: code scrolls sideways at 1280 px:\n  " + "\n  ".join(
        f"{scroll} > {client} px: {line.strip()[:100]}" for scroll, client, line in wide)
    wide_tables = [t for t in tables if t["scrollWidth"] > t["clientWidth"] + 1
                   or t["tableRight"] > t["columnRight"] + 1]
    assert not wide_tables, f"{page_path}: tables wider than the column at 1280 px: " + "; ".join(
        f"{t['head']!r} ({t['scrollWidth']} > {t['clientWidth']} px)" for t in wide_tables)
    nan = [(t["head"], t["nan"]) for t in tables if t["nan"]]
    assert not nan, f"{page_path}: 'nan' in a rendered table (say undetermined, or —): {nan}"


@pytest.mark.parametrize("page_path", PAGES)
def test_phone_width_has_no_sideways_scroll(server, browser, page_path):
    # The page is no wider than the phone; a table wider than its column scrolls in its box, with a line
    # above it saying so (reading.js).
    page = _open(browser, server, page_path, width=390)
    _goto(page, f"{server}/{page_path}")
    page.wait_for_function("() => document.readyState === 'complete'")
    width = page.evaluate("document.documentElement.scrollWidth")
    culprits = [] if width <= 391 else page.evaluate("""() => [...document.querySelectorAll('body *')]
        .filter(e => e.getBoundingClientRect().right > 391 && e.offsetParent !== null)
        .filter(e => ![...e.children].some(c => c.getBoundingClientRect().right > 391))
        .slice(0, 5).map(e => e.tagName.toLowerCase() + '.' + [...e.classList].join('.'))""")
    tables = page.evaluate(TABLES_JS)
    # A figure keeps 520 px (labels ~8 px, not the ~5 px of a figure squeezed into the 358-px column).
    squeezed = page.eval_on_selector_all("article figure img", """els => els
        .filter(e => e.naturalWidth > 0 && e.offsetParent !== null)
        .filter(e => e.clientWidth < Math.min(520, e.naturalWidth) - 1)
        .map(e => [(e.getAttribute('src') || '').slice(-20), e.clientWidth, e.naturalWidth])""")
    page.close()
    assert width <= 391, f"{page_path}: {width} px wide at 390 px; widest: {culprits}"
    assert not squeezed, f"{page_path}: figures squeezed on a phone (shown, natural px): {squeezed}"
    for t in tables:
        if t["scrollWidth"] > t["clientWidth"] + 1:
            assert t["overflow"] in ("auto", "scroll"), f"{page_path}: {t['head']!r} is clipped, not scrolled"
            assert t["hint"], f"{page_path}: {t['head']!r} scrolls sideways with no line saying so"


def test_chapters_have_figures(wide_view):
    # Read from the pages' load at 1280 px (wide_view), not loaded again.
    for chapter in ("notebooks/01_sources.html", "notebooks/02_detectors.html", "notebooks/03_noise.html",
                    "notebooks/04_principles.html", "notebooks/05_azimuth_elevation.html"):
        assert wide_view(chapter)["images"] >= 4, f"{chapter}: expected its figures"
    assert "C.1/EPD sun/0" in wide_view("notebooks/reproduction.html")["body"]


def test_explorer_chapter_runs_without_a_kernel(server, browser):
    # tests/test_web.py drives this page's explorers against Python; here: they mount, and the kernel
    # explorer's launch buttons are there too.
    page = browser.new_page()
    page.goto(f"{server}/notebooks/08_explorer.html", wait_until="load")
    page.wait_for_function("[...document.querySelectorAll('[data-pilsencube-explorer]')].every(e => e.explorer)")
    assert page.locator("[data-pilsencube-explorer]").count() == 2
    state = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.set({yaw_deg: 90})")
    assert state["settings"]["yaw_deg"] == 90 and len(state["tps_C"]) == 6
    launch = page.locator("a[href*='mybinder.org'], a[href*='colab.research.google.com']")
    assert launch.count() >= 1, "no Binder/Colab launch button"
    page.close()
