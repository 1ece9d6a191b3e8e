"""Input checks and small 3-vector / 3x3 kernels shared by the chapter modules.

Every kernel here is written out element by element with broadcasting, never
through ``matmul`` or a reduction, so each member of a stack is computed by the
same sequence of floating-point operations as it would be on its own: a stack
gives bit for bit what a loop over its members gives.
"""
import numpy as np

#: Default tolerance of the scale-free essential-matrix residuals (see
#: :func:`horn.constraints.essential_residual`).
DEFAULT_TOL = 1e-8


def _where(mask):
    """Describe the first True entry of a boolean stack mask, for error messages."""
    if mask.ndim == 0:
        return ""
    first = tuple(int(i) for i in np.argwhere(mask)[0])
    return f" (first at stack index {first})"


def as_real(x, name, trailing, check_finite=True):
    """Return ``x`` as a float64 array whose shape ends in ``trailing``.

    Raises ValueError for anything that is not a finite real array of that shape
    (``check_finite=False``: a caller that checks finiteness itself, more cheaply).
    """
    try:
        a = np.asarray(x)
    except Exception as err:  # ragged lists and the like
        raise ValueError(f"{name} is not an array of numbers: {err}") from None
    if a.dtype == object or a.dtype.kind not in "iuf":
        raise ValueError(f"{name} must hold real numbers, got dtype {a.dtype}")
    a = a.astype(np.float64, copy=False)
    want = "(..., " + ", ".join(str(n) for n in trailing) + ")"
    if a.ndim < len(trailing) or a.shape[a.ndim - len(trailing):] != tuple(trailing):
        raise ValueError(f"{name} must have shape {want}, got {a.shape}")
    if not check_finite:
        return a
    axes = tuple(range(-len(trailing), 0))
    bad = ~np.isfinite(a).all(axis=axes)
    if bad.any():
        raise ValueError(f"{name} contains NaN or infinite entries{_where(bad)}")
    return a


def as_matrices(E, name="E", check_finite=True):
    """A finite real (..., 3, 3) float64 array."""
    return as_real(E, name, (3, 3), check_finite)


def as_vectors(v, name):
    """A finite real (..., 3) float64 array."""
    return as_real(v, name, (3,))


def require_nonzero(a, name, what):
    """Raise if any vector (last axis) of a stack is exactly zero."""
    zero = ~(a != 0).any(axis=-1)
    if zero.any():
        raise ValueError(f"{name} is zero{_where(zero)}: {what}")


def max_abs(a, axes):
    """Largest absolute entry over ``axes``, kept for broadcasting."""
    return np.abs(a).max(axis=axes, keepdims=True)


def dot(u, v):
    """u . v over the last axis."""
    return u[..., 0] * v[..., 0] + u[..., 1] * v[..., 1] + u[..., 2] * v[..., 2]


def cross(u, v):
    """u x v over the last axis."""
    u0, u1, u2 = u[..., 0], u[..., 1], u[..., 2]
    v0, v1, v2 = v[..., 0], v[..., 1], v[..., 2]
    return np.stack([u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0], axis=-1)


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
    return dot(A[..., :, 0], cross(A[..., :, 1], A[..., :, 2]))


def require_rotation(R, name="R", tol=DEFAULT_TOL):
    """Raise unless every member of ``R`` is orthonormal with determinant +1 within ``tol``."""
    err = np.abs(matmul(R, transpose(R)) - np.eye(3)).max(axis=(-2, -1))
    bad = err > tol
    if bad.any():
        raise ValueError(f"{name} is not orthonormal: |R R^T - I| = {err[bad].max():.3g} > tol={tol:g}{_where(bad)}")
    bad = det(R) <= 0
    if bad.any():
        raise ValueError(f"{name} has determinant -1, a reflection, not a rotation{_where(bad)}")
