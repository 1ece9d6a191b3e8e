"""Which equations of the paper are proved where: every one of eqs 1-29 has a proof and a pairing.

Proof cells carry the cell tags ``proof`` and ``eq-N``; the numeric cells that run the ``horn``
function implementing an equation carry ``pairing`` and ``eq-N``.  The scanning lives in
``book/proofs.py``, which also builds the book's proof ledger.
"""
import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "book"))
import proofs  # noqa: E402

FLOAT_LITERAL = re.compile(r"(?<![\w.])\d+\.\d*|(?<![\w.])\d+e-?\d+|(?<![\w.])\.\d+")
LEDGER = {row["eq"]: row for row in proofs.ledger()}


@pytest.mark.parametrize("n", proofs.EQUATIONS)
def test_every_equation_has_a_proof_cell_with_an_assert(n):
    assert LEDGER[n]["proofs"], f"eq {n} has no cell tagged proof and eq-{n} that asserts"


@pytest.mark.parametrize("n", proofs.EQUATIONS)
def test_every_equation_has_a_numeric_pairing_with_horn_and_a_test(n):
    cells = [src for _, _, src, tags in proofs.cells("pairing") if n in proofs.equations(tags)]
    assert any(proofs.horn_functions(src) and "assert" in src for src in cells), \
        f"eq {n} has no pairing cell that calls a horn function and asserts"
    assert LEDGER[n]["tests"], f"eq {n}: no test calls {LEDGER[n]['functions']}"


def test_the_ledger_covers_exactly_eqs_1_to_29():
    assert sorted(LEDGER) == list(range(1, 30))
    tagged = set().union(*(proofs.equations(tags) for _, _, _, tags in proofs.cells("proof")))
    assert tagged == set(range(1, 30)), "a proof cell names an equation the paper does not have"


def test_proof_cells_end_in_an_exact_assert_and_use_no_floats():
    cells = list(proofs.cells("proof"))
    assert len(cells) >= 29
    for name, number, src, _ in cells:
        where = f"{name} cell {number}"
        lines = [line.strip() for line in src.splitlines() if line.strip() and not line.strip().startswith("#")]
        assert lines[-1].startswith("assert"), f"{where} does not end in an assert"
        assert "hs.is_zero(" in src, f"{where} does not decide by the exact zero test"
        code = "\n".join(line.split("#")[0] for line in src.splitlines())
        assert not FLOAT_LITERAL.search(code), f"{where} has a floating-point literal"
        assert "simplify(" not in code, f"{where}: simplify may not decide a proof"


def test_the_ledger_page_shows_every_equation():
    import json
    nb = json.loads((proofs.BOOK / "proof-ledger.ipynb").read_text())
    shown = "".join("".join(out.get("data", {}).get("text/markdown", ""))
                    for cell in nb["cells"] for out in cell.get("outputs", []))
    assert shown == proofs.markdown(proofs.ledger()), "the ledger page is stale: run make notebooks"
    for n in proofs.EQUATIONS:
        assert f"\n| {{prf:ref}}`{n} <eq-" in shown, f"eq {n} has no link to its theorem box"
