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


def ledger():
    """One row per equation: chapter, proof cells, horn functions and tests."""
    proofs, pairings = list(cells("proof")), list(cells("pairing"))
    rows = []
    for n in EQUATIONS:
        proved = [(stem, k) for stem, k, src, tags in proofs if n in equations(tags) and "assert" in src]
        paired = [f for stem, k, src, tags in pairings if n in equations(tags) for f in horn_functions(src)]
        paired = list(dict.fromkeys(paired))
        rows.append({"eq": n, "chapter": proved[0][0] if proved else None, "proofs": proved,
                     "functions": paired, "tests": tests_calling(paired)})
    return rows


def markdown(rows, tests_shown=2):
    """The ledger as a MyST table, with links to the chapters."""
    out = ["| eq | chapter | proof cells | `horn` | tests |", "|---|---|---|---|---|"]
    for row in rows:
        chapter = f"{{doc}}`{row['chapter']}`" if row["chapter"] else "**missing**"
        cells_ = ", ".join(f"{k}" for _, k in row["proofs"]) or "**missing**"
        funcs = ", ".join(f"`{f}`" for f in row["functions"]) or "**missing**"
        tests = row["tests"][:tests_shown]
        more = f" and {len(row['tests']) - tests_shown} more" if len(row["tests"]) > tests_shown else ""
        shown = "<br>".join(f"`{t}`" for t in tests) + more if tests else "**missing**"
        out.append(f"| {row['eq']} | {chapter} | {cells_} | {funcs} | {shown} |")
    return "\n".join(out)
