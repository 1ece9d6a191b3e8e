"""The paper's statements, each written once as exact sympy objects with its hypotheses (needs sympy).

Every numbered equation of the note (1-29) and every claim it makes in words is registered here
under the label of the theorem box that states it (``eq-12``; ``claim-two``), with parts after a
slash where a box states several facts (``eq-28/trace``).  A statement is an identity
``lhs = rhs`` that holds for every baseline ``b`` and every rotation ``R = M(q)/(q . q)``, or a
pair that is ``distinct``.  Its hypotheses name the expressions that must not vanish: a
statement may divide by ``b . b`` only when it says ``b != 0``.

A proof cell of the book ends by calling :func:`establish` with its label and the
two sides it derived.  That checks that they are the registered statement, decides it exactly,
checks every denominator against the hypotheses, and records it; the proof ledger lists what
execution so established.

The statements are written out by chapter, in modules named as the package's chapter modules
(``horn.statements.baseline`` holds chapter 06's eqs 7-13), on the symbols that
:func:`horn.statements.shared.symbols` shares; :func:`registry` assembles them in the order
the proof ledger lists them.  The statements the book argues in words and those an experiment
measures are the tables :data:`ARGUED` (``argued.py``) and :data:`MEASURED` (``measured.py``).
"""
import json
import os
from functools import lru_cache
from typing import NamedTuple

import sympy as sp                       # the doctests use it

from .. import symbolic as hs
from . import (baseline, baseline_columns, coplanarity, degenerate_configurations, essential_matrix,
               how_many_solutions, least_squares, noisy_essential, orientation, pixels_to_rays, real_image_pair,
               shared, solutions, svd_method)
from .argued import ARGUED, Argued
from .measured import MEASURED, Measured

#: The chapters' modules, in the order the registry (and the proof ledger) lists their statements;
#: each registers its statements with ``register(add, g)``, ``g`` the symbols they share.
CHAPTERS = (coplanarity, essential_matrix, baseline, baseline_columns, orientation, solutions, how_many_solutions,
            svd_method, noisy_essential, pixels_to_rays, least_squares, degenerate_configurations, real_image_pair)


class Statement(NamedTuple):
    """One registered statement: ``lhs = rhs`` (kind ``equal``) or ``lhs != rhs`` (kind ``distinct``)."""

    label: str
    lhs: object
    rhs: object
    nonzero: tuple
    """``(reason, expression)`` pairs: the hypotheses, each an expression that does not vanish."""
    kind: str = "equal"
    invariant: object = None
    """For ``distinct``: a function whose values at ``lhs`` and ``rhs`` differ by a non-zero constant."""

    @property
    def hypotheses(self):
        return [reason for reason, _ in self.nonzero]


@lru_cache(maxsize=None)
def registry():
    """``{label: Statement}`` for every statement of the paper, in the book's order."""
    g = shared.symbols()
    out = {}

    def add(label, lhs, rhs, *nonzero, **extra):
        out[label] = Statement(label, lhs, rhs, (g.rot,) + nonzero, **extra)
    for chapter in CHAPTERS:
        chapter.register(add, g)
    return out


def statement(label):
    """The registered statement ``label``; a KeyError names the labels that exist."""
    found = registry()
    if label not in found:
        raise KeyError(f"no statement {label!r} is registered; the labels are {', '.join(found)}")
    return found[label]


#: The labels that :func:`establish` has established in this process, in order.
ESTABLISHED = []
_COVERED = set()


def establish(label, lhs, rhs):
    """Establish the registered statement ``label`` from the two sides a proof cell derived.

    Looks the statement up, checks once that its hypotheses cover every denominator of its sides
    (:func:`horn.symbolic.covered`), checks that ``lhs`` and ``rhs`` are its two sides and that
    it holds exactly (:func:`horn.symbolic.holds`), and records the label in ``ESTABLISHED``
    and, when the environment names one, in the file ``$HORN_PROOF_RECORD`` (one JSON line a
    statement).  Raises AssertionError, naming the statement, when any of this fails.

    >>> b, q, R = hs.general_pose()
    >>> establish("eq-6", hs.skew(b) * b, sp.zeros(3, 1))
    True
    >>> establish("eq-6", hs.skew(b) * b, b)
    Traceback (most recent call last):
    ...
    AssertionError: eq-6: the right side is not the registered statement's
    """
    s = statement(label)
    if label not in _COVERED:
        hs.covered(s)
        _COVERED.add(label)
    hs.holds(s, lhs, rhs)
    ESTABLISHED.append(label)
    record = os.environ.get("HORN_PROOF_RECORD")
    if record:
        with open(record, "a", encoding="utf-8") as out:
            out.write(json.dumps({"label": label}) + "\n")
    return True


def equation_of(label):
    """The paper's equation number of a label (``eq-28/trace`` -> 28), or None for a claim."""
    head = label.split("/")[0]
    return int(head[3:]) if head.startswith("eq-") else None


# How each statement of the prose is supported.  A statement the book makes is one of three kinds:
#   certified: registered by the chapters' modules and decided exactly by a proof cell's ``establish`` call;
#   argued:    written out as a proof in words, in a ``{prf:proof}`` box of the chapter that directly
#              follows the statement box with the label;
#   measured:  asserted by an experiment cell of the chapter, tagged with the label, under a MyST
#              target ``(label)=``, with the bound it asserts and the number of cases it ran.
# Key points and the summary cite one of these labels for every fact they state
# (``tests/book/test_claims.py``).  A measured statement is never called proved.


def support(label):
    """``("certified" | "argued" | "measured", detail)`` for a label a chapter cites; a KeyError
    names what exists.  Certified labels are the theorem boxes of :func:`registry` (``eq-12``,
    ``claim-two``) and their parts (``eq-28/trace``)."""
    boxes = {name.split("/")[0] for name in registry()} | set(registry())
    if label in boxes:
        return "certified", label
    if label in ARGUED:
        return "argued", ARGUED[label]
    if label in MEASURED:
        return "measured", MEASURED[label]
    raise KeyError(f"{label!r} is neither certified, argued nor measured: register it in horn/statements/")
