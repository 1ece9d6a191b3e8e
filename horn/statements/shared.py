"""What the chapters' statements share: the general pose and the symbols of more than one chapter.

Every statement holds for every baseline ``b`` and every rotation ``R = M(q)/(q . q)``
(:func:`horn.symbolic.general_essential`); ``l`` and ``r`` are the two rays, and ``p`` plays
``r' = R r`` where a statement is about a general vector.
"""
from types import SimpleNamespace

import sympy as sp

from .. import symbolic as hs


def symbols():
    """The shared symbols and matrices, as attributes.

    ``b, R, B, E`` the general pose and its essential matrix; ``bb = b . b``, ``bbT = b b^T``,
    ``EEt = E E^T``, ``I3``; ``C`` the cofactor matrix of ``E`` (the paper's Cofactors(E) is
    ``C^T``); ``F = (2 b b^T - (b . b) I)/(b . b)``, the half-turn about ``b``; ``r1, r2, r3``
    the columns of ``R``; ``G`` a general matrix; the vectors ``l, r, p, v, w, u`` and
    ``rp = R r``; ``alpha, beta``; the left camera's ``fx, fy, sk, cx, cy``; and the
    hypotheses ``rot`` (every statement's) and ``b_nonzero``.
    """
    b, q, R, B, E = hs.general_essential()
    bb = b.dot(b)
    qq = sum(c**2 for c in q)
    I3 = sp.eye(3)
    bbT = b * b.T
    r = hs.vector("r")
    fx, fy, sk, cx, cy = sp.symbols("f_x f_y s c_x c_y", real=True)
    return SimpleNamespace(
        b=b, R=R, B=B, E=E, bb=bb, bbT=bbT, EEt=E * E.T, I3=I3,
        C=hs.cofactors(E),
        F=(2 * bbT - bb * I3) / bb,
        r1=R[:, 0], r2=R[:, 1], r3=R[:, 2],
        G=sp.Matrix(3, 3, sp.symbols("g0:9", real=True)),
        l=hs.vector("l"), r=r, p=hs.vector("p"), v=hs.vector("v"), w=hs.vector("w"), u=hs.vector("u"),
        rp=R * r,
        alpha=sp.Symbol("alpha", real=True), beta=sp.Symbol("beta", real=True),
        fx=fx, fy=fy, sk=sk, cx=cx, cy=cy,
        rot=("q != 0: R = M(q)/(q . q)", qq),
        b_nonzero=("b != 0", bb),
    )
