"""Every registered statement of the paper could fail: its mutants are refuted, exactly.

For each statement ``lhs = rhs`` of ``horn/statements/`` the mutants change the right side: a
sign flip, a factor of two, a transpose, ``b -> -b`` and ``R -> R^T`` (``q -> (q0, -q1, -q2,
-q3)``).  A mutant that leaves the side unchanged is no mutant.  Every other one must be refuted
by a counterexample: an exact rational point, where the hypotheses hold, at which its two sides
differ (that proves it is not an identity, so no proof cell can establish it), unless it is listed
below as equivalent, with the reason.  A ``distinct`` statement's mutant is the pair made equal.
"""
import random

import pytest
import sympy as sp

from horn import statements
from horn import symbolic as hs

REGISTRY = statements.registry()
B_SYMBOLS = list(hs.vector("b"))
Q_SYMBOLS = list(sp.symbols("q0:4", real=True))

MUTANTS = {
    "sign flip": lambda rhs: -rhs,
    "factor 2": lambda rhs: 2 * rhs,
    "transpose": lambda rhs: rhs.T if isinstance(rhs, sp.MatrixBase) and rhs.is_square else rhs,
    "b -> -b": lambda rhs: rhs.subs({x: -x for x in B_SYMBOLS}, simultaneous=True),
    "R -> R^T": lambda rhs: rhs.subs({x: -x for x in Q_SYMBOLS[1:]}, simultaneous=True),
}

#: Mutants that change the right side yet give a true statement, and why.
EQUIVALENT = {
    ("eq-8", "b -> -b"): "b (b . v) - (b . b) v is even in b",
    ("eq-12", "b -> -b"): "E E^T is quadratic in b, so the right side is even in b",
    ("eq-12", "R -> R^T"): "E E^T = -B^2 does not depend on R (eq 7)",
    ("eq-15", "b -> -b"): "(r3 . b) b is even in b",
    ("eq-16", "b -> -b"): "(r1 . b) b and (r2 . b) b are even in b",
    ("eq-20", "b -> -b"): "the rows (r_i . b) b^T are even in b",
    ("eq-21", "b -> -b"): "(b (R^T b)^T)^T is even in b",
    ("eq-24", "b -> -b"): "E is linear in b, so its cofactors and B E are quadratic: the right side is even in b",
    ("claim-ls-jacobian/variance-rotation", "b -> -b"): "D is quadratic in b, and so is its derivative in a rotation",
    ("claim-ls-sum-of-squares", "b -> -b"): "b x r' - t l and l x b - t r' are odd in b, so their squared lengths are even",
    ("claim-ls-symmetry/flip-D", "b -> -b"): "D is quadratic in b",
    ("claim-ls-symmetry/twist-D", "b -> -b"): "D is quadratic in b",
    ("claim-ls-pixels/scale-D", "b -> -b"): "both squared lengths are quadratic in b",
}


def _point(symbols, nonzero, rng):
    """An exact rational point at which every hypothesis holds."""
    for _ in range(50):
        point = {s: sp.Rational(rng.randint(-9, 9), rng.randint(1, 5)) for s in symbols}
        if all(sp.sympify(e).xreplace(point) != 0 for e in nonzero):
            return point
    raise AssertionError("no point found where the hypotheses hold")


def refuted(lhs, rhs, nonzero, tries=3):
    """Whether ``lhs = rhs`` fails at some exact rational point where the hypotheses hold."""
    diff = sp.Matrix(lhs - rhs) if isinstance(lhs, sp.MatrixBase) else sp.Matrix([lhs - rhs])
    symbols = sorted(diff.free_symbols | set().union(*(sp.sympify(e).free_symbols for e in nonzero)), key=str)
    rng = random.Random(0)
    for _ in range(tries):
        point = _point(symbols, nonzero, rng)
        if any(sp.sympify(x).xreplace(point) != 0 for x in diff):
            return True
    return False


CASES = [(label, name) for label, s in REGISTRY.items() if s.kind == "equal" for name in MUTANTS]


@pytest.mark.parametrize("label, mutant", CASES)
def test_every_mutant_of_every_statement_is_refuted_or_listed(label, mutant):
    s = REGISTRY[label]
    hyp = [e for _, e in s.nonzero]
    changed = MUTANTS[mutant](s.rhs)
    if (changed - s.rhs).is_zero_matrix if isinstance(changed, sp.MatrixBase) else (changed - s.rhs) == 0:
        return                                             # not a mutant: the side did not change
    if refuted(s.lhs, changed, hyp):
        assert (label, mutant) not in EQUIVALENT, f"{label}: the {mutant} mutant is listed as equivalent but is refuted"
        return
    assert (label, mutant) in EQUIVALENT, f"{label}: the {mutant} mutant survives; list it as equivalent, with the reason"
    assert not refuted(s.lhs, s.rhs, hyp), f"{label} itself is refuted"


@pytest.mark.parametrize("label", [label for label, s in REGISTRY.items() if s.kind == "distinct"])
def test_a_distinct_statement_made_equal_is_not_established(label):
    s = REGISTRY[label]
    with pytest.raises(AssertionError, match=label):
        statements.establish(label, s.lhs, s.lhs)


def test_establish_refuses_another_statement_under_the_label():
    s = REGISTRY["eq-24"]
    with pytest.raises(AssertionError, match="eq-24: the right side"):
        statements.establish("eq-24", s.lhs, 2 * s.rhs)
    with pytest.raises(AssertionError, match="eq-9: the left side"):
        statements.establish("eq-9", sp.zeros(3, 3), sp.zeros(3, 3))


@pytest.mark.parametrize("label", list(REGISTRY))
def test_every_statement_states_the_hypotheses_its_denominators_need(label):
    hs.covered(REGISTRY[label])


def test_a_statement_that_divides_by_b_dot_b_needs_b_nonzero():
    s = REGISTRY["eq-29"]
    bare = s._replace(nonzero=tuple(h for h in s.nonzero if h[0] != "b != 0"))
    with pytest.raises(ValueError, match="do not say is non-zero"):
        hs.covered(bare)


def test_decide_refuses_a_denominator_outside_the_hypotheses():
    b, q, R, B, E = hs.general_essential()
    bb = b.dot(b)
    qq = sum(x**2 for x in q)
    lhs, rhs = (hs.cofactors(E) - B * E) / bb, R              # eq 24 divided by b . b
    with pytest.raises(ValueError, match="not among its hypotheses"):
        hs.decide(lhs, rhs, [qq])                              # b != 0 not assumed
    assert hs.decide(lhs, rhs, [qq, bb])


def test_is_zero_refuses_zero_denominators_and_what_is_not_sympy():
    b, q, R, B, E = hs.general_essential()
    x, y = sp.symbols("x y")
    q1, q2 = (x + y) ** 2 - x**2 - 2 * x * y - y**2, (x - y) ** 2 - x**2 + 2 * x * y - y**2
    for zero_over_zero in (1 + q1 / q2, hs.det(E.T) / hs.det(E) - 2):
        with pytest.raises(ValueError, match="identically zero"):
            hs.is_zero(zero_over_zero)
    for junk in (0, "0", True, sp.zeros(0, 0), 0.5 * x):
        with pytest.raises(ValueError):
            hs.is_zero(junk)
