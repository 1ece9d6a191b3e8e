"""Small Sphinx fixes for the book, loaded through ``sphinx.local_extensions`` in ``_config.yml``.

- Every page gets each of its scripts once.  sphinx-togglebutton and sphinx-thebe register their
  inline scripts twice (once with the file name None, once with ''), and the second copy of
  thebe's ``const`` declarations throws in the browser.
- The repository root and ``tests/package/`` are importable, so the test-suite page can document ``tests.*``.
"""
import sys
from pathlib import Path

# The repository: the folder above this one, or above the course edition's copy of it.
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "horn" / "__init__.py").is_file())
for folder in (ROOT, ROOT / "tests" / "package"):   # the package tests import their own conftest
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))


def _unique_scripts(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = (script.filename or "", script.priority, tuple(sorted(script.attributes.items())))
        if key not in seen:
            seen.add(key)
            unique.append(script)
    scripts[:] = unique


def setup(app):
    # Early: html-page-context stops at the first handler that returns a template name.
    app.connect("html-page-context", _unique_scripts, priority=100)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
