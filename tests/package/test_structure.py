"""The package's structure: one module per chapter, private names stay in their module, no name hides a module."""
import ast
import re
from pathlib import Path

import horn

HORN = Path(horn.__file__).parent
BOOK = HORN.parent / "book"
TESTS = HORN.parent / "tests" / "package"
#: Helper modules every chapter module may use, the layer of checks and the written-out formulas.
SHARED = {"_validate", "_kernel", "_elementwise"}


def _modules():
    return sorted(p for p in HORN.glob("*.py") if p.stem != "__init__")


def test_no_private_name_crosses_a_module():
    for path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level:
                for alias in node.names:
                    allowed = node.module is None and alias.name in SHARED
                    assert allowed or not alias.name.startswith("_"), f"{path.name} imports {alias.name} from {node.module}"
                assert node.module is None or node.module in SHARED or not node.module.startswith("_"), path.name
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.attr.startswith("_") \
                    and not node.attr.startswith("__") and node.value.id not in ("self", "cls"):
                raise AssertionError(f"{path.name} uses {node.value.id}.{node.attr}")


def _imports(tree):
    """The modules of ``horn`` a module imports, at its top or inside a function: ``from .x import y`` and
    ``from . import x``."""
    found = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.ImportFrom) and n.level:
            found |= {n.module} if n.module else {alias.name for alias in n.names}
    return found


def test_no_import_cycle_between_the_modules():
    """Chapter modules, the symbolic helpers and the statements' registry included."""
    graph = {path.stem: _imports(ast.parse(path.read_text())) for path in _modules()}
    assert "symbolic" in graph["statements"]

    def reach(start, seen):
        for nxt in graph.get(start, ()):
            if nxt not in seen:
                seen.add(nxt)
                reach(nxt, seen)
        return seen
    for name in graph:
        assert name not in reach(name, set()), f"{name} imports itself through others"


def test_no_public_function_hides_a_module():
    modules = {p.stem for p in _modules()}
    assert not modules & set(horn.__all__), sorted(modules & set(horn.__all__))


def test_the_tree_mirrors_the_book():
    """Each numbered chapter with a module: book/NN-name.ipynb, horn/name.py, tests/package/test_name.py."""
    paired = 0
    for nb in sorted(BOOK.glob("[0-9][0-9]-*.ipynb")):
        module = re.sub(r"^\d\d-", "", nb.stem).replace("-", "_")
        if (HORN / f"{module}.py").exists():
            paired += 1
            assert (TESTS / f"test_{module}.py").exists(), f"{nb.name} has no tests/package/test_{module}.py"
            assert f"``{module}``" in horn.__doc__, f"horn's docstring does not list {module}"
    chapters = {p.stem for p in _modules()} - SHARED - {"scene", "symbolic", "statements"}
    numbered = {re.sub(r"^\d\d-", "", p.stem).replace("-", "_") for p in BOOK.glob("[0-9][0-9]-*.ipynb")}
    assert chapters <= numbered, f"modules with no chapter: {sorted(chapters - numbered)}"
    assert paired == len(chapters) >= 10
    numbers = [int(p.name[:2]) for p in sorted(BOOK.glob("*.ipynb"))]
    assert numbers == list(range(len(numbers))), "notebooks are numbered 00, 01, ... in reading order"
