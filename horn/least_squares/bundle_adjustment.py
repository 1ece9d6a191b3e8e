"""Maximum likelihood: two-view bundle adjustment, the pose and the points that minimise the reprojection error
in pixels, the points eliminated at each step (chapter 13, *Maximum likelihood: two-view bundle adjustment*).
"""
from typing import NamedTuple

import numpy as np

from .. import _elementwise as ew
from .. import _validate as v
from ..noisy_essential import _nearest_rotation
from ..pixels_to_rays import _rays_from_pixels
from .exact_cost import _relative_orientation
from .steps import _judge, _more_damping, _rounding, _step, _tangent

class Adjustment(NamedTuple):
    """The result of :func:`bundle_adjust`."""

    b: np.ndarray
    """Unit baseline, (..., 3), in left camera coordinates."""
    R: np.ndarray
    """Rotation, (..., 3, 3), taking right camera coordinates to left ones."""
    points: np.ndarray
    """The points, (..., n, 3), in left camera coordinates, on the scale of the unit baseline."""
    residuals: np.ndarray
    """The reprojection errors in pixels, (..., n, 4), ``(u, v)`` in the left image and then in the right one."""
    iterations: np.ndarray
    """Levenberg-Marquardt iterations, counting the start and each step taken that did not end the fit, (...)."""


#: Why bundle adjustment of a member failed, by status code (0 is success).
_BA_FAILURES = {
    2: "the normal equations are singular{at}: the pixels do not fix the pose and the points",
    3: "no step lowers the reprojection error{at}: the pixels may not fix the pose and the points",
    4: "bundle_adjust did not converge in {max_iter} iterations{at}",
    5: "a point lies in the plane z = 0 of a camera{at}, where it has no pixel: the start is too far from the pose",
}


def _projection(x, K):
    """Pixels of points ``x`` (..., n, 3) in a camera ``K`` (..., 3, 3), and the derivative (..., n, 2, 3)
    of each pixel in its point: ``(1/z) [[fx, s, -(u - cx)], [0, fy, -(v - cy)]]``."""
    fx, s, cx = K[..., None, 0, 0], K[..., None, 0, 1], K[..., None, 0, 2]
    fy, cy = K[..., None, 1, 1], K[..., None, 1, 2]
    z = x[..., 2]
    du, dv = (fx * x[..., 0] + s * x[..., 1]) / z, fy * x[..., 1] / z
    zero = np.zeros_like(z)
    J = np.stack([np.stack([fx / z + zero, s / z + zero, -du / z], -1),
                  np.stack([zero, fy / z + zero, -dv / z], -1)], -2)
    return np.stack([du + cx, dv + cy], -1), J


def _reprojection(p_l, p_r, K_l, K_r, b, R, X, jacobian=True):
    """Reprojection errors (m, n, 4) and, with ``jacobian``, their derivatives: in the points (m, n, 4, 3)
    and in the pose step ``(db1, db2, omega)`` (m, n, 4, 5; the left rows are zero).  A right point is
    ``x_r = R^T (X - b)``; it changes by ``R^T dX``, by ``-R^T db`` and, when ``R`` becomes
    ``(I + [omega]x) R``, by ``R^T [X - b]x omega`` (chapter 13 derives it)."""
    Rt = ew.transpose(R)[..., None, :, :]
    Xb = X - b[..., None, :]
    x_r = ew.matvec(Rt, Xb)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        q_l, A_l = _projection(X, K_l)
        q_r, A_r = _projection(x_r, K_r)
    e = np.concatenate([q_l - p_l, q_r - p_r], -1)
    bad = ~(X[..., 2] != 0) | ~(x_r[..., 2] != 0) | ~np.isfinite(e).all(-1)
    if not jacobian:
        return e, None, None, bad.any(-1)
    u1, u2 = _tangent(b)
    # d x_r / d(db1, db2, omega) = [-R^T u1, -R^T u2, R^T [X - b]x], (m, n, 3, 5)
    P = np.concatenate([-ew.matvec(Rt[..., 0, :, :], u1)[..., None, :, None] + 0 * Xb[..., None],
                        -ew.matvec(Rt[..., 0, :, :], u2)[..., None, :, None] + 0 * Xb[..., None],
                        np.matmul(Rt, ew.skew(Xb))], -1)
    A_rRt = np.matmul(A_r, Rt)
    JX = np.concatenate([A_l, A_rRt], -2)
    Jp = np.concatenate([np.zeros(A_r.shape[:-1] + (5,)), np.matmul(A_r, P)], -2)
    return e, JX, Jp, bad.any(-1)


def _positive_definite(V):
    """Whether each symmetric 3x3 block of ``V`` (..., 3, 3) is positive definite beyond rounding, by
    Sylvester's criterion on ``V`` scaled to a unit diagonal: its diagonal positive, its leading 2x2
    minor ``1 - a^2`` positive and its determinant above 1e-14 (for a positive definite block the
    scaled determinant is at most the smallest scaled eigenvalue times 9/4).  Elementwise
    arithmetic only, so that the answer does not depend on the machine's LAPACK."""
    d = np.diagonal(V, 0, -2, -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1 / np.sqrt(d)
        a, b, c = V[..., 0, 1] * s[..., 0] * s[..., 1], V[..., 0, 2] * s[..., 0] * s[..., 2], V[..., 1, 2] * s[..., 1] * s[..., 2]
        det = 1 + 2 * a * b * c - a * a - b * b - c * c
    return (d > 0).all(-1) & (a * a < 1) & (det > 1e-14)


def _normal_step(e, JX, Jp, lam):
    """The damped Gauss-Newton step of the pose and of every point, the points eliminated.

    With ``U = sum Jp^T Jp``, ``W_k = Jp_k^T JX_k``, ``V_k = JX_k^T JX_k`` and the gradients
    ``g_p = sum Jp^T e``, ``g_k = JX_k^T e_k``, each diagonal raised by the factor ``1 + lam``
    (Marquardt), the pose step solves ``(U - sum W_k V_k^-1 W_k^T) dp = -(g_p - sum W_k V_k^-1 g_k)``
    (the Schur complement of the 3x3 blocks ``V_k``), and then ``dX_k = -V_k^-1 (g_k + W_k^T dp)``.
    Returns ``(dp, dX, g_p, g_X, dU, dV, singular, broken)``, ``dU`` and ``dV`` the undamped diagonals,
    ``singular`` where the damped system is not positive definite beyond rounding or not finite,
    ``broken`` where it is not finite."""
    JXt, Jpt = np.swapaxes(JX, -1, -2), np.swapaxes(Jp, -1, -2)
    U = np.matmul(Jpt, Jp).sum(-3)
    W = np.matmul(Jpt, JX)
    V = np.matmul(JXt, JX)
    g_p = np.matmul(Jpt, e[..., None]).sum(-3)[..., 0]
    g_X = np.matmul(JXt, e[..., None])[..., 0]
    dU, dV = np.diagonal(U, 0, -2, -1), np.diagonal(V, 0, -2, -1)
    Ud = U + lam[:, None, None] * (dU[..., :, None] * np.eye(5))
    Vd = V + lam[:, None, None, None] * (dV[..., :, None] * np.eye(3))
    finite = lambda x, axes: np.isfinite(x).all(axis=axes)
    broken = ~(finite(Ud, (-2, -1)) & finite(Vd, (-3, -2, -1)) & finite(W, (-3, -2, -1))
               & finite(g_p, -1) & finite(g_X, (-2, -1)))
    singular = broken.copy()
    singular |= ~_positive_definite(np.where(singular[:, None, None, None], np.eye(3), Vd)).all(-1)
    Vd = np.where(singular[:, None, None, None], np.eye(3), Vd)
    Y = np.linalg.solve(Vd, np.concatenate([np.swapaxes(W, -1, -2), g_X[..., None]], -1))  # V^-1 [W^T, g]
    S = Ud - np.matmul(W, Y[..., :5]).sum(-3)
    rhs = g_p - np.matmul(W, Y[..., 5:]).sum(-3)[..., 0]
    singular |= ~(finite(S, (-2, -1)) & (np.diagonal(S, 0, -2, -1) > 0).all(-1))
    S = np.where(singular[:, None, None], np.eye(5), S)
    scale = 1 / np.sqrt(np.diagonal(S, 0, -2, -1))
    singular |= ~(np.linalg.eigvalsh(scale[..., :, None] * S * scale[..., None, :])[..., 0] > 1e-14)
    S = np.where(singular[:, None, None], np.eye(5), S)
    dp = -np.linalg.solve(S, rhs[..., None])[..., 0]
    dX = -Y[..., 5] - np.matmul(Y[..., :5], dp[:, None, :, None])[..., 0]
    return dp, dX, g_p, g_X, dU, dV, singular, broken


def _triangulate(l, r, b, R):
    """The midpoints of the shortest segments between the left rays and the right rays ``b + mu R r``,
    in left coordinates; NaN where the two rays are parallel."""
    rp = ew.matvec(R[..., None, :, :], r)
    bb = b[..., None, :]
    ll, lr, rr, lb, rb = ew.dot(l, l), ew.dot(l, rp), ew.dot(rp, rp), ew.dot(l, bb), ew.dot(rp, bb)
    with np.errstate(divide="ignore", invalid="ignore"):
        det = lr * lr - ll * rr
        lam, mu = (lr * rb - rr * lb) / det, (ll * rb - lr * lb) / det
    return 0.5 * (lam[..., None] * l + bb + mu[..., None] * rp)


def _adjust(p_l, p_r, K_l, K_r, b, R, X, max_iter, ftol, gtol, xtol):
    """Levenberg-Marquardt on flat (m, n, 2) pixels from the poses (m, 3), (m, 3, 3) and points (m, n, 3),
    with the damping schedule and the stopping tests of :func:`_fit`, but a first damping of 1e-7, not
    1e-3: the Schur complement of the pose is far smaller than the pose's own diagonal, which the
    damping scales, so a larger start would slow the first steps for nothing.  Returns
    ``(b, R, X, iterations, status)``."""
    b, R, X = b.copy(), R.copy(), X.copy()
    m = b.shape[0]
    lam, nu = np.full(m, 1e-7), np.full(m, 2.0)
    iterations = np.zeros(m, dtype=int)
    status = np.full(m, 4)
    active = np.ones(m, dtype=bool)
    e, JX, Jp, bad = _reprojection(p_l, p_r, K_l, K_r, b, R, X)
    status[bad], active[bad] = 5, False
    iterations[:] = 1
    # a reprojection error is a difference of pixels, each the sum of f x / z and the principal point
    centre = np.abs(np.concatenate([K_l[:, :2, 2], K_r[:, :2, 2]], -1))[:, None, :]
    pixels = np.abs(np.concatenate([p_l, p_r], -1)) + centre
    floor = lambda e, a: _rounding(e, pixels[a] + np.abs(e))
    while active.any():
        a = np.flatnonzero(active)
        ea, cost = e[a], np.sum(e[a] ** 2, axis=(-2, -1))
        dp, dX, g_p, g_X, dU, dV, singular, broken = _normal_step(ea, JX[a], Jp[a], lam[a])
        # the gradient test: the cosine between the residuals and every column of J at most gtol
        cosine = np.maximum(np.abs(g_p / np.sqrt(np.where(dU > 0, dU, 1.0))).max(-1),
                            np.abs(g_X / np.sqrt(np.where(dV > 0, dV, 1.0))).max((-2, -1)))
        cosine = cosine / np.sqrt(np.where(cost > 0, cost, 1.0))
        done = ~singular & ((cost == 0) | (cosine <= gtol))
        # damped normal equations that rounding leaves not positive definite (a far point's block, whose
        # smallest eigenvalue is near the damping): more damping, as for a refused step; singular when
        # the damping passes 1e16 and they still are, or at once where they are not finite
        more = a[singular & ~broken]
        _more_damping(more, lam, nu)
        hopeless = np.concatenate([a[broken], more[lam[more] > 1e16]])
        status[hopeless], status[a[done]] = 2, 0
        active[hopeless] = active[a[done]] = False
        keep = ~(singular | done)
        a, dp, dX, cost = a[keep], dp[keep], dX[keep], cost[keep]
        if not a.size:
            continue
        Jd = np.matmul(JX[a], dX[..., None])[..., 0] + np.matmul(Jp[a], dp[:, None, :, None])[..., 0]
        predicted = -(2 * np.sum(e[a] * Jd, axis=(-2, -1)) + np.sum(Jd * Jd, axis=(-2, -1)))
        bn, Rn = _step(b[a], R[a], dp)
        Xn = X[a] + dX
        en, _, _, bad_n = _reprojection(p_l[a], p_r[a], K_l[a], K_r[a], bn, Rn, Xn, jacobian=False)
        actual = cost - np.where(bad_n, np.inf, np.sum(np.where(bad_n[:, None, None], 0.0, en) ** 2, axis=(-2, -1)))
        size = np.maximum(np.abs(dp).max(-1), (np.abs(dX).max(-1) / np.maximum(1.0, np.abs(X[a]).max(-1))).max(-1))
        level = np.maximum(floor(e[a], a), np.where(bad_n, 0.0, floor(np.where(bad_n[:, None, None], 0.0, en), a)))
        take = _judge(a, actual, predicted, cost, level, size, lam, nu, status, active, ftol, xtol)
        t = a[take]
        b[t], R[t], X[t] = bn[take], Rn[take], Xn[take]
        fresh = t[active[t]]
        if fresh.size:
            over = fresh[iterations[fresh] >= max_iter]
            active[over] = False
            fresh = fresh[iterations[fresh] < max_iter]
        if fresh.size:
            e[fresh], JX[fresh], Jp[fresh], bad_f = _reprojection(p_l[fresh], p_r[fresh], K_l[fresh], K_r[fresh],
                                                                  b[fresh], R[fresh], X[fresh])
            iterations[fresh] += 1
            status[fresh[bad_f]], active[fresh[bad_f]] = 5, False
    return b, R, X, iterations, status


def bundle_adjust(p_l, p_r, K_l, K_r=None, b0=None, R0=None, max_iter=100, ftol=1e-12, gtol=1e-10, xtol=1e-12):
    """Two-view bundle adjustment: the pose and the points that minimise the reprojection error in pixels.

    Minimises ``sum_k |pi(K_l X_k) - p_l,k|^2 + |pi(K_r R^T (X_k - b)) - p_r,k|^2`` over the unit ``b``, the
    rotation ``R`` and the points ``X_k`` in left coordinates (eqs 1-5): maximum likelihood for equal Gaussian
    pixel noise, to a local minimum on the start's side of ``b``.  Chapter 13: :ref:`ls-bundle-adjustment`.

    Parameters
    ----------
    p_l, p_r : array_like, shape (..., n, 2)
        ``n >= 5`` pixel pairs, left image and right image.
    K_l, K_r : array_like, shape (..., 3, 3)
        Camera matrices; ``K_r`` defaults to ``K_l``.  Stack shapes broadcast with the pixels'.
    b0, R0 : array_like, optional
        A start, (..., 3) and (..., 3, 3), both or neither; default :func:`relative_orientation` of the rays.
    max_iter : int
        Iterations before a member that has not converged raises.
    ftol, gtol, xtol : float
        As :func:`relative_orientation`; a point's step counts relative to the point where that is above 1.

    Returns
    -------
    Adjustment
        ``(b, R, points, residuals, iterations)``.

    Raises
    ------
    ValueError
        For bad input, fewer than 5 pairs (8 without a start), a pair parallel under the start, a point on a
        camera's plane ``z = 0``, normal equations never positive definite however damped, or no convergence.

    Examples
    --------
    >>> s, K = synthetic_scene(4, 30), np.array([[1000.0, 0, 320], [0, 1000.0, 240], [0, 0, 1]])
    >>> fit = bundle_adjust(pixels_from_rays(s.l, K), pixels_from_rays(s.r, K), K)
    >>> bool(np.allclose(fit.b, s.b / np.linalg.norm(s.b)) and np.allclose(fit.R, s.R)), fit.points.shape
    (True, (30, 3))
    """
    p_l, p_r = v.real_array(p_l, "p_l", (2,)), v.real_array(p_r, "p_r", (2,))
    if p_l.ndim < 2 or p_l.shape != p_r.shape:
        raise ValueError(f"p_l and p_r must both have shape (..., n, 2), got {p_l.shape} and {p_r.shape}")
    n = p_l.shape[-2]
    if n < 5:
        raise ValueError(f"a relative orientation has 5 degrees of freedom and needs at least 5 pixel pairs, got {n}")
    K_l = v.calibrations(K_l, "K_l")
    K_r = K_l if K_r is None else v.calibrations(K_r, "K_r")
    max_iter = v.integer(max_iter, "max_iter", low=1)
    ftol, gtol, xtol = (v.real_number(x, name, low=0.0, low_open=True)
                        for x, name in ((ftol, "ftol"), (gtol, "gtol"), (xtol, "xtol")))
    if (b0 is None) != (R0 is None):
        raise ValueError("give both b0 and R0, or neither")
    named = [("the pixels", p_l.shape[:-2]), ("K_l", K_l.shape[:-2]), ("K_r", K_r.shape[:-2])]
    lead = v.stacks(*named)
    l = _rays_from_pixels(np.broadcast_to(p_l, lead + (n, 2)), K_l[..., None, :, :])
    r = _rays_from_pixels(np.broadcast_to(p_r, lead + (n, 2)), K_r[..., None, :, :])
    if b0 is None:
        start = _relative_orientation(l, r)
        b0, R0 = start.b, start.R
    else:
        b0 = v.unit(v.vectors(b0, "b0", nonzero="a zero baseline has no direction"))
        R0 = _nearest_rotation(v.rotations(R0, "R0"))
        lead = v.stacks(*named, ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
    flat = lambda x, tail: np.broadcast_to(x, lead + tail).reshape((-1,) + tail)
    l, r, b, R = flat(l, (n, 3)), flat(r, (n, 3)), flat(b0, (3,)), flat(R0, (3, 3))
    args = flat(p_l, (n, 2)), flat(p_r, (n, 2)), flat(K_l, (3, 3)), flat(K_r, (3, 3))
    with np.errstate(all="ignore"):        # every result is checked: non-finite members raise below
        X = _triangulate(l, r, b, R)
        v.require(~np.isfinite(X).all(axis=(-2, -1)).reshape(lead),
                  "a ray pair is parallel under the start{at}: it has no point to start from")
        b, R, X, its, status = _adjust(*args, b, R, X, max_iter, ftol, gtol, xtol)
        failed = status != 0
        if failed.any():
            code = int(status[failed][0])
            raise ValueError(_BA_FAILURES[code].format(at=v.at(failed.reshape(lead)), max_iter=max_iter))
        e = _reprojection(*args, b, R, X, jacobian=False)[0]
    v.require(~np.isfinite(X).all(axis=(-2, -1)).reshape(lead) | ~np.isfinite(e).all(axis=(-2, -1)).reshape(lead),
              "a point or a reprojection error is too large for float64{at}: scale the pixels or the cameras")
    shape = lambda x: x.reshape(lead + x.shape[1:])
    return Adjustment(shape(b), shape(R), shape(X), shape(e), shape(its))
