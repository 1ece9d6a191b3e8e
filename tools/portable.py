#!/usr/bin/env python3
"""The portability passes (``make portable``): no stored output may depend on the machine.

Usage: python tools/portable.py perturbed | reduced-simd | opencv-baseline

Each pass executes every notebook once, by nbval on every core, and ``tools/nbrecord.py`` keeps
what each cell printed (``_build/nbval/<pass>/``), as it does for ``make test``'s own nbval run
(``_build/nbval/plain/``).

``perturbed``
    nbval of every notebook, each kernel started with ``tools/perturb_blas.py`` as an IPython
    start-up file (in a temporary IPYTHONDIR), which moves every BLAS/LAPACK result by a few
    ulps.  Fails if any stored output changes, or if the wrapping was not in force in every
    notebook's kernel.
``reduced-simd``
    nbval of every notebook with ``NPY_DISABLE_CPU_FEATURES`` switching off every SIMD dispatch
    target of numpy's own loops that this CPU has (AVX2/FMA3 and AVX-512 on x86-64), so that
    ``exp``, ``log``, ``arccos``, ``power`` and the reductions take their baseline paths.  The list
    is read from numpy at run time; with nothing to switch off the notebooks run unchanged.
    Then the determinism check: every output of this run, figures included, must be what
    ``make test``'s plain run printed (cells tagged ``nbval-ignore-output``, the timings,
    excepted).  The two runs are two executions in two kernels, so an unseeded random draw shows
    as a difference.  (The perturbed run cannot serve here: several figures, which nbval does not
    compare, move with the last digits of BLAS.)  Where the plain run's record is missing or is of
    another version of a notebook, the plain run is made first.

``opencv-baseline``
    nbval of the notebooks that import OpenCV, with ``OPENCV_CPU_DISABLE`` switching off every SIMD
    dispatch target of OpenCV that this CPU has (the names ``cv2.getCPUFeaturesLine()`` stars), as
    a machine without them would run it. SIFT then finds keypoints that differ in their last digits
    (by up to 6e-4 px here), and RANSAC's poses move a little: no printed output may change. nbval
    compares the printed outputs; the figures, which follow the keypoints by fractions of a display
    pixel, are not compared.

None of them sets or changes ``OPENBLAS_CORETYPE`` or ``OPENBLAS_L2_SIZE``: some machines set
them on purpose.
"""
import configparser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
sys.path.insert(0, str(ROOT / "tools"))
import nbrecord  # noqa: E402
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))


def has_code(path):
    """Whether a notebook has a code cell, and so a kernel under nbval."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return any(c["cell_type"] == "code" and "".join(c["source"]).strip() for c in cells)
NBVAL = [sys.executable, "-m", "pytest", "-q", "-n", "auto", "--dist", "loadgroup", "--nbval", "--nbval-current-env",
         "--nbval-sanitize-with", str(BOOK / "sanitize.cfg")]


def nbval(env, run, paths=(BOOK,)):
    """nbval of every notebook (or of ``paths``), recorded as run ``run``."""
    env = dict(os.environ, PYTHONHASHSEED="0", HORN_NBVAL_RUN=run, **env)
    return subprocess.run(NBVAL + [str(p) for p in paths], cwd=ROOT, env=env).returncode


def perturbed():
    with tempfile.TemporaryDirectory() as tmp:
        startup = Path(tmp, "ipython", "profile_default", "startup")
        startup.mkdir(parents=True)
        shutil.copy(ROOT / "tools" / "perturb_blas.py", startup / "00-perturb-blas.py")
        log = Path(tmp, "log")
        log.mkdir()
        code = nbval({"IPYTHONDIR": str(startup.parent.parent), "HORN_PERTURB_LOG": str(log)}, "perturbed")
        counts = [json.loads(p.read_text()) for p in log.glob("*.json")]
    kernels, calls = len(counts), sum(sum(c.values()) for c in counts)
    print(f"perturbation pass: the wrapping was in force in {kernels} kernels, {calls} results moved")
    expected = sum(map(has_code, NOTEBOOKS))
    if kernels < expected or calls == 0:
        print(f"the wrapping did not reach every notebook ({kernels} kernels for {expected} notebooks with code)")
        return 1
    return code


def dispatch_targets():
    """numpy's SIMD dispatch targets that this CPU has, beyond the build's baseline."""
    from numpy._core import _multiarray_umath as m
    return [f for f in m.__cpu_dispatch__ if m.__cpu_features__.get(f)]


def reduced_simd():
    targets = dispatch_targets()
    env = {"NPY_DISABLE_CPU_FEATURES": " ".join(targets)} if targets else {}
    if not targets:
        print("reduced-SIMD pass: this CPU has no SIMD dispatch targets beyond numpy's baseline; "
              "the notebooks run once more unchanged, for the determinism check")
    else:
        check = subprocess.run([sys.executable, "-c", "from numpy._core import _multiarray_umath as m; "
                                f"print(any(m.__cpu_features__[f] for f in {targets!r}))"],
                               env=dict(os.environ, **env), capture_output=True, text=True)
        if check.stdout.strip() != "False":
            print(f"could not switch off {targets}: {check.stdout}{check.stderr}")
            return 1
        print(f"reduced-SIMD pass: NPY_DISABLE_CPU_FEATURES={env['NPY_DISABLE_CPU_FEATURES']!r}")
    return nbval(env, "reduced-simd") or determinism("plain", "reduced-simd")


def opencv_targets():
    """OpenCV's SIMD dispatch targets that this CPU has, beyond its build's baseline: the names
    ``cv2.getCPUFeaturesLine()`` marks with a star, less those it also marks with a question mark
    (built, but not on this CPU: OpenCV refuses to switch those off, as unknown)."""
    import cv2
    return [word[1:] for word in cv2.getCPUFeaturesLine().split() if word.startswith("*") and not word.endswith("?")]


def opencv_baseline():
    notebooks = [path for path in NOTEBOOKS if "import cv2" in path.read_text(encoding="utf-8")]
    targets = opencv_targets()
    if not targets:
        print("OpenCV-baseline pass: this CPU has no OpenCV dispatch targets beyond its baseline; "
              "the notebooks that use OpenCV run once more unchanged")
        return nbval({}, "opencv-baseline", notebooks)
    env = {"OPENCV_CPU_DISABLE": ",".join(targets)}
    probe = "import cv2; print(sum(cv2.checkHardwareSupport(i) for i in range(512)))"
    counts = [subprocess.run([sys.executable, "-c", probe], env=dict(os.environ, **extra), capture_output=True, text=True)
              for extra in ({}, env)]
    if "unknown CPU feature" in counts[1].stderr or not int(counts[1].stdout) < int(counts[0].stdout):
        print(f"could not switch off OpenCV's {targets}: {counts[1].stdout}{counts[1].stderr}")
        return 1
    print(f"OpenCV-baseline pass: OPENCV_CPU_DISABLE={env['OPENCV_CPU_DISABLE']!r}, for "
          f"{', '.join(path.name for path in notebooks)}")
    return nbval(env, "opencv-baseline", notebooks)


def sanitizers():
    config = configparser.ConfigParser()
    config.read(BOOK / "sanitize.cfg")
    return [(re.compile(config[s]["regex"]), config[s]["replace"]) for s in config.sections()]


def comparable(record, subs):
    """``{cell number: [output text]}`` of a run's record (``tools/nbrecord.py``), as
    :func:`determinism` compares it: the outputs of the cells nbval checks (not those tagged
    ``nbval-ignore-output``), figures included, execution counts and output metadata dropped,
    sanitizers applied."""
    found = {}
    for cell in record["cells"]:
        if cell["checked"]:
            texts = [json.dumps({k: v for k, v in out.items() if k not in ("execution_count", "metadata")},
                                sort_keys=True) for out in cell["outputs"]]
            for pattern, replace in subs:
                texts = [pattern.sub(replace, text) for text in texts]
            found[cell["cell"]] = texts
    return found


def determinism(first, second):
    """Every notebook's outputs in run ``second`` against run ``first``; 1 if any differs.  A
    missing or stale record of ``first`` is made first."""
    notebooks = [path for path in NOTEBOOKS if has_code(path)]
    if any(nbrecord.read(path, first) is None for path in notebooks):
        print(f"the {first} run is missing or stale: running it", flush=True)
        nbval({}, first)
    subs, differ = sanitizers(), []
    for path in notebooks:
        runs = [nbrecord.read(path, run) for run in (first, second)]
        if None in runs:
            print(f"{path.name}: no complete record of both runs")
            differ.append(path.name)
            continue
        a, b = (comparable(run, subs) for run in runs)
        cells = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
        print(f"{path.name}: {'identical' if not cells else f'differs in cells {cells}'}", flush=True)
        if cells:
            differ.append(path.name)
    print(f"determinism: {len(notebooks) - len(differ)} of {len(notebooks)} notebooks print the same "
          f"in the {first} and {second} runs")
    return 1 if differ else 0


if __name__ == "__main__":
    passes = {"perturbed": perturbed, "reduced-simd": reduced_simd, "opencv-baseline": opencv_baseline}
    if len(sys.argv) != 2 or sys.argv[1] not in passes:
        sys.exit(__doc__)
    sys.exit(passes[sys.argv[1]]())
