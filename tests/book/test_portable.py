"""The portability passes of ``make portable`` (tools/portable.py), the wrapping they rely on, and
the comparison of two recorded runs that checks the outputs are the same from one execution to the next."""
import json
import os
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import portable  # noqa: E402

PROBE = r"""
import runpy, json, numpy as np
runpy.run_path(%r)
import numpy.lib._polynomial_impl as poly
A = np.array([[0.0, -3, 2], [3, 0, -1], [-2, 1, 0]])          # skew([1, 2, 3]): det exactly 0
B = np.arange(9.0).reshape(3, 3)
out = {
    "det": float(np.linalg.det(A)),
    "det_exact": float(np.linalg.det.__wrapped__(A)),
    "matmul": float(np.abs(np.matmul(A, B) - A @ B).max()),
    "einsum": float(np.abs(np.einsum("ij,jk->ik", A, B) - A @ B).max()),
    "svd_last": float(np.linalg.svd(A, compute_uv=False)[-1]),
    "polyfit_wrapped": poly.lstsq is np.linalg.lstsq and hasattr(poly.lstsq, "__wrapped__"),
    "int_dot": repr(np.dot(np.arange(3), np.arange(3))),
}
try:
    np.linalg.inv(np.zeros((3, 3)))
    out["inv_raises"] = False
except np.linalg.LinAlgError:
    out["inv_raises"] = True
print(json.dumps(out))
"""


def probe():
    code = PROBE % str(ROOT / "tools" / "perturb_blas.py")
    return json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)


def test_perturbation_moves_blas_results_and_exact_zeros_by_a_few_ulps():
    got = probe()
    eps = 2.0**-52
    assert got["det_exact"] == 0 and got["det"] != 0 and abs(got["det"]) <= 3 * eps * 3**3
    assert 0 < got["matmul"] <= 3 * eps * 3 * 8 and 0 < got["einsum"] <= 3 * eps * 3 * 8
    assert got["svd_last"] != 0                     # a zero singular value moves too
    assert got["polyfit_wrapped"]                   # numpy's own modules see the wrapped lstsq
    assert got["inv_raises"]                        # errors are not hidden
    assert got["int_dot"] == "np.int64(5)"          # integers are exact and stay so


MEMBERS = r"""
import runpy, json, numpy as np
runpy.run_path(%r)
A = np.stack([np.eye(3) * 1e-6, np.eye(3) * 1e6])               # a small member beside a large one
x = np.ones((2, 3, 1))
out = {"matmul": np.abs(np.matmul(A, x) - np.matmul.__wrapped__(A, x))[:, :, 0].max(axis=-1).tolist(),
       "solve": np.abs(np.linalg.solve(A, x) - np.linalg.solve.__wrapped__(A, x))[:, :, 0].max(axis=-1).tolist()}
print(json.dumps(out))
"""


def test_each_member_of_a_stack_moves_by_ulps_of_its_own_size():
    """A batched product or solve rounds each member on its own: the small member of a stack moves by
    ulps of its own entries, not of the large member's (1e12 times larger)."""
    code = MEMBERS % str(ROOT / "tools" / "perturb_blas.py")
    got = json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    eps = 2.0**-52
    for name, (small, large) in got.items():
        size = {"matmul": (1e-6, 1e6), "solve": (1e6, 1e-6)}[name]
        # 1-3 ulps of the member's size, and the rounding of the moved result: at most 4
        assert 0 < small <= 4 * eps * size[0] and 0 < large <= 4 * eps * size[1], (name, small, large)


def test_reduced_simd_switches_off_only_dispatch_targets_of_this_cpu():
    from numpy._core import _multiarray_umath as m
    targets = portable.dispatch_targets()
    assert set(targets) <= set(m.__cpu_dispatch__)
    assert not set(targets) & set(m.__cpu_baseline__)
    assert all(m.__cpu_features__[f] for f in targets)


def test_opencv_baseline_switches_off_only_what_this_cpu_dispatches_to_and_opencv_knows():
    import cv2
    targets = portable.opencv_targets()
    words = cv2.getCPUFeaturesLine().split()
    baseline = [w for w in words if not w.startswith("*")]
    assert not set(targets) & set(baseline)
    assert not [t for t in targets if t.endswith("?")]     # built for, but not on this CPU
    run = subprocess.run([sys.executable, "-c", "import cv2"], capture_output=True, text=True,
                         env=dict(os.environ, OPENCV_CPU_DISABLE=",".join(targets)))
    assert "unknown CPU feature" not in run.stderr, run.stderr


def test_outputs_compared_between_runs_skip_timings_keep_figures_and_apply_the_sanitizers():
    record = {"cells": [
        {"cell": 0, "checked": True, "outputs": [{"output_type": "stream", "name": "stdout", "text": "at 0x7f3a2b1c9d80\n"}]},
        {"cell": 1, "checked": False, "outputs": [{"output_type": "stream", "name": "stdout", "text": "1.23 s\n"}]},
        {"cell": 2, "checked": True, "outputs": [{"output_type": "display_data", "metadata": {"w": 1},
                                                  "data": {"image/png": "iVBORw0KGgo"}}]}]}
    got = portable.comparable(record, portable.sanitizers())
    assert sorted(got) == [0, 2]
    assert "0xADDRESS" in got[0][0] and "0x7f3a" not in got[0][0]
    assert "iVBORw0KGgo" in got[2][0] and '"w"' not in got[2][0]


def test_ci_and_the_workflow_run_the_passes():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "make test" in ci and "make portable" in ci
    make = (ROOT / "Makefile").read_text()
    for what in ("perturbed", "reduced-simd", "opencv-baseline"):
        assert f"tools/portable.py {what}" in make
    workflow = yaml.safe_load((ROOT / ".github" / "workflows" / "book.yml").read_text())
    assert any("bash .ci/run" in s.get("run", "") for s in workflow["jobs"]["build"]["steps"])
    for text in (ci, make):
        assert "OPENBLAS_CORETYPE" not in text and "OPENBLAS_L2_SIZE" not in text
