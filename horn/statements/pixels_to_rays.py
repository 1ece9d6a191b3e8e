"""Chapter 02, from pixels to rays: camera matrices and the fundamental matrix."""
import sympy as sp


def _ray_of(K, p):                           # back-substitution, as horn.rays_from_pixels computes it
    y = (p[1] - K[1, 2]) / K[1, 1]
    return sp.Matrix([(p[0] - K[0, 2] - K[0, 1] * y) / K[0, 0], y, 1])


def register(add, g):
    """Register the fundamental matrix of two cameras and its inverse."""
    fx, fy, sk, cx, cy = g.fx, g.fy, g.sk, g.cx, g.cy
    gx, gy, sk2, dx, dy = sp.symbols("g_x g_y t d_x d_y", real=True)
    K_l = sp.Matrix([[fx, sk, cx], [0, fy, cy], [0, 0, 1]])
    K_r = sp.Matrix([[gx, sk2, dx], [0, gy, dy], [0, 0, 1]])
    pl, pr = sp.Matrix([*sp.symbols("u_l v_l", real=True), 1]), sp.Matrix([*sp.symbols("u_r v_r", real=True), 1])
    cameras = (("f_x f_y g_x g_y != 0: both focal lengths of both cameras", fx * fy * gx * gy),)
    F_pix = K_l.inv().T * g.E * K_r.inv()
    add("claim-fundamental", (pl.T * F_pix * pr)[0], (_ray_of(K_l, pl).T * g.E * _ray_of(K_r, pr))[0], *cameras)
    add("claim-fundamental/inverse", K_l.T * F_pix * K_r, g.E, *cameras)
