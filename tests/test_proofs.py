"""Which equations of the paper are proved where: every equation has a proof cell and a pairing.

Proof cells carry the cell tags ``proof`` and ``eq-N``; the numeric cells that run the ``horn``
function implementing an equation carry ``pairing`` and ``eq-N``.
"""
import json
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parent.parent / "book"
EQUATIONS = range(1, 19)          # eqs 1-18 so far
FLOAT_LITERAL = re.compile(r"(?<![\w.])\d+\.\d*|(?<![\w.])\d+e-?\d+|(?<![\w.])\.\d+")


def tagged_cells(kind):
    for path in sorted(BOOK.glob("*.ipynb")):
        for cell in json.loads(path.read_text())["cells"]:
            tags = cell.get("metadata", {}).get("tags", [])
            if cell["cell_type"] == "code" and kind in tags:
                yield path.name, "".join(cell["source"]), tags


def equations(tags):
    return {int(t[3:]) for t in tags if re.fullmatch(r"eq-\d+", t)}


@pytest.mark.parametrize("n", EQUATIONS)
def test_every_equation_has_a_proof_cell_with_an_assert(n):
    cells = [src for _, src, tags in tagged_cells("proof") if n in equations(tags)]
    assert cells, f"eq {n} has no cell tagged proof and eq-{n}"
    assert any("assert" in src for src in cells), f"eq {n}: no proof cell asserts anything"


@pytest.mark.parametrize("n", EQUATIONS)
def test_every_equation_has_a_numeric_pairing_with_horn(n):
    cells = [src for _, src, tags in tagged_cells("pairing") if n in equations(tags)]
    assert any("horn." in src and "assert" in src for src in cells), f"eq {n} has no pairing cell using horn"


def test_proof_cells_end_in_an_exact_assert_and_use_no_floats():
    cells = list(tagged_cells("proof"))
    assert cells
    for name, src, _ in cells:
        lines = [line.strip() for line in src.splitlines() if line.strip() and not line.strip().startswith("#")]
        assert lines[-1].startswith("assert"), f"{name}: a proof cell does not end in an assert:\n{src}"
        assert "hs.is_zero(" in src, f"{name}: a proof cell does not decide by the exact zero test"
        code = "\n".join(line.split("#")[0] for line in src.splitlines())
        assert not FLOAT_LITERAL.search(code), f"{name}: a float literal in a proof cell:\n{src}"
        assert "simplify(" not in code, f"{name}: simplify may not decide a proof"
