"""Small Sphinx fixes for the book, loaded through ``sphinx.local_extensions`` in ``_config.yml``.

- Every page gets each of its scripts once.  sphinx-togglebutton and sphinx-thebe register their
  inline scripts twice (once with the file name None, once with ''), and the second copy of
  thebe's ``const`` declarations throws in the browser.
- The repository root and ``tests/package/`` are importable, so the test-suite page can document ``tests.*``.
- A bibliography is a list of list items.  docutils marks each entry ``role="doc-biblioentry"``,
  a role that DPUB-ARIA 1.1 deprecates; under ``role="list"`` its entries are then no list items.
"""
import sys
from pathlib import Path

from docutils import nodes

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


def _visit_citation(self, node):
    """docutils' own ``visit_citation`` (0.21), but each entry is ``role="listitem"``."""
    if not isinstance(node.previous_sibling(), type(node)):
        self.body.append('<div role="list" class="citation-list">\n')
    self.body.append(self.starttag(node, "div", classes=[node.tagname], role="listitem"))


def setup(app):
    # Early: html-page-context stops at the first handler that returns a template name.
    app.connect("html-page-context", _unique_scripts, priority=100)
    # docutils' depart_citation closes the entry, and the list after the last one.
    app.add_node(nodes.citation, override=True, html=(_visit_citation, None))
    return {"parallel_read_safe": True, "parallel_write_safe": True}
