"""The paper's statements, each written once as exact sympy objects with its hypotheses (needs sympy).

Every numbered equation of the note (1-29) and every claim it makes in words is registered here
under the label of the theorem box that states it (``eq-12``; ``claim-two``), with parts after a
slash where a box states several facts (``eq-28/trace``).  A statement is an identity
``lhs = rhs`` that holds for every baseline ``b`` and every rotation ``R = M(q)/(q . q)``, or a
pair that is ``distinct``.  Its hypotheses name the expressions that must not vanish: a
statement may divide by ``b . b`` only when it says ``b != 0``.

A proof cell of the book ends by calling :func:`establish` with its label and the
two sides it derived.  That checks that they are the registered statement, decides it exactly,
checks every denominator against the hypotheses, and records it; the proof ledger lists what
execution so established.
"""
import json
import os
from functools import lru_cache
from typing import NamedTuple

import sympy as sp

from . import symbolic as hs


class Statement(NamedTuple):
    """One registered statement: ``lhs = rhs`` (kind ``equal``) or ``lhs != rhs`` (kind ``distinct``)."""

    label: str
    lhs: object
    rhs: object
    nonzero: tuple
    """``(reason, expression)`` pairs: the hypotheses, each an expression that does not vanish."""
    kind: str = "equal"
    invariant: object = None
    """For ``distinct``: a function whose values at ``lhs`` and ``rhs`` differ by a non-zero constant."""

    @property
    def hypotheses(self):
        return [reason for reason, _ in self.nonzero]


def _trace_against(R):
    return lambda M: (M * R.T).trace()


@lru_cache(maxsize=None)
def registry():
    """``{label: Statement}`` for every statement of the paper, in the book's order."""
    b, q, R, B, E = hs.general_essential()
    bb = b.dot(b)
    qq = sum(c**2 for c in q)
    I3 = sp.eye(3)
    Z3 = sp.zeros(3, 3)
    l, r, p, v, w, u = (hs.vector(n) for n in "lrpvwu")
    alpha, beta, lam = sp.symbols("alpha beta lambda", real=True)
    e1, e2, e3 = (E[:, i] for i in range(3))
    r1, r2, r3 = (R[:, i] for i in range(3))
    C = hs.cofactors(E)                     # the cofactor matrix; the paper's Cofactors(E) is C^T
    cof = C.T
    EEt = E * E.T
    bbT = b * b.T
    R_minus = hs.reduced((C + B * E) / bb)   # cancel keeps the 1/(b . b): C + B E = (2 b b^T - (b . b) I) R
    F = (2 * bbT - bb * I3) / bb
    G = sp.Matrix(3, 3, sp.symbols("g0:9", real=True))
    g1, g2, g3 = (G[:, i] for i in range(3))
    rot = ("q != 0: R = M(q)/(q . q)", qq)
    b_nonzero = ("b != 0", bb)
    n = l.cross(p)                           # p plays r' = R r, a general vector
    rp = R * r
    out = {}

    def add(label, lhs, rhs, *nonzero, **extra):
        out[label] = Statement(label, lhs, rhs, (rot,) + nonzero, **extra)

    # Coplanarity (eqs 1-5) and the rotation lemma.
    add("lemma-rotation", R * R.T, I3)
    add("lemma-rotation/det", hs.det(R), sp.Integer(1))
    add("eq-1", (b.cross(p).dot(n) / n.dot(n)) * l - b - (b.cross(l).dot(n) / n.dot(n)) * p,
        l.dot(b.cross(p)) / n.dot(n) * n, ("l and r' not parallel", n.dot(n)))
    add("eq-2", (b + beta * rp).dot(b.cross(rp)), sp.Integer(0))       # alpha [l b r'] with alpha l = b + beta r'
    add("eq-3", l.dot(b.cross(rp)), (R.T * l).dot((R.T * b).cross(r)))
    add("eq-4", (l.T * B * R * r)[0], l.dot(b.cross(rp)))
    add("eq-4/skew", B * p, b.cross(p))
    add("eq-5", (l.T * E * r)[0], l.dot(b.cross(rp)))
    # The essential matrix (eq 6) and its constraints.
    add("eq-6", B * b, sp.zeros(3, 1))
    add("eq-6/skew", B.T, -B)
    add("claim-det", hs.det(E), sp.Integer(0))
    add("claim-eigen", hs.det(lam * I3 - hs.reduced(EEt)), lam * (lam - bb) ** 2)
    add("claim-eigen/vectors", EEt * sp.Matrix.hstack(b, b.cross(w)), sp.Matrix.hstack(sp.zeros(3, 1), bb * b.cross(w)))
    add("claim-cubic", 2 * EEt * E - EEt.trace() * E, Z3)
    # The scalar constraint and the rank-one test of eq 12 (the check decompose makes).
    sig1, sig2 = sp.symbols("sigma1 sigma2", real=True)
    pq4 = sp.symbols("p0:4", real=True)
    U4 = hs.rotation_from_quaternion(pq4)
    M_sv = U4 * sp.diag(sig1**2, sig2**2, 0) * U4.T          # E E^T of any E with singular values sigma1, sigma2, 0
    add("claim-scalar", EEt.trace() ** 2 - 2 * (EEt * EEt).trace(), sp.Integer(0))
    add("claim-scalar/singular", M_sv.trace() ** 2 - 2 * (M_sv * M_sv).trace(), -(sig1**2 - sig2**2) ** 2,
        ("p != 0: U = M(p)/(p . p)", sum(x**2 for x in pq4)))
    add("claim-rank-one", hs.det(lam * I3 - (bb * I3 - bbT)), lam * (lam - bb) ** 2)
    # The baseline (eqs 7-13).
    add("eq-7", EEt, -B**2)
    add("eq-8", B**2 * v, b * b.dot(v) - bb * v)
    add("eq-9", B**2, bbT - bb * I3)
    add("eq-10", (B**2).trace(), -2 * bb)
    add("eq-11", bbT, B**2 - sp.Rational(1, 2) * (B**2).trace() * I3)
    add("eq-12", bbT, sp.Rational(1, 2) * EEt.trace() * I3 - EEt)
    M = sp.Rational(1, 2) * EEt.trace() * I3 - EEt
    for i in range(3):
        m = M[i, :].T
        add(f"eq-13/row{i + 1}", m * m.T / M[i, i], bbT, (f"b{i + 1} != 0", b[i] ** 2))
    # The baseline from columns (eqs 14-18).
    add("eq-14", E, sp.Matrix.hstack(b.cross(r1), b.cross(r2), b.cross(r3)))
    add("eq-15", e1.cross(e2), r3.dot(b) * b)
    add("eq-16", sp.Matrix.hstack(e2.cross(e3), e3.cross(e1)), sp.Matrix.hstack(r1.dot(b) * b, r2.dot(b) * b))
    add("eq-17", sum((b.cross(ri)).dot(b.cross(ri)) for ri in (r1, r2, r3)), 2 * bb)
    half = hs.reduced(sp.Rational(1, 2) * EEt.trace())            # exact normal forms keep it small
    for k, c in enumerate((e2.cross(e3), e3.cross(e1), e1.cross(e2)), start=1):
        c = hs.reduced(c)
        add(f"eq-18/pair{k}", c * c.T * half / c.dot(c), bbT, (f"the cross product of pair {k} != 0", c.dot(c)))
    # The orientation (eqs 19-24).
    add("eq-19", sp.Matrix.hstack(g2.cross(g3), g3.cross(g1), g1.cross(g2)), G.cofactor_matrix())
    add("eq-19/adjugate", sp.Matrix.hstack(g2.cross(g3), g3.cross(g1), g1.cross(g2)).T, G.adjugate())
    add("eq-20", cof, sp.Matrix.hstack(r1.dot(b) * b, r2.dot(b) * b, r3.dot(b) * b).T)
    add("eq-21", cof, (b * (R.T * b).T).T)
    add("eq-22", cof, (bbT * R).T)
    add("eq-23", B * E, bbT * R - bb * R)
    add("eq-24", bb * R, cof.T - B * E)
    # The relationship between the solutions (eqs 25-29, section 2.4).
    add("eq-25", -B * R_minus, E, b_nonzero)
    add("eq-25/rotation", R_minus * R_minus.T, I3, b_nonzero)
    add("eq-25/det", hs.det(R_minus), sp.Integer(1), b_nonzero)
    add("eq-26", bb * R_minus, bbT * R - bb * R + bbT * R, b_nonzero)
    add("eq-27", bb * R_minus, (2 * bbT - bb * I3) * R, b_nonzero)
    add("eq-28", F, sp.cos(sp.pi) * I3 + sp.sin(sp.pi) * B + (1 - sp.cos(sp.pi)) * bbT / bb, b_nonzero)
    add("eq-28/orthonormal", F * F.T, I3, b_nonzero)
    add("eq-28/symmetric", F.T, F, b_nonzero)
    add("eq-28/det", hs.det(F), sp.Integer(1), b_nonzero)
    add("eq-28/axis", F * b, b, b_nonzero)
    add("eq-28/trace", F.trace(), sp.Integer(-1), b_nonzero)
    add("eq-28/not-identity", F, I3, b_nonzero, kind="distinct", invariant=lambda M: M.trace())
    add("eq-29", R_minus, F * R, b_nonzero)
    add("eq-29/back", R, F * R_minus, b_nonzero)
    add("eq-29/distinct", R_minus, R, b_nonzero, kind="distinct", invariant=_trace_against(R))
    add("claim-minus-E", -B * R, -E)
    add("claim-minus-E/b", B * R_minus, -E, b_nonzero)
    # Exactly two decompositions: E alone fixes b b^T (eq 12), and E with +-b fixes R (eq 24).
    X = sp.Matrix(3, 3, sp.symbols("x0:9", real=True))                # any matrix
    c = hs.vector("c")
    outer_of = lambda M: sp.Rational(1, 2) * (M * M.T).trace() * sp.eye(3) - M * M.T
    rotation_of = lambda M, s: (hs.cofactors(M) - hs.skew(s) * M) / s.dot(s)
    add("claim-two/outer", outer_of(X).subs(dict(zip(X, E))), bbT)
    add("claim-two/rotation", rotation_of(X, c).subs(dict(zip(X, E))).subs(dict(zip(c, b))), R, b_nonzero)
    add("claim-two/other", rotation_of(X, c).subs(dict(zip(X, E))).subs(dict(zip(c, -b))), F * R, b_nonzero)
    add("claim-two/distinct", b, -b, b_nonzero, kind="distinct", invariant=lambda x: x)
    # Section 2.5: of the four combinations exactly one puts a point in front of both cameras.
    depth_l = lambda s, ray_l, ray_r: s.cross(ray_r).dot(ray_l.cross(ray_r)) / ray_l.cross(ray_r).dot(ray_l.cross(ray_r))
    depth_r = lambda s, ray_l, ray_r: s.cross(ray_l).dot(ray_l.cross(ray_r)) / ray_l.cross(ray_r).dot(ray_l.cross(ray_r))
    l_meets = (b + beta * p) / alpha                                  # the rays meet: alpha l = b + beta r'
    Fp = F * p                                                        # r' under R_- = F R_+
    k = bb / (bb + 2 * beta * b.dot(p))
    meets = (("alpha != 0", alpha), b_nonzero, ("l and r' not parallel", l_meets.cross(p).dot(l_meets.cross(p))),
             ("l and F r' not parallel", l_meets.cross(Fp).dot(l_meets.cross(Fp))),
             ("b . b + 2 beta b . r' != 0", bb + 2 * beta * b.dot(p)))
    add("claim-positive/plus", sp.Matrix([depth_l(b, l_meets, p), depth_r(b, l_meets, p)]), sp.Matrix([alpha, beta]), *meets)
    add("claim-positive/reversed", sp.Matrix([depth_l(-b, l_meets, p), depth_r(-b, l_meets, p)]), sp.Matrix([-alpha, -beta]), *meets)
    add("claim-positive/twisted", sp.Matrix([depth_l(b, l_meets, Fp), depth_r(b, l_meets, Fp)]), sp.Matrix([k * alpha, -k * beta]), *meets)
    # The SVD method.
    a = hs.vector("a")
    pq = sp.symbols("p0:4", real=True)
    U = hs.rotation_from_quaternion(pq)
    Wq = sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    D = sp.diag(1, 1, 0)
    svd = (("p != 0: U = M(p)/(p . p)", sum(x**2 for x in pq)),)
    add("claim-svd", hs.skew(U * a), U * hs.skew(a) * U.T, *svd)
    add("claim-svd/W", hs.skew(sp.Matrix([0, 0, 1])), Wq * D)
    add("claim-svd/WDWt", Wq * D * Wq.T, D)
    add("claim-svd/WDW", Wq * D * Wq, -D)
    # The nearest essential matrix, for fixed singular vectors (the chapter on noisy E).
    s_, s1, s2, s3 = sp.symbols("s s1 s2 s3", real=True)
    dist2 = (s1 - s_) ** 2 + (s2 - s_) ** 2 + s3**2
    add("claim-nearest", sp.diff(dist2, s_).subs(s_, (s1 + s2) / 2), sp.Integer(0))
    add("claim-nearest/minimum", sp.diff(dist2, s_, 2), sp.Integer(4))
    # From pixels to rays: camera matrices and the fundamental matrix.
    fx, fy, sk, cx, cy, gx, gy, sk2, dx, dy = sp.symbols("f_x f_y s c_x c_y g_x g_y t d_x d_y", real=True)
    K_l = sp.Matrix([[fx, sk, cx], [0, fy, cy], [0, 0, 1]])
    K_r = sp.Matrix([[gx, sk2, dx], [0, gy, dy], [0, 0, 1]])
    pl, pr = sp.Matrix([*sp.symbols("u_l v_l", real=True), 1]), sp.Matrix([*sp.symbols("u_r v_r", real=True), 1])

    def ray_of(K, p):                      # back-substitution, as horn.rays_from_pixels computes it
        y = (p[1] - K[1, 2]) / K[1, 1]
        return sp.Matrix([(p[0] - K[0, 2] - K[0, 1] * y) / K[0, 0], y, 1])
    cameras = (("f_x f_y g_x g_y != 0: both focal lengths of both cameras", fx * fy * gx * gy),)
    F_pix = K_l.inv().T * E * K_r.inv()
    add("claim-fundamental", (pl.T * F_pix * pr)[0], (ray_of(K_l, pl).T * E * ray_of(K_r, pr))[0], *cameras)
    add("claim-fundamental/inverse", K_l.T * F_pix * K_r, E, *cameras)
    # Least-squares relative orientation: the derivatives of the residual and its variance.
    d_b, omega = hs.vector("delta"), hs.vector("omega")
    s_step = sp.Symbol("epsilon", real=True)
    t_res = lambda bb_, RR: l.dot(bb_.cross(RR * r))
    step = hs.rotation_from_quaternion((1, *(s_step * omega / 2)))
    add("claim-ls-jacobian/b", sp.diff(t_res(b + s_step * d_b, R), s_step).subs(s_step, 0), d_b.dot(rp.cross(l)))
    add("claim-ls-jacobian/rotation", sp.diff(t_res(b, step * R), s_step).subs(s_step, 0),
        omega.dot(rp.cross(l.cross(b))))
    D_of = lambda bb_, RR: (bb_.cross(RR * r)).dot(bb_.cross(RR * r)) + bb_.cross(l).dot(bb_.cross(l)) - 2 * t_res(bb_, RR) ** 2
    bxr, bxl = b.cross(rp), b.cross(l)
    add("claim-ls-jacobian/variance-b", sp.diff(D_of(b + s_step * d_b, R), s_step).subs(s_step, 0),
        d_b.dot(2 * (rp.cross(bxr) + l.cross(bxl)) - 4 * t_res(b, R) * rp.cross(l)))
    add("claim-ls-jacobian/variance-rotation", sp.diff(D_of(b, step * R), s_step).subs(s_step, 0),
        omega.dot(2 * rp.cross(bxr.cross(b)) - 4 * t_res(b, R) * rp.cross(l.cross(b))))
    # Two-view bundle adjustment: the derivatives of a right point and of a pixel.
    X_pt, zeta = hs.vector("X"), hs.vector("zeta")
    x_right = lambda bb_, RR, XX: RR.T * (XX - bb_)
    add("claim-ba-jacobian/right-point",
        sp.diff(x_right(b + s_step * d_b, step * R, X_pt + s_step * zeta), s_step).subs(s_step, 0),
        R.T * (zeta - d_b + (X_pt - b).cross(omega)))
    xs = hs.vector("x")
    u_px, v_px = (fx * xs[0] + sk * xs[1] + cx * xs[2]) / xs[2], (fy * xs[1] + cy * xs[2]) / xs[2]
    add("claim-ba-jacobian/projection", sp.Matrix([u_px, v_px]).jacobian(xs),
        sp.Matrix([[fx, sk, -(u_px - cx)], [0, fy, -(v_px - cy)]]) / xs[2], ("x3 != 0: the point is off the camera's plane z = 0", xs[2]))
    add("claim-ls-weights", (l.dot(l) * v - v.dot(l) * l).dot(l.dot(l) * v - v.dot(l) * l),
        l.dot(l) * (l.dot(l) * v.dot(v) - v.dot(l) ** 2))
    # The cost's terms, with p playing r' = R r: D as a sum of squares, and its four poses of equal cost.
    t_p = lambda bb_, pp: l.dot(bb_.cross(pp))
    D_p = lambda bb_, pp: bb_.cross(pp).dot(bb_.cross(pp)) + bb_.cross(l).dot(bb_.cross(l)) - 2 * t_p(bb_, pp) ** 2
    add("claim-ls-sum-of-squares", D_p(b, p) - 2 * t_p(b, p) ** 2 + t_p(b, p) ** 2 * (l.dot(l) + p.dot(p)),
        (b.cross(p) - t_p(b, p) * l).dot(b.cross(p) - t_p(b, p) * l)
        + (l.cross(b) - t_p(b, p) * p).dot(l.cross(b) - t_p(b, p) * p))
    add("claim-ls-symmetry/flip-t", t_p(-b, p), -t_p(b, p))
    add("claim-ls-symmetry/flip-D", D_p(-b, p), D_p(b, p))
    add("claim-ls-symmetry/twist-t", t_p(b, F * p), -t_p(b, p), b_nonzero)
    add("claim-ls-symmetry/twist-D", D_p(b, F * p), D_p(b, p), b_nonzero)
    add("claim-ls-symmetry/twist-cross-r", b.cross(F * p), -b.cross(p), b_nonzero)
    add("claim-ls-symmetry/twist-cross-l", F * l.cross(b), -l.cross(b), b_nonzero)
    # Pixel noise: the gradient of the residual of rays with unit z, and Sampson's weight for unit rays.
    grad = lambda f_, x_: sp.Matrix([sp.diff(f_, xi) for xi in x_])
    add("claim-ls-pixels/gradient-l", grad(l.dot(b.cross(R * r)), l), b.cross(R * r))
    add("claim-ls-pixels/gradient-r", grad(l.dot(b.cross(R * r)), r), R.T * l.cross(b))
    P2 = sp.diag(1, 1, 0)
    sq = lambda x_: (P2 * x_).dot(P2 * x_)
    V_pix = lambda l_, r_: sq(b.cross(R * r_)) + sq(R.T * l_.cross(b))
    lt, rt = l / l[2], r / r[2]
    in_image = (("l_3 != 0: the left ray meets the image plane", l[2]),
                ("r_3 != 0: the right ray meets the image plane", r[2]))
    add("claim-ls-pixels/scale-t", l[2] * r[2] * lt.dot(b.cross(R * rt)), l.dot(b.cross(R * r)), *in_image)
    add("claim-ls-pixels/scale-D", l[2] ** 2 * r[2] ** 2 * V_pix(lt, rt),
        l[2] ** 2 * sq(b.cross(R * r)) + r[2] ** 2 * sq(R.T * l.cross(b)), *in_image)
    # Degenerate configurations: planes and critical surfaces.
    H = sp.Matrix(3, 3, sp.symbols("h0:9", real=True))
    add("claim-planar", (H * r).T * hs.skew(u) * (H * r), sp.zeros(1, 1))
    nvec = hs.vector("n")
    P_plane = b + rp                                                  # the point, in left coordinates
    d_plane = nvec.dot(P_plane)                                       # the plane n . P = d through it
    add("claim-planar/homography", (R + b * nvec.T * R / (d_plane - nvec.dot(b))) * r, P_plane,
        ("n . R r != 0: the right ray is not parallel to the plane", nvec.dot(rp)))
    M = sp.Matrix(3, 3, sp.symbols("m0:9", real=True))
    dvec = hs.vector("d")
    s_crit = dvec.dot(M * b) / dvec.dot(M * dvec)
    P_crit = s_crit * dvec
    add("claim-critical", (P_crit.T * M * (P_crit - b))[0], sp.Integer(0),
        ("d^T M d != 0: the ray is not tangent to the surface at the centre", dvec.dot(M * dvec)))
    q2 = sp.symbols("k0:4", real=True)
    R2 = hs.rotation_from_quaternion(q2)
    b2 = hs.vector("c")
    right_ray = R.T * (p - b)                                         # p: a point in left coordinates, pose (b, R)
    add("claim-critical/rays", (p.T * hs.skew(b2) * R2 * right_ray)[0], (p.T * (hs.skew(b2) * R2 * R.T) * (p - b))[0],
        ("k != 0: R_2 = M(k)/(k . k)", sum(x**2 for x in q2)))
    # A plane's two poses, the plane pair it makes critical, and the rectangular critical quadric.
    # In right coordinates x, the plane is n . x = 1 and H = R + b n^T = R (I + u n^T), u = R^T b.
    w_pl = u + u.dot(u) / 2 * nvec                                    # H^T H - I = w n^T + n w^T
    W_pl = sp.expand(w_pl.dot(w_pl))
    v_pl = (W_pl * nvec - u.dot(u) * nvec.dot(nvec) / 2 * w_pl).applyfunc(sp.expand)        # W u_2: the second pose's R_2^T b_2, times W
    # cleared of the denominator W = w . w: divided by W^2 (and W), these say u_2 + |u_2|^2 n_2 / 2 = n,
    # so that (I + n_2 u_2^T)(I + u_2 n_2^T) = I + w n^T + n w^T = (I + n u^T)(I + u n^T), and 1 + n_2 . u_2 = 1 + n . u
    add("claim-plane-two-poses/gram", (W_pl * v_pl + v_pl.dot(v_pl) / 2 * w_pl).applyfunc(sp.expand),
        (W_pl**2 * nvec).applyfunc(sp.expand))
    add("claim-plane-two-poses/det", W_pl + w_pl.dot(v_pl), W_pl * (1 + nvec.dot(u)))
    x, m2, c2 = hs.vector("x"), hs.vector("a"), hs.vector("c")        # a point; the second pose's n_2 and b_2
    R_true = G + c2 * m2.T - b * nvec.T                               # R + b n^T = R_2 + b_2 n_2^T, R_2 = G any matrix
    add("claim-plane-critical", ((R_true * x + b).T * hs.skew(c2) * G * x)[0], (1 - nvec.dot(x)) * (b.T * hs.skew(c2) * G * x)[0])
    S_sym = (E + E.T) / 2
    sigma2 = (S_sym.trace() ** 2 - (S_sym * S_sym).trace()) / 2
    add("claim-rectangular", S_sym.trace() ** 3 + 8 * hs.det(S_sym), 4 * S_sym.trace() * sigma2)
    # A rectified pair: R = I, b = (|b|, 0, 0), one focal length f, one row c_y, the right c_x larger by
    # d_offs; the left pixel (u, v) and the right pixel (u - d, v) see the point z l at z = f |b| / (d + d_offs).
    f_px, u_px, v_px, disp, cx, cy, doffs, length = sp.symbols("f u v d c_x c_y d_offs B", real=True)
    l_px = sp.Matrix([(u_px - cx) / f_px, (v_px - cy) / f_px, 1])
    r_px = sp.Matrix([(u_px - disp - cx - doffs) / f_px, (v_px - cy) / f_px, 1])
    z_px = f_px * length / (disp + doffs)
    rectified = (("f != 0", f_px), ("d + d_offs != 0", disp + doffs))
    add("claim-rectified-truth", z_px * l_px - sp.Matrix([length, 0, 0]) - z_px * sp.eye(3) * r_px, sp.zeros(3, 1), *rectified)
    add("claim-rectified-truth/parallax", l_px.cross(r_px), (disp + doffs) / f_px * sp.Matrix([0, -1, (v_px - cy) / f_px]),
        *rectified)
    return out


def statement(label):
    """The registered statement ``label``; a KeyError names the labels that exist."""
    found = registry()
    if label not in found:
        raise KeyError(f"no statement {label!r} is registered; the labels are {', '.join(found)}")
    return found[label]


#: The labels that :func:`establish` has established in this process, in order.
ESTABLISHED = []
_COVERED = set()


def establish(label, lhs, rhs):
    """Establish the registered statement ``label`` from the two sides a proof cell derived.

    Looks the statement up, checks once that its hypotheses cover every denominator of its sides
    (:func:`horn.symbolic.covered`), checks that ``lhs`` and ``rhs`` are its two sides and that
    it holds exactly (:func:`horn.symbolic.holds`), and records the label in ``ESTABLISHED``
    and, when the environment names one, in the file ``$HORN_PROOF_RECORD`` (one JSON line a
    statement).  Raises AssertionError, naming the statement, when any of this fails.

    >>> b, q, R = hs.general_pose()
    >>> establish("eq-6", hs.skew(b) * b, sp.zeros(3, 1))
    True
    >>> establish("eq-6", hs.skew(b) * b, b)
    Traceback (most recent call last):
    ...
    AssertionError: eq-6: the right side is not the registered statement's
    """
    s = statement(label)
    if label not in _COVERED:
        hs.covered(s)
        _COVERED.add(label)
    hs.holds(s, lhs, rhs)
    ESTABLISHED.append(label)
    record = os.environ.get("HORN_PROOF_RECORD")
    if record:
        with open(record, "a", encoding="utf-8") as out:
            out.write(json.dumps({"label": label}) + "\n")
    return True


def equation_of(label):
    """The paper's equation number of a label (``eq-28/trace`` -> 28), or None for a claim."""
    head = label.split("/")[0]
    return int(head[3:]) if head.startswith("eq-") else None


# How each statement of the prose is supported.  A statement the book makes is one of three kinds:
#   certified: registered above and decided exactly by a proof cell's ``establish`` call;
#   argued:    written out as a proof in words, in a ``{prf:proof}`` box of the chapter that directly
#              follows the statement box with the label;
#   measured:  asserted by an experiment cell of the chapter, tagged with the label, under a MyST
#              target ``(label)=``, with the bound it asserts and the number of cases it ran.
# Key points and the summary cite one of these labels for every fact they state
# (``tests/book/test_claims.py``).  A measured statement is never called proved.

class Argued(NamedTuple):
    """A statement proved in words: the label of its statement box in ``chapter``, which a
    ``{prf:proof}`` box with the written argument follows directly."""

    label: str
    chapter: str
    statement: str


class Measured(NamedTuple):
    """A statement an experiment supports: the cell tagged ``label`` in ``chapter`` asserts ``bound``
    on ``sample`` cases (``sample`` is a literal of the chapter's code)."""

    label: str
    chapter: str
    statement: str
    bound: str
    sample: int


def _argued(*rows):
    return {row[0]: Argued(*row) for row in rows}


def _measured(*rows):
    return {row[0]: Measured(*row) for row in rows}


#: Statements proved in words, by chapter.
ARGUED = _argued(
    # argued, 00-intro
    # argued, 01-notation
    ("claim-swap-cameras", "01-notation",
     "With the two cameras exchanged the pose is R' = R^T, b' = -R^T b, and its essential matrix is "
     "[-R^T b]x R^T = E^T, because a rotation preserves cross products: [R^T b]x = R^T B R."),
    # argued, 02-pixels-to-rays
    # argued, 03-worked-example
    # argued, 04-coplanarity
    ("claim-every-rotation", "04-coplanarity",
     "Every rotation is M(q)/(q . q) for a non-zero quaternion q: by Euler's theorem it turns through some theta "
     "about a unit axis w (det(R - I) = 0), that turn is Rodrigues' formula, and q = (cos theta/2, sin theta/2 w) "
     "gives it; the half-turns have q0 = 0."),
    ("claim-coplanar-alpha-zero", "04-coplanarity",
     "If the rays meet (eq 1) with alpha = 0, then b = -beta r' and the triple product [l b r'] vanishes for every l."),
    # argued, 05-essential-matrix
    ("claim-jacobian-rank", "05-essential-matrix",
     "The Jacobian of (b, q) -> B M(q)/(q . q) has rank at most six wherever q != 0 (the scale of q is in its kernel), "
     "rank six at the rational point b = (1, -2, 3), q = (1, 2, -1, 3), hence on a dense open set, where by the "
     "constant-rank theorem the map sends a small neighbourhood onto a six-dimensional manifold of essential "
     "matrices; and rank three at b = 0."),
    ("claim-cubic-converse", "05-essential-matrix",
     "A non-zero real 3x3 matrix with 2 E E^T E - Tr(E E^T) E = 0 has singular values s, s, 0 with s > 0, and every such "
     "matrix is B R with |b| = s; so a non-zero matrix is essential exactly when it satisfies the cubic constraint."),
    ("claim-scalar-test", "05-essential-matrix",
     "For a real 3x3 E with det E = 0 and singular values s1, s2, 0, (Tr E E^T)^2 - 2 Tr((E E^T)^2) = -(s1^2 - s2^2)^2 "
     "(claim-scalar/singular, with E E^T = U Sigma^2 U^T and U a rotation); so a non-zero E is essential exactly "
     "when det E = 0 and this scalar vanishes (claim-det, claim-scalar, claim-cubic-converse)."),
    ("claim-rank-one-test", "05-essential-matrix",
     "A non-zero real 3x3 E is essential exactly when N = Tr(E E^T)/2 I - E E^T is an outer product b b^T: "
     "eq 12 one way; the other way E E^T = (b . b) I - b b^T has eigenvalues b . b, b . b, 0 (claim-rank-one), "
     "and claim-cubic-converse applies."),
    ("claim-rank-one-bound", "05-essential-matrix",
     "For a non-zero real 3x3 E with det E = 0, with b read off N by eq 13 from the row of its largest diagonal "
     "element, the rank-one residual |N - b b^T|_F / (sqrt 2 Tr N) is at least the cubic residual delta/lambda "
     "(the Schur complement of N_kk has determinant -lambda delta^2 / N_kk), with equality for diag(1, tau, 0)."),
    # argued, 06-baseline
    ("claim-largest-diagonal", "06-baseline",
     "For b != 0 the largest diagonal element of b b^T is at least b . b / 3, so it is not zero: the three "
     "diagonal elements b_i^2 add up to the trace b . b."),
    # argued, 07-baseline-columns
    ("claim-rotation-columns", "07-baseline-columns",
     "The columns of a rotation satisfy r1 x r2 = r3, r2 x r3 = r1, r3 x r1 = r2 (orthonormal columns, and the "
     "sign is the triple product [r1 r2 r3] = det R = +1); for a reflection each carries a minus sign."),
    ("claim-largest-pair", "07-baseline-columns",
     "For b != 0 the largest of e2 x e3, e3 x e1, e1 x e2 has length at least |b|^2 / sqrt(3), so it is not zero: "
     "the lengths are |r_k . b| |b| and the (r_k . b)^2 add up to b . b."),
    # argued, 08-orientation
    ("claim-wrong-cofactors", "08-orientation",
     "For b != 0 and a rotation R, the matrix (C^T - B E) / (b . b) that eq 24 gives with the cofactor matrix "
     "transposed is a rotation exactly when R^T b = +-b (exactly when R^T b b^T is symmetric), and then it is R."),
    # argued, 09-solutions
    ("claim-at-most-two", "09-solutions",
     "If E = B R with b != 0 and R a rotation, then any decomposition E = B' R' with R' a rotation has "
     "b' = b and R' = R_+, or b' = -b and R' = R_-: E alone fixes b b^T (claim-two/outer), and E with "
     "+-b fixes R (claim-two/rotation, eq 25)."),
    # argued, 10-how-many-solutions
    ("claim-one-positive", "10-how-many-solutions",
     "Under the hypotheses of claim-positive and with beta != 0, the depths under (-b, R_-) are (-kappa alpha, "
     "kappa beta) (the depths are linear in the baseline, and F(-b) = F(b)); the four depth pairs have four "
     "different sign patterns, so exactly one of the four combinations puts the point in front of both cameras. "
     "l is parallel to F r' only for r' along b or a point equally far from both centres (b . b + 2 beta b . r' = 0)."),
    # argued, 11-svd-method
    # argued, 12-noisy-essential
    ("claim-nearest-singular-vectors", "12-noisy-essential",
     "Of all essential matrices, U diag(s, s, 0) V^T with s = (s1 + s2)/2 is nearest in the Frobenius norm to "
     "the fitted matrix E~ = U diag(s1, s2, s3) V^T (s1 >= s2 >= s3 >= 0): by von Neumann's trace inequality (cited) "
     "the nearest one with singular values s, s, 0 for a given s > 0 has the singular vectors of E~, and "
     "claim-nearest fits s."),
    # argued, 13-least-squares
    ("claim-ls-variance", "13-least-squares",
     "For unit rays with independent errors of mean zero and variance sigma^2 in each direction across each ray, "
     "the residual t = l . (b x r') has, to first order in the errors, the variance sigma^2 D with "
     "D = |b x r'|^2 + |b x l|^2 - 2 t^2 (from the perpendicular parts of b x r' and l x b, claim-ls-weights)."),
    ("claim-ls-zero-set", "13-least-squares",
     "For unit rays l, r' and a unit baseline b, D = 0 exactly when both rays lie along the baseline (t = 0) or "
     "when l, r' and b are mutually perpendicular (|t| = 1): D is the sum of the squared lengths of "
     "b x r' - t l and l x b - t r' (claim-ls-sum-of-squares)."),
    ("claim-ls-pixel-variance", "13-least-squares",
     "With independent errors of mean zero and variance sigma^2 in each pixel coordinate of both images and equal "
     "focal lengths f, the residual t~ = l~^T E r~ of the rays with unit z has, to first order, the variance "
     "(sigma/f)^2 (|P E r~|^2 + |P E^T l~|^2), P = diag(1, 1, 0), so t~^2 over it is Sampson's distance; for unit "
     "rays it equals t^2 / D_pix (claim-ls-pixels)."),
    ("claim-frozen-weights", "13-least-squares",
     "A stationary point of sum t_k^2 / D_k satisfies sum (t_k / D_k) grad t_k - (t_k^2 / 2 D_k^2) grad D_k = 0, "
     "while re-weighting with w_k = 1/D_k frozen during each step can rest only where sum (t_k / D_k) grad t_k = 0; "
     "the conditions differ by sum (t_k^2 / 2 D_k^2) grad D_k."),
    ("claim-ba-schur", "13-least-squares",
     "With the points' 3x3 blocks V_k invertible, the damped normal equations of bundle adjustment are solved "
     "exactly by the pose step of the reduced system (U - sum W_k V_k^-1 W_k^T) dp = -(g_p - sum W_k V_k^-1 g_k) "
     "and then dX_k = -V_k^-1 (g_k + W_k^T dp): block elimination of the points."),
    # argued, 14-degenerate-configurations
    ("claim-ranks", "14-degenerate-configurations",
     "For k >= 8 ray pairs the eight-point system has rank at most 6 on a plane or with a shared centre and at most 7 "
     "on the critical surface of a second pose (claim-planar, claim-critical); outside a set of measure zero of each "
     "family the rank is exactly 6, 6 and 7, and 8 in general position: each minor is a rational function of the "
     "family's rational parameters, non-zero at an exact rational example of each family (the cell computes its rank)."),
)

#: Statements measured by an experiment, by chapter.
MEASURED = _measured(
    # measured, 00-intro
    # measured, 01-notation
    # measured, 02-pixels-to-rays
    ("meas-opencv-fundamental", "02-pixels-to-rays",
     "On exact pixel pairs of a synthetic calibrated scene, OpenCV's findFundamentalMat(p_r, p_l) with "
     "FM_8POINT returns G = K_l^-T E K_r^-1, and findEssentialMat given both camera matrices returns E, "
     "each up to scale and sign.",
     "after scaling to unit Frobenius norm and choosing the better sign, every entry of G and of E "
     "differs from OpenCV's by < 1e-8, on 30 pixel pairs", 30),
    ("meas-opencv-skew", "02-pixels-to-rays",
     "With OpenCV 5.1, undistortPoints ignored the skew of a camera matrix, and findEssentialMat given a camera "
     "matrix with a skew of 2.5 px returned a wrong E, while E through findFundamentalMat's G was right.",
     "on 30 exact pixel pairs: undistortPoints with and without the skew agree to < 1e-15 and differ from "
     "horn.rays_from_pixels by > 1e-4; findEssentialMat's E differs from the true E by > 1e-5 and E through G "
     "by < 1e-6 (unit Frobenius norm, better sign)", 30),
    ("meas-pixel-noise", "02-pixels-to-rays",
     "For the left camera, f = 1000 px and a 640 x 480 image, one pixel of noise became about 1/f radian of "
     "ray noise per direction within 4 degrees of the optical axis, and less between 18 degrees and the "
     "corners (21.8 degrees).",
     "per-direction RMS angular error of 20000 rays drawn within 4 degrees of the axis within 3% of "
     "sigma_px / f; that of the rays beyond 18 degrees among 20000 drawn uniformly over the image (about a "
     "tenth of them) smaller than within 4 degrees", 20000),
    # measured, 03-worked-example
    ("meas-worked-zero-det", "03-worked-example",
     "The triple-product determinant horn.det is exactly 0 for a share of random essential matrices; for "
     "each of them det(E) E^-T through np.linalg.inv is the zero matrix or has no inverse to use, while the "
     "cross-product cofactors of horn.decompose still give the rotation.",
     "horn.det(E) == 0 for more than 1/10 of 1000 random essential matrices; for every one of them "
     "np.linalg.inv raises or det(E) E^-T is the zero matrix (which, depends on LAPACK), and "
     "horn.decompose recovers R to < 1e-12", 1000),
    # measured, 04-coplanarity
    # measured, 05-essential-matrix
    ("meas-rank-one-cubic", "05-essential-matrix",
     "On random singular matrices U diag(1, tau, 0) V^T the rank-one residual was at most two and a half "
     "times the cubic residual.",
     "cubic residual - 1e-14 <= rank-one residual <= 2.5 x cubic residual + 1e-14 for each of 1000 matrices, "
     "tau uniform in [0, 1], U and V random rotations", 1000),
    ("meas-unconstrained-fit", "05-essential-matrix",
     "Eight-point fits to 50 ray pairs whose left rays carry noise sigma in x and y had median cubic and "
     "determinant residuals growing about in proportion to sigma, and the matrix eq 24 made of them missed "
     "orthonormality by about as much as the cubic residual.",
     "over 15 levels of sigma from 1e-8 to 1e-1, medians of 20 fits per level: cubic residual ~ sigma^p with "
     "0.8 < p < 1.2, det residual ~ sigma^p with 0.7 < p < 1.2 and < 1/2 of the cubic one at each level, "
     "max|R R^T - I| between 0.3 and 5 x the cubic residual at each level", 20),
    # measured, 06-baseline
    ("meas-largest-row", "06-baseline",
     "With b = (1, delta, 0.3) and E perturbed by a relative 1e-12, the row of b b^T with the largest diagonal element "
     "recovers b to the level of the perturbation, while row 2 loses digits as delta = b2 / b1 shrinks.",
     "median relative error from row 1 < 1e-10 at each of 21 values of delta; at delta = 1e-10 the median error "
     "from row 2 > 1000 x that from row 1", 200),
    # measured, 07-baseline-columns
    ("meas-columns-rows", "07-baseline-columns",
     "With E perturbed by a relative 1e-12 and R^T b = (1, 1/2, delta), the baseline from the largest column "
     "cross product was slightly more accurate than the one from the largest row of b b^T.",
     "median relative error from the largest cross product between 0.6 and 1 times that from the largest row, "
     "at each of 21 values of delta from 1e-10 to 1 (0.72 to 0.91 measured); medians over 200 random rotations "
     "per delta", 200),
    ("meas-largest-pair", "07-baseline-columns",
     "With E perturbed by a relative 1e-12, the baseline from the largest column cross product stays "
     "accurate at the level of the perturbation for R^T b = (1, 1/2, delta), while the fixed pair "
     "e1 x e2, which shrinks with delta, loses accuracy.",
     "median relative error of b from the largest pair (and from the rows of b b^T) < 1e-10 at each of "
     "21 values of delta from 1e-10 to 1; at delta = 1e-10 the fixed pair's median error > 1000 x the "
     "largest pair's; medians over 200 random rotations per delta", 200),
    # measured, 08-orientation
    ("meas-wrong-cofactors", "08-orientation",
     "With the cofactor matrix transposed, eq 24 gives matrices far from rotations for random essential matrices.",
     "the largest absolute entry of R~ R~^T - I, R~ = (C^T - B E) / (b . b), is > 0.01 for each of 500 random E, "
     "with a median > 0.5 (about 0.9 measured)", 500),
    ("meas-inverse-cofactors", "08-orientation",
     "The cofactor matrix from cross products of columns is accurate; det(E) E^-T through np.linalg.det and "
     "np.linalg.inv needs the inverse of a singular matrix: where LU meets an exact zero there is none, and where "
     "there is one its accuracy rests on the determinant and the inverse sharing their rounding (not asserted).",
     "relative error (to b . b) of the cross-product cofactors < 1e-14 for all 500 random E; the triple-product "
     "det E is exactly 0 for more than a tenth; inv raises for an E with a zero row", 500),
    # measured, 10-how-many-solutions
    ("meas-positive-per-matrix", "10-how-many-solutions",
     "Of the essential matrices OpenCV's five-point solver returned for exact five-pair sets from random "
     "scenes, none had more than one positive combination, and many had none.",
     "over the essential matrices of 200 exact sets (938 in the book's run): none has more than one positive "
     "combination, and between 1/5 and 3/5 have none (362, 39%, in the book's run)", 200),
    ("meas-positive-counts", "10-how-many-solutions",
     "With OpenCV's five-point solver, exact five-pair sets from random scenes had a positive pose (the "
     "true one) and often more than one; sets of five random ray pairs often had none.",
     "of 200 exact sets: every one has >= 1 positive pose including the true pose, and >= 1/2 have more "
     "than one; of 200 random sets: >= 3/10 have no positive pose", 200),
    # measured, 11-svd-method
    # measured, 12-noisy-essential
    ("meas-projection-svd", "12-noisy-essential",
     "On noisy eight-point estimates, Horn's formulas after the projection onto the nearest essential matrix "
     "gave the same pose as the SVD method on the raw matrix, and the pipeline's median rotation error grew "
     "about in proportion to the noise.",
     "rotations and unit baselines of the two agree to < 1e-9 in each of 160 scenes of 100 ray pairs "
     "(20 per level, 8 levels of sigma from 1e-5 to 10^-1.5); the median rotation error of the pipeline "
     "fits sigma^p with 0.8 < p < 1.2 over the 8 levels", 160),
    ("meas-fitted-not-essential", "12-noisy-essential",
     "With ray noise sigma = 1e-3, the eight-point estimate is not essential, and the matrix eq 24 makes of it "
     "is not a rotation.",
     "horn.is_essential is False for each of 20 scenes of 100 ray pairs, and |R R^T - I| > 1e-5 for the R of "
     "horn.decompose(check=False) in each (besides one scene shown in detail)", 20),
    ("meas-routes-gap", "12-noisy-essential",
     "Projecting onto the essential matrices before Horn's formulas and taking the nearest rotation after them "
     "give different poses: the angle between their rotations is of the order of the error itself and grows "
     "linearly with the noise.",
     "median gap / median rotation error > 0.3 at each of sigma = 1e-4, 1e-3, 1e-2 (about 0.5, 0.5, 0.6 measured), "
     "and the median gap grows like sigma^p with 0.8 < p < 1.2; 50 scenes of 100 ray pairs per level", 50),
    # measured, 13-least-squares
    ("meas-ls-compare", "13-least-squares",
     "In the comparison at 0.5, 1 and 2 px, every method's errors grew with the noise, the eight-point pipeline "
     "and OpenCV USAC were close at 0.5 and 1 px, and at 2 px OpenCV's errors were above the eight-point "
     "pipeline's and least squares'.",
     "median and 90th-percentile errors, rotation and baseline: increasing from level to level for each of the "
     "seven methods; OpenCV's / eight-point's between 2/3 and 1.5 at 0.5 and 1 px; at 2 px OpenCV's > the "
     "eight-point pipeline's and least squares'; 200 scenes of 50 points per level", 200),
    ("meas-ls-ml", "13-least-squares",
     "Against two-view bundle adjustment (maximum likelihood), PoseLib's refinement of the Sampson error with a "
     "least-squares loss ended closest to its rotation and baseline, the book's least-squares fit next, with median errors close "
     "to bundle adjustment's; PoseLib's default Cauchy loss moved further from it as the noise grew.",
     "at each of 0.5, 1 and 2 px, 200 scenes of 50 points, for the rotation and for the baseline: the median angle "
     "between a method's estimate and bundle adjustment's over bundle adjustment's median error (the gap) < 0.01 for PoseLib's least-squares "
     "refinement, between 0.02 and 0.5 for least squares and below that of the eight-point pipeline, OpenCV, "
     "PoseLib with the Cauchy loss and PoseLib's LO-RANSAC; least squares' median errors / bundle adjustment's "
     "between 0.85 and 1.2, the eight-point pipeline's > 1.2; the Cauchy loss's gap increasing with the noise", 200),
    ("meas-ls-ml-edges", "13-least-squares",
     "With a wide field of view the book's least-squares fit moved further from bundle adjustment's pose than with "
     "the usual one, while PoseLib's least-squares Sampson refinement stayed on it.",
     "100 scenes of 50 points at 1 px with fov = 3: least squares' gap (as in meas-ls-ml) > its gap at fov = 1 and "
     "1 px, rotation and baseline; PoseLib's least-squares refinement's gaps < 0.01; least squares' median errors < 1.3 x bundle "
     "adjustment's", 100),
    ("meas-ls-outliers", "13-least-squares",
     "With 10, 30 and 50% outliers among 100 pairs, PoseLib's LO-RANSAC and OpenCV's USAC kept almost no outliers; "
     "with a threshold of 4 px they kept nearly every inlier, and least squares then bundle adjustment on "
     "PoseLib's inliers came close to bundle adjustment on the true inliers; with 1.96 px they lost some inliers "
     "and PoseLib's pipeline's final errors were larger.",
     "100 scenes per fraction, 1 px of noise on the inliers, each outlier's right pixel uniform over the rectangle "
     "of the scene's right pixels: median precision > 0.97 for both estimators at both "
     "thresholds; at 4 px median recall > 0.97 and the median errors of PoseLib + least squares and of PoseLib + "
     "least squares + bundle adjustment < 1.2 x the reference's; at 1.96 px median recall < 0.99; the final "
     "rotation error over the reference's, averaged over the fractions, larger at 1.96 px than at 4 px", 100),
    ("meas-ls-points", "13-least-squares",
     "At one pixel of noise and 15 to 120 points, every method's median error fell with the number of points, "
     "least squares had the lowest of the first three at each count, neither the eight-point pipeline nor OpenCV "
     "was ahead at every count, and least squares stayed close to bundle adjustment.",
     "median rotation and baseline errors decreasing with the count for each of the seven methods; least squares' "
     "< the eight-point pipeline's and OpenCV's at each of 4 counts, its median rotation error <= 0.7 x the "
     "eight-point pipeline's; for rotation and for baseline, the eight-point pipeline's median < OpenCV's at some "
     "but not all counts; least squares' medians between 0.85 and 1.25 x bundle adjustment's, PoseLib's "
     "least-squares refinement's < 1.05 x; 100 scenes per count", 100),
    ("meas-ls-horn-start", "13-least-squares",
     "Horn's method from the 60 icosahedral starts, with no initial guess, found on every one of 100 general and "
     "100 planar scenes a cost no higher than that of its iteration from the true rotation.",
     "cost <= (1 + 1e-6) x the cost from the true rotation, in each of 100 general and 100 planar scenes of 50 "
     "points at 1 px, the right camera's axes turned by a random rotation", 100),
    ("meas-ls-frozen", "13-least-squares",
     "Started from the truth, Horn's frozen-weight iteration and the exact-cost fit ended close together at "
     "|b| = 1 and tens of degrees apart in the baseline at |b| = 0.03; from |b| = 0.1 down the exact fit's "
     "baseline was the closer to the truth; Horn's iteration took more iterations, more as the baseline shortened, "
     "and in a few scenes did not settle in 1,000.",
     "per length (1, 0.3, 0.1, 0.03, 0.01), 100 scenes of 50 points at 1 px: Horn's settled in >= 95, the rest still "
     "stepping > 1e-6 rad over 20 more iterations; at |b| = 1 the median distances between the end poses < 0.25 x "
     "the median errors; the median baseline distance increasing from 1 to 0.03 and > 10 deg there; median "
     "rotation distance < 0.5 deg at every length; exact fit's median baseline error < Horn's at 0.1, 0.03, 0.01; "
     "Horn's median iterations >= the exact fit's at every length and increasing from 1 to 0.03", 100),
    ("meas-ls-pixels", "13-least-squares",
     "With a wide field of view (edges 56 degrees from the axis) Horn's iteration with the pixel weights had smaller "
     "median rotation and baseline errors than with the angular weights, and with the usual one (27 degrees) "
     "errors within 10% of them.",
     "median errors with 1/D_px < with 1/D, rotation and baseline, on 200 scenes of 50 points at 1 px with fov = 3, "
     "and their ratio between 0.9 and 1.1 on 200 with fov = 1; both started from the truth, all settled", 200),
    ("meas-ls-accuracy", "13-least-squares",
     "Least squares on the rays had the smallest median and 90th-percentile rotation and baseline errors of the "
     "first three methods (eight-point + Horn, OpenCV USAC, least squares) at each of 0.5, 1 and 2 px of pixel noise.",
     "median and 90th-percentile errors of least squares < those of the eight-point pipeline and OpenCV, for rotation and "
     "baseline, at each of 3 noise levels; 200 scenes of 50 points per level", 200),
    ("meas-ls-iterations", "13-least-squares",
     "Started from the closed-form pipeline, the least-squares fit converged in few iterations.",
     "each of the 600 fits (200 scenes per level, 3 levels) took < 30 iterations, and the median was <= 10", 200),
    # measured, 14-degenerate-configurations
    ("meas-homography-both", "14-degenerate-configurations",
     "Of the four candidates that the decomposition of a plane's exact homography gives, the true pose put every "
     "point in front of both cameras in each scene, and a second candidate did too in some scenes but not all.",
     "true pose among the candidates with all 60 points in front in each of 200 scenes of a plane n . P = 5 tilted by "
     "up to 0.8; the count of scenes with two such candidates strictly between 0 and 200", 200),
    ("meas-model-choice", "14-degenerate-configurations",
     "On scenes of 60 points from a plane to a relief of 0.3 of the depth, with 1 px of noise, the homography's pose "
     "and the fit of E (its starts including the homography's poses) were both accurate up to a relief of 0.01, "
     "the fit of E from the eight-point starts alone was not, and the fit of E was the more accurate from 0.03; "
     "GRIC chose the homography in most flat scenes and the essential matrix from 0.03, its choice close to the "
     "better route; on flat scenes the plane's other pose was also in front in many scenes and kept in some.",
     "100 scenes per relief (0, 0.003, 0.01, 0.03, 0.1, 0.3): GRIC chose H in > 70 at 0 and 0.003, in 10-80 at "
     "0.01, in <= 5 from 0.03; up to 0.01 median baseline errors of H < 1 deg, of E < 1.5 deg, of E from the "
     "eight-point starts > 20 deg, and the fit of E kept a start from H in > 50; at 0, the eight-point starts alone "
     "ended within 1 deg of the other pose in > 50; both of E's median errors < H's from 0.03; GRIC's choice's median baseline "
     "error <= 1.5 times the better route's at each relief; a fit from the truth at a lower cost in <= 2 of 100 "
     "at each relief; up to 0.01, the other pose all in front in 20-80, and kept by H and by E in 5-50 each", 100),
    # measured, 15-real-image-pair
    ("meas-real-matches", "15-real-image-pair",
     "On the Motorcycle pair, SIFT with a ratio test of 0.8 gave about a thousand matches, and about nine in ten "
     "of those with a ground truth at the left pixel lie within 2 px of the true match.",
     "one image pair: between 900 and 1,200 matches; the share confirmed to 2 px of the matches with a ground "
     "truth between 0.8 and 0.95", 1),
    ("meas-real-ransac", "15-real-image-pair",
     "At a threshold of 1 px, over random orders of the matches, OpenCV's RANSAC and USAC and PoseLib's LO-RANSAC "
     "each kept in the median nearly every confirmed match and few contradicted ones, and most of the "
     "contradicted matches each kept lie on their row, against a minority of all contradicted matches; plain "
     "RANSAC lost more than 2% of the confirmed matches (recall < 0.98) in some orders, USAC and LO-RANSAC in "
     "almost none; dropping the contradicted matches from PoseLib's inliers hardly moved bundle adjustment's pose.",
     "100 random orders of the matches, among those with a ground truth: median precision >= 0.9 and median "
     "recall >= 0.98 for each estimator; of the contradicted matches it kept, a median >= 60% within 1 px of "
     "their row, against <= 50% of all contradicted matches; recall < 0.98 in 10-40% of the orders for plain "
     "RANSAC and <= 5% for the other two; without the contradicted matches PoseLib kept, bundle adjustment's pose "
     "moved by < 0.01 deg (rotation) and < 0.1 deg (baseline)", 100),
    ("meas-real-decomposition", "15-real-image-pair",
     "Of the four solutions of each essential matrix OpenCV's RANSAC and USAC returned, one put the inliers in "
     "front of both cameras and the others almost none, and horn.positive_solution chose recoverPose's pose; "
     "the few matrices that were not essential within horn's tolerance were refused, and decomposed after "
     "horn.nearest_essential.",
     "200 runs (100 orders, two estimators): >= 99% of the inliers in front for one solution, <= 1% for each "
     "other; the positive solution within 1e-6 deg of recoverPose's rotation and baseline; at most 5 matrices "
     "refused, each as not essential", 100),
    ("meas-real-pose", "15-real-image-pair",
     "After USAC or LO-RANSAC every method found the rotation within about 0.1 deg of I and the baseline within "
     "1.2 deg of the x axis in 95% of the orders, least squares and bundle adjustment within 0.04 deg and "
     "0.15 deg; plain RANSAC's own pose was several times further off, and least squares on its inliers left "
     "large baseline errors in some orders; bundle adjustment on the confirmed matches was within 0.07 deg and "
     "0.2 deg.",
     "100 random orders of the matches: 95th percentiles < 0.11 deg (rotation) and < 1.2 deg (baseline) for "
     "every method after USAC or LO-RANSAC, < 0.04 deg and < 0.15 deg for their least-squares and bundle-"
     "adjustment fits; plain RANSAC's median rotation error between 0.2 and 0.4 deg and > 3 x USAC's, the "
     "95th percentile of the baseline error of least squares on its inliers > 0.5 deg; the oracle < 0.07 deg "
     "and < 0.2 deg", 100),
    ("meas-real-limits", "15-real-image-pair",
     "Bundle adjustment's residuals put the keypoints' localisation at about a quarter of a pixel; over "
     "bootstrap resamples of the confirmed matches the rotation scattered by a few hundredths of a degree "
     "and the baseline by about a tenth; the oracle's rotation error, almost all about y, lay beyond the 95th "
     "percentile of that scatter but was reached by a few percent of the resamples, and bundle adjustment on "
     "PoseLib's inliers turned about y by less than half of it; a change of the right camera's c_x by 1 px "
     "hardly turned the rotation, one of its c_y by 1 px turned it by about 0.05 deg about x.",
     "200 bootstrap resamples of the confirmed matches: sigma per coordinate (k - 5 degrees of freedom) between "
     "0.15 and 0.35 px; median rotation scatter between 0.005 and 0.05 deg, median baseline scatter between "
     "0.05 and 0.3 deg; its 95th percentile < the oracle's error <= 4 x the median, and <= 5% of the resamples "
     "as far; the component about y >= 0.95 of the error; f theta x y <= 0.15 px at the worst corner and "
     "<= 0.02 px for the median match; PoseLib's inliers about y <= 0.5 x the oracle's; the confirmed matches' "
     "median row change <= 0.1 px; c_x + 1 px: < 0.001 deg; c_y + 1 px: 0.05-0.06 deg about x, < 0.005 deg "
     "about y and z", 200),
    ("meas-real-depth", "15-real-image-pair",
     "With the pose of bundle adjustment on PoseLib's inliers and the known baseline length, the confirmed "
     "inliers' triangulated depths agree with the disparity's to under 1% in the median, and to a few tenths "
     "of a percent with the true pose; the fitted pose's signed error grows with the depth, as its rotation "
     "about y predicts once the true pose's own errors are added; the contradicted matches that RANSAC kept "
     "have depths off by more than 5% in the median.",
     "one image pair, >= 800 matches: median |relative error| <= 1.2% with the fitted pose and <= 0.5% with the "
     "true pose; the fitted pose's median signed error beyond 4 m > 1.3 x that nearer than 3 m > 0; the "
     "rotation's prediction plus the true pose's median signed error within 0.1 percentage points of the "
     "fitted pose's in both ranges; median >= 5% for the kept contradicted matches", 1),
    ("meas-real-rotated", "15-real-image-pair",
     "With the right camera turned by a known 12 deg rotation, on the matches whose turned pixel stays in the "
     "image, OpenCV's USAC, PoseLib's LO-RANSAC, least squares and bundle adjustment found the rotation within "
     "0.1 deg and the baseline within 0.5 deg, and least squares on the same inliers gave the same rotation "
     "and baseline errors as without the turn.",
     "one image pair: rotation error < 0.1 deg and baseline error < 0.5 deg for each of the four; the same-"
     "inlier rotation and baseline errors equal to < 2e-4 deg, the margin the fits' stopping rule (ftol) allows", 1),
)


def support(label):
    """``("certified" | "argued" | "measured", detail)`` for a label a chapter cites; a KeyError
    names what exists.  Certified labels are the theorem boxes of :func:`registry` (``eq-12``,
    ``claim-two``) and their parts (``eq-28/trace``)."""
    boxes = {name.split("/")[0] for name in registry()} | set(registry())
    if label in boxes:
        return "certified", label
    if label in ARGUED:
        return "argued", ARGUED[label]
    if label in MEASURED:
        return "measured", MEASURED[label]
    raise KeyError(f"{label!r} is neither certified, argued nor measured: register it in horn/statements.py")
