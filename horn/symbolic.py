"""Symbolic set-up shared by every proof in the book and the tests (needs sympy).

A proof in this book holds for every baseline ``b`` in R^3 and every rotation
``R`` in SO(3): ``b`` is three real symbols, and ``R = M(q) / (q . q)`` is the
Euler-Rodrigues (quaternion) form, which reaches every rotation, half-turns
included, as ``q`` ranges over the non-zero quaternions.  An identity is proved
when ``lhs - rhs`` reduces to exactly zero as a rational function of the
symbols (:func:`is_zero`); no floating-point number may take part.
"""
import sympy as sp
from sympy.core import random as sympy_random

__all__ = ["vector", "skew", "quaternion_matrix", "rotation_from_quaternion", "det", "cofactors", "general_pose", "general_essential",
           "is_zero", "decide", "covered", "holds", "reduced", "equal"]


def vector(name, n=3):
    """A column of ``n`` real symbols ``name1 ... name_n``.

    >>> vector("b").T
    Matrix([[b1, b2, b3]])
    """
    return sp.Matrix(sp.symbols(f"{name}1:{n + 1}", real=True))


def skew(v):
    """The matrix ``V`` with ``V w = v x w``.

    >>> skew(vector("b"))
    Matrix([
    [  0, -b3,  b2],
    [ b3,   0, -b1],
    [-b2,  b1,   0]])
    """
    v1, v2, v3 = v
    return sp.Matrix([[0, -v3, v2], [v3, 0, -v1], [-v2, v1, 0]])


def quaternion_matrix(q):
    """``M(q)``, with ``M(q) = (q . q) R`` for the rotation ``R`` of ``q = (w, x, y, z)``.

    >>> w, x, y, z = sp.symbols("w x y z", real=True)
    >>> quaternion_matrix((w, x, y, z))[0, 1]
    -2*w*z + 2*x*y
    """
    w, x, y, z = q
    return sp.Matrix([
        [w**2 + x**2 - y**2 - z**2, 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), w**2 - x**2 + y**2 - z**2, 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), w**2 - x**2 - y**2 + z**2]])


def rotation_from_quaternion(q):
    """The rotation ``M(q) / (q . q)`` of a symbolic quaternion ``q``.

    >>> R = rotation_from_quaternion(sp.symbols("q0:4", real=True))
    >>> is_zero(R * R.T - sp.eye(3)) and is_zero(R.det() - 1)
    True
    """
    return quaternion_matrix(q) / sum(c**2 for c in q)


def det(M):
    """The determinant of a 3x3 symbolic matrix as the triple product of its columns.

    Exact like ``Matrix.det()``, and much faster on large rational entries, because it forms
    no intermediate quotients.

    >>> is_zero(det(skew(vector("b"))))
    True
    """
    c1, c2, c3 = (M[:, i] for i in range(3))
    return c1.dot(c2.cross(c3))


def cofactors(M):
    """The cofactor matrix of a 3x3 symbolic matrix, its columns the cross products of columns of ``M``.

    Columns ``m2 x m3, m3 x m1, m1 x m2``: the same matrix as ``M.cofactor_matrix()`` (the paper's
    eq 19 writes its transpose, the adjugate), built without minors.

    >>> G = sp.Matrix(3, 3, sp.symbols("g0:9"))
    >>> is_zero(cofactors(G) - G.cofactor_matrix())
    True
    """
    m1, m2, m3 = (M[:, i] for i in range(3))
    return sp.Matrix.hstack(m2.cross(m3), m3.cross(m1), m1.cross(m2))


def general_essential():
    """Every essential matrix: ``(b, q, R, B, E)`` with ``(b, q, R)`` of :func:`general_pose`, ``B = skew(b)``, ``E = B R``.

    >>> b, q, R, B, E = general_essential()
    >>> is_zero(E - skew(b) * R)
    True
    """
    b, q, R = general_pose()
    B = skew(b)
    return b, q, R, B, B * R


def general_pose():
    """Symbols for every pose: ``(b, q, R)`` with ``b = (b1, b2, b3)``, ``q = (q0, ..., q3)``, ``R = rotation_from_quaternion(q)``.

    >>> b, q, R = general_pose()
    >>> q
    (q0, q1, q2, q3)
    """
    q = sp.symbols("q0:4", real=True)
    return vector("b"), q, rotation_from_quaternion(q)


def _entries(expr, what="is_zero"):
    """The entries of a sympy scalar or matrix; anything else is refused."""
    if isinstance(expr, sp.MatrixBase):
        if expr.shape[0] * expr.shape[1] == 0:
            raise ValueError(f"{what} got an empty matrix, which proves nothing")
        return list(expr)
    if isinstance(expr, sp.Basic):
        return [expr]
    raise ValueError(f"{what} takes a sympy expression or matrix, got {type(expr).__name__} {expr!r}: "
                     "a Python number or string proves nothing")


def _refuse(e):
    """Refuse an entry outside the class that :func:`is_zero` decides, or with a zero denominator in sight."""
    if e.has(sp.Float):
        raise ValueError(f"a floating-point number takes part in {e}; proofs must be exact: "
                         "write 1/2 as sp.Rational(1, 2), or convert with sp.nsimplify(x, rational=True)")
    symbols = sorted(e.free_symbols, key=str)
    if symbols and not e.is_rational_function(*symbols) or not symbols and not e.is_rational:
        raise ValueError(f"{e} is not a rational function of its symbols with rational coefficients, "
                         "the class of expressions is_zero decides")
    for power in e.atoms(sp.Pow):
        if power.exp.is_negative and sp.expand(power.base) == 0:
            raise ValueError(f"a denominator is identically zero ({power.base}): the expression is 0/0 "
                             "and proves nothing")


def _fraction(e):
    """Numerator and denominator of one entry over a common denominator, refusing a zero denominator."""
    _refuse(e)
    num, den = sp.fraction(sp.together(e))
    if sp.expand(den) == 0:
        raise ValueError(f"the common denominator of {e} is identically zero: 0/0 proves nothing")
    return num, den


def _in_ring(e, gens):
    """Numerator and denominator of a rational expression ``e`` as polynomials of sympy's sparse ring
    (``gens`` maps each symbol to its generator): sums and products multiplied out term by term, the
    denominators multiplied together (no gcd is taken, so nothing is cancelled)."""
    one = next(iter(gens.values())).ring.one
    if e.is_Symbol:
        return gens[e], one
    if e.is_Rational:
        return one * e.p, one * e.q
    if e.is_Add or e.is_Mul:
        parts = [_in_ring(a, gens) for a in e.args]
        num, den = parts[0]
        for n, d in parts[1:]:
            if e.is_Mul:
                num, den = num * n, den * d
            elif d == den:
                num = num + n
            else:
                num, den = num * d + n * den, den * d
        return num, den
    if e.is_Pow and e.exp.is_Integer:
        n, d = _in_ring(e.base, gens)
        k = int(e.exp)
        return (n**k, d**k) if k >= 0 else (d**-k, n**-k)
    raise ValueError(f"{e} is not a rational function of its symbols with rational coefficients")


def is_zero(expr):
    """Whether a symbolic scalar or matrix is identically zero, decided exactly.

    Decides exactly this class: entries that are rational functions of real symbols with
    rational coefficients (sums, products, integer powers and quotients of symbols and
    rationals; no floats, no ``sqrt``, no functions).  Each entry is brought over a common
    denominator in the ring of polynomials with rational coefficients (sympy's sparse
    polynomials: every product multiplied out, the denominators multiplied together): the
    entry is identically zero exactly when that numerator has no terms.  No heuristic
    simplification takes part, and no cancellation either, so that a denominator found
    identically zero (0/0) is refused, never cancelled away.

    An identity so decided holds wherever its denominators do not vanish.  ``is_zero`` refuses
    (``ValueError``) what it cannot decide soundly: a denominator that is identically zero (so
    that the entry is 0/0, as a division by ``det E`` would be), a floating-point number, an
    expression outside the class, an empty matrix, and anything that is not a sympy object
    (``0``, ``"0"``, ``True``).  Which denominators may vanish is the business of the
    statement's hypotheses: see :func:`holds`.

    >>> b = vector("b")
    >>> is_zero(skew(b) * b)
    True
    >>> is_zero(skew(b) + skew(b).T), is_zero(skew(b) * skew(b))
    (True, False)
    >>> x, y = sp.symbols("x y")
    >>> zero1, zero2 = (x + y)**2 - x**2 - 2*x*y - y**2, (x - y)**2 - x**2 + 2*x*y - y**2
    >>> is_zero(1 + zero1 / zero2)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: a denominator is identically zero (...): the expression is 0/0 and proves nothing
    """
    entries = _entries(expr)
    for e in entries:
        _refuse(e)
    symbols = sorted(set().union(*(e.free_symbols for e in entries)), key=str) or [sp.Dummy("none")]
    gens = dict(zip(symbols, sp.polys.rings.ring(symbols, sp.QQ)[1:]))
    for e in entries:
        num, den = _in_ring(e, gens)
        if not den:
            raise ValueError(f"the common denominator of {e} is identically zero: 0/0 proves nothing")
        if num:
            return False
    return True


def _factors(expr):
    """The irreducible polynomial factors of an expression's numerator, as expanded polynomials.

    sympy's multivariate factorisation (Wang's algorithm) draws evaluation points at random, and
    a rare draw makes it run for many minutes; the generator is seeded first, so that every run
    takes the same, quick path.
    """
    num, _ = sp.fraction(sp.together(expr))
    sympy_random.seed(0)
    return [sp.expand(f) for f, _ in sp.factor_list(num)[1]]


def _allowed(den, factors):
    """Whether every factor of a denominator is a non-zero number or one of ``factors``, up to a constant."""
    for part in sp.Mul.make_args(den):
        base = part.base if isinstance(part, sp.Pow) else part
        if base.is_number:
            if base == 0:
                return False
            continue
        base = sp.expand(base)
        if any(sp.cancel(base / f).is_number for f in factors):
            continue
        if not all(any(sp.cancel(g / f).is_number for f in factors) for g in _factors(base)):
            return False
    return True


def _hypothesis_factors(nonzero):
    """The irreducible factors of the expressions a statement assumes non-zero."""
    return [f for e in nonzero for f in _factors(e)]


def _check_denominator(den, factors, what):
    if not _allowed(den, factors):
        raise ValueError(what.format(sp.factor(den)))


def decide(lhs, rhs, nonzero=()):
    """Whether ``lhs = rhs`` identically, where each of the ``nonzero`` expressions does not vanish.

    :func:`is_zero` of the difference, with one more check: every factor of every denominator
    must be a factor of one of the ``nonzero`` expressions (the statement's hypotheses), so that
    an identity that divides by ``b . b`` is not accepted unless ``b != 0`` is assumed.
    """
    factors = _hypothesis_factors(nonzero)
    for e in _entries(lhs - rhs, "decide"):
        num, den = _fraction(e)
        _check_denominator(den, factors, "a denominator of the statement, {}, is not among its hypotheses")
        if sp.expand(num) != 0:
            return False
    return True


def _nonzero_difference(d, nonzero):
    """Whether ``d`` (a number, vector or matrix) is non-zero under the hypotheses ``nonzero``."""
    entries = [sp.cancel(x) for x in _entries(d if isinstance(d, sp.MatrixBase) else sp.sympify(d), "establish")]
    if all(x.is_number for x in entries):
        return any(x != 0 for x in entries)
    square = sp.cancel(sum(x**2 for x in entries))
    return any((sp.cancel(square / e)).is_number and sp.cancel(square / e) > 0 for e in nonzero)


def covered(statement):
    """Raise unless every denominator of a registered statement's two sides is covered by its hypotheses.

    Checked on each side separately, so that a division by ``b . b`` that cancels in the
    difference of the sides still needs ``b != 0``.
    """
    factors = _hypothesis_factors(e for _, e in statement.nonzero)
    what = (f"{statement.label} divides by {{}}, which its hypotheses "
            f"({', '.join(statement.hypotheses)}) do not say is non-zero")
    for side in (statement.lhs, statement.rhs):
        for e in _entries(side if isinstance(side, sp.MatrixBase) else sp.sympify(side), "establish"):
            _check_denominator(_fraction(e)[1], factors, what)


def holds(statement, lhs, rhs):
    """Raise AssertionError, naming the statement, unless ``lhs`` and ``rhs`` are its two sides and it holds.

    ``statement`` is a registered ``Statement`` of ``horn.statements``.  The two sides given must
    be the registered ones, decided exactly under the statement's hypotheses (:func:`decide`), so
    that a proof cannot prove something else under the label.  An ``equal`` statement must then
    hold; for a ``distinct`` one its invariant must take values at ``lhs`` and ``rhs`` whose
    difference is non-zero under the hypotheses (``Tr(R_- R^T) = -1`` against 3).
    :func:`horn.statements.establish` calls this after looking the label up.
    """
    label, hyp = statement.label, [e for _, e in statement.nonzero]
    for side, mine, theirs in (("left", lhs, statement.lhs), ("right", rhs, statement.rhs)):
        if isinstance(theirs, sp.MatrixBase) != isinstance(mine, sp.MatrixBase) or (
                isinstance(theirs, sp.MatrixBase) and mine.shape != theirs.shape):
            raise AssertionError(f"{label}: the {side} side has the wrong shape for the registered statement")
        if not decide(mine, theirs, hyp):
            raise AssertionError(f"{label}: the {side} side is not the registered statement's")
    if statement.kind == "equal":
        if not decide(lhs, rhs, hyp):
            raise AssertionError(f"{label} does not hold")
    elif not _nonzero_difference(statement.invariant(lhs) - statement.invariant(rhs), hyp):
        raise AssertionError(f"{label}: the two sides are not shown to be distinct")
    return True


def reduced(expr):
    """Each entry as one reduced fraction (``cancel``): an exact normal form that keeps later steps small.

    >>> b, q, R = general_pose()
    >>> reduced((skew(b) * R) * (skew(b) * R).T)[0, 0]
    b2**2 + b3**2
    """
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(sp.cancel)
    return sp.cancel(expr)


def equal(lhs, rhs):
    """``is_zero(lhs - rhs)``: whether two symbolic expressions or matrices are identical."""
    return is_zero(sp.Matrix(lhs) - sp.Matrix(rhs)) if isinstance(lhs, sp.MatrixBase) else is_zero(lhs - rhs)
