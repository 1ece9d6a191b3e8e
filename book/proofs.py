"""Where each equation of the paper is proved, paired with ``horn``, and tested.

The book's notebooks tag their cells: ``proof`` with ``eq-N`` for a cell that proves equation N
symbolically, ``pairing`` with ``eq-N`` for a cell that checks the ``horn`` function implementing
it.  This module reads those tags; the proof ledger page and ``tests/test_proofs.py`` both use it.
"""
import ast
import json
import re
from pathlib import Path

BOOK = Path(__file__).resolve().parent
TESTS = BOOK.parent / "tests"
EQUATIONS = range(1, 30)
_EQ_TAG = re.compile(r"eq-(\d+)")
#: Set-up helpers that pairing cells call to make data; they implement no equation.
SETUP = {"random_essential", "random_rotation", "synthetic_scene", "rotation_from_quaternion"}


def cells(kind):
    """``(notebook stem, cell number, source, tags)`` of every code cell tagged ``kind``, in book order."""
    for path in sorted(BOOK.glob("*.ipynb")):
        number = 0
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] != "code":
                continue
            number += 1
            tags = cell.get("metadata", {}).get("tags", [])
            if kind in tags:
                yield path.stem, number, "".join(cell["source"]), tags


def equations(tags):
    """The equation numbers named by ``eq-N`` tags."""
    return {int(m.group(1)) for t in tags for m in [_EQ_TAG.fullmatch(t)] if m}


def horn_functions(source):
    """Names of ``horn`` functions called in a cell, in order of first use."""
    return [f for f in dict.fromkeys(re.findall(r"\bhorn\.(\w+)\(", source)) if f not in SETUP]


def tests_calling(names):
    """``file::test`` for each test function under ``tests/`` that calls one of ``horn.<name>``."""
    found = []
    for path in sorted(TESTS.glob("test_*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
                called = {n.attr for n in ast.walk(node)
                          if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) and n.value.id == "horn"}
                if called & set(names):
                    found.append(f"{path.name}::{node.name}")
    return found


#: The kernel of :mod:`horn._kernel` that computes an equation when ``horn.decompose`` runs; the
#: functions of the pairing cells are the readable versions the chapters explain.
KERNELS = {12: "baseline", 13: "baseline", 19: "decompose", 24: "decompose", 25: "decompose"}
_BOX = re.compile(r"```\{prf:\w+\} (Eqs? [^\n]*)\n:label: (eq-\d+)")


def theorem_labels():
    """``{N: label}``: the theorem box that states equation N (``Eqs 21 and 22`` is one box)."""
    found = {}
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            for title, label in _BOX.findall("".join(cell["source"])):
                head = re.match(r"Eqs? ([\d ,and–-]+)", title).group(1)
                for n in map(int, re.findall(r"\d+", head)):
                    found.setdefault(n, label)
    return found


def ledger():
    """One row per equation: chapter, theorem box, proof cells, horn functions, kernel and tests."""
    proofs, pairings = list(cells("proof")), list(cells("pairing"))
    labels = theorem_labels()
    rows = []
    for n in EQUATIONS:
        proved = [(stem, k) for stem, k, src, tags in proofs if n in equations(tags) and "assert" in src]
        paired = [f for stem, k, src, tags in pairings if n in equations(tags) for f in horn_functions(src)]
        paired = list(dict.fromkeys(paired))
        rows.append({"eq": n, "chapter": proved[0][0] if proved else None, "label": labels.get(n),
                     "proofs": proved, "functions": paired, "kernel": KERNELS.get(n),
                     "tests": tests_calling(paired)})
    return rows


def markdown(rows, tests_shown=2):
    """The ledger as a MyST table of links: theorem, chapter, functions, kernel and tests."""
    out = ["| eq | proved in | `horn` | kernel | tests |", "|---|---|---|---|---|"]
    for row in rows:
        eq = f"{{prf:ref}}`{row['eq']} <{row['label']}>`" if row["label"] else f"{row['eq']} **no theorem box**"
        chapter = f"{{doc}}`{row['chapter']}`" if row["chapter"] and row["proofs"] else "**missing**"
        funcs = ", ".join(f"{{py:func}}`horn.{f}`" for f in row["functions"]) or "**missing**"
        kernel = f"{{py:func}}`{row['kernel']} <horn._kernel.{row['kernel']}>`" if row["kernel"] else "(none)"
        tests = row["tests"][:tests_shown]
        more = f" and {len(row['tests']) - tests_shown} more" if len(row["tests"]) > tests_shown else ""
        shown = "<br>".join(_test_link(t) for t in tests) + more if tests else "**missing**"
        out.append(f"| {eq} | {chapter} | {funcs} | {kernel} | {shown} |")
    return "\n".join(out)


def _test_link(test):
    """``file.py::name`` as a link to the test on the test-suite page."""
    module, name = test.split("::")
    return f"{{py:func}}`{name} <tests.{module[:-3]}.{name}>`"
