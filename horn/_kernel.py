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
determinant and the sign rule; ``horn._elementwise`` applies them to ``(..., 3)`` arrays.
"""
import math

import numpy as np


class _Vector:
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)

    @staticmethod
    def select(first, second, a, b, c):
        """Componentwise ``a`` where ``first``, else ``b`` where ``second``, else ``c``."""
        return tuple(np.where(first, p, np.where(second, q, r)) for p, q, r in zip(a, b, c))


class _Scalar:
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)
    select = staticmethod(lambda first, second, a, b, c: a if first else (b if second else c))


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
    k1 = cross((x[1], x[4], x[7]), (x[2], x[5], x[8])) if crosses is None else crosses[0]
    return dot((x[0], x[3], x[6]), k1)


def gram(x):
    """The six distinct entries of ``E E^T``, ``(m00, m11, m22, m01, m02, m12)``."""
    a, b, c, d, e, f, g, h, i = x
    return (a * a + b * b + c * c, d * d + e * e + f * f, g * g + h * h + i * i,
            a * d + b * e + c * f, a * g + b * h + c * i, d * g + e * h + f * i)


def sign_rule(b, ops=VECTOR):
    """Flip ``b`` so that its component of largest magnitude is positive; ties go to the lower index."""
    a0, a1, a2 = ops.abs(b[0]), ops.abs(b[1]), ops.abs(b[2])
    lead, = ops.select((a0 >= a1) & (a0 >= a2), a1 >= a2, (b[0],), (b[1],), (b[2],))
    s = 1.0 - 2.0 * (lead < 0)
    return b[0] * s, b[1] * s, b[2] * s


def baseline(g, ops=VECTOR):
    """Eq 12 with the largest-diagonal rule of eq 13, then the sign rule: ``b`` as three rows.

    Only the Gram entries ``g`` are needed.  ``b b^T = N = 1/2 Tr(E E^T) I - E E^T``; the row of
    ``N`` with the largest diagonal element ``N_kk`` divided by ``sqrt(N_kk)`` is ``b``.
    """
    m00, m11, m22, m01, m02, m12 = g
    half = 0.5 * (m00 + m11 + m22)
    d0, d1, d2 = half - m00, half - m11, half - m22           # the diagonal of N
    pick0 = (d0 >= d1) & (d0 >= d2)                           # argmax, ties to the lower index
    n0, n1, n2, nkk = ops.select(pick0, d1 >= d2, (d0, -m01, -m02, d0), (-m01, d1, -m12, d1), (-m02, -m12, d2, d2))
    root = ops.sqrt(nkk)
    return sign_rule((n0 / root, n1 / root, n2 / root), ops)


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
    s = 1.0 / dot(b, b)
    c1, c2, c3 = crosses                                      # the columns of C
    e1, e2, e3 = columns(x)
    w1, w2, w3 = cross(b, e1), cross(b, e2), cross(b, e3)    # the columns of B E
    Rp = [(c1[0] - w1[0]) * s, (c2[0] - w2[0]) * s, (c3[0] - w3[0]) * s,
          (c1[1] - w1[1]) * s, (c2[1] - w2[1]) * s, (c3[1] - w3[1]) * s,
          (c1[2] - w1[2]) * s, (c2[2] - w2[2]) * s, (c3[2] - w3[2]) * s]
    Rm = [(c1[0] + w1[0]) * s, (c2[0] + w2[0]) * s, (c3[0] + w3[0]) * s,
          (c1[1] + w1[1]) * s, (c2[1] + w2[1]) * s, (c3[1] + w3[1]) * s,
          (c1[2] + w1[2]) * s, (c2[2] + w2[2]) * s, (c3[2] + w3[2]) * s]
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
