"""The built book as its readers see it: every page of both editions, in Chromium, at 1280 and 390 px.

``make browser`` (after ``make book`` and ``make student``).  Playwright drives Debian's
``chromium``; each edition is served on 127.0.0.1 and every request to any other host is blocked,
so MathJax and everything else must come from the book itself.  On every page, at both widths,
the test fails if:

- the rendered text outside code blocks and typeset math contains TeX (``$``, ``\\mathbf`` ...);
- an equation whose source has ``\\tag{N}`` is not a display showing "(N)";
- a theorem box for eq N does not show N in its title, or any box shows a number of its own;
- MathJax reports an error, or the console logs one;
- an element overflows the viewport, or is clipped, without a horizontal scroll container;
- a figure's alt text is empty or a file name, or its image has fewer than 1.5 pixels per CSS pixel;
- a request goes to a host other than localhost;
- a proof cell or a numeric-check cell lacks its label, or the page shows two search fields;
- fewer equations are typeset than the page's source holds, or a Sphinx error box shows.

Internal links and images must resolve, and the proof ledger must list eqs 1-29.  Screenshots of
every page at both widths go to ``_build/screenshots/<edition>/``.
"""
import functools
import http.server
import os
import re
import shutil
import threading
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parent.parent
EDITIONS = {"book": ROOT / "_build" / "html", "course": ROOT / "_build" / "student" / "_build" / "html"}
# make student reads only the course edition (BROWSER_EDITIONS=course); make browser reads both.
EDITIONS = {k: v for k, v in EDITIONS.items() if k in os.environ.get("BROWSER_EDITIONS", "book,course").split(",")}
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# Chromium itself resolves no host but localhost, so nothing from outside can load; the test also
# records every request to another host, and fails on it.
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1"]
WIDTHS = {"desktop": 1280, "phone": 390}
INSPECT = (Path(__file__).parent / "inspect_page.js").read_text(encoding="utf-8")

# A missing book or browser is a failure, never a skip: a green run must mean the pages were read.
for _edition, _html in EDITIONS.items():
    if not _html.is_dir():
        pytest.fail(f"{_html.relative_to(ROOT)} does not exist: build the {_edition} first "
                    "(make book, make student)", pytrace=False)
if CHROMIUM is None:
    pytest.fail("chromium is not installed (Debian: apt-get install chromium)", pytrace=False)


def pages_of(html):
    """Every page a reader reads: not Sphinx's own (search, index, module source) nor redirects."""
    return sorted(p.relative_to(html).as_posix() for p in html.rglob("*.html")
                  if not p.relative_to(html).parts[0].startswith("_") and p.name not in ("genindex.html", "search.html")
                  and 'http-equiv="Refresh"' not in p.read_text(encoding="utf-8")[:2000])


PAGES = [(edition, page) for edition, html in EDITIONS.items() for page in pages_of(html)]


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def servers():
    running, urls = [], {}
    for edition, html in EDITIONS.items():
        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(html)))
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        running.append(httpd)
        urls[edition] = f"http://127.0.0.1:{httpd.server_address[1]}"
    yield urls
    for httpd in running:
        httpd.shutdown()


@pytest.fixture(scope="module")
def browser():
    with sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        yield chromium
        chromium.close()


def read_page(browser, url, width):
    """Load ``url`` at ``width`` CSS px, no other host reachable; what the reader sees."""
    context = browser.new_context(viewport={"width": width, "height": 900}, device_scale_factor=1)
    blocked, console = [], []

    def request(r):
        if not r.url.startswith(("data:", "blob:")) and urlsplit(r.url).hostname not in ("127.0.0.1", "localhost"):
            blocked.append(r.url)

    page = context.new_page()
    page.on("request", request)
    page.on("console", lambda m: console.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: console.append(str(e)))
    page.goto(url, wait_until="load")
    if page.locator("script[src*='mathjax']").count():
        page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30_000)
    seen = page.evaluate(INSPECT)
    seen.update(blocked=blocked, console=console)
    return context, page, seen


def problems(seen, source):
    found = []
    for key, what in [("tex", "raw TeX in the text"), ("tags", "equation labels"), ("boxes", "theorem boxes"),
                      ("mathErrors", "MathJax errors"), ("figures", "figures"), ("console", "console errors"),
                      ("cellLabels", "proof and check cells"),
                      ("bareRefs", "links to theorem boxes that show only the kind of box"),
                      ("blocked", "requests to other hosts")]:
        if seen[key]:
            found.append(f"{what}: " + "; ".join(map(str, seen[key][:8])))
    if seen["overflowCount"] or seen["pageWidth"] > seen["viewport"] + 1:
        found.append(f"{seen['overflowCount']} elements overflow a {seen['viewport']}-px viewport (page "
                     f"{seen['pageWidth']} px wide): " + "; ".join(seen["overflow"][:6]))
    sources = len(re.findall(r'class="math notranslate nohighlight"', source))
    if seen["typeset"] < sources:
        found.append(f"only {seen['typeset']} of {sources} equations typeset")
    if seen["searchFields"] > 1:
        found.append(f"{seen['searchFields']} search fields")
    if seen["errorBoxes"]:
        found.append(f"{seen['errorBoxes']} Sphinx error boxes")
    return found


def test_both_editions_have_their_pages():
    for edition, html in EDITIONS.items():
        pages = pages_of(html)
        assert "book/00-intro.html" in pages and "book/18-proof-ledger.html" in pages and len(pages) >= 15, edition


#: What in a page leads to the full notebooks, solutions included: download, launch and repository buttons.
TO_THE_SOLUTIONS = ("dropdown-download-buttons", "colab.research.google.com", "mybinder.org", "github.com/horn-book")


@pytest.mark.skipif("course" not in EDITIONS, reason="the course edition is not being read")
def test_the_course_edition_has_no_way_to_the_solutions():
    html = EDITIONS["course"]
    for page in pages_of(html):
        text = (html / page).read_text(encoding="utf-8")
        found = [marker for marker in TO_THE_SOLUTIONS if marker in text]
        assert not found, f"course {page} links to the full notebooks: {found}"
        assert "solution-start" not in text and "BEGIN SOLUTION" not in text, page
    if "book" in EDITIONS:      # the full book keeps its buttons, so the markers do find them
        text = (EDITIONS["book"] / "book" / "06-baseline.html").read_text(encoding="utf-8")
        assert all(marker in text for marker in TO_THE_SOLUTIONS[:3])


@pytest.mark.skipif("book" not in EDITIONS, reason="the full book is not being read")
def test_assignments_number_the_exercises_as_the_book_shows_them():
    import sys
    sys.path.insert(0, str(ROOT / "tools"))
    import course
    shown = {}
    for page in pages_of(EDITIONS["book"]):
        text = (EDITIONS["book"] / page).read_text(encoding="utf-8")
        for label, number in re.findall(r'<div class="exercise admonition" id="([\w-]+)">\s*'
                                        r'<p class="admonition-title"><span class="caption-number">Exercise (\d+)', text):
            shown[label] = int(number)
    assert len(shown) >= 30 and shown == course.exercise_numbers()


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("edition, page", PAGES)
def test_page_as_a_reader_sees_it(edition, page, width, browser, servers):
    context, tab, seen = read_page(browser, f"{servers[edition]}/{page}", WIDTHS[width])
    try:
        shot = SHOTS / edition / f"{Path(page).stem}-{WIDTHS[width]}.png"
        shot.parent.mkdir(parents=True, exist_ok=True)
        tab.screenshot(path=str(shot), full_page=True)
    finally:
        context.close()
    found = problems(seen, (EDITIONS[edition] / page).read_text(encoding="utf-8"))
    assert not found, f"{edition}/{page} at {WIDTHS[width]} px:\n  " + "\n  ".join(found)


@functools.lru_cache(maxsize=None)
def ids_of(path):
    return set(re.findall(r'\bid="([^"]+)"', path.read_text(encoding="utf-8")))


@pytest.mark.parametrize("edition, page", PAGES)
def test_internal_links_and_images_resolve(edition, page):
    path = EDITIONS[edition] / page
    html = path.read_text(encoding="utf-8")
    broken = []
    for attr, target in re.findall(r'\b(href|src)="([^"]+)"', html):
        parts = urlsplit(target)
        if parts.scheme or target.startswith(("//", "mailto:", "javascript:")):
            continue
        dest = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
        if dest.is_dir():
            dest = dest / "index.html"
        if not dest.exists():
            broken.append(target)
        elif parts.fragment and dest.suffix == ".html" and unquote(parts.fragment) not in ids_of(dest):
            broken.append(target)
    assert not broken, f"broken internal links or images: {sorted(set(broken))[:10]}"


@pytest.mark.parametrize("edition", EDITIONS)
def test_proof_ledger_lists_every_equation(edition, browser, servers):
    context, _, seen = read_page(browser, f"{servers[edition]}/book/18-proof-ledger.html", WIDTHS["desktop"])
    context.close()
    rows = [int(x) for x in seen["ledger"] if x.isdigit()]
    assert sorted(rows) == list(range(1, 30))
    assert "unestablished" not in seen["text"], "the ledger shows a statement that execution did not establish"
