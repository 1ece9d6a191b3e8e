"""Chapter 05, the essential matrix and its constraints, after eq 6 (whose box stands in chapter 06).

The ledger lists eq 6 with the constraints it leads to, as here.
"""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register eq 6, the determinant, eigenvalues, cubic and scalar constraints, and the rank-one test."""
    b, B, E, EEt, bb, I3 = g.b, g.B, g.E, g.EEt, g.bb, g.I3
    lam = sp.Symbol("lambda", real=True)
    # The essential matrix (eq 6) and its constraints.
    add("eq-6", B * b, sp.zeros(3, 1))
    add("eq-6/skew", B.T, -B)
    add("claim-det", hs.det(E), sp.Integer(0))
    add("claim-eigen", hs.det(lam * I3 - hs.reduced(EEt)), lam * (lam - bb) ** 2)
    add("claim-eigen/vectors", EEt * sp.Matrix.hstack(b, b.cross(g.w)), sp.Matrix.hstack(sp.zeros(3, 1), bb * b.cross(g.w)))
    add("claim-cubic", 2 * EEt * E - EEt.trace() * E, sp.zeros(3, 3))
    # The scalar constraint and the rank-one test of eq 12 (the check decompose makes).
    sig1, sig2 = sp.symbols("sigma1 sigma2", real=True)
    pq4 = sp.symbols("p0:4", real=True)
    U4 = hs.rotation_from_quaternion(pq4)
    M_sv = U4 * sp.diag(sig1**2, sig2**2, 0) * U4.T          # E E^T of any E with singular values sigma1, sigma2, 0
    add("claim-scalar", EEt.trace() ** 2 - 2 * (EEt * EEt).trace(), sp.Integer(0))
    add("claim-scalar/singular", M_sv.trace() ** 2 - 2 * (M_sv * M_sv).trace(), -(sig1**2 - sig2**2) ** 2,
        ("p != 0: U = M(p)/(p . p)", sum(x**2 for x in pq4)))
    add("claim-rank-one", hs.det(lam * I3 - (bb * I3 - g.bbT)), lam * (lam - bb) ** 2)
