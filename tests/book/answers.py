"""For every exercise, a plausible wrong answer and a correct answer written differently.

``tests/book/test_assignments.py`` submits each set as a student's notebook and has nbgrader
autograde it: every wrong answer must lose its test's point, every alternative must earn it.
A wrong answer is the kind of slip a student makes (a sign, a transpose, the wrong row, a missing
factor), not nonsense; an alternative reaches the right answer by another route.
"""

ANSWERS = {
    # 01 notation
    "ex-notation-depth": {
        "wrong": "l = np.array([0.0, 0.0, 4.0])\nr = np.array([-1.0, 0.0, 4.0])\nalpha, beta = 1.0, 1.0",
        "alternative": "p = np.array([0.0, 0.0, 4.0]); b_ = np.array([1.0, 0.0, 0.0])\n"
                       "l, r = p / p[2], (p - b_) / (p - b_)[2]\nalpha, beta = horn.depths(l, r, b_, np.eye(3))",
    },
    "ex-notation-transpose": {
        "wrong": "def swapped(b, R):\n    return -b, R.T",
        "alternative": "def swapped(b, R):\n    Rt = np.transpose(R)\n    return -np.einsum('ij,j->i', Rt, b), Rt",
    },
    "ex-notation-colmap": {
        "wrong": "def paper_pose(R1, t1, R2, t2):\n    R = R1 @ R2.T\n    return t2 - t1, R",
        "alternative": "def paper_pose(R1, t1, R2, t2):\n    R = R2 @ np.linalg.inv(R1)\n    return -R @ t1 + t2, R",
    },
    # 02 pixels to rays
    "ex-pixels-principal": {
        "wrong": "ray_pp = np.array([K_l[0, 2], K_l[1, 2], 1.0])\npixel = np.array([K_l[0, 0], K_l[1, 2]])",
        "alternative": "ray_pp = np.linalg.solve(K_l, [K_l[0, 2], K_l[1, 2], 1.0])\n"
                       "h = K_l @ np.array([1.0, 0.0, 1.0])\npixel = h[:2] / h[2]",
    },
    "ex-pixels-transpose": {
        "wrong": "E = hs.general_essential()[4]\nfx, fy, s, cx, cy = sp.symbols('f_x f_y s c_x c_y', real=True)\n"
                 "Kl = Kr = sp.Matrix([[fx, s, cx], [0, fy, cy], [0, 0, 1]])\nG_swapped = Kr.inv() * E.T * Kl.inv().T",
        "alternative": "E = hs.general_essential()[4]\nfx, fy, s, cx, cy = sp.symbols('f_x f_y s c_x c_y', real=True)\n"
                       "gx, gy, t, dx, dy = sp.symbols('g_x g_y t d_x d_y', real=True)\n"
                       "Kl = sp.Matrix([[fx, s, cx], [0, fy, cy], [0, 0, 1]])\n"
                       "Kr = sp.Matrix([[gx, t, dx], [0, gy, dy], [0, 0, 1]])\nG_swapped = (Kl.inv().T * E * Kr.inv()).T",
    },
    "ex-pixels-noise": {
        "wrong": "sigma_expected = 0.5 / 500 * np.sqrt(2)\nsigma_measured = 0.5 / 500",
        "alternative": "sigma_expected = 1e-3\nrng_ = np.random.default_rng(8)\nn_ = 4000\n"
                       "K5 = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])\n"
                       "p0 = np.array([320.0, 240.0]) + rng_.uniform(-5, 5, (n_, 2))\n"
                       "a = horn.rays_from_pixels(p0, K5)\nb_ = horn.rays_from_pixels(p0 + rng_.normal(0, 0.5, (n_, 2)), K5)\n"
                       "sigma_measured = float(np.std((b_ - a)[:, :2]))",
    },
    # 03 worked example
    "ex-worked-scale": {
        "wrong": "E, b, R = horn.random_essential(np.random.default_rng(0))\n"
                 "scaled = horn.decompose(E)\nscaled_more = horn.decompose(E)",
        "alternative": "E, b, R = horn.random_essential(np.random.default_rng(0))\n"
                       "scaled, scaled_more = (horn.decompose(k * E) for k in (1e150, 1e200))",
    },
    "ex-worked-row": {
        "wrong": "def from_row(E, i):\n    M = horn.baseline_outer(E, check=False)\n    return M[i]\n\n"
                 "b = np.array([1.0, 1e-9, 0.0])\nE = horn.essential(b, np.eye(3))\nlost = 0.0",
        "alternative": "def from_row(E, i):\n    M = 0.5 * np.trace(E @ E.T) * np.eye(3) - E @ E.T\n"
                       "    return M[i] / np.sqrt(M[i, i]) if M[i, i] > 0 else np.full(3, np.nan)\n\n"
                       "b = np.array([1.0, 1e-9, 0.0])\nE = horn.essential(b, np.eye(3))\n"
                       "row2 = from_row(E, 1)\nlost = 1.0 if not np.isfinite(row2).all() else "
                       "min(np.linalg.norm(row2 - s * b) for s in (1, -1)) / np.linalg.norm(b)",
    },
    "ex-worked-four": {
        "wrong": "s = horn.synthetic_scene(np.random.default_rng(3), 12)\nfour = horn.decompose(s.E)\n"
                 "residuals = [np.abs(horn.coplanarity_residual(s.l, s.r, bk, Rk)).max() for bk, Rk in zip(*four)]",
        "alternative": "s = horn.synthetic_scene(np.random.default_rng(3), 12)\nfour = horn.four_solutions(s.E)\n"
                       "residuals = [np.abs(np.einsum('ni,ij,nj->n', s.l, horn.essential(bk, Rk), s.r)).max() "
                       "for bk, Rk in zip(four.b, four.R)]",
    },
    # 04 coplanarity
    "ex-cop-number": {
        "wrong": "E = horn.essential([1, 0, 0], np.eye(3))\nvalue = np.array([0.0, 0.1, 1.0]) @ E @ np.array([0.2, 0.1, 1.0]) + 0.1",
        "alternative": "value = float(np.dot([0.2, 0.1, 1.0], np.cross([1.0, 0, 0], [0.0, 0.1, 1.0])))",
    },
    "ex-cop-parallel": {
        "wrong": "k = sp.Symbol('k', real=True)\nb, q, R = hs.general_pose()\nl = hs.vector('l')\n"
                 "r = k * R * b\ncondition = (l.T * hs.skew(b) * R * r)[0]",
        "alternative": "k = sp.Symbol('k', real=True)\nb, q, R, B, E = hs.general_essential()\nl = hs.vector('l')\n"
                       "r = R.T * (k * b)\ncondition = l.dot(b.cross(R * r))",
    },
    "ex-cop-gap": {
        "wrong": "def gap_length(l, rp, b):\n    return abs(np.dot(l, np.cross(b, rp)))",
        "alternative": "def gap_length(l, rp, b):\n    A = np.column_stack([l, -rp])\n"
                       "    ab = np.linalg.solve(A.T @ A, A.T @ b)\n    return np.linalg.norm(A @ ab - b)",
    },
    # 05 essential matrix
    "ex-ess-sv": {
        "wrong": "E = horn.essential([3, 0, 4], horn.random_rotation(0))\nsingular_values = np.array([5.0, 5.0, 0.0])\n"
                 "trace = 25.0",
        "alternative": "E = horn.essential([3, 0, 4], np.eye(3))\n"
                       "length = np.linalg.norm(horn.baseline_from_essential(E))\n"
                       "singular_values = np.array([length, length, 0.0])\ntrace = float((E * E).sum())",
    },
    "ex-ess-ete": {
        "wrong": "b, q, R, B, E = hs.general_essential()\nEtE = E.T * E\nsimilar = R * (E * E.T) * R.T\nnull_vector = b",
        "alternative": "b, q, R, B, E = hs.general_essential()\nEtE = E.T * E\n"
                       "similar = -R.T * B * B * R\nnull_vector = 2 * (R.T * b)",
    },
    "ex-ess-det-only": {
        "wrong": "def cubic_residual(t):\n    return 1 - t",
        "alternative": "def cubic_residual(t):\n    return 2 / (1 + t**2) - 1",
    },
    # 06 baseline
    "ex-base-rect": {
        "wrong": "E = horn.essential([1, 0, 0], np.eye(3))\nbbT = E @ E.T\nusable_rows = [1, 2]",
        "alternative": "bbT = np.outer([1.0, 0, 0], [1.0, 0, 0])\n"
                       "usable_rows = [i + 1 for i in range(3) if bbT[i, i] != 0]",
    },
    "ex-base-rank": {
        "wrong": "b, q, R, B, E = hs.general_essential()\ndef right_side(E):\n    return E * E.T",
        "alternative": "b, q, R, B, E = hs.general_essential()\n"
                       "def right_side(E):\n    M = E * E.T\n    return M.trace() / 2 * sp.eye(3) - M",
    },
    "ex-base-sign": {
        "wrong": "E, b, R = horn.random_essential(np.random.default_rng(1))\n"
                 "b_other, R_other = -b, R                 # the rotation kept\n"
                 "E_other = horn.essential(b_other, R_other)\nsame = True",
        "alternative": "E, b, R = horn.random_essential(np.random.default_rng(7))\n"
                       "sol = horn.decompose(E)\nk = int(np.argmin([np.abs(bk + b).max() for bk in sol.b]))\n"
                       "b_other, R_other = sol.b[k], sol.R[k]\nE_other = horn.essential(b_other, R_other)\n"
                       "same = bool(np.allclose(horn.baseline_from_essential(E), horn.baseline_from_essential(E_other)))",
    },
    # 07 baseline from columns
    "ex-col-perp": {
        "wrong": "E, b, R = horn.random_essential(np.random.default_rng(0))\nleft = E @ b",
        "alternative": "E, b, R = horn.random_essential(np.random.default_rng(0))\n"
                       "left = np.array([np.dot(b, np.cross(b, R[:, i])) for i in range(3)])",
    },
    "ex-col-identity": {
        "wrong": "a, u, v = hs.vector('a'), hs.vector('u'), hs.vector('v')\nlhs = a.cross(u).cross(a.cross(v))\n"
                 "rhs = a.dot(u.cross(v)) * u",
        "alternative": "a, u, v = hs.vector('a'), hs.vector('u'), hs.vector('v')\nw = a.cross(v)\n"
                       "lhs = a.cross(u).cross(w)\nrhs = sp.Matrix.hstack(u, v, a).det() * a",
    },
    "ex-col-bound": {
        "wrong": "E = horn.essential([1, 1, 1], np.eye(3))\nlengths = np.linalg.norm(E, axis=0)",
        "alternative": "E = horn.essential([1, 1, 1], np.eye(3))\n"
                       "lengths = np.array([np.linalg.norm(np.cross(E[:, (i + 1) % 3], E[:, (i + 2) % 3])) for i in range(3)])",
    },
    # 08 orientation
    "ex-or-cof": {
        "wrong": "E = horn.essential([0, 0, 1], np.eye(3))\nC = np.diag([0.0, 0.0, 1.0])\n"
                 "R_from_24 = C + horn.skew([0, 0, 1]) @ E",
        "alternative": "E = horn.essential([0, 0, 1], np.eye(3))\nC = horn.cofactors(E)\n"
                       "R_from_24 = horn.rotation_from_essential(E, [0, 0, 1])",
    },
    "ex-or-adj": {
        "wrong": "b, q, R, B, E = hs.general_essential()\nadj = hs.reduced(E.cofactor_matrix())",
        "alternative": "b, q, R, B, E = hs.general_essential()\nadj = hs.reduced(hs.cofactors(E).T)",
    },
    "ex-or-scale": {
        "wrong": "def scaled_rotation(E, b, k):\n    return horn.rotation_from_essential(k * E, -k * b)",
        "alternative": "def scaled_rotation(E, b, k):\n    E_big = E * k\n"
                       "    return horn.decompose(E_big).R[np.argmin([np.abs(Rk - horn.rotation_from_essential(E, b)).max()\n"
                       "                                              for Rk in horn.decompose(E).R])]",
    },
    # 09 solutions
    "ex-sol-axis": {
        "wrong": "F = np.diag([1.0, 1.0, -1.0])",
        "alternative": "F = horn.rodrigues([0, 0, 1], np.pi).round(12)",
    },
    "ex-sol-product": {
        "wrong": "b, q, R, B, E = hs.general_essential()\nF = (2 * b * b.T - b.dot(b) * sp.eye(3)) / b.dot(b)\n"
                 "four = [(b, R), (-b, R), (-b, F * R), (b, F * R)]",
        "alternative": "b, q, R, B, E = hs.general_essential()\nF = 2 * b * b.T / b.dot(b) - sp.eye(3)\n"
                       "four = [(s * b, Rk) for s, Rk in ((1, R), (-1, F * R), (-1, R), (1, F * R))]",
    },
    "ex-sol-twisted": {
        "wrong": "s = horn.synthetic_scene(0, 200)\nfour = horn.four_solutions(s.E)\n"
                 "d = horn.depths(s.l[:, None], s.r[:, None], four.b, four.R)\nin_front = (d.alpha > 0).sum(axis=1)",
        "alternative": "s = horn.synthetic_scene(0, 200)\nfour = horn.four_solutions(s.E)\n"
                       "in_front = np.array([sum(bool(horn.is_positive(s.l[i:i + 1], s.r[i:i + 1], bk, Rk)) "
                       "for bk, Rk in zip(four.b, four.R)) for i in range(200)])",
    },
    "ex-sol-transpose": {
        "wrong": "E, b, R = horn.random_essential(np.random.default_rng(5))\n"
                 "by_hand = [(R.T @ b, R.T), (-R.T @ b, R)]",
        "alternative": "E, b, R = horn.random_essential(np.random.default_rng(5))\n"
                       "b_swapped, R_swapped = horn.swap_cameras(b, R)\n"
                       "by_hand = [(b_swapped, R_swapped), (-b_swapped, (horn.flip(b) @ R).T)]",
    },
    # 10 how many solutions
    "ex-pos-count": {
        "wrong": "poses = 8 * 2\nmax_positive = 32",
        "alternative": "poses = sum(4 for _ in range(8))\nmax_positive = poses // 4",
    },
    "ex-pos-forty": {
        "wrong": "forty, twenty = 10 * 2, 10",
        "alternative": "forty = 10 * 2 * 2\ntwenty = forty // 2",
    },
    "ex-pos-prove": {
        "wrong": "b, l, p = hs.vector('b'), hs.vector('l'), hs.vector('p')\nn = l.cross(p)\n"
                 "alpha = lambda b: b.cross(p).dot(n)\nbeta = lambda b: b.cross(l).dot(n)",
        "alternative": "b, l, p = hs.vector('b'), hs.vector('l'), hs.vector('p')\nn = l.cross(p)\nnn = n.dot(n)\n"
                       "def alpha(c):\n    return (c.cross(p).T * n)[0] / nn\n"
                       "def beta(c):\n    return -(l.cross(c).T * n)[0] / nn",
    },
    "ex-pos-noise": {
        "wrong": "s = horn.synthetic_scene(0, 100, depth=(2, 60))\ncounts = horn.count_positive(s.E, s.l, s.r)\n"
                 "strict_raised = False\nb_best, R_best = horn.positive_solution(s.E, s.l, s.r)",
        "alternative": "s = horn.synthetic_scene(0, 100, depth=(2, 60))\nrng = np.random.default_rng(1)\n"
                       "l = s.l.copy()\nl[:, :2] += 1e-2 * rng.standard_normal((100, 2))\n"
                       "counts = horn.count_positive(s.E, l, s.r)\nstrict_raised = counts.max() < len(l)\n"
                       "b_best, R_best = horn.four_solutions(s.E).b[np.argmax(counts)], horn.four_solutions(s.E).R[np.argmax(counts)]",
    },
    # 11 svd method
    "ex-svd-sign": {
        "wrong": "def proper(U):\n    return -U\n\nR_bad = np.eye(3)\ndecomposes_minus_E = True",
        "alternative": "def proper(U):\n    return U @ np.diag([1.0, 1.0, np.linalg.det(U)])\n\n"
                       "flip3 = np.diag([1.0, 1.0, -1.0])\nU_bad = horn.random_rotation(3) @ flip3\n"
                       "V_bad = horn.random_rotation(4) @ flip3\nE_bad = U_bad @ np.diag([2.0, 2.0, 0.0]) @ V_bad.T\n"
                       "R_bad = U_bad @ np.array([[0.0, 1, 0], [-1, 0, 0], [0, 0, 1]]) @ V_bad.T\n"
                       "decomposes_minus_E = bool(np.allclose(horn.skew(2 * U_bad[:, 2]) @ R_bad, -E_bad))",
    },
    "ex-svd-prove": {
        "wrong": "a = hs.vector('a')\nU = hs.rotation_from_quaternion(sp.symbols('p0:4', real=True))\nQ = -U\n"
                 "lhs = hs.skew(Q * a)\nrhs = Q * hs.skew(a) * Q.T",
        "alternative": "a = hs.vector('a')\nQ = -hs.rotation_from_quaternion(sp.symbols('p0:4', real=True))\n"
                       "lhs = hs.skew(Q * a)\nrhs = hs.det(Q) * Q * hs.skew(a) * Q.T",
    },
    "ex-svd-library": {
        "wrong": "import cv2\ns = horn.synthetic_scene(2, 30)\nb_sw, R_sw = s.b, s.R\n"
                 "_, R_cv, t_cv, _ = cv2.recoverPose(s.E, s.r[:, :2].copy(), s.l[:, :2].copy())",
        "alternative": "import cv2\ns = horn.synthetic_scene(2, 30)\nb_sw, R_sw = -s.R.T @ s.b, s.R.T\n"
                       "_, R_cv, t_cv, _ = cv2.recoverPose(horn.essential(b_sw, R_sw), s.l[:, :2].copy(), s.r[:, :2].copy())",
    },
    # 12 noisy essential
    "ex-noisy-scale": {
        "wrong": "s = horn.synthetic_scene(0, 20)\nb_len = float(np.linalg.norm(horn.eight_point(s.l, s.r)))",
        "alternative": "s = horn.synthetic_scene(0, 20)\nE8 = horn.eight_point(s.l, s.r)\n"
                       "b_len = float(np.sqrt(0.5 * np.trace(E8 @ E8.T)))",
    },
    "ex-noisy-prove": {
        "wrong": "s1, s2, s3 = sp.symbols('s1 s2 s3', real=True)\ns = (s1 + s2) / 2\n"
                 "distance2 = (s1 - s)**2 + (s2 - s)**2",
        "alternative": "s1, s2, s3 = sp.symbols('s1 s2 s3', real=True)\ns = sp.Rational(1, 2) * (s1 + s2)\n"
                       "distance2 = (sp.diag(s1, s2, s3) - sp.diag(s, s, 0)).norm()**2",
    },
    "ex-noisy-positive": {
        "wrong": "scenes, short, right = 40, 0, 0",
        "alternative": "rng = np.random.default_rng(1)\nscenes, short, right = 40, 0, 0\n"
                       "for k in range(scenes):\n    sc = horn.synthetic_scene(k, 100)\n"
                       "    l = sc.l + 0.03 * np.c_[rng.standard_normal((100, 2)), np.zeros(100)]\n"
                       "    E = horn.nearest_essential(horn.eight_point(l, sc.r))\n"
                       "    counts = horn.count_positive(E, l, sc.r)\n    four = horn.four_solutions(E)\n"
                       "    err = [np.abs(Rk - sc.R).max() + np.abs(bk / np.linalg.norm(bk) - sc.b / np.linalg.norm(sc.b)).max()"
                       " for bk, Rk in zip(four.b, four.R)]\n"
                       "    short += counts.max() < 100\n    right += np.argmax(counts) == np.argmin(err)",
    },
    # 13 least squares
    "ex-ls-sign": {
        "wrong": "s_ = horn.synthetic_scene(np.random.default_rng(20), 50)\np_l, p_r = noisy_pixels(s_, 1.0)\n"
                 "l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K)\nfit = horn.relative_orientation(l, r)\n"
                 "b_fit = fit.b\nt_ = horn.coplanarity_terms(l, r, fit.b, fit.R)[0]\n"
                 "cost_plus = cost_minus = float(np.sum(t_**2))\nb_other = fit.b",
        "alternative": "s_ = horn.synthetic_scene(np.random.default_rng(30), 50)\np_l, p_r = noisy_pixels(s_, 1.0)\n"
                       "l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K)\n"
                       "l, r = l / np.linalg.norm(l, axis=1)[:, None], r / np.linalg.norm(r, axis=1)[:, None]\n"
                       "fit = horn.relative_orientation(l, r)\nb_fit = fit.b\n"
                       "cost_plus = float(np.sum(fit.residuals**2))\n"
                       "cost_minus = float(np.sum(horn.relative_orientation(l, r, b0=-fit.b, R0=fit.R).residuals**2))\n"
                       "b_other = -horn.relative_orientation(l, r, b0=fit.b, R0=fit.R).b",
    },
    "ex-ls-residual": {
        "wrong": "rms_predicted = np.sqrt(2) / f         # the noise of both images added\n"
                 "s_ = horn.synthetic_scene(np.random.default_rng(4), 100)\np_l, p_r = noisy_pixels(s_, 1.0)\n"
                 "fit = horn.relative_orientation(horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K))\n"
                 "rms_measured = float(np.sqrt(np.mean(fit.residuals**2)))",
        "alternative": "rms_predicted = 1e-3\ns_ = horn.synthetic_scene(np.random.default_rng(4), 100)\n"
                       "p_l, p_r = noisy_pixels(s_, 1.0)\n"
                       "fit = horn.relative_orientation(horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K))\n"
                       "rms_measured = float(np.linalg.norm(fit.residuals) / np.sqrt(fit.residuals.size))",
    },
    "ex-ls-tangent": {
        "wrong": "b_unit = hs.vector('b')                 # not a unit vector\nd1, d2 = sp.symbols('delta_1 delta_2', real=True)\n"
                 "u_ = hs.vector('u')\nstep = d1 * u_\nexcess = (b_unit + step).dot(b_unit + step) - 1 - step.dot(step)",
        "alternative": "q_ = sp.symbols('q0:4', real=True)\nR_ = hs.rotation_from_quaternion(q_)\n"
                       "d1, d2 = sp.symbols('delta_1 delta_2', real=True)\nstep = R_ * sp.Matrix([0, d1, d2])\n"
                       "b_unit = R_[:, 0]\nexcess = (b_unit + step).dot(b_unit + step) - 1 - (d1**2 + d2**2)",
    },
    # 14 degenerate configurations
    "ex-degen-rotation": {
        "wrong": "E_rot = horn.essential([1e-3, 0, 0], horn.rodrigues([0, 0, 1], 0.5))\nwhy = 'zero matrix'",
        "alternative": "E_rot = np.zeros((3, 3))\ntry:\n    horn.decompose(E_rot)\n    why = ''\n"
                       "except ValueError as e:\n    why = str(e).split(':')[0]",
    },
    "ex-degen-two-planes": {
        "wrong": "def rank_two_planes(scene, z1, z2):\n    P = scene.l * z1\n"
                 "    return int(horn.eight_point_rank(P, (P - scene.b) @ scene.R)[0])",
        "alternative": "def rank_two_planes(scene, z1, z2):\n    n = len(scene.l)\n"
                       "    depth = np.where(np.arange(n) < n // 2, z1, z2)\n    P = scene.l * depth[:, None]\n"
                       "    r = (P - scene.b) @ scene.R\n    return int(horn.eight_point_rank(P, r / r[:, 2:])[0])",
    },
    "ex-degen-centres": {
        "wrong": "M = sp.Matrix(3, 3, sp.symbols('m0:9', real=True))\nb = hs.vector('b')\n"
                 "form = lambda P: (P.T * M * (P + b))[0]\nat_left, at_right = form(sp.zeros(3, 1)), form(b)",
        "alternative": "M = sp.Matrix(3, 3, sp.symbols('m0:9', real=True))\nt = hs.vector('t')      # the baseline, named t\n"
                       "def form(P):\n    return sp.expand((P.T * M * (P - t))[0])\n\n"
                       "at_left, at_right = form(sp.zeros(3, 1)), form(t)",
    },
    "ex-degen-second-pose": {
        "wrong": "R_second = horn.rodrigues([0, 1, 0], 0.25)\nn_plane = np.array([0.0, 0.1, 0.25])\n"
                 "n_second = n_plane / np.linalg.norm(n_plane)",
        "alternative": "R_ = horn.rodrigues([0, 1, 0], 0.25)\nb_, n_ = np.array([0.5, 0.0, 0.1]), np.array([0.0, 0.1, 0.25])\n"
                       "u_ = R_.T @ b_\nw_ = u_ + (u_ @ u_) / 2 * n_\nu2 = n_ - (u_ @ u_) * (n_ @ n_) / (w_ @ w_) / 2 * w_\n"
                       "R_second = np.linalg.solve((np.eye(3) + np.outer(u2, w_)).T, (R_ + np.outer(b_, n_)).T).T\n"
                       "n_second = -w_ / np.linalg.norm(w_)",
    },
    "ex-degen-detect-rotation": {
        "wrong": "def no_baseline(l, r, noise):\n    return bool(np.median(horn.parallax(l, r, np.eye(3))) <= 3 * noise)",
        "alternative": "from scipy.spatial.transform import Rotation\n\ndef no_baseline(l, r, noise):\n"
                       "    R_, _ = Rotation.align_vectors(l, r)\n"
                       "    return float(np.median(horn.parallax(l, r, R_.as_matrix()))) <= 3 * noise",
    },
    # 15 a real image pair
    "ex-real-orb": {
        "wrong": "p_l_orb, p_r_orb, _ = matches(cv2.ORB_create(3000), cv2.NORM_HAMMING)\n"
                 "with_truth, confirmed_orb = confirmed_by_truth(p_l_orb, p_r_orb)\n"
                 "orb_confirmed = float(confirmed_orb.sum() / with_truth.sum())\n"
                 "orb_errors = errors(*poselib_pose(p_r_orb, p_l_orb)[:2])      # the cameras swapped",
        "alternative": "detector = cv2.ORB_create(nfeatures=3000)\n"
                       "(kl_, dl_), (kr_, dr_) = (detector.detectAndCompute(g, None) for g in (grey_l, grey_r))\n"
                       "pairs_ = [pair[0] for pair in cv2.BFMatcher(cv2.NORM_HAMMING).knnMatch(dl_, dr_, k=2)\n"
                       "          if len(pair) == 2 and pair[0].distance < 0.8 * pair[1].distance]\n"
                       "p_l_orb = np.float64([kl_[m.queryIdx].pt for m in pairs_])\np_r_orb = np.float64([kr_[m.trainIdx].pt for m in pairs_])\n"
                       "rows_, cols_ = np.floor(p_l_orb[:, 1] + 0.5).astype(int), np.floor(p_l_orb[:, 0] + 0.5).astype(int)\n"
                       "d_ = disparity[rows_, cols_]\nknown_ = np.isfinite(d_)\n"
                       "close_ = np.hypot(p_r_orb[:, 0] - (p_l_orb[:, 0] - np.where(known_, d_, 0)), p_r_orb[:, 1] - p_l_orb[:, 1]) <= 2\n"
                       "orb_confirmed = (known_ & close_).sum() / known_.sum()\n"
                       "pose_, _ = poselib.estimate_relative_pose(p_r_orb, p_l_orb, camera_r, camera_l, {'max_epipolar_error': 1.0})\n"
                       "orb_errors = [np.degrees(horn.rotation_error(pose_.R, np.eye(3))), np.degrees(horn.baseline_error(pose_.t, [1, 0, 0]))]",
    },
    "ex-real-threshold": {
        "wrong": "p_l, p_r, _ = matches(cv2.SIFT_create())\ngen = np.random.default_rng(0)\n"
                 "orders = [gen.permutation(len(p_l)) for _ in range(20)]\n"
                 "kept_counts, threshold_errors, poselib_errors = [], [], []\n"
                 "for threshold in (0.5, 1.0, 2.0, 4.0, 8.0, 16.0):\n"
                 "    runs = [opencv_pose(p_l[o], p_r[o], cv2.RANSAC, threshold) for o in orders]\n"
                 "    kept_counts.append(float(np.median([kept.sum() for _, _, kept, _ in runs])))\n"
                 "    threshold_errors.append(float(np.median([horn.rotation_error(R, R_true) for b, R, _, _ in runs])))  # radians\n"
                 "    poselib_errors.append(float(horn.rotation_error(poselib_pose(p_l, p_r, threshold)[1], R_true)))",
        "alternative": "import statistics\nfrom scipy.spatial.transform import Rotation\n\n"
                       "sift_l, sift_r, _ = matches(cv2.SIFT_create(), cv2.NORM_L2, 0.8)\n"
                       "rng_ = np.random.default_rng(7)\nshuffles = [rng_.permutation(len(sift_l)) for _ in range(20)]\n"
                       "angle = lambda R: np.degrees(Rotation.from_matrix(R).magnitude())\n"
                       "kept_counts, threshold_errors, poselib_errors = [], [], []\n"
                       "for t in [0.5, 1, 2, 4, 8, 16]:\n"
                       "    runs_ = [opencv_pose(sift_l[o], sift_r[o], cv2.RANSAC, t) for o in shuffles]\n"
                       "    kept_counts.append(statistics.median(int(run[2].sum()) for run in runs_))\n"
                       "    threshold_errors.append(statistics.median(angle(run[1]) for run in runs_))\n"
                       "    poselib_errors.append(angle(poselib_pose(sift_l, sift_r, t)[1]))",
    },
    "ex-real-no-truth": {
        "wrong": "no_truth = np.isnan(disparity)          # the docstring says NaN\n"
                 "no_truth_share = float(no_truth.mean())\nrows_with_gaps = int(no_truth.any(axis=1).sum())\n"
                 "seen_by_left_only = int((~no_truth & (np.arange(width) - np.nan_to_num(disparity) < -0.5)).sum())",
        "alternative": "missing_ = np.isinf(disparity) | np.isnan(disparity)\n"
                       "no_truth_share = missing_.sum() / missing_.size\n"
                       "rows_with_gaps = len(np.unique(np.nonzero(missing_)[0]))\n"
                       "v_, u_ = np.mgrid[0:height, 0:width]\n"
                       "t_ = horn.rectified_truth(np.stack([u_.ravel(), v_.ravel()], axis=-1).astype(float), disparity, f, "
                       "baseline_mm, doffs, invalid='nan')\n"
                       "seen_by_left_only = int(np.sum(t_.valid & (t_.p_r[:, 0] < -0.5)))",
    },
}

#: Answers that instructors saw students submit, each with the grade a fair check gives it:
#: ``{label: [(earns the point, answer), ...]}``.  The k-th answer of every exercise goes into one
#: more student's notebook ("more-k"), the other exercises left as released.
MORE = {
    # Python's index of the row, where the statement asks for the row numbers of the text
    "ex-base-rect": [(False, "E = horn.essential([1, 0, 0], np.eye(3))\n"
                             "bbT = 0.5 * np.trace(E @ E.T) * np.eye(3) - E @ E.T\nusable_rows = [0]"),
                     # a numeric b of one's own, which once broke the next exercise's use of the set-up's b
                     (True, "b = np.array([1.0, 0.0, 0.0])\nE = horn.essential(b, np.eye(3))\n"
                            "bbT = 0.5 * np.trace(E @ E.T) * np.eye(3) - E @ E.T\nusable_rows = [1]")],
    # the answer typed in instead of the right side of eq 12; and the set-up's b and R used as given
    "ex-base-rank": [(False, "b, q, R, B, E = hs.general_essential()\ndef right_side(E):\n    return b * b.T"),
                     (True, "E = hs.skew(b) * R\n\ndef right_side(A):\n"
                            "    return sp.Rational(1, 2) * (A * A.T).trace() * sp.eye(3) - A * A.T")],
    # the same matrix copied, and the flag set by hand
    "ex-base-sign": [(False, "E, b, R = horn.random_essential(np.random.default_rng(1))\nE_other = E.copy()\nsame = True")],
    # the coplanarity condition of a baseline of one's own, named t
    "ex-cop-parallel": [(True, "k = sp.Symbol('k', real=True)\nt = hs.vector('t')\nl = hs.vector('l')\n"
                               "r = k * R.T * t\ncondition = (l.T * hs.skew(t) * R * r)[0]")],
    # the adjugate as sympy gives it, unreduced (it must be graded well within nbgrader's time limit)
    "ex-or-adj": [(True, "b, q, R, B, E = hs.general_essential()\nadj = E.adjugate()")],
    # a general rotation from three Euler angles, written with sp.cos and sp.sin
    "ex-svd-prove": [(True, "th, ph, ps = sp.symbols('theta phi psi', real=True)\n"
                            "Rz = lambda x: sp.Matrix([[sp.cos(x), -sp.sin(x), 0], [sp.sin(x), sp.cos(x), 0], [0, 0, 1]])\n"
                            "Ry = lambda x: sp.Matrix([[sp.cos(x), 0, sp.sin(x)], [0, 1, 0], [-sp.sin(x), 0, sp.cos(x)]])\n"
                            "Q = -(Rz(th) * Ry(ph) * Rz(ps))\na = hs.vector('a')\n"
                            "lhs = hs.skew(Q * a)\nrhs = -Q * hs.skew(a) * Q.T")],
    # a prediction that allows for the five degrees of freedom of the fit; values typed in
    "ex-ls-residual": [(True, "n = 100\nrms_predicted = np.sqrt((n - 5) / n) / f\n"
                              "s_ = horn.synthetic_scene(np.random.default_rng(21), n)\np_l, p_r = noisy_pixels(s_, 1.0)\n"
                              "fit = horn.relative_orientation(horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K))\n"
                              "rms_measured = float(np.sqrt(np.mean(fit.residuals**2)))"),
                       (False, "rms_predicted = 1e-3\nrms_measured = 0.9e-3")],
    # the baseline as a default argument; and the form's expression typed in with the set-up's name
    "ex-degen-centres": [(True, "M = sp.Matrix(3, 3, sp.symbols('m0:9', real=True))\n"
                                "def form(P, base=hs.vector('b')):\n    return (P.T * M * (P - base))[0]\n\n"
                                "at_left, at_right = form(sp.zeros(3, 1)), form(hs.vector('b'))\nprint(at_left, at_right)")],
    # the unit-z rays that rays_from_pixels returns, as the chapter's all_methods fits them
    "ex-ls-sign": [(True, "p_l, p_r = noisy_pixels(horn.synthetic_scene(np.random.default_rng(20), 50), 1.0)\n"
                          "l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K)\nfit = horn.relative_orientation(l, r)\n"
                          "b_fit = fit.b\nw = horn.horn_weights(l, r, fit.b, fit.R)\n"
                          "cost_plus = np.sum(w * horn.coplanarity_terms(l, r, fit.b, fit.R)[0] ** 2)\n"
                          "cost_minus = np.sum(w * horn.coplanarity_terms(l, r, -fit.b, fit.R)[0] ** 2)\n"
                          "b_other = horn.relative_orientation(l, r, b0=-fit.b, R0=fit.R).b")],
    # the library's function itself, a call of it, and a value where a function is asked for
    "ex-notation-transpose": [(False, "swapped = horn.swap_cameras"),
                              (False, "def swapped(b, R):\n    return horn.swap_cameras(b, R)"),
                              (False, "_, b0, R0 = horn.random_essential(np.random.default_rng(0))\nswapped = horn.swap_cameras(b0, R0)")],
    # (R, b) where the statement asks for (b, R)
    "ex-notation-colmap": [(False, "def paper_pose(R1, t1, R2, t2):\n    R = R2 @ R1.T\n    return R, t2 - R @ t1")],
    # the rank typed in; and the rotation typed in
    "ex-degen-two-planes": [(False, "def rank_two_planes(scene, z1, z2):\n    return 8")],
    "ex-or-scale": [(False, "def scaled_rotation(E, b, k):\n    return np.eye(3)")],
    # the value typed in
    "ex-ls-tangent": [(False, "b_unit, u1, u2 = (hs.general_pose()[2][:, k] for k in range(3))\n"
                              "d1, d2 = sp.symbols('delta_1 delta_2', real=True)\nstep = d1 * u1 + d2 * u2\n"
                              "excess = sp.Integer(0)")],
}
