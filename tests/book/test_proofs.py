"""The proof cells as sources, and what a tampered proof cell establishes when it runs.

Every statement is registered once in ``horn/statements/``.  These tests check that each proof
cell establishes exactly, with no float and no ``simplify``, only the statements it is tagged with;
that every equation has a numeric pairing with ``horn`` and a test; and, by executing a chapter
with its proof replaced, that an ``assert True`` or a weakened proof leaves its statement
unestablished.  What the book's own execution established is tested in ``test_proof_ledger.py``.
"""
import re
import sys
from pathlib import Path

import nbformat
import pytest

from horn import statements

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "book"))
import proofs  # noqa: E402

FLOAT_LITERAL = re.compile(r"(?<![\w.])\d+\.\d*|(?<![\w.])\d+e-?\d+|(?<![\w.])\.\d+")
LABELS = list(statements.registry())


def test_every_equation_of_the_paper_is_registered():
    numbers = {statements.equation_of(label) for label in LABELS} - {None}
    assert numbers == set(range(1, 30))


@pytest.mark.parametrize("n", proofs.EQUATIONS)
def test_every_equation_has_a_numeric_pairing_with_horn_and_a_test(n):
    cells = [src for _, _, src, tags in proofs.cells("pairing") if n in proofs.equations(tags)]
    assert any(proofs.horn_functions(src) and "assert" in src for src in cells), \
        f"eq {n} has no pairing cell that calls a horn function and asserts"
    row = next(r for r in proofs.ledger({}) if r["eq"] == n)
    assert row["tests"], f"eq {n}: no test calls {row['functions']}"


def test_proof_cells_establish_their_own_statements_exactly_and_use_no_floats():
    found = list(proofs.cells("proof"))
    assert len(found) >= 30
    for name, number, src, tags in found:
        where = f"{name} cell {number}"
        code = "\n".join(line.split("#")[0] for line in src.splitlines())
        named = set(re.findall(r'(?<![\w.])establish\(f?"([\w/{}+-]+?)(?:/[^"]*)?"', code))
        assert named, f"{where} establishes nothing"
        assert named <= set(proofs.labels_of(tags)), f"{where} establishes {named} but is tagged {tags}"
        assert not FLOAT_LITERAL.search(code), f"{where} has a floating-point literal"
        assert "simplify(" not in code, f"{where}: simplify may not decide a proof"


def _tampered(tmp_path, stem, label, replacement):
    """The chapter ``stem`` up to the proof cell of ``label``, that cell replaced (or deleted),
    executed; what it established.  The cells after it do not take part."""
    path = proofs.BOOK / f"{stem}.ipynb"
    nb = nbformat.read(path, as_version=4)
    hits = [c for c in nb.cells if c.cell_type == "code" and "proof" in c.metadata.get("tags", [])
            and label in c.metadata["tags"]]
    assert len(hits) == 1
    nb.cells = nb.cells[:nb.cells.index(hits[0]) + 1]
    if replacement is None:
        nb.cells.remove(hits[0])
    else:
        hits[0].source = replacement
    copy = tmp_path / f"_tampered-{stem}.ipynb"         # run in book/, where its imports resolve
    nbformat.write(nb, copy)
    return proofs.execute_proofs([copy], folder=proofs.BOOK)[copy.stem]


@pytest.mark.parametrize("replacement", ["assert True  # hs.is_zero(R_minus - F * R)", "assert hs.is_zero(0)"],
                         ids=["assert-true", "is-zero-of-a-python-zero"])
def test_a_tampered_proof_of_eq_29_leaves_eq_29_unestablished(tmp_path, replacement):
    got = _tampered(tmp_path, "09-solutions", "eq-29", replacement)
    assert "eq-25" in got and not any(label.startswith("eq-29") for label in got)
    missing = [r for r in proofs.ledger({label: ["09-solutions"] for label in got}) if r["eq"] == 29][0]["missing"]
    assert missing == ["eq-29", "eq-29/back", "eq-29/distinct"]


def test_every_theorem_box_states_a_registered_statement_and_every_statement_has_a_box():
    boxes = set()
    for path in sorted(proofs.BOOK.glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown":
                boxes |= set(re.findall(r"```\{prf:(?:theorem|lemma)\}[^\n]*\n:label: (\S+)", cell.source))
    heads = {proofs._box(label.split("/")[0]) for label in LABELS}
    assert boxes == heads, f"boxes without a statement: {sorted(boxes - heads)}; statements without a box: {sorted(heads - boxes)}"
