"""The package's structure: one module or package per chapter, arguments checked once at the door, docstrings
that state a contract, private names that stay where they belong, and no module too long to read."""
import ast
import importlib
import inspect
import re
import sys
from collections import Counter
from pathlib import Path

import numpy as np

import horn
from horn import _validate

HORN = Path(horn.__file__).parent
BOOK = HORN.parent / "book"
TESTS = HORN.parent / "tests" / "package"
#: Helper modules every chapter module may use, the layer of checks and the written-out formulas.
SHARED = {"_validate", "_kernel", "_elementwise"}
#: The longest a module of horn may be, in lines.
LONGEST_MODULE = 600
#: The longest a public docstring may be, in lines, as ``inspect.getdoc`` gives it (the aim is 30; four sections
#: and an example leave a function of several arguments a few more).
LONGEST_DOCSTRING = 36
#: The public functions of horn, by the identity of the function object.
PUBLIC = {id(getattr(horn, name)): name for name in horn.__all__ if inspect.isfunction(getattr(horn, name))}


def _modules():
    """Every Python file of the package, those of its sub-packages included."""
    return sorted(HORN.rglob("*.py"))


def _dotted(path):
    """``horn.least_squares.exact_cost`` for horn/least_squares/exact_cost.py, ``horn.least_squares`` for its __init__."""
    parts = path.relative_to(HORN.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _unit(dotted):
    """The chapter's unit a module belongs to: ``least_squares`` for ``horn.least_squares.exact_cost``."""
    return dotted.split(".")[1] if "." in dotted else ""


def _target(path, node):
    """The dotted module a relative ``from ... import`` of the file at ``path`` reads from."""
    package = _dotted(path).split(".") if path.name == "__init__.py" else _dotted(path).split(".")[:-1]
    base = package[:len(package) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(path, tree):
    """``(target module, imported name)`` for every relative import of a file, at its top or inside a function;
    ``from . import x`` gives ``(package.x, None)``."""
    found = []
    for n in ast.walk(tree):
        if isinstance(n, ast.ImportFrom) and n.level:
            target = _target(path, n)
            for alias in n.names:
                if n.module is None:
                    found.append((f"{target}.{alias.name}", None))
                else:
                    found.append((target, alias.name))
    return found


def _is_core(module, name):
    """Whether ``name`` is the private core ``_f`` of a public function ``f`` of the module."""
    return name.startswith("_") and id(getattr(module, name[1:], None)) in PUBLIC and hasattr(module, name)


def test_no_private_name_crosses_a_chapter():
    """Within a chapter's package any name may pass between its modules; between chapters only public names, the
    shared layers and the cores of public functions (``from ..noisy_essential import _nearest_rotation``)."""
    for path in _modules():
        tree = ast.parse(path.read_text())
        here = _dotted(path)
        for target, name in _imports(path, tree):
            if _unit(target) == _unit(here) and here != "horn":
                continue
            if name is None:
                assert target.split(".")[-1] in SHARED or not target.split(".")[-1].startswith("_"), (path, target)
                continue
            module = importlib.import_module(target)
            allowed = not name.startswith("_") or _is_core(module, name) or target.split(".")[-1] in SHARED
            assert allowed, f"{path.relative_to(HORN)} imports {name} from {target}"
            assert target.split(".")[-1] in SHARED or not target.split(".")[-1].startswith("_"), (path, target)
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.attr.startswith("_") \
                    and not node.attr.startswith("__") and node.value.id not in ("self", "cls"):
                raise AssertionError(f"{path.name} uses {node.value.id}.{node.attr}")


def test_no_import_cycle_between_the_chapters():
    """Chapter modules and packages, the symbolic helpers and the statements' registry included."""
    graph = {}
    for path in _modules():
        here = _unit(_dotted(path))
        graph.setdefault(here, set()).update(_unit(t) for t, _ in _imports(path, ast.parse(path.read_text())))
    for unit in graph:
        graph[unit].discard(unit)
    assert "symbolic" in graph["statements"]

    def reach(start, seen):
        for nxt in graph.get(start, ()):
            if nxt not in seen:
                seen.add(nxt)
                reach(nxt, seen)
        return seen
    for name in graph:
        assert name not in reach(name, set()), f"{name} imports itself through others"


def _units():
    """The chapters' units: the modules and the packages directly under horn/."""
    return {p.stem for p in HORN.glob("*.py") if p.stem != "__init__"} | {p.parent.name for p in HORN.glob("*/__init__.py")}


def test_no_public_function_hides_a_module():
    modules = _units() | {_dotted(p).split(".")[-1] for p in _modules()}
    assert not modules & set(horn.__all__), sorted(modules & set(horn.__all__))


def test_the_tree_mirrors_the_book():
    """Each numbered chapter with a module or a package: book/NN-name.ipynb, horn/name.py or horn/name/,
    tests/package/test_name.py."""
    paired = 0
    for nb in sorted(BOOK.glob("[0-9][0-9]-*.ipynb")):
        module = re.sub(r"^\d\d-", "", nb.stem).replace("-", "_")
        if module in _units():
            paired += 1
            assert (TESTS / f"test_{module}.py").exists(), f"{nb.name} has no tests/package/test_{module}.py"
            assert f"``{module}``" in horn.__doc__, f"horn's docstring does not list {module}"
    chapters = _units() - SHARED - {"scene", "symbolic", "statements"}
    numbered = {re.sub(r"^\d\d-", "", p.stem).replace("-", "_") for p in BOOK.glob("[0-9][0-9]-*.ipynb")}
    assert chapters <= numbered, f"modules with no chapter: {sorted(chapters - numbered)}"
    assert paired == len(chapters) >= 10
    numbers = [int(p.name[:2]) for p in sorted(BOOK.glob("*.ipynb"))]
    assert numbers == list(range(len(numbers))), "notebooks are numbered 00, 01, ... in reading order"


def test_no_module_is_longer_than_600_lines():
    long = {str(p.relative_to(HORN)): n for p in _modules() if (n := len(p.read_text().splitlines())) > LONGEST_MODULE}
    assert not long, f"modules over {LONGEST_MODULE} lines: {long}"


def _public_calls(path):
    """``(function, public function it calls)`` for every call in a file that reaches a public function of horn,
    the names resolved in the module's namespace (``ew.det`` is the private layer's, not ``horn.det``)."""
    module = importlib.import_module(_dotted(path))
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if not isinstance(node, (ast.FunctionDef, ast.Lambda)):
            continue
        for call in ast.walk(node):
            if not isinstance(call, ast.Call):
                continue
            f, obj = call.func, None
            if isinstance(f, ast.Name):
                obj = vars(module).get(f.id)
            elif isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name):
                obj = getattr(vars(module).get(f.value.id), f.attr, None)
            name = getattr(node, "name", "<lambda>")
            if id(obj) in PUBLIC and PUBLIC[id(obj)] != name:
                found.append((name, PUBLIC[id(obj)]))
    return found


def test_no_function_of_horn_calls_a_public_function():
    """A public function checks its arguments and calls a core that trusts them; whoever needs its work calls the
    core.  Result types such as ``Orientation`` are classes, not functions, and may be built anywhere."""
    calls = {str(p.relative_to(HORN)): c for p in _modules() if (c := _public_calls(p))}
    assert not calls, f"calls of public functions, which check their arguments again: {calls}"


def test_the_call_finder_sees_a_call_of_a_public_function(tmp_path, monkeypatch):
    """The test above would see a call that checks again: a module that calls ``horn.in_front``."""
    package = tmp_path / "horn_probe"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "probe.py").write_text("from horn import in_front\nfrom horn import _elementwise as ew\n"
                                      "def f(l, r, b, R):\n    return in_front(l, r, b, R), ew.det(R)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(sys.modules[__name__], "HORN", package)
    assert _public_calls(package / "probe.py") == [("f", "in_front")]


def test_every_public_docstring_is_a_short_contract():
    """One line of what it does, then parameters, returns, raises and an example; the argument lives in the chapter."""
    for name in horn.__all__:
        f = getattr(horn, name)
        if not inspect.isfunction(f):
            continue
        doc = inspect.getdoc(f)
        lines = doc.splitlines()
        assert len(lines) <= LONGEST_DOCSTRING, f"{name}'s docstring has {len(lines)} lines"
        assert lines[0].endswith(".") and (len(lines) == 1 or not lines[1]), f"{name}: a first line of its own"
        assert "Examples\n--------" in doc, f"{name} has no example"


#: The checks of horn._validate that take a caller's argument (the rest raise for results or do arithmetic).
CHECKS = ("real_array", "matrices", "vectors", "ray_sets", "ray_pairs", "real_number", "tolerance", "integer",
          "stack_shape", "interval", "option", "rotations", "calibrations", "essential_rows")


def _entries(call):
    """The public functions ``call()`` enters, and the entries into the checks of ``_validate`` from outside it,
    each by the public function whose frame is the nearest one up the stack."""
    codes = {getattr(_validate, name).__code__ for name in CHECKS}
    public = {getattr(horn, name).__code__: name for name in PUBLIC.values()}
    entered, checks = Counter(), Counter()

    def profile(frame, event, arg):
        if event != "call":
            return
        if frame.f_code in public:
            entered[public[frame.f_code]] += 1
        if frame.f_code in codes and frame.f_back.f_code.co_filename != _validate.__file__:
            f = frame.f_back
            while f is not None and f.f_code not in public:
                f = f.f_back
            checks[public[f.f_code] if f is not None else None] += 1
    sys.setprofile(profile)
    try:
        call()
    finally:
        sys.setprofile(None)
    return entered, checks


def test_one_bundle_adjust_call_checks_its_arguments_once_at_its_door():
    s = horn.synthetic_scene(4, 50)
    K = np.array([[1000.0, 0, 320], [0, 1000.0, 240], [0, 0, 1]])
    p_l, p_r = horn.pixels_from_rays(s.l, K), horn.pixels_from_rays(s.r, K)
    entered, checks = _entries(lambda: horn.bundle_adjust(p_l, p_r, K))
    assert dict(entered) == {"bundle_adjust": 1}, dict(entered)
    assert set(checks) == {"bundle_adjust"}, dict(checks)


def test_the_entry_count_sees_a_door_entered_twice():
    """The count above sees every door a call passes through: two public calls, two doors entered."""
    s = horn.synthetic_scene(4, 50)
    entered, checks = _entries(lambda: (horn.eight_point(s.l, s.r), horn.relative_orientation(s.l, s.r)))
    assert entered["eight_point"] == 1 and entered["relative_orientation"] == 1 and len(entered) == 2
    assert checks["eight_point"] >= 1 and checks["relative_orientation"] >= 1
