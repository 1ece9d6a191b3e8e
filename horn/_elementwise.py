"""3-vector and 3x3 operations on ``(..., 3)`` and ``(..., 3, 3)`` arrays, written elementwise.

Never through ``matmul`` or a reduction, so each member of a stack is computed by the same
sequence of floating-point operations as it would be on its own.  The cross product, the
column cross products, the determinant and the sign rule are those of :mod:`horn._kernel`,
applied to the components, either on float64 arrays or on :class:`Wide` numbers, whose exponent
has no bounds.
"""
import numpy as np

from . import _kernel


class Wide:
    """Numbers held as a mantissa in [1/2, 1) and an integer exponent of their own, with ``*``, ``+`` and ``-``.

    Each operation rounds its mantissa exactly as float64 rounds the same operation, and then moves
    the exponent into the exponent array, so nothing overflows or underflows on the way: a formula
    of the kernel evaluated on Wide numbers gives bit for bit what float64 arithmetic with an
    unbounded exponent range gives.  (In a sum, a term below 2^-1074 of the other is dropped, as
    that arithmetic rounds it away too.)  Zero has the exponent ``ZERO``, below any other.
    """

    ZERO = -(1 << 20)
    __slots__ = ("m", "e")

    def __init__(self, m, e):
        self.m, self.e = m, e

    @classmethod
    def of(cls, x):
        """``x`` (finite float64) as Wide numbers; a tuple of arrays as a tuple of Wide numbers."""
        if isinstance(x, tuple):
            return tuple(cls.of(c) for c in x)
        return cls.normal(*np.frexp(x))

    @classmethod
    def normal(cls, m, e):
        """The Wide numbers ``m 2^e``, the mantissa brought back into [1/2, 1)."""
        m, k = np.frexp(m)
        return cls(m, np.where(m == 0, cls.ZERO, np.asarray(e, dtype=np.int64) + k))

    def __mul__(self, other):
        return Wide.normal(self.m * other.m, self.e + other.e)

    def _aligned(self, other):
        top = np.maximum(self.e, other.e)
        return np.ldexp(self.m, self.e - top), np.ldexp(other.m, other.e - top), top

    def __add__(self, other):
        a, b, top = self._aligned(other)
        return Wide.normal(a + b, top)

    def __sub__(self, other):
        a, b, top = self._aligned(other)
        return Wide.normal(a - b, top)


def wide_entries(A):
    """The nine entries of (..., 3, 3) matrices as :class:`Wide` numbers, in the layout of :mod:`horn._kernel`."""
    return [Wide.of(x) for x in entries(A)]


def components(v):
    """The three components of (..., 3) vectors."""
    return v[..., 0], v[..., 1], v[..., 2]


def entries(A):
    """The nine entries of (..., 3, 3) matrices, row by row, in the layout of :mod:`horn._kernel`."""
    return [A[..., i, j] for i in range(3) for j in range(3)]


def vector(parts):
    """(..., 3) vectors from three components (filled in place: much cheaper than stacking small arrays)."""
    a, b, c = (np.asarray(x) for x in parts)
    out = np.empty(np.broadcast_shapes(a.shape, b.shape, c.shape) + (3,), dtype=np.result_type(a, b, c))
    out[..., 0], out[..., 1], out[..., 2] = a, b, c
    return out


def matrix(parts):
    """(..., 3, 3) matrices from nine entries, row by row (filled in place, as :func:`vector`)."""
    parts = [np.asarray(x) for x in parts]
    out = np.empty(np.broadcast_shapes(*(x.shape for x in parts)) + (3, 3), dtype=np.result_type(*parts))
    for k, x in enumerate(parts):
        out[..., k // 3, k % 3] = x
    return out


def dot(u, v):
    """u . v over the last axis."""
    return _kernel.dot(components(u), components(v))


def cross(u, v):
    """u x v over the last axis."""
    return vector(_kernel.cross(components(u), components(v)))


def matmul(A, B):
    """A B for stacks of 3x3 matrices."""
    return (A[..., :, 0, None] * B[..., None, 0, :]
            + A[..., :, 1, None] * B[..., None, 1, :]
            + A[..., :, 2, None] * B[..., None, 2, :])


def matvec(A, v):
    """A v for stacks of 3x3 matrices and 3-vectors."""
    return A[..., :, 0] * v[..., 0, None] + A[..., :, 1] * v[..., 1, None] + A[..., :, 2] * v[..., 2, None]


def outer(u, v):
    """u v^T over the last axis."""
    return u[..., :, None] * v[..., None, :]


def transpose(A):
    """A^T for stacks of matrices."""
    return np.swapaxes(A, -1, -2)


def trace(A):
    """Trace of stacks of 3x3 matrices."""
    return A[..., 0, 0] + A[..., 1, 1] + A[..., 2, 2]


def det(A):
    """Determinant of stacks of 3x3 matrices, as the triple product of the columns."""
    return _kernel.det(entries(A))


def column_crosses(A):
    """Rows ``e2 x e3``, ``e3 x e1``, ``e1 x e2`` of stacks of 3x3 matrices (the adjugate)."""
    return np.stack([vector(c) for c in _kernel.column_crosses(entries(A))], axis=-2)


def skew(b):
    """The matrix ``B`` of ``v -> b x v`` for (..., 3) vectors."""
    b1, b2, b3 = components(b)
    z = np.zeros_like(b1)
    return matrix([z, -b3, b2, b3, z, -b1, -b2, b1, z])


def sign_rule(b):
    """``b`` flipped so that its component of largest magnitude is positive (ties: lower index)."""
    return vector(_kernel.sign_rule(components(b)))
