"""The built book, opened page by page in headless Chromium (make browser, after make book).

Serves _build/html on 127.0.0.1, loads every page, lets MathJax run, and fails if an equation is
left untypeset or MathJax reports an error, a page shows a Sphinx error box, an internal link or
image is broken, or the proof ledger misses an equation.  Saves screenshots of a few pages under
_build/screenshots/ for review.
"""
import functools
import http.server
import re
import shutil
import subprocess
import threading
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parent.parent
HTML = ROOT / "_build" / "html"
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars"]
PAGES = sorted(p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
               if not p.relative_to(HTML).parts[0].startswith("_"))

# A missing book or browser is a failure, never a skip: a green run must mean the pages were read.
if not HTML.is_dir():
    pytest.fail(f"{HTML.relative_to(ROOT)} does not exist: build the book first (make book)", pytrace=False)
if CHROMIUM is None:
    pytest.fail("chromium is not installed (Debian: apt-get install chromium)", pytrace=False)


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def server():
    handler = functools.partial(_Quiet, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


def chromium(url, tmp_path, *extra):
    profile = tmp_path / "profile"
    out = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "--virtual-time-budget=20000",
                          *extra, url], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout


@functools.lru_cache(maxsize=None)
def ids_of(path):
    return set(re.findall(r'\bid="([^"]+)"', path.read_text(encoding="utf-8")))


def test_there_are_pages():
    assert "book/intro.html" in PAGES and "book/proof-ledger.html" in PAGES and len(PAGES) >= 15


@pytest.mark.parametrize("page", PAGES)
def test_page_typesets_and_has_no_errors(page, server, tmp_path):
    dom = chromium(f"{server}/{page}", tmp_path, "--dump-dom")
    assert "</html>" in dom
    errors = re.findall(r'data-mjx-error="([^"]*)"', dom)
    assert not errors, f"MathJax errors: {errors}"
    untypeset = re.findall(r'<(?:span|div) class="math[^"]*"[^>]*>\s*(\\[(\[]|\$\$?)', dom)
    assert not untypeset, f"{len(untypeset)} equations left untypeset"
    math_sources = len(re.findall(r'class="math notranslate nohighlight"', (HTML / page).read_text(encoding="utf-8")))
    assert dom.count("<mjx-container") >= math_sources
    assert 'class="system-message"' not in dom and 'class="problematic"' not in dom, "a Sphinx error box"


@pytest.mark.parametrize("page", PAGES)
def test_internal_links_and_images_resolve(page):
    path = HTML / page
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


def test_proof_ledger_lists_every_equation(server, tmp_path):
    dom = chromium(f"{server}/book/proof-ledger.html", tmp_path, "--dump-dom")
    rows = re.findall(r"<tr[^>]*>\s*<td[^>]*>\s*(?:<p>)?\s*(\d+)\s*(?:</p>)?\s*</td>", dom)
    assert sorted(map(int, rows)) == list(range(1, 30))
    assert "missing" not in dom


@pytest.mark.parametrize("page, height", [("book/intro.html", 1600), ("book/baseline.html", 1600),
                                          ("book/solutions.html", 9000)])     # tall enough for the figure
def test_screenshots_for_review(page, height, server, tmp_path):
    SHOTS.mkdir(parents=True, exist_ok=True)
    shot = SHOTS / (Path(page).stem + ".png")
    chromium(f"{server}/{page}", tmp_path, f"--screenshot={shot}", f"--window-size=1280,{height}")
    assert shot.exists() and shot.stat().st_size > 20_000
