"""Chapter 13, least-squares relative orientation: the residual's derivatives and variance, the cost's terms
and symmetries, and pixel noise."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register the derivatives (for the fit and for bundle adjustment), the weights, and the cost's terms."""
    b, R, F, l, r, p, v, rp, b_nonzero = g.b, g.R, g.F, g.l, g.r, g.p, g.v, g.rp, g.b_nonzero
    fx, fy, sk, cx, cy = g.fx, g.fy, g.sk, g.cx, g.cy
    # The derivatives of the residual and of its variance.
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
