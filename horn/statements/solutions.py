"""Chapter 09, the relationship between the solutions: eqs 25-29 (section 2.4) and the decompositions of -E."""
import sympy as sp

from .. import symbolic as hs


def _trace_against(R):
    return lambda M: (M * R.T).trace()


def register(add, g):
    """Register eqs 25-29 and the decompositions of -E."""
    R, B, E, F, bb, bbT, I3, b_nonzero = g.R, g.B, g.E, g.F, g.bb, g.bbT, g.I3, g.b_nonzero
    R_minus = hs.reduced((g.C + B * E) / bb)   # cancel keeps the 1/(b . b): C + B E = (2 b b^T - (b . b) I) R
    add("eq-25", -B * R_minus, E, b_nonzero)
    add("eq-25/rotation", R_minus * R_minus.T, I3, b_nonzero)
    add("eq-25/det", hs.det(R_minus), sp.Integer(1), b_nonzero)
    add("eq-26", bb * R_minus, bbT * R - bb * R + bbT * R, b_nonzero)
    add("eq-27", bb * R_minus, (2 * bbT - bb * I3) * R, b_nonzero)
    add("eq-28", F, sp.cos(sp.pi) * I3 + sp.sin(sp.pi) * B + (1 - sp.cos(sp.pi)) * bbT / bb, b_nonzero)
    add("eq-28/orthonormal", F * F.T, I3, b_nonzero)
    add("eq-28/symmetric", F.T, F, b_nonzero)
    add("eq-28/det", hs.det(F), sp.Integer(1), b_nonzero)
    add("eq-28/axis", F * g.b, g.b, b_nonzero)
    add("eq-28/trace", F.trace(), sp.Integer(-1), b_nonzero)
    add("eq-28/not-identity", F, I3, b_nonzero, kind="distinct", invariant=lambda M: M.trace())
    add("eq-29", R_minus, F * R, b_nonzero)
    add("eq-29/back", R, F * R_minus, b_nonzero)
    add("eq-29/distinct", R_minus, R, b_nonzero, kind="distinct", invariant=_trace_against(R))
    add("claim-minus-E", -B * R, -E)
    add("claim-minus-E/b", B * R_minus, -E, b_nonzero)
