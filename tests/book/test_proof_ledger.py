"""What executing the book established, statement by statement, and the proof ledger's page.

Every statement is registered once in ``horn/statements/``.  These tests read the record of what
the chapters' ``establish`` calls recorded when the book ran (``book/proofs.py``: made by the
nbval run of ``make test``, see ``tools/nbrecord.py``, or by executing the chapters when there is no
record for the current code): an emptied, deleted, weakened or ``assert True`` proof leaves its
statement unestablished, and the test names it.  ``make test`` runs this file after the run that
makes the record, with the ledger page ``book/19-proof-ledger.ipynb``.
"""
import sys
from pathlib import Path

import nbformat
import pytest

from horn import statements

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "book"))
import proofs  # noqa: E402

LABELS = list(statements.registry())


@pytest.fixture(scope="module")
def done():
    return proofs.established()


@pytest.mark.parametrize("label", LABELS)
def test_every_registered_statement_is_established_by_a_proof_cell(label, done):
    n = statements.equation_of(label)
    what = f"eq {n} ({label})" if n else label
    assert label in done, f"{what} is registered but no proof cell established it when the book ran"


def test_the_ledger_page_shows_what_execution_established(done):
    nb = nbformat.read(proofs.BOOK / "19-proof-ledger.ipynb", as_version=4)
    shown = "".join("".join(out.get("data", {}).get("text/markdown", ""))
                    for cell in nb.cells for out in cell.get("outputs", []))
    assert shown == proofs.markdown(proofs.ledger(done)), "the ledger page is stale: run make notebooks"
    assert "unestablished" not in shown
    for n in proofs.EQUATIONS:
        assert f"\n| {{prf:ref}}`{n} <eq-" in shown, f"eq {n} has no row linking to its theorem box"


def test_the_ledger_shows_how_each_statement_is_supported(done):
    """Certified rows say so; every argued statement links its box, which its written proof follows,
    and every measured one its experiment, with the bound and the sample size; every statement cell
    names its statement, never only the label a theorem box's link would hide."""
    import re
    shown = proofs.markdown(proofs.ledger(done))
    rows = {}
    for line in shown.split("\n")[2:]:
        first = re.split(r"(?<!\\)\|", line)[1]
        rows[re.search(r"<([^>]+)>`", first).group(1)] = line
        assert len(re.split(r"(?<!\\)\|", line)) == 8, f"a | splits the row: {line[:80]}"
        assert not re.search(r"\{prf:ref\}`([^`<]+) <\1>`", first), f"link text equal to its label shows as 'Theorem': {first}"
    assert all(" | certified | " in line for label, line in rows.items() if label.startswith("eq-"))
    for label, entry in statements.ARGUED.items():
        row = rows[label]
        assert f"argued: {{prf:ref}}`the statement and its proof <{label}>`" in row and f"{{doc}}`{entry.chapter}`" in row, label
    for label, entry in statements.MEASURED.items():
        row = rows[label]
        assert f"{{ref}}`the experiment <{label}>`; bound: " in row and f"sample size {entry.sample}" in row, label
