"""Chapter 12, when E is not essential: the nearest essential matrix, for fixed singular vectors."""
import sympy as sp


def register(add, g):
    """Register the stationary point and the minimum of the distance in the common singular value."""
    s_, s1, s2, s3 = sp.symbols("s s1 s2 s3", real=True)
    dist2 = (s1 - s_) ** 2 + (s2 - s_) ** 2 + s3**2
    add("claim-nearest", sp.diff(dist2, s_).subs(s_, (s1 + s2) / 2), sp.Integer(0))
    add("claim-nearest/minimum", sp.diff(dist2, s_, 2), sp.Integer(4))
