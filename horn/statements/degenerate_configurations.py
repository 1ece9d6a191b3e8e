"""Chapter 14, degenerate configurations: planes, critical surfaces, a plane's two poses and the rectangular quadric."""
import sympy as sp

from .. import symbolic as hs


def register(add, g):
    """Register the statements about planes and critical surfaces."""
    b, R, E, G, r, p, u, rp = g.b, g.R, g.E, g.G, g.r, g.p, g.u, g.rp
    # Planes and critical surfaces.
    H = sp.Matrix(3, 3, sp.symbols("h0:9", real=True))
    add("claim-planar", (H * r).T * hs.skew(u) * (H * r), sp.zeros(1, 1))
    nvec = hs.vector("n")
    P_plane = b + rp                                                  # the point, in left coordinates
    d_plane = nvec.dot(P_plane)                                       # the plane n . P = d through it
    add("claim-planar/homography", (R + b * nvec.T * R / (d_plane - nvec.dot(b))) * r, P_plane,
        ("n . R r != 0: the right ray is not parallel to the plane", nvec.dot(rp)))
    M = sp.Matrix(3, 3, sp.symbols("m0:9", real=True))
    dvec = hs.vector("d")
    s_crit = dvec.dot(M * b) / dvec.dot(M * dvec)
    P_crit = s_crit * dvec
    add("claim-critical", (P_crit.T * M * (P_crit - b))[0], sp.Integer(0),
        ("d^T M d != 0: the ray is not tangent to the surface at the centre", dvec.dot(M * dvec)))
    q2 = sp.symbols("k0:4", real=True)
    R2 = hs.rotation_from_quaternion(q2)
    b2 = hs.vector("c")
    right_ray = R.T * (p - b)                                         # p: a point in left coordinates, pose (b, R)
    add("claim-critical/rays", (p.T * hs.skew(b2) * R2 * right_ray)[0], (p.T * (hs.skew(b2) * R2 * R.T) * (p - b))[0],
        ("k != 0: R_2 = M(k)/(k . k)", sum(x**2 for x in q2)))
    # A plane's two poses, the plane pair it makes critical, and the rectangular critical quadric.
    # In right coordinates x, the plane is n . x = 1 and H = R + b n^T = R (I + u n^T), u = R^T b.
    w_pl = u + u.dot(u) / 2 * nvec                                    # H^T H - I = w n^T + n w^T
    W_pl = sp.expand(w_pl.dot(w_pl))
    v_pl = (W_pl * nvec - u.dot(u) * nvec.dot(nvec) / 2 * w_pl).applyfunc(sp.expand)        # W u_2: the second pose's R_2^T b_2, times W
    # cleared of the denominator W = w . w: divided by W^2 (and W), these say u_2 + |u_2|^2 n_2 / 2 = n,
    # so that (I + n_2 u_2^T)(I + u_2 n_2^T) = I + w n^T + n w^T = (I + n u^T)(I + u n^T), and 1 + n_2 . u_2 = 1 + n . u
    add("claim-plane-two-poses/gram", (W_pl * v_pl + v_pl.dot(v_pl) / 2 * w_pl).applyfunc(sp.expand),
        (W_pl**2 * nvec).applyfunc(sp.expand))
    add("claim-plane-two-poses/det", W_pl + w_pl.dot(v_pl), W_pl * (1 + nvec.dot(u)))
    x, m2, c2 = hs.vector("x"), hs.vector("a"), hs.vector("c")        # a point; the second pose's n_2 and b_2
    R_true = G + c2 * m2.T - b * nvec.T                               # R + b n^T = R_2 + b_2 n_2^T, R_2 = G any matrix
    add("claim-plane-critical", ((R_true * x + b).T * hs.skew(c2) * G * x)[0], (1 - nvec.dot(x)) * (b.T * hs.skew(c2) * G * x)[0])
    S_sym = (E + E.T) / 2
    sigma2 = (S_sym.trace() ** 2 - (S_sym * S_sym).trace()) / 2
    add("claim-rectangular", S_sym.trace() ** 3 + 8 * hs.det(S_sym), 4 * S_sym.trace() * sigma2)
