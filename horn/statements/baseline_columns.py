"""Chapter 07, the baseline from the columns of E: eqs 14-18."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register eqs 14-18, eq 18 once for each pair of columns."""
    b, E, EEt, r1, r2, r3 = g.b, g.E, g.EEt, g.r1, g.r2, g.r3
    e1, e2, e3 = (E[:, i] for i in range(3))
    add("eq-14", E, sp.Matrix.hstack(b.cross(r1), b.cross(r2), b.cross(r3)))
    add("eq-15", e1.cross(e2), r3.dot(b) * b)
    add("eq-16", sp.Matrix.hstack(e2.cross(e3), e3.cross(e1)), sp.Matrix.hstack(r1.dot(b) * b, r2.dot(b) * b))
    add("eq-17", sum((b.cross(ri)).dot(b.cross(ri)) for ri in (r1, r2, r3)), 2 * g.bb)
    half = hs.reduced(sp.Rational(1, 2) * EEt.trace())            # exact normal forms keep it small
    for k, c in enumerate((e2.cross(e3), e3.cross(e1), e1.cross(e2)), start=1):
        c = hs.reduced(c)
        add(f"eq-18/pair{k}", c * c.T * half / c.dot(c), g.bbT, (f"the cross product of pair {k} != 0", c.dot(c)))
