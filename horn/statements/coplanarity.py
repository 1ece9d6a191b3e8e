"""Chapter 04, the coplanarity condition: the rotation lemma and eqs 1-5."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register the rotation lemma and eqs 1-5."""
    b, R, B, E, l, r, p, rp, beta = g.b, g.R, g.B, g.E, g.l, g.r, g.p, g.rp, g.beta
    n = l.cross(p)                           # p plays r' = R r, a general vector
    add("lemma-rotation", R * R.T, g.I3)
    add("lemma-rotation/det", hs.det(R), sp.Integer(1))
    add("eq-1", (b.cross(p).dot(n) / n.dot(n)) * l - b - (b.cross(l).dot(n) / n.dot(n)) * p,
        l.dot(b.cross(p)) / n.dot(n) * n, ("l and r' not parallel", n.dot(n)))
    add("eq-2", (b + beta * rp).dot(b.cross(rp)), sp.Integer(0))       # alpha [l b r'] with alpha l = b + beta r'
    add("eq-3", l.dot(b.cross(rp)), (R.T * l).dot((R.T * b).cross(r)))
    add("eq-4", (l.T * B * R * r)[0], l.dot(b.cross(rp)))
    add("eq-4/skew", B * p, b.cross(p))
    add("eq-5", (l.T * E * r)[0], l.dot(b.cross(rp)))
