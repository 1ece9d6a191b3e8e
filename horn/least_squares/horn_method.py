"""Horn's method: the closed-form baseline for a rotation, and Horn's iteration with the weights held at the
current pose for each step, from the 60 icosahedral rotations (chapter 13, *Horn's method*).
"""
import itertools
from typing import NamedTuple

import numpy as np

from .. import _elementwise as ew
from .. import _validate as v
from ..how_many_solutions import _in_front
from ..noisy_essential import _nearest_rotation
from ..scene import _rotation_from_quaternion
from .terms import (_FAILURES, ALONG_BASELINE, Orientation, _coplanarity, _in_image, _most_in_front, _pixel_variance,
                    _unweighted, _variance)

#: The values of the ``weights`` argument of :func:`horn_relative_orientation`.
HORN_WEIGHTS = ("angles", "pixels", "none")


def icosahedral_rotations():
    """The 60 rotations of the icosahedron, a fixed set spread evenly over all rotations.

    They are the rotations of the 120 unit quaternions of the 600-cell, ``q`` and ``-q`` giving the
    same rotation: the eight ``(+-1, 0, 0, 0)`` and their permutations, the sixteen
    ``(+-1, +-1, +-1, +-1) / 2``, and the 96 even permutations of ``(+-phi, +-1, +-1/phi, 0) / 2`` with
    ``phi`` the golden ratio.  Every rotation is within 44.5 degrees of one of them (:func:`horn.rotation_error`).

    Returns
    -------
    ndarray, shape (60, 3, 3)
        In a fixed order, the identity first.

    Examples
    --------
    >>> Rs = icosahedral_rotations()
    >>> Rs.shape, bool(np.allclose(Rs[0], np.eye(3)))
    ((60, 3, 3), True)
    """
    return _icosahedral_rotations()


def _icosahedral_rotations():
    """:func:`icosahedral_rotations`, a new array at each call."""
    phi = (1 + 5 ** 0.5) / 2
    signs = lambda k: np.array(list(itertools.product((1.0, -1.0), repeat=k)))
    even = [p for p in itertools.permutations(range(4))
            if sum(p[i] > p[j] for i in range(4) for j in range(i + 1, 4)) % 2 == 0]
    q = [np.eye(4)[k] * s for k in range(4) for s in (1.0, -1.0)]
    q += list(signs(4) / 2)
    for s in signs(3):
        u = np.array([phi, 1.0, 1 / phi, 0.0]) * np.append(s, 1.0) / 2
        for p in even:
            w = np.zeros(4)
            w[list(p)] = u
            q.append(w)
    q = np.array(q)
    lead = q[np.arange(len(q)), np.argmax(np.abs(q) > 0, axis=1)]
    q = q[lead > 0]
    return _rotation_from_quaternion(q)


def baseline_from_rotation(l, r, R, weights=None):
    """The unit baseline that minimises ``sum_k w_k t_k^2`` for a given rotation, in closed form.

    The unit eigenvector of the smallest eigenvalue of ``Z = sum_k w_k c_k c_k^T``, ``c_k = R r_k x l_k``, with
    the sign that puts more pairs in front of both cameras (on a tie, its largest component positive).
    Chapter 13 derives it: :ref:`ls-horn-method`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        Ray pairs, ``n >= 2``.
    R : array_like, shape (..., 3, 3)
        Rotation.  The stack shapes broadcast.
    weights : array_like, shape (..., n), optional
        Non-negative weights held fixed; default all 1.

    Returns
    -------
    b : ndarray, shape (..., 3)
    cost : ndarray, shape (...)
        The smallest eigenvalue, ``sum_k w_k t_k^2`` at ``b``.

    Raises
    ------
    ValueError
        For bad rays or rotations, negative weights, or a ``Z`` whose two smallest eigenvalues are
        at most 1e-12 times its largest, where the baseline is not determined.

    Examples
    --------
    >>> s = synthetic_scene(4, 20)
    >>> b, cost = baseline_from_rotation(s.l, s.r, s.R)
    >>> bool(np.allclose(b, s.b)), bool(cost < 1e-20)
    (True, True)
    """
    l, r = v.ray_sets(l, "l"), v.ray_sets(r, "r")
    R = v.rotations(R, "R")
    v.stacks(("l", l.shape[:-2]), ("r", r.shape[:-2]), ("R", R.shape[:-2]))
    np.broadcast_shapes(l.shape[-2:], r.shape[-2:])
    if weights is not None:
        weights = v.real_array(weights, "weights", ())
        v.require(weights < 0, "weights must not be negative{at}")
    return _baseline_from_rotation(l, r, R, weights)


def _baseline_from_rotation(l, r, R, weights=None):
    """:func:`baseline_from_rotation` for validated rays, rotations and weights."""
    w = np.ones(np.broadcast_shapes(l.shape[-2:], r.shape[-2:])[0]) if weights is None else weights
    l, r = v.unit(l), v.unit(r)
    c = ew.cross(ew.matvec(R[..., None, :, :], r), l)
    C = np.einsum("...k,...ki,...kj->...ij", w, c, c)
    values, vectors = np.linalg.eigh(C)
    v.require(~(values[..., 1] > 1e-12 * values[..., 2]), "the baseline is not determined by these rays for "
                                                           "this rotation{at}: two eigenvalues of Z are zero")
    b = vectors[..., 0]
    k = np.argmax(np.abs(b), axis=-1)[..., None]
    b = b * np.sign(np.take_along_axis(b, k, -1))
    ahead = _in_front(l, r, b[..., None, :], R[..., None, :, :]).sum(axis=-1)
    behind = _in_front(l, r, -b[..., None, :], R[..., None, :, :]).sum(axis=-1)
    return np.where((behind > ahead)[..., None], -b, b), values[..., 0]


def _horn_weights(l, rp, b, R, t, c, d, weights):
    """``(w, code)`` at the current pose for Horn's scheme: the weights to hold for a step, and the failure
    code (:data:`_FAILURES`) of each member, 0 where every pair has a weight."""
    if weights == "none":
        return np.ones(t.shape), np.zeros(t.shape[:-1], dtype=int)
    if weights == "angles":
        D, size = _variance(l, rp, b[..., None, :], t, c, d, gradients=False)
        along, perpendicular = _unweighted(D, t, size)
    else:
        D = _pixel_variance(l, rp, b[..., None, :], R)
        none = ~(D > ALONG_BASELINE)
        return 1 / np.where(none, 1.0, D), np.where(none.any(axis=-1), 6, 0)
    code = np.where(perpendicular.any(axis=-1), 5, np.where(along.any(axis=-1), 1, 0))
    return 1 / np.where(along | perpendicular, 1.0, D), code


def _horn_fit(l, r, b, R, weights, max_iter, xtol):
    """Horn's iteration from each start, on flat (m, n, 3) rays and (m, 3), (m, 3, 3) starts.

    Each iteration holds the weights at the current pose and solves Horn's linear system of
    :func:`horn_iterate` for the step ``(db, omega)`` and the multiplier ``mu``.  Then ``b <- (b + db) / |b + db|`` and ``R <- M(1, omega/2) R / (1 + |omega|^2/4)``.
    A member has settled when the largest component of a step is at most ``xtol``.

    Returns ``(b, R, iterations, status)`` as :func:`_fit`: status 0 for settled, else a key of :data:`_FAILURES`.
    """
    b, R = b.copy(), R.copy()
    m = b.shape[0]
    iterations = np.zeros(m, dtype=int)
    status = np.full(m, 4)
    a = np.arange(m)
    while a.size:
        t, c, d, rp = _coplanarity(l[a], r[a], b[a], R[a])
        w, code = _horn_weights(l[a], rp, b[a], R[a], t, c, d, weights)
        iterations[a] += 1
        status[a[code != 0]] = code[code != 0]
        wc, wd = w[..., None] * c, w[..., None] * d
        A = np.zeros((a.size, 7, 7))
        A[:, :3, :3] = np.matmul(np.swapaxes(wc, -1, -2), c)
        A[:, :3, 3:6] = np.matmul(np.swapaxes(wc, -1, -2), d)
        A[:, 3:6, :3] = np.swapaxes(A[:, :3, 3:6], -1, -2)
        A[:, 3:6, 3:6] = np.matmul(np.swapaxes(wd, -1, -2), d)
        A[:, :3, 6] = A[:, 6, :3] = b[a]
        rhs = np.zeros((a.size, 7))
        rhs[:, :3] = -np.sum(t[..., None] * wc, axis=-2)
        rhs[:, 3:6] = -np.sum(t[..., None] * wd, axis=-2)
        diag = np.diagonal(A, axis1=-2, axis2=-1)[..., :6]
        S = np.ones((a.size, 7))
        S[:, :6] = 1 / np.sqrt(np.where(diag > 0, diag, 1.0))     # Jacobi scaling of the six unknowns
        A, rhs = S[:, :, None] * A * S[:, None, :], S * rhs
        singular = (code == 0) & ~(diag.min(axis=-1) > 0)
        singular[~singular] = ~(np.linalg.cond(A[~singular]) < 1e12)
        status[a[singular & (code == 0)]] = 2
        go = (code == 0) & ~singular
        x = np.zeros((a.size, 7))
        x[go] = S[go] * np.linalg.solve(A[go], rhs[go][..., None])[..., 0]
        db, omega = x[:, :3], x[:, 3:6]
        q = np.concatenate([np.ones((a.size, 1)), 0.5 * omega], axis=-1)
        b_new = v.unit(b[a] + db)
        R_new = ew.matmul(_rotation_from_quaternion(q), R[a])
        b[a[go]], R[a[go]] = b_new[go], R_new[go]
        settled = go & (np.abs(x[:, :6]).max(axis=-1) <= xtol)
        status[a[settled]] = 0
        a = a[go & ~settled & (iterations[a] < max_iter)]
    return b, R, iterations, status


class HornIteration(NamedTuple):
    """The result of :func:`horn_iterate`."""

    b: np.ndarray
    """Unit baseline where the iteration stopped, (..., 3)."""
    R: np.ndarray
    """Rotation where it stopped, (..., 3, 3)."""
    iterations: np.ndarray
    """Steps taken, (...)."""
    settled: np.ndarray
    """Whether a step of at most ``xtol`` was reached within ``max_iter`` steps, (...)."""


def horn_iterate(l, r, b0, R0, weights="angles", max_iter=100, xtol=1e-10):
    """Horn's iteration from one start, with the weights held at the current pose for each step.

    Each step solves Horn's seven linear equations for the baseline step ``db`` (``b . db = 0``) and the
    rotation step ``omega`` that minimise ``sum_k w_k (t_k + c_k . db + d_k . omega)^2``, then renormalises
    ``b`` and turns ``R`` by the unit quaternion ``(1, omega/2)``.  Chapter 13 derives it: :ref:`ls-horn-method`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs.
    b0, R0 : array_like
        The start, (..., 3) and (..., 3, 3): a baseline, not zero, and a rotation within 1e-8; stacks broadcast.
    weights : str
        ``"angles"``, ``"pixels"`` or ``"none"``, as :func:`horn_relative_orientation`.
    max_iter : int
        Steps allowed.
    xtol : float
        Settled when the largest component of a step (radians) is at most this.

    Returns
    -------
    HornIteration
        ``(b, R, iterations, settled)``.

    Raises
    ------
    ValueError
        For bad input, or a member where a pair has no weight or the linear system is singular (the pairs
        do not fix the pose), naming it.  Not settling is not an error: see ``settled``.

    Examples
    --------
    >>> s = synthetic_scene(4, 30)
    >>> it = horn_iterate(s.l, s.r, s.b + [0.05, 0.0, 0.0], s.R)
    >>> bool(it.settled), bool(np.allclose(it.b, s.b / np.linalg.norm(s.b)) and np.allclose(it.R, s.R))
    (True, True)
    """
    l, r, weights, max_iter, xtol = _horn_options(l, r, weights, max_iter, xtol)
    b0 = v.vectors(b0, "b0", nonzero="a zero baseline has no direction")
    R0 = v.rotations(R0, "R0")
    v.stacks(("the rays", l.shape[:-2]), ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
    return _horn_iterate(l, r, b0, R0, weights, max_iter, xtol)


def _horn_iterate(l, r, b0, R0, weights="angles", max_iter=100, xtol=1e-10):
    """:func:`horn_iterate` for validated rays, start and options (whose stacks broadcast)."""
    l, r = v.unit(l), v.unit(r)
    b0, R0 = v.unit(b0), _nearest_rotation(R0)
    lead = np.broadcast_shapes(l.shape[:-2], b0.shape[:-1], R0.shape[:-2])
    n = l.shape[-2]
    flat = lambda x, tail: np.broadcast_to(x, lead + tail).reshape((-1,) + tail)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        b, R, its, status = _horn_fit(flat(l, (n, 3)), flat(r, (n, 3)), flat(b0, (3,)), flat(R0, (3, 3)),
                                      weights, max_iter, xtol)
    bad = (status != 0) & (status != 4)
    if bad.any():
        code = int(status[bad][0])
        raise ValueError(_FAILURES[code].format(at=v.at(bad.reshape(lead)), max_iter=max_iter))
    shape = lambda x: x.reshape(lead + x.shape[1:])
    return HornIteration(shape(b), shape(R), shape(its), shape(status == 0))


def _horn_options(l, r, weights, max_iter, xtol):
    """The validated rays and options of :func:`horn_iterate` and :func:`horn_relative_orientation`."""
    l, r = v.ray_pairs(l, r, 5, "a relative orientation has 5 degrees of freedom and needs at least 5 ray pairs")
    weights = v.option(weights, "weights", HORN_WEIGHTS)
    max_iter = v.integer(max_iter, "max_iter", low=1)
    xtol = v.real_number(xtol, "xtol", low=0.0, low_open=True)
    if weights == "pixels":
        _in_image(v.unit(l), v.unit(r))
    return l, r, weights, max_iter, xtol


def _weighted_residuals(l, r, b, R, weights):
    """``t / sqrt(D)`` at the pose, for the weights of :func:`horn_relative_orientation`, and the failure code."""
    t, c, d, rp = _coplanarity(l, r, b, R)
    w, code = _horn_weights(l, rp, b, R, t, c, d, weights)
    return t * np.sqrt(w), code


def horn_relative_orientation(l, r, R0=None, starts=None, weights="angles", max_iter=100, xtol=1e-10):
    """Horn's relative orientation, with the weights held fixed for each step, from no initial guess.

    From each start rotation, its closed-form baseline, then :func:`horn_iterate`.  Of the starts that settle
    it keeps the lowest cost ``sum_k w_k t_k^2`` (within a relative 1e-9, then the most pairs in front, then
    the first), and of its four poses of equal cost the one most in front.  Chapter 13: :ref:`ls-horn-method`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs, left and right, each in its camera's coordinates.
    R0 : array_like, shape (..., 3, 3), optional
        One start rotation (within 1e-8); its pose is returned as it settles, with no choice among four.
    starts : array_like, optional
        The ``k >= 1`` start rotations without ``R0``, (k, 3, 3); default the 60 :func:`icosahedral_rotations`.
    weights : str
        ``"angles"``: :func:`horn_weights`; ``"pixels"``: :func:`pixel_weights`; ``"none"``: all alike.
    max_iter : int
        Iterations allowed to each start.
    xtol : float
        Settled when the largest component of a step (radians) is at most this.

    Returns
    -------
    Orientation
        ``(b, R, residuals, iterations, start, in_front)``, residuals ``sqrt(w_k) t_k``, ``start`` -1 for ``R0``.

    Raises
    ------
    ValueError
        For bad rays, fewer than 5 pairs, a bad start or option, or a member where no start settled.

    Examples
    --------
    >>> s = synthetic_scene(4, 30); fit = horn_relative_orientation(s.l, s.r)
    >>> bool(np.allclose(fit.b, s.b / np.linalg.norm(s.b)) and np.allclose(fit.R, s.R)), int(fit.in_front)
    (True, 30)
    """
    l, r, weights, max_iter, xtol = _horn_options(l, r, weights, max_iter, xtol)
    if R0 is not None:
        if starts is not None:
            raise ValueError("give R0 or starts, not both")
        R0 = v.rotations(R0, "R0")
        v.stacks(("the rays", l.shape[:-2]), ("R0", R0.shape[:-2]))
    elif starts is not None:
        starts = v.rotations(starts, "starts")
        if starts.ndim != 3 or starts.shape[0] == 0:
            raise ValueError(f"starts must have shape (k, 3, 3) with k >= 1, got {starts.shape}")
    return _horn_relative_orientation(l, r, R0, starts, weights, max_iter, xtol)


def _horn_relative_orientation(l, r, R0=None, starts=None, weights="angles", max_iter=100, xtol=1e-10):
    """:func:`horn_relative_orientation` for validated rays, start or starts, and options."""
    l, r = v.unit(l), v.unit(r)
    n = l.shape[-2]
    if R0 is not None:
        R0 = _nearest_rotation(R0)
        lead = np.broadcast_shapes(l.shape[:-2], R0.shape[:-2])
        Rs = np.broadcast_to(R0, lead + (3, 3))[..., None, :, :]
    else:
        S = _icosahedral_rotations() if starts is None else _nearest_rotation(starts)
        lead = l.shape[:-2]
        Rs = np.broadcast_to(S, lead + S.shape)
    k = Rs.shape[-3]
    l, r = (np.broadcast_to(x[..., None, :, :], lead + (k, n, 3)).reshape(-1, n, 3) for x in (l, r))
    Rf = Rs.reshape(-1, 3, 3)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        b_start = _baseline_from_rotation(l, r, Rf)[0]
        bf, Rf, its, status = _horn_fit(l, r, b_start, Rf, weights, max_iter, xtol)
        if R0 is None:
            bf, Rf = _most_in_front(l, r, bf, Rf)
        rho, code = _weighted_residuals(l, r, bf, Rf, weights)
    status = np.where((status == 0) & (code != 0), code, status)
    front = _in_front(l, r, bf[:, None, :], Rf[:, None, :, :]).sum(axis=-1)
    m = l.shape[0] // k
    ok = (status == 0).reshape(m, k)
    cost = np.where(ok, np.sum(rho * rho, axis=-1).reshape(m, k), np.inf)
    lowest = cost.min(axis=-1, keepdims=True)
    near = ok & (cost <= lowest * (1 + 1e-9))
    score = np.where(near, front.reshape(m, k), -1)
    first = np.argmax(score, axis=-1)                      # the most in front among the lowest; ties to the first
    failed = ~ok.any(axis=-1)
    if failed.any():
        codes = status.reshape(m, k)[np.flatnonzero(failed)[0]]
        other = codes[codes != 4]
        why = (f"; from some, {_FAILURES[int(other[0])].format(at='', max_iter=max_iter)}" if other.size else "")
        raise ValueError(f"Horn's iteration settled from none of the {k} starts in {max_iter} iterations"
                         f"{v.at(failed.reshape(lead))}{why}; allow more iterations (max_iter), fit the "
                         f"exact cost with relative_orientation, or, if the scene may be planar, decompose its "
                         f"homography with poses_from_homography; if the rays may show no baseline (a pure "
                         f"rotation), rotation_only fits the rotation")
    idx = np.arange(m) * k + first
    pick = lambda x: x[idx].reshape(lead + x.shape[1:])
    start = np.where(R0 is None, first, -1).reshape(lead)
    return Orientation(pick(bf), pick(Rf), pick(rho), pick(its), start, pick(front))
