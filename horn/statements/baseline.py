"""Chapter 06, recovering the baseline: eqs 7-13."""
import sympy as sp


def register(add, g):
    """Register eqs 7-13, eq 13 once for each row of b b^T."""
    b, B, EEt, bb, bbT, I3, v = g.b, g.B, g.EEt, g.bb, g.bbT, g.I3, g.v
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
