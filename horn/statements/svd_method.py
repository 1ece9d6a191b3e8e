"""Chapter 11, Horn and the SVD method: a rotation's conjugation of a skew matrix, and the matrix W."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register the statements the SVD method rests on."""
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
