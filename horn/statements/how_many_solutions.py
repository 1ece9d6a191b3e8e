"""Chapter 10, how many solutions: exactly two decompositions, and the depths of the four combinations
(section 2.5)."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register the two decompositions and the depths of three of the four combinations."""
    b, p, R, E, F, bb, alpha, beta, b_nonzero = g.b, g.p, g.R, g.E, g.F, g.bb, g.alpha, g.beta, g.b_nonzero
    # Exactly two decompositions: E alone fixes b b^T (eq 12), and E with +-b fixes R (eq 24).
    X = sp.Matrix(3, 3, sp.symbols("x0:9", real=True))                # any matrix
    c = hs.vector("c")
    outer_of = lambda M: sp.Rational(1, 2) * (M * M.T).trace() * sp.eye(3) - M * M.T
    rotation_of = lambda M, s: (hs.cofactors(M) - hs.skew(s) * M) / s.dot(s)
    add("claim-two/outer", outer_of(X).subs(dict(zip(X, E))), g.bbT)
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
