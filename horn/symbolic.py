"""Symbolic set-up shared by every proof in the book and the tests (needs sympy).

A proof in this book holds for every baseline ``b`` in R^3 and every rotation
``R`` in SO(3): ``b`` is three real symbols, and ``R = M(q) / (q . q)`` is the
Euler-Rodrigues (quaternion) form, which reaches every rotation, half-turns
included, as ``q`` ranges over the non-zero quaternions.  An identity is proved
when ``lhs - rhs`` reduces to exactly zero as a rational function of the
symbols (:func:`is_zero`); no floating-point number may take part.
"""
import sympy as sp

__all__ = ["vector", "skew", "quaternion_matrix", "rotation", "det", "cofactors", "general_pose", "general_essential", "is_zero", "reduced", "equal"]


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


def rotation(q):
    """The rotation ``M(q) / (q . q)`` of a symbolic quaternion ``q``.

    >>> R = rotation(sp.symbols("q0:4", real=True))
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
    """Symbols for every pose: ``(b, q, R)`` with ``b = (b1, b2, b3)``, ``q = (q0, ..., q3)``, ``R = rotation(q)``.

    >>> b, q, R = general_pose()
    >>> q
    (q0, q1, q2, q3)
    """
    q = sp.symbols("q0:4", real=True)
    return vector("b"), q, rotation(q)


def is_zero(expr):
    """Whether a symbolic scalar or matrix is identically zero, decided exactly.

    Each entry is brought over a common denominator (``together``) and its
    numerator expanded: the entry is zero exactly when that polynomial has no
    terms.  No heuristic simplification takes part.  Raises ValueError if a
    floating-point number appears, since a proof must not depend on rounding.

    >>> b = vector("b")
    >>> is_zero(skew(b) * b)
    True
    >>> is_zero(skew(b) + skew(b).T), is_zero(skew(b) * skew(b))
    (True, False)
    """
    entries = list(expr) if isinstance(expr, sp.MatrixBase) else [sp.sympify(expr)]
    for e in entries:
        if e.has(sp.Float):
            raise ValueError(f"a floating-point number takes part in {e}; proofs must be exact")
        if sp.expand(sp.numer(sp.together(e))) != 0:
            return False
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
