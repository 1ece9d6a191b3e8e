"""The book's variant: the exact cost ``sum_k t_k^2 / D_k``, fitted by Levenberg-Marquardt from the closed-form
starts (chapter 13, *The book's variant: the exact cost*).
"""
import numpy as np

from .. import _elementwise as ew
from .. import _validate as v
from ..degenerate_configurations import _eight_point_rank, _homography_from_rays, _poses_from_homography
from ..how_many_solutions import _count_positive, _in_front
from ..noisy_essential import _eight_point, _nearest_essential, _nearest_rotation
from ..solutions import _four_solutions
from .horn_method import _horn_relative_orientation
from .steps import _judge, _rounding, _step, _tangent
from .terms import _FAILURES, Orientation, _coplanarity, _most_in_front, _unweighted, _variance

#: The values of the ``weights`` argument.
WEIGHTS = ("angles", "none")


def _terms(l, r, b, R, weights, jacobian=True):
    """The residuals ``t / sqrt(D)`` (or ``t``) and their Jacobian in ``(db1, db2, omega)``, for (m, n, 3) rays.

    ``t`` and its derivatives are computed once, and ``D`` and its derivatives from them.
    Returns ``(rho, J, code, floor)``: ``code`` is 0 for a member whose pairs all have a weight, else the key of
    :data:`_FAILURES` that says why one has none (:func:`_unweighted`); its residuals are then not used.
    ``floor`` is the rounding level of the member's cost (:func:`_rounding`): each ``t`` is a sum of
    products of unit vectors, so its rounding is a few ``eps``, and ``rho = t / sqrt(D)`` carries that
    over ``sqrt(D)`` and the relative rounding of ``D``, ``eps (|b x r'|^2 + |b x l|^2) / D``, half of it.
    """
    t, c, d, rp = _coplanarity(l, r, b, R)
    J = None
    if jacobian:
        u1, u2 = (u[..., None, :] for u in _tangent(b))
        tangent = lambda g: np.stack([ew.dot(g, u1), ew.dot(g, u2)], -1)
        J = np.concatenate([tangent(c), d], axis=-1)
    if weights == "none":
        return t, J, np.zeros(t.shape[:-1], dtype=int), _rounding(t, 1.0)
    if jacobian:
        D, size, gb, gw = _variance(l, rp, b[..., None, :], t, c, d)
    else:
        D, size = _variance(l, rp, b[..., None, :], t, c, d, gradients=False)
    along, perpendicular = _unweighted(D, t, size)
    code = np.where(perpendicular.any(axis=-1), 5, np.where(along.any(axis=-1), 1, 0))
    D = np.where(along | perpendicular, 1.0, D)
    rho = t / np.sqrt(D)
    if jacobian:   # d(t / sqrt D) = dt / sqrt D - (t / 2) D^(-3/2) dD
        JD = np.concatenate([tangent(gb), gw], axis=-1)
        J = J / np.sqrt(D)[..., None] - (rho / (2 * D))[..., None] * JD
    return rho, J, code, _rounding(rho, 1 / np.sqrt(D) + np.abs(rho) * size / (2 * D))


def _fit(l, r, b, R, weights, max_iter, ftol, gtol, xtol):
    """Levenberg-Marquardt from each start, on flat (m, n, 3) rays and (m, 3), (m, 3, 3) starts.

    The damping ``lam`` multiplies the diagonal of ``J^T J`` (Marquardt's scaling).  After a step
    that lowers the cost it shrinks by the factor ``max(1/3, 1 - (2 q - 1)^3)``, ``q`` the ratio of
    the actual to the predicted decrease, and after one that does not it grows by ``nu``, which
    doubles at each refusal in a row (Nielsen's schedule: it neither crawls nor oscillates).  A
    member has converged when the cosine between the residuals and every column of ``J`` is at
    most ``gtol`` (the gradient test of MINPACK), when a step changes the cost by a relative
    amount of at most ``ftol`` (or by no more than its rounding), up or down, and predicted no
    more (:func:`_judge`), or when a step is at most ``xtol``.

    Each trial pose's residuals and Jacobian are computed together, so that a step taken needs no
    second evaluation.  Returns ``(b, R, iterations, status)``, status 0 for a fit that converged,
    else a key of :data:`_FAILURES`.  Iterations count the poses whose Jacobian was used: the start
    and each step taken that did not end the fit.
    """
    b, R = b.copy(), R.copy()
    m = b.shape[0]
    lam, nu = np.full(m, 1e-3), np.full(m, 2.0)
    iterations = np.ones(m, dtype=int)
    status = np.full(m, 4)
    rho, J, code, floor = _terms(l, r, b, R, weights)
    status[code != 0] = code[code != 0]
    active = code == 0
    while active.any():
        a = np.flatnonzero(active)
        Ja, rh = J[a], rho[a]
        H = np.matmul(np.swapaxes(Ja, -1, -2), Ja)
        g = np.matmul(np.swapaxes(Ja, -1, -2), rh[..., None])[..., 0]
        diag = np.diagonal(H, axis1=-2, axis2=-1)
        cost = np.sum(rh * rh, axis=-1)
        flat = ~(diag.min(axis=-1) > 0)
        scale = 1 / np.sqrt(np.where(flat[..., None], 1.0, diag))
        flat |= ~(np.linalg.eigvalsh(scale[..., :, None] * H * scale[..., None, :])[..., 0] > 1e-10)
        cosine = np.abs(g * scale).max(axis=-1) / np.sqrt(np.where(cost > 0, cost, 1.0))
        done = ~flat & ((cost == 0) | (cosine <= gtol))
        status[a[flat]], status[a[done]] = 2, 0
        active[a[flat | done]] = False
        keep = ~(flat | done)
        a, H, g, diag, cost = a[keep], H[keep], g[keep], diag[keep], cost[keep]
        if not a.size:
            continue
        A = H + lam[a, None, None] * (diag[..., :, None] * np.eye(5))
        delta = -np.linalg.solve(A, g[..., None])[..., 0]
        predicted = -(2 * np.sum(g * delta, axis=-1) + np.sum(delta * np.matmul(H, delta[..., None])[..., 0], axis=-1))
        bn, Rn = _step(b[a], R[a], delta)
        # the trial pose's residuals and Jacobian together: where the step is taken, the Jacobian is ready
        rho_n, J_n, code_n, floor_n = _terms(l[a], r[a], bn, Rn, weights)
        actual = cost - np.where(code_n == 0, np.sum(rho_n * rho_n, axis=-1), np.inf)
        take = _judge(a, actual, predicted, cost, np.maximum(floor[a], floor_n), np.abs(delta).max(axis=-1),
                      lam, nu, status, active, ftol, xtol)
        t = a[take]
        b[t], R[t], rho[t], J[t], floor[t] = bn[take], Rn[take], rho_n[take], J_n[take], floor_n[take]
        moved = t[active[t]]
        iterations[moved] += 1
        active[moved[iterations[moved] > max_iter]] = False
    return b, R, iterations, status


def _starts(l, r, which="closed-form"):
    """The starts from the closed forms, in six slots.  Slots 0-3: of the four solutions of the
    projected eight-point estimate, each that puts the most ray pairs in front (more than one when
    they tie).  Slots 4 and 5 (``which="closed-form"`` only): where the system is close to rank 6 (its
    seventh singular value at most ``NEAR_PLANAR`` times its ninth, or rank 6 or less: a plane, or
    nearly), the two poses of the rays' homography.  Where the system has rank below 8 and these give
    no pose (a critical surface, say), slot 0 holds Horn's method's pose instead, which needs no
    start.  Returns the starts ``b`` (..., 6, 3), ``R`` (..., 6, 3, 3) and the mask (..., 6) of the
    ones to fit; raises, naming the member, where there is none."""
    rank, S = _eight_point_rank(l, r)
    low = rank < 8
    b = np.zeros(l.shape[:-2] + (6, 3))
    R = np.broadcast_to(np.eye(3), l.shape[:-2] + (6, 3, 3)).copy()
    tried = np.zeros(l.shape[:-2] + (6,), dtype=bool)
    full = ~low
    if full.any():
        E = _nearest_essential(_eight_point(l[full], r[full]))
        sol = _four_solutions(E)
        counts = _count_positive(E, l[full], r[full])
        best = counts.max(axis=-1, keepdims=True)
        none = np.zeros(low.shape, dtype=bool)
        none[full] = best[..., 0] == 0
        v.require(none, "no solution of the eight-point estimate puts any ray pair in front of both "
                        "cameras{at}; give a start b0, R0, or use horn_relative_orientation, which needs none")
        b[full, :4], R[full, :4], tried[full, :4] = sol.b, sol.R, counts == best
    if which == "closed-form":
        ninth = S[..., 8] if S.shape[-1] > 8 else np.zeros(S.shape[:-1])   # eight pairs: the ninth value is 0
        _fill(tried, b, R, (S[..., 6] <= NEAR_PLANAR * ninth) | (rank <= 6), slice(4, 6), _homography_poses, l, r)
    _fill(tried, b, R, low & ~tried.any(axis=-1), slice(0, 1), _horn_pose, l, r)
    v.require(~tried.any(axis=-1), "the eight-point system has rank below 8, the rays' homography gives no pose "
              "and Horn's method settled from none of its starts{at}: if the rays show no baseline (a pure "
              "rotation), horn.rotation_only fits the rotation; otherwise give a start b0, R0")
    return b, R, tried


def _homography_poses(l, r):
    """The two poses of the rays' homography: unit baselines (m, 2, 3) and rotations (m, 2, 3, 3)."""
    p = _poses_from_homography(_homography_from_rays(l, r))
    return v.unit(p.t[..., :2, :]), p.R[..., :2, :, :]


def _horn_pose(l, r):
    """Horn's method's pose, as one start: (m, 1, 3) and (m, 1, 3, 3)."""
    fit = _horn_relative_orientation(l, r)
    return fit.b[:, None], fit.R[:, None]


def _fill(tried, b, R, where, slots, starts, l, r):
    """Put the starts ``starts(l, r)`` of the members ``where`` into ``slots``, in place.  A member
    for which ``starts`` raises (its rays give no such start) gets none: the members are tried
    together, and one by one only if that raises."""
    if not where.any():
        return
    lw, rw = l[where], r[where]
    try:
        bs, Rs = starts(lw, rw)
        ok = np.ones(len(lw), dtype=bool)
    except ValueError:
        k = slots.stop - slots.start
        bs, Rs, ok = np.zeros((len(lw), k, 3)), np.zeros((len(lw), k, 3, 3)), np.zeros(len(lw), dtype=bool)
        for i in range(len(lw)):
            try:
                bs[i], Rs[i] = (x[0] for x in starts(lw[i:i + 1], rw[i:i + 1]))
                ok[i] = True
            except ValueError:
                pass
    use = np.zeros(where.shape, dtype=bool)
    use[where] = ok
    b[use, slots], R[use, slots], tried[use, slots] = bs[ok], Rs[ok], True


#: Where the eight-point system counts as close to rank 6, and :func:`relative_orientation` also starts from
#: the rays' homography: its seventh singular value at most this many times its ninth.
NEAR_PLANAR = 10.0


#: The values of the ``starts`` argument of :func:`relative_orientation`.
STARTS = ("closed-form", "eight-point")


def relative_orientation(l, r, b0=None, R0=None, weights="angles", starts="closed-form", max_iter=200, ftol=1e-10,
                         gtol=1e-10, xtol=1e-10):
    """The least-squares baseline and rotation from ray pairs: the exact cost ``sum_k t_k^2 / D_k`` (eqs 2-5).

    A local minimum over unit ``b`` and rotations ``R``; the starts, the choice among them and the stopping
    rule are those of chapter 13, :ref:`ls-exact-cost-rules`.

    Parameters
    ----------
    l, r : array_like, shape (..., n, 3)
        ``n >= 5`` ray pairs (8 without a start), each ray in its camera's coordinates.
    b0, R0 : array_like, optional
        A start, (..., 3) and (..., 3, 3), both or neither, ``R0`` a rotation within 1e-8; stacks broadcast.
    weights : str
        ``"angles"``: :func:`horn_weights`; ``"none"``: ``D_k = 1``.
    starts : str
        Without ``b0``, ``"closed-form"``: the eight-point solutions, the homography's poses near rank 6, Horn's
        method where neither exists; ``"eight-point"``: the eight-point solutions alone (or Horn's method).
    max_iter : int
        Iterations before a member that has not converged raises.
    ftol, gtol, xtol : float
        The stopping rule's relative change of the cost, gradient cosine and step (radians).

    Returns
    -------
    Orientation
        ``(b, R, residuals, iterations, start, in_front)``; ``start`` numbers the start kept, -1 one given.

    Raises
    ------
    ValueError
        For bad input, too few pairs, a pair along the baseline, rays that fix no pose, or where no start converges.

    Examples
    --------
    >>> s = synthetic_scene(4, 30); fit = relative_orientation(s.l, s.r)
    >>> bool(np.allclose(fit.R, s.R)), int(fit.in_front)
    (True, 30)
    """
    l, r = v.ray_pairs(l, r, 5, "a relative orientation has 5 degrees of freedom and needs at least 5 ray pairs")
    weights = v.option(weights, "weights", WEIGHTS)
    starts = v.option(starts, "starts", STARTS)
    max_iter = v.integer(max_iter, "max_iter", low=1)
    ftol, gtol, xtol = (v.real_number(x, name, low=0.0, low_open=True)
                        for x, name in ((ftol, "ftol"), (gtol, "gtol"), (xtol, "xtol")))
    if (b0 is None) != (R0 is None):
        raise ValueError("give both b0 and R0, or neither")
    if b0 is not None:
        b0 = v.vectors(b0, "b0", nonzero="a zero baseline has no direction")
        R0 = v.rotations(R0, "R0")
        v.stacks(("the rays", l.shape[:-2]), ("b0", b0.shape[:-1]), ("R0", R0.shape[:-2]))
    return _relative_orientation(l, r, b0, R0, weights, starts, max_iter, ftol, gtol, xtol)


def _relative_orientation(l, r, b0=None, R0=None, weights="angles", starts="closed-form", max_iter=200, ftol=1e-10,
                          gtol=1e-10, xtol=1e-10):
    """:func:`relative_orientation` for validated rays, options and start (whose stacks broadcast)."""
    n = l.shape[-2]
    l, r = v.unit(l), v.unit(r)
    if b0 is None:
        if n < 8:
            raise ValueError(f"without a start, relative_orientation needs at least 8 ray pairs, got {n}: its starts "
                             f"come from the eight-point estimate; give a start b0, R0 (5 to 7 pairs can have "
                             f"several exact poses, up to 10 for 5 pairs, and a fit ends at one of them)")
        lead = l.shape[:-2]
        b, R, tried = _starts(l, r, starts)
    else:
        b0 = v.unit(b0)
        R0 = _nearest_rotation(R0)      # a rotation within 1e-8 becomes one to rounding
        lead = np.broadcast_shapes(l.shape[:-2], b0.shape[:-1], R0.shape[:-2])
        b, R = np.broadcast_to(b0, lead + (3,))[..., None, :], np.broadcast_to(R0, lead + (3, 3))[..., None, :, :]
        tried = np.ones(lead + (1,), dtype=bool)
    k = tried.shape[-1]
    b, R, tried = (np.broadcast_to(x, lead + (k,) + x.shape[len(lead) + 1:]) for x in (b, R, tried))
    l, r = (np.broadcast_to(x[..., None, :, :], lead + (k, n, 3)) for x in (l, r))
    member, which = np.nonzero(tried.reshape(-1, k))
    flat = lambda x: x.reshape((-1, k) + x.shape[len(lead) + 1:])[member, which]
    bf, Rf, its, status = _fit(flat(l), flat(r), flat(b), flat(R), weights, max_iter, ftol, gtol, xtol)
    lf, rf = flat(l), flat(r)
    if b0 is None:
        bf, Rf = _most_in_front(lf, rf, bf, Rf)
    rho = _terms(lf, rf, bf, Rf, weights, jacobian=False)[0]
    front = _in_front(lf, rf, bf[:, None, :], Rf[:, None, :, :]).sum(axis=-1)
    # Per member, the best fit: converged, the most pairs in front, then the lowest cost, then the first.
    cost = np.sum(rho * rho, axis=-1)
    ok = (status == 0)
    most = np.full(member.max() + 1 if member.size else 0, -1)
    np.maximum.at(most, member[ok], front[ok])
    lowest = np.full(most.shape, np.inf)
    top = ok & (front == most[member])
    np.minimum.at(lowest, member[top], cost[top])
    higher = ~(cost <= lowest[member] * (1 + 1e-9))        # costs within 1e-9 of each other count as equal
    rank = np.lexsort((which, higher, -front, ~ok, member))
    first = rank[np.r_[True, member[rank][1:] != member[rank][:-1]]]
    failed = status[first] != 0
    if failed.any():
        code = int(status[first][failed][0])
        bad = np.zeros(int(np.prod(lead)), dtype=bool)
        bad[member[first][failed]] = True
        raise ValueError(_FAILURES[code].format(at=v.at(bad.reshape(lead)), max_iter=max_iter))
    pick = lambda x: x[first].reshape(lead + x.shape[1:])
    start = np.where(b0 is None, which[first], -1).reshape(lead)
    return Orientation(pick(bf), pick(Rf), pick(rho), pick(its), start, pick(front))
