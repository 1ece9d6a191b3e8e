"""The formulas of the paper written out entry by entry: the kernel path behind :func:`horn.decompose`.

A stack of ``N`` matrices is held as nine contiguous arrays ``x[k]`` of length ``N``, entry
``E[i, j]`` at ``k = 3 i + j``, and a stack of vectors as three arrays.  Every formula is
written on these with elementwise arithmetic only.  That is much faster than small-matrix
products on an ``(N, 3, 3)`` array, and each member is computed by exactly the operations it
would get on its own: a stack gives bit for bit what a loop over its members gives.

The same functions run on nine Python floats (``ops=SCALAR``), which is what a single matrix
takes: the operations, and so the rounding, are those of the batched path, at a fraction of
numpy's per-call overhead.  The arrays must already be scaled by a power of two so that the
largest absolute entry of each member lies in [1/2, 1) (:func:`horn._validate.scaled_rows`);
then nothing here overflows, and a finite non-zero member never divides by zero.

This is the only implementation of the cross product, the column cross products, the
determinant and the sign rule; :mod:`horn._elementwise` applies them to ``(..., 3)`` arrays.
"""
import math

import numpy as np


class _Vector:
    where = staticmethod(np.where)
    both = staticmethod(np.logical_and)
    negate = staticmethod(np.logical_not)
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)


class _Scalar:
    where = staticmethod(lambda c, a, b: a if c else b)
    both = staticmethod(lambda a, b: a and b)
    negate = staticmethod(lambda a: not a)
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)


VECTOR, SCALAR = _Vector, _Scalar


def cross(a, b):
    """``a x b`` of two 3-sequences."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    """``a . b`` of two 3-sequences."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def columns(x):
    """The columns ``e1, e2, e3`` of a matrix held as nine rows."""
    return (x[0], x[3], x[6]), (x[1], x[4], x[7]), (x[2], x[5], x[8])


def column_crosses(x):
    """``e2 x e3``, ``e3 x e1``, ``e1 x e2`` (eqs 15-16, 19): the rows of the adjugate, the columns of ``C``."""
    e1, e2, e3 = columns(x)
    return cross(e2, e3), cross(e3, e1), cross(e1, e2)


def det(x, crosses=None):
    """``e1 . (e2 x e3)``, from the column cross products when they are at hand."""
    k1 = cross(columns(x)[1], columns(x)[2]) if crosses is None else crosses[0]
    return dot(columns(x)[0], k1)


def gram(x):
    """The six distinct entries of ``E E^T``, ``(m00, m11, m22, m01, m02, m12)``."""
    r0, r1, r2 = x[0:3], x[3:6], x[6:9]
    return dot(r0, r0), dot(r1, r1), dot(r2, r2), dot(r0, r1), dot(r0, r2), dot(r1, r2)


def sign_rule(b, ops=VECTOR):
    """Flip ``b`` so that its component of largest magnitude is positive; ties go to the lower index."""
    where = ops.where
    a0, a1, a2 = ops.abs(b[0]), ops.abs(b[1]), ops.abs(b[2])
    lead = where(ops.both(a0 >= a1, a0 >= a2), b[0], where(a1 >= a2, b[1], b[2]))
    s = where(lead < 0, -1.0, 1.0)
    return b[0] * s, b[1] * s, b[2] * s


def baseline(g, ops=VECTOR):
    """Eq 12 with the largest-diagonal rule of eq 13, then the sign rule: ``b`` as three rows.

    Only the Gram entries ``g`` are needed.  ``b b^T = N = 1/2 Tr(E E^T) I - E E^T``; the row of
    ``N`` with the largest diagonal element ``N_kk`` divided by ``sqrt(N_kk)`` is ``b``.
    """
    where = ops.where
    m00, m11, m22, m01, m02, m12 = g
    half = 0.5 * (m00 + m11 + m22)
    d0, d1, d2 = half - m00, half - m11, half - m22           # the diagonal of N
    pick0 = ops.both(d0 >= d1, d0 >= d2)                      # argmax, ties to the lower index
    pick1 = ops.both(ops.negate(pick0), d1 >= d2)
    row = (where(pick0, d0, where(pick1, -m01, -m02)),
           where(pick0, -m01, where(pick1, d1, -m12)),
           where(pick0, -m02, where(pick1, -m12, d2)))
    root = ops.sqrt(where(pick0, d0, where(pick1, d1, d2)))
    return sign_rule((row[0] / root, row[1] / root, row[2] / root), ops)


def rank_one_residual(g, b, ops=VECTOR):
    """``|N - b b^T|_F / (sqrt(2) Tr N)`` with ``N = 1/2 Tr(E E^T) I - E E^T`` (eq 12).

    Zero exactly when ``E`` is essential and ``b`` is its baseline.  It is first order in the
    distance of ``E`` from the essential matrices, and at least the cubic residual when
    ``det E = 0`` (the essential-matrix chapter shows why).
    """
    m00, m11, m22, m01, m02, m12 = g
    half = 0.5 * (m00 + m11 + m22)
    r00 = (half - m00) - b[0] * b[0]
    r11 = (half - m11) - b[1] * b[1]
    r22 = (half - m22) - b[2] * b[2]
    r01 = m01 + b[0] * b[1]
    r02 = m02 + b[0] * b[2]
    r12 = m12 + b[1] * b[2]
    sq = r00 * r00 + r11 * r11 + r22 * r22 + 2.0 * (r01 * r01 + r02 * r02 + r12 * r12)
    return ops.sqrt(0.5 * sq) / half


def det_residual(d, g, ops=VECTOR):
    """``|det E| / |E|_F^3`` from the determinant and the Gram entries."""
    t = g[0] + g[1] + g[2]
    return ops.abs(d) / (t * ops.sqrt(t))


def cubic_residual(x, g, ops=VECTOR):
    """``|2 E E^T E - Tr(E E^T) E|_F / |E|_F^3``: the classic cubic constraint, for diagnosis only."""
    m00, m11, m22, m01, m02, m12 = g
    t = m00 + m11 + m22
    M = ((m00, m01, m02), (m01, m11, m12), (m02, m12, m22))
    sq = 0.0
    for i in range(3):
        for j in range(3):
            v = 2.0 * (M[i][0] * x[j] + M[i][1] * x[3 + j] + M[i][2] * x[6 + j]) - t * x[3 * i + j]
            sq = sq + v * v
    return ops.sqrt(sq) / (t * ops.sqrt(t))


def rotations(x, b, crosses):
    """Eqs 24 and 25: ``R_+ = (C - B E) / (b . b)`` and ``R_- = (C + B E) / (b . b)``, nine rows each."""
    inv_bb = 1.0 / dot(b, b)
    Rp, Rm = [None] * 9, [None] * 9
    for j, e in enumerate(columns(x)):
        be = cross(b, e)                                      # column j of B E
        for i in range(3):
            c = crosses[j][i] * inv_bb                        # C[i, j]: column j of C is crosses[j]
            v = be[i] * inv_bb
            Rp[3 * i + j] = c - v
            Rm[3 * i + j] = c + v
    return Rp, Rm


def decompose(x, ops=VECTOR, check=True):
    """Both decompositions of ``E`` and, with ``check``, the two residuals of the essential test.

    Returns ``b`` (three rows), ``R_+`` and ``R_-`` (nine rows each), and ``(det, rank_one)``
    residuals, or None without ``check``.
    """
    g = gram(x)
    crosses = column_crosses(x)
    b = baseline(g, ops)
    Rp, Rm = rotations(x, b, crosses)
    if not check:
        return b, Rp, Rm, None
    return b, Rp, Rm, (det_residual(det(x, crosses), g, ops), rank_one_residual(g, b, ops))
