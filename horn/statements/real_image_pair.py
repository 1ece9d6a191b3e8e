"""Chapter 15, a real image pair: the pose and depths of a rectified pair."""
import sympy as sp


def register(add, g):
    """Register the rectified pair's true pose and its parallax."""
    # A rectified pair: R = I, b = (|b|, 0, 0), one focal length f, one row c_y, the right c_x larger by
    # d_offs; the left pixel (u, v) and the right pixel (u - d, v) see the point z l at z = f |b| / (d + d_offs).
    f_px, u_px, v_px, disp, cx, cy, doffs, length = sp.symbols("f u v d c_x c_y d_offs B", real=True)
    l_px = sp.Matrix([(u_px - cx) / f_px, (v_px - cy) / f_px, 1])
    r_px = sp.Matrix([(u_px - disp - cx - doffs) / f_px, (v_px - cy) / f_px, 1])
    z_px = f_px * length / (disp + doffs)
    rectified = (("f != 0", f_px), ("d + d_offs != 0", disp + doffs))
    add("claim-rectified-truth", z_px * l_px - sp.Matrix([length, 0, 0]) - z_px * sp.eye(3) * r_px, sp.zeros(3, 1), *rectified)
    add("claim-rectified-truth/parallax", l_px.cross(r_px), (disp + doffs) / f_px * sp.Matrix([0, -1, (v_px - cy) / f_px]),
        *rectified)
