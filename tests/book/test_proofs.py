"""The paper's statements are established by executing the book's proof cells, and nothing else counts.

Every statement is registered once in ``horn/statements.py``.  These tests execute the chapters
(``book/proofs.py``, cached by a hash of all code that a proof runs) and read what the cells'
``hs.establish`` calls recorded: an emptied, deleted, weakened or ``assert True`` proof leaves its
statement unestablished, and the test names it.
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


@pytest.fixture(scope="module")
def done():
    return proofs.established()


@pytest.mark.parametrize("label", LABELS)
def test_every_registered_statement_is_established_by_a_proof_cell(label, done):
    n = statements.equation_of(label)
    what = f"eq {n} ({label})" if n else label
    assert label in done, f"{what} is registered but no proof cell established it when the book ran"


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
        named = set(re.findall(r'hs\.establish\(f?"([\w/{}+-]+?)(?:/[^"]*)?"', code))
        assert named, f"{where} establishes nothing"
        assert named <= set(proofs.labels_of(tags)), f"{where} establishes {named} but is tagged {tags}"
        assert not FLOAT_LITERAL.search(code), f"{where} has a floating-point literal"
        assert "simplify(" not in code, f"{where}: simplify may not decide a proof"


def test_the_ledger_page_shows_what_execution_established(done):
    nb = nbformat.read(proofs.BOOK / "18-proof-ledger.ipynb", as_version=4)
    shown = "".join("".join(out.get("data", {}).get("text/markdown", ""))
                    for cell in nb.cells for out in cell.get("outputs", []))
    assert shown == proofs.markdown(proofs.ledger(done)), "the ledger page is stale: run make notebooks"
    assert "unestablished" not in shown
    for n in proofs.EQUATIONS:
        assert f"\n| {{prf:ref}}`{n} <eq-" in shown, f"eq {n} has no row linking to its theorem box"


def _tampered(tmp_path, stem, label, replacement):
    """The chapter ``stem`` with the proof cell of ``label`` replaced, executed; what it established."""
    path = proofs.BOOK / f"{stem}.ipynb"
    nb = nbformat.read(path, as_version=4)
    hits = [c for c in nb.cells if c.cell_type == "code" and "proof" in c.metadata.get("tags", [])
            and label in c.metadata["tags"]]
    assert len(hits) == 1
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
