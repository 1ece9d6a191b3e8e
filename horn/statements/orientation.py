"""Chapter 08, recovering the orientation: eqs 19-24."""
import sympy as sp


def register(add, g):
    """Register eqs 19-24."""
    b, R, B, E, G, bb, bbT, r1, r2, r3 = g.b, g.R, g.B, g.E, g.G, g.bb, g.bbT, g.r1, g.r2, g.r3
    g1, g2, g3 = (G[:, i] for i in range(3))
    cof = g.C.T
    add("eq-19", sp.Matrix.hstack(g2.cross(g3), g3.cross(g1), g1.cross(g2)), G.cofactor_matrix())
    add("eq-19/adjugate", sp.Matrix.hstack(g2.cross(g3), g3.cross(g1), g1.cross(g2)).T, G.adjugate())
    add("eq-20", cof, sp.Matrix.hstack(r1.dot(b) * b, r2.dot(b) * b, r3.dot(b) * b).T)
    add("eq-21", cof, (b * (R.T * b).T).T)
    add("eq-22", cof, (bbT * R).T)
    add("eq-23", B * E, bbT * R - bb * R)
    add("eq-24", bb * R, cof.T - B * E)
