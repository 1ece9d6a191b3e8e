"""Chapter *When E is not essential*: essential matrices estimated from noisy rays.

The linear eight-point method of Longuet-Higgins fits ``E`` to ``l^T E r = 0``
over many ray pairs by least squares on its nine entries.  It does not enforce
the three constraints of an essential matrix, so with noisy rays its result is
not decomposable (section 1 of the paper).
"""
import numpy as np

from ._array import _where, as_vectors, max_abs


def eight_point(l, r):
    """The linear eight-point estimate of ``E`` from ``n >= 8`` ray pairs.

    Each ray is first scaled to unit length; ``E`` is the unit vector ``e``
    minimizing ``|A e|`` with row ``k`` of ``A`` the entries of ``l_k r_k^T``
    (the right singular vector of the smallest singular value), reshaped to 3x3.

    Parameters
    ----------
    l : array_like, shape (..., n, 3)
        Left rays, in left camera coordinates.
    r : array_like, shape (..., n, 3)
        Right rays, in right camera coordinates.

    Returns
    -------
    E : ndarray, shape (..., 3, 3)
        Scaled to ``|E|_F = sqrt(2)``, the norm of an essential matrix with a
        unit baseline (eq 17); its sign is arbitrary.  With exact rays from
        eight or more points in general position it is ``+-B R / |b|``; with
        noisy rays it is in general not an essential matrix.

    Raises
    ------
    ValueError
        For fewer than 8 ray pairs, mismatched shapes or zero rays.

    Examples
    --------
    >>> s = synthetic_scene(0, 12)
    >>> E = eight_point(s.l, s.r)
    >>> bool(np.allclose(E, s.E) or np.allclose(E, -s.E))
    True
    """
    l = as_vectors(l, "l")
    r = as_vectors(r, "r")
    if l.ndim < 2 or l.shape != r.shape:
        raise ValueError(f"l and r must both have shape (..., n, 3), got {l.shape} and {r.shape}")
    if l.shape[-2] < 8:
        raise ValueError(f"the eight-point method needs at least 8 ray pairs, got {l.shape[-2]}")
    for v, name in ((l, "l"), (r, "r")):
        zero = ~(v != 0).any(axis=-1)
        if zero.any():
            raise ValueError(f"{name} holds a zero ray{_where(zero)}")
    l = l / max_abs(l, (-1,))
    r = r / max_abs(r, (-1,))
    l = l / np.sqrt((l * l).sum(-1, keepdims=True))
    r = r / np.sqrt((r * r).sum(-1, keepdims=True))
    A = (l[..., :, :, None] * r[..., :, None, :]).reshape(l.shape[:-1] + (9,))
    if A.shape[-2] < 9:  # eight rows: add a zero row so the reduced SVD keeps the null vector
        A = np.concatenate([A, np.zeros(A.shape[:-2] + (9 - A.shape[-2], 9))], axis=-2)
    _, _, Vt = np.linalg.svd(A, full_matrices=False)
    return np.sqrt(2.0) * Vt[..., -1, :].reshape(l.shape[:-2] + (3, 3))
