"""What the book's proof cells establish when they run, equation by equation.

Every statement of the paper is registered once in :mod:`horn.statements`.  A proof cell ends by
calling :func:`horn.statements.establish`, which decides the statement and, when the environment
names a file in ``HORN_PROOF_RECORD``, writes its label there.  :func:`established` executes the
chapters with such a file and reads what each one established; the proof ledger page and
``tests/book/test_proofs.py`` are built from that, never from cell tags alone.  The result is cached
under ``_build/`` by a hash of every notebook's code and of ``horn/``'s symbolic modules, so it is
recomputed whenever anything a proof runs changes.  Under ``make test`` the record comes from the
one nbval run of the chapters (``tools/nbrecord.py``), not from an execution of its own.
"""
import ast
import functools
import hashlib
import json
import os
import re
import sys
import tempfile
from pathlib import Path

import nbformat

BOOK = Path(__file__).resolve().parent
ROOT = BOOK.parent
TESTS = ROOT / "tests"
CACHE = ROOT / "_build" / "proof-record.json"
EQUATIONS = range(1, 30)
#: Set-up helpers that pairing cells call to make data; they implement no equation.
SETUP = {"random_essential", "random_rotation", "synthetic_scene", "rotation_from_quaternion"}
#: The kernel of :mod:`horn._kernel` that computes an equation when ``horn.decompose`` runs; the
#: functions of the pairing cells are the readable versions the chapters explain.
KERNELS = {12: "baseline", 13: "baseline", 19: "column_crosses", 24: "rotations", 25: "rotations"}
_EQ_TAG = re.compile(r"(?:eq|claim|lemma)-[\w-]+")


def cells(kind, notebooks=None):
    """``(notebook stem, cell number, source, tags)`` of every code cell tagged ``kind``, in book order."""
    for path in notebooks or sorted(BOOK.glob("*.ipynb")):
        number = 0
        for cell in json.loads(Path(path).read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] != "code":
                continue
            number += 1
            tags = cell.get("metadata", {}).get("tags", [])
            if kind in tags:
                yield Path(path).stem, number, "".join(cell["source"]), tags


def labels_of(tags):
    """The statement labels named by a cell's tags (``eq-12``, ``claim-two``)."""
    return [t for t in tags if _EQ_TAG.fullmatch(t)]


def equations(tags):
    """The equation numbers named by ``eq-N`` tags."""
    return {int(t[3:]) for t in labels_of(tags) if t[3:].isdigit()}


def key(notebooks):
    """The hash of every notebook's code and of the symbolic modules: what the record depends on."""
    digest = hashlib.sha256()
    for path in notebooks:
        for cell in json.loads(Path(path).read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] == "code":
                digest.update("".join(cell["source"]).encode())
    for path in (ROOT / "horn" / "symbolic.py", *sorted((ROOT / "horn" / "statements").glob("*.py"))):
        digest.update(path.read_bytes())
    return digest.hexdigest()


def execute_proofs(notebooks, folder=None):
    """``{notebook stem: [labels]}``: what each notebook's proof cells establish, by running it, in
    ``folder`` (default: the notebook's own folder, where its imports resolve)."""
    sys.path.insert(0, str(ROOT / "tools"))
    from execute_notebooks import executed
    found = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path in notebooks:
            record = Path(tmp, Path(path).stem + ".jsonl")
            record.touch()
            os.environ["HORN_PROOF_RECORD"] = str(record)
            try:
                executed(nbformat.read(path, as_version=4), Path(folder or Path(path).parent, Path(path).name),
                         quiet=True, allow_errors=True)
            finally:
                del os.environ["HORN_PROOF_RECORD"]
            found[Path(path).stem] = [json.loads(line)["label"] for line in record.read_text().splitlines()]
    return found


def proof_notebooks():
    """The chapters with a proof cell."""
    return [p for p in sorted(BOOK.glob("*.ipynb")) if any(True for _ in cells("proof", [p]))]


def store(key_, found):
    """Write the record ``{notebook stem: [labels]}`` for the code hashed as ``key_``; return
    ``{label: [notebook stems]}``.  Called after the proof chapters ran, here or under nbval."""
    labels = {}
    for stem, got in found.items():
        for label in got:
            labels.setdefault(label, [])
            if stem not in labels[label]:
                labels[label].append(stem)
    CACHE.parent.mkdir(parents=True, exist_ok=True)
    part = CACHE.with_name(f"{CACHE.name}.{os.getpid()}")      # whole or not at all, for parallel readers
    part.write_text(json.dumps({"key": key_, "labels": labels}, indent=1))
    os.replace(part, CACHE)
    return labels


def established():
    """``{label: [notebook stems]}`` for every statement that executing the chapters established.

    Read from the record when it is for the current code (``make test``'s nbval run writes it,
    see ``tools/nbrecord.py``); otherwise the proof chapters are executed here."""
    notebooks = proof_notebooks()
    key_ = key(notebooks)
    if CACHE.exists():
        cached = json.loads(CACHE.read_text())
        if cached.get("key") == key_:
            return cached["labels"]
    return store(key_, execute_proofs(notebooks))


def horn_functions(source):
    """Names of ``horn`` functions called in a cell, in order of first use."""
    return [f for f in dict.fromkeys(re.findall(r"\bhorn\.(\w+)\(", source)) if f not in SETUP]


@functools.lru_cache(maxsize=None)
def _test_calls():
    """``(folder/file::test, {horn names it calls})`` for each test function under ``tests/``."""
    found = []
    for path in sorted(TESTS.glob("*/test_*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
                called = {n.attr for n in ast.walk(node)
                          if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name) and n.value.id == "horn"}
                found.append((f"{path.parent.name}/{path.name}::{node.name}", frozenset(called)))
    return tuple(found)


def tests_calling(names):
    """``folder/file::test`` for each test function under ``tests/`` that calls one of ``horn.<name>``."""
    return [test for test, called in _test_calls() if called & set(names)]


def ledger(done=None):
    """One row per equation and per named claim: what execution established, where, and what checks it."""
    from horn.statements import ARGUED, MEASURED, equation_of, registry
    done = established() if done is None else done
    registered = list(registry())
    pairings = list(cells("pairing"))
    groups = {}
    for label in registered:
        n = equation_of(label)
        groups.setdefault(n if n is not None else label.split("/")[0], []).append(label)
    rows = []
    for key, parts in groups.items():
        box = f"eq-{key}" if isinstance(key, int) else key
        proved = [p for p in parts if p in done]
        missing = [p for p in parts if p not in done]
        where = list(dict.fromkeys(stem for p in proved for stem in done[p]))
        tag = {key} if isinstance(key, int) else set()
        paired = [f for _, _, src, tags in pairings
                  if (tag & equations(tags)) or box in tags for f in horn_functions(src)]
        paired = list(dict.fromkeys(paired))
        rows.append({"eq": key if isinstance(key, int) else None, "label": box, "parts": parts, "kind": "certified",
                     "proved": proved, "missing": missing, "chapters": where, "functions": paired,
                     "kernel": KERNELS.get(key) if isinstance(key, int) else None,
                     "tests": tests_calling(paired)})
    for entry in (*ARGUED.values(), *MEASURED.values()):
        rows.append({"eq": None, "label": entry.label, "parts": [entry.label], "proved": [], "missing": [],
                     "chapters": [entry.chapter], "functions": [], "kernel": None, "tests": [],
                     "kind": "argued" if entry.label in ARGUED else "measured", "entry": entry})
    return rows


def _box(label):
    """The theorem box of a label: eqs 22 and 27 share the boxes of 21 and 26."""
    return {"eq-22": "eq-21", "eq-27": "eq-26"}.get(label, label)


@functools.lru_cache(maxsize=None)
def titles():
    """``{label: title}`` of every theorem box of the book (``claim-two``: "Two decompositions")."""
    found = {}
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in json.loads(path.read_text(encoding="utf-8"))["cells"]:
            if cell["cell_type"] == "markdown":
                for title, options in re.findall(r"```\{prf:\w+\} ?([^\n]*)\n((?::[\w-]+:[^\n]*\n)*)", "".join(cell["source"])):
                    label = re.search(r":label: (\S+)", options)
                    if label:
                        found[label.group(1)] = title
    return found


def _cell(text):
    """Text for one cell of a Markdown table: a | would end the cell."""
    return text.replace("|", "\\|")


def support(row):
    """The ledger's support column: certified, argued (with a link to the statement, which its proof in
    words follows) or measured (with a link to the experiment, its bound and its sample size)."""
    if row["kind"] == "argued":
        return f"argued: {{prf:ref}}`the statement and its proof <{row['label']}>`"
    if row["kind"] == "measured":
        entry = row["entry"]
        return f"measured: {{ref}}`the experiment <{entry.label}>`; bound: {_cell(entry.bound)}; sample size {entry.sample}"
    return "certified"


def statement_cell(row):
    """The statement column: the equation's number or the box's title, as a link; argued and measured
    rows also say what they state."""
    if row["kind"] == "measured":
        return f"{{ref}}`{row['label']} <{row['label']}>`: {_cell(row['entry'].statement)}"
    name = str(row["eq"]) if row["eq"] is not None else titles().get(_box(row["label"]), row["label"])
    link = f"{{prf:ref}}`{name} <{_box(row['label'])}>`"
    return f"{link}: {_cell(row['entry'].statement)}" if row["kind"] == "argued" else link


def markdown(rows, tests_shown=2):
    """The ledger as a MyST table of links: statement, support, chapter, functions, kernel and tests."""
    out = ["| statement | support | established in | `horn` | kernel | tests |", "|---|---|---|---|---|---|"]
    for row in rows:
        if row["missing"]:
            where = "**unestablished: " + ", ".join(f"`{m}`" for m in row["missing"]) + "**"
        else:
            parts = f" ({len(row['parts'])} parts)" if len(row["parts"]) > 1 else ""
            where = ", ".join(f"{{doc}}`{c}`" for c in row["chapters"]) + parts
        funcs = ", ".join(f"{{py:func}}`horn.{f}`" for f in row["functions"]) or "—"
        kernel = f"{{py:func}}`{row['kernel']} <horn._kernel.{row['kernel']}>`" if row["kernel"] else "—"
        tests = row["tests"][:tests_shown]
        more = f" and {len(row['tests']) - tests_shown} more" if len(row["tests"]) > tests_shown else ""
        shown = "<br>".join(_test_link(t) for t in tests) + more if tests else "—"
        out.append(f"| {statement_cell(row)} | {support(row)} | {where} | {funcs} | {kernel} | {shown} |")
    return "\n".join(out)


def _test_link(test):
    """``file.py::name`` as a link to the test on the test-suite page."""
    module, name = test.split("::")
    return f"{{py:func}}`{name} <tests.{module[:-3].replace('/', '.')}.{name}>`"
