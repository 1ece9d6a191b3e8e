#!/usr/bin/env python3
"""Speed and accuracy of horn.decompose against the SVD method and OpenCV, in one run.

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


if __name__ == "__main__":
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    rows, single, ratios = run(N)
    sys.exit(0 if report(N, rows, single, ratios) else 1)
