"""The batched kernels behind :func:`horn.decompose` and :func:`horn.essential_residual`.

A stack of ``N`` matrices is held as nine contiguous arrays ``x[k]`` of length ``N``, entry
``E[i, j]`` at ``k = 3 i + j``, and every formula of the paper is written out on them with
elementwise arithmetic.  That is much faster than small-matrix products on an ``(N, 3, 3)``
array, and each member is still computed by exactly the operations it would get on its own.
The arrays must already be divided by each member's largest absolute entry.

The same functions also run on nine Python floats (``ops=SCALAR``), which is what a single
matrix takes: the operations, and so the rounding, are exactly those of the batched path, at a
fraction of numpy's per-call overhead.
"""
import math

import numpy as np


class _Vector:
    where = staticmethod(np.where)
    both = staticmethod(np.logical_and)
    negate = staticmethod(np.logical_not)
    sqrt = staticmethod(np.sqrt)
    abs = staticmethod(np.abs)
    zero = staticmethod(np.zeros_like)


class _Scalar:
    where = staticmethod(lambda c, a, b: a if c else b)
    both = staticmethod(lambda a, b: a and b)
    negate = staticmethod(lambda a: not a)
    sqrt = staticmethod(math.sqrt)
    abs = staticmethod(abs)
    zero = staticmethod(lambda like: 0.0)


VECTOR, SCALAR = _Vector, _Scalar


def to_rows(E):
    """``(..., 3, 3)`` to nine contiguous rows ``(9, N)``, always a copy, and the leading shape."""
    lead = E.shape[:-2]
    return E.reshape(-1, 9).T.copy(), lead


def scaled_rows(E):
    """Rows of ``E``, each member divided by its largest absolute entry, and that entry.

    The entry is NaN or inf exactly when the member has a NaN or infinite entry.
    """
    x, lead = to_rows(E)
    if not x.shape[1]:
        return x, np.zeros(0), lead
    s = np.maximum(x.max(axis=0), -x.min(axis=0))   # max and min propagate NaN
    with np.errstate(invalid="ignore"):
        x /= np.where(s > 0, s, 1.0)
    return x, s, lead


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def gram(x):
    """The six distinct entries of E E^T, (m00, m11, m22, m01, m02, m12), shared by both kernels."""
    r0, r1, r2 = x[0:3], x[3:6], x[6:9]
    d = lambda u, v: u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    return d(r0, r0), d(r1, r1), d(r2, r2), d(r0, r1), d(r0, r2), d(r1, r2)


def residuals(x, g=None, ops=VECTOR):
    """Scale-free residuals ``|det E| / |E|^3`` and ``|2 E E^T E - Tr(E E^T) E| / |E|^3``."""
    m00, m11, m22, m01, m02, m12 = gram(x) if g is None else g
    tr = m00 + m11 + m22
    f3 = tr * ops.sqrt(tr)
    c1, c2, c3 = (x[0], x[3], x[6]), (x[1], x[4], x[7]), (x[2], x[5], x[8])
    k1 = _cross(c2, c3)
    det = c1[0] * k1[0] + c1[1] * k1[1] + c1[2] * k1[2]
    M = ((m00, m01, m02), (m01, m11, m12), (m02, m12, m22))
    sq = ops.zero(tr)
    for i in range(3):
        for j in range(3):
            v = M[i][0] * x[j]
            v += M[i][1] * x[3 + j]
            v += M[i][2] * x[6 + j]
            v *= 2.0
            v -= tr * x[3 * i + j]
            v *= v
            sq += v
    return ops.abs(det) / f3, ops.sqrt(sq) / f3


def baseline(x, g=None, ops=VECTOR):
    """Eq 12 with the largest-diagonal rule of eq 13 and the sign rule: ``b`` (for E / s) as three rows."""
    where = ops.where
    m00, m11, m22, m01, m02, m12 = gram(x) if g is None else g
    half = 0.5 * (m00 + m11 + m22)
    d0, d1, d2 = half - m00, half - m11, half - m22           # the diagonal of b b^T
    pick0 = ops.both(d0 >= d1, d0 >= d2)                      # argmax, ties to the lower index
    pick1 = ops.both(ops.negate(pick0), d1 >= d2)
    row = (where(pick0, d0, where(pick1, -m01, -m02)),
           where(pick0, -m01, where(pick1, d1, -m12)),
           where(pick0, -m02, where(pick1, -m12, d2)))
    root = ops.sqrt(where(pick0, d0, where(pick1, d1, d2)))
    b = [row[0] / root, row[1] / root, row[2] / root]
    a0, a1, a2 = ops.abs(b[0]), ops.abs(b[1]), ops.abs(b[2])   # the sign rule: largest component positive
    lead = where(ops.both(a0 >= a1, a0 >= a2), b[0], where(a1 >= a2, b[1], b[2]))
    flip = where(lead < 0, -1.0, 1.0)
    return b[0] * flip, b[1] * flip, b[2] * flip


def decompose(x, g=None, ops=VECTOR):
    """:func:`baseline`, then eqs 24 and 25.

    Returns ``b`` as three rows and ``R_+``, ``R_-`` as nine rows each (for E / s).
    """
    b = baseline(x, g, ops)
    inv_bb = 1.0 / (b[0] * b[0] + b[1] * b[1] + b[2] * b[2])
    cols = [(x[0], x[3], x[6]), (x[1], x[4], x[7]), (x[2], x[5], x[8])]
    cof = [_cross(cols[1], cols[2]), _cross(cols[2], cols[0]), _cross(cols[0], cols[1])]   # columns of C
    Rp, Rm = [None] * 9, [None] * 9
    for j in range(3):
        be = _cross(b, cols[j])                               # column j of B E
        for i in range(3):
            c = cof[j][i] * inv_bb
            e = be[i] * inv_bb
            Rp[3 * i + j] = c - e
            Rm[3 * i + j] = c + e
    return b, Rp, Rm
