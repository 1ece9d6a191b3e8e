#!/usr/bin/env python3
"""Speed and accuracy of horn.decompose against the SVD method and OpenCV, and the speed of the pose fits against
PoseLib, in one run.

Usage: python benchmarks/bench.py [N]        (default N = 1,000,000; make bench)

On one random stack of N exact essential matrices it times
  * horn.decompose (with its essential-matrix check),
  * the Hartley-Zisserman SVD method batched in numpy (horn.svd_decompose),
  * a Python loop over cv2.decomposeEssentialMat,
and prints matrices per second, the ratios, and the largest rotation and baseline errors
against the ground truth; then the latency of one matrix for each.  Each timing is the best
of a few repetitions.  Two more ratios, each from timings taken in turn in this one run:
the cost of the essential-matrix check (decompose on a stack of 65,536 with the check over
without it) and the latency of one matrix against OpenCV's.  Targets: horn at least 5x the
batched SVD method and at least 25x the OpenCV loop per matrix, with errors no larger than the
SVD method's; the check at most 1.15x; one matrix at most 2x OpenCV's time.

Then the pose fits, on 1,000 synthetic problems of 50 pixel pairs with 1 px of noise, each started from
the eight-point pipeline (horn.relative_pose): the time per problem of horn.relative_orientation and of
horn.bundle_adjust over that of PoseLib's refine_relative_pose (its Sampson refinement) from the same
start, with PoseLib's default loss (Cauchy's) and with the least-squares loss, for one problem at a
time and for the 1,000 in one batched call (PoseLib in a loop: it has no batched call), each ratio
from timings taken in turn.  Targets for
relative_orientation, against PoseLib's default: batched at most 2x its time per problem, one problem
at most 10x.
"""
import sys
import time

import numpy as np

import horn


def best_of(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return min(times), out


def ratio_in_turn(f, g, repeat=25):
    """Best time of ``f`` over best time of ``g``, the two run in turn so that both see the same machine."""
    tf, tg = [], []
    for _ in range(repeat):
        tf.append(best_of(f, 1)[0])
        tg.append(best_of(g, 1)[0])
    return min(tf) / min(tg)


def errors(b_est, R_est, b, R):
    """Largest rotation angle error and baseline direction error (radians) over the stack, for the nearer
    of the two solutions and either sign of the baseline (horn.rotation_error, horn.baseline_error)."""
    rot = np.minimum(horn.rotation_error(R_est[:, 0], R), horn.rotation_error(R_est[:, 1], R))
    ang = np.minimum(horn.baseline_error(b_est, b), horn.baseline_error(-b_est, b))
    return rot.max(), ang.max()


def opencv_loop(E):
    import cv2
    N = len(E)
    R = np.empty((N, 2, 3, 3))
    t = np.empty((N, 3))
    for k in range(N):
        R1, R2, tk = cv2.decomposeEssentialMat(E[k])
        R[k, 0], R[k, 1], t[k] = R1, R2, tk[:, 0]
    return t, R


def run(N, repeat=3, seed=1990):
    E, b, R = horn.random_essential(np.random.default_rng(seed), size=N)
    rows = {}
    t, sol = best_of(lambda: horn.decompose(E), repeat)
    rows["horn.decompose"] = (t, *errors(sol.b[:, 0], sol.R, b, R))
    t, sol = best_of(lambda: horn.svd_decompose(E), 1)
    rows["SVD method (numpy, batched)"] = (t, *errors(sol.b[:, 0], sol.R, b, R))
    try:
        t, (tc, Rc) = best_of(lambda: opencv_loop(E), 1)
        rows["cv2.decomposeEssentialMat loop"] = (t, *errors(tc, Rc, b, R))
    except ImportError:
        pass
    latency = {"horn.decompose": lambda: horn.decompose(E[0]), "SVD method (numpy, batched)": lambda: horn.svd_decompose(E[0])}
    if "cv2.decomposeEssentialMat loop" in rows:
        import cv2
        latency["cv2.decomposeEssentialMat loop"] = lambda: cv2.decomposeEssentialMat(E[0])
    single = {}
    for name, f in latency.items():
        reps = 2000
        t, _ = best_of(lambda: [f() for _ in range(reps)], 3)
        single[name] = t / reps
    stack = E[:65536]
    ratios = {"check": ratio_in_turn(lambda: horn.decompose(stack), lambda: horn.decompose(stack, check=False))}
    if "cv2.decomposeEssentialMat loop" in latency:
        one, cv = latency["horn.decompose"], latency["cv2.decomposeEssentialMat loop"]
        ratios["one matrix"] = ratio_in_turn(lambda: [one() for _ in range(500)], lambda: [cv() for _ in range(500)])
    return rows, single, ratios


def report(N, rows, single, ratios):
    base = rows["horn.decompose"][0]
    print(f"{N:,} exact essential matrices, one random stack")
    print(f"{'method':34s} {'matrices/s':>12s} {'horn is x faster':>17s} {'max R angle':>17s} {'max b angle':>12s} {'one matrix':>11s}")
    for name, (t, rot, ang) in rows.items():
        print(f"{name:34s} {N / t:12.3g} {t / base:17.1f} {rot:17.1e} {ang:12.1e} {single[name] * 1e6:9.1f} us")
    svd = rows["SVD method (numpy, batched)"]
    checks = [("horn at least 5x the batched SVD method", svd[0] / base >= 5),
              ("horn errors no larger than the SVD method's", rows["horn.decompose"][1] <= max(svd[1], 1e-15)
               and rows["horn.decompose"][2] <= max(svd[2], 1e-15))]
    if "cv2.decomposeEssentialMat loop" in rows:
        checks.append(("horn at least 25x the OpenCV loop per matrix", rows["cv2.decomposeEssentialMat loop"][0] / base >= 25))
    print(f"the essential-matrix check costs {ratios['check']:.3f}x decompose without it (65,536 matrices)")
    checks.append(("the check at most 1.15x", ratios["check"] <= 1.15))
    if "one matrix" in ratios:
        print(f"one matrix: horn.decompose takes {ratios['one matrix']:.2f}x the time of cv2.decomposeEssentialMat")
        checks.append(("one matrix at most 2x OpenCV's time", ratios["one matrix"] <= 2.0))
    for what, ok in checks:
        print(f"{'met' if ok else 'MISSED'}: {what}")
    return all(ok for _, ok in checks)


def pose_fits(m=1000, n=50, seed=2000):
    """Time per problem of relative_orientation and bundle_adjust over PoseLib's refine_relative_pose, with
    its default loss and with the least-squares loss, one problem at a time and m problems in one call, all
    from the eight-point start; the ratios, keyed (horn function, PoseLib loss, "one" or "batched")."""
    import poselib
    rng = np.random.default_rng(seed)
    f = 1000.0
    K = np.array([[f, 0.0, 320.0], [0.0, f, 240.0], [0.0, 0.0, 1.0]])
    camera = {"model": "PINHOLE", "width": 640, "height": 480, "params": [f, f, 320.0, 240.0]}
    scenes = [horn.synthetic_scene(rng, n) for _ in range(m)]
    p_l = np.stack([horn.pixels_from_rays(s.l, K) + rng.normal(0.0, 1.0, (n, 2)) for s in scenes])
    p_r = np.stack([horn.pixels_from_rays(s.r, K) + rng.normal(0.0, 1.0, (n, 2)) for s in scenes])
    l, r = horn.rays_from_pixels(p_l, K), horn.rays_from_pixels(p_r, K)
    b0, R0 = horn.relative_pose(l, r)

    def poselib_refine(k, options):
        # PoseLib's camera 1 is the paper's right camera: points2D_1 = p_r, and its (R, t) is (R, b)
        start = poselib.CameraPose()
        start.R, start.t = R0[k], b0[k]
        return poselib.refine_relative_pose(p_r[k], p_l[k], start, camera, camera, options)

    one = {"relative_orientation": lambda k: horn.relative_orientation(l[k], r[k], b0[k], R0[k]),
           "bundle_adjust": lambda k: horn.bundle_adjust(p_l[k], p_r[k], K, b0=b0[k], R0=R0[k])}
    batched = {"relative_orientation": lambda: horn.relative_orientation(l, r, b0, R0),
               "bundle_adjust": lambda: horn.bundle_adjust(p_l, p_r, K, b0=b0, R0=R0)}
    losses = {"default (Cauchy)": {}, "least squares": {"loss_type": "TRIVIAL"}}
    few = range(20)
    ratios = {}
    for name in one:
        for loss, options in losses.items():
            ratios[name, loss, "one"] = ratio_in_turn(lambda: [one[name](k) for k in few],
                                                      lambda: [poselib_refine(k, options) for k in few], 5)
            ratios[name, loss, "batched"] = ratio_in_turn(batched[name], lambda: [poselib_refine(k, options) for k in range(m)], 3)
    return m, n, ratios


def report_pose_fits(m, n, ratios):
    print(f"pose fits, {m:,} problems of {n} pixel pairs at 1 px, from the eight-point start; time per problem "
          "over that of PoseLib's refine_relative_pose:")
    print(f"  {'':22s} {'PoseLib loss':18s} {'one problem':>12s} {f'{m:,} in one call':>18s}")
    for name in ("relative_orientation", "bundle_adjust"):
        for loss in ("default (Cauchy)", "least squares"):
            print(f"  {name:22s} {loss:18s} {ratios[name, loss, 'one']:11.1f}x {ratios[name, loss, 'batched']:17.1f}x")
    print("  (PoseLib has no batched call: its time for the 1,000 is a loop over them)")
    target = "default (Cauchy)"
    checks = [(f"relative_orientation batched at most 2x PoseLib's time per problem ({target} loss)",
               ratios["relative_orientation", target, "batched"] <= 2),
              (f"relative_orientation one problem at most 10x PoseLib's ({target} loss)",
               ratios["relative_orientation", target, "one"] <= 10)]
    for what, ok in checks:
        print(f"{'met' if ok else 'MISSED'}: {what}")
    return all(ok for _, ok in checks)


if __name__ == "__main__":
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rows, single, ratios = run(N)
    ok = report(N, rows, single, ratios)
    ok = report_pose_fits(*pose_fits()) and ok
    sys.exit(0 if ok else 1)
