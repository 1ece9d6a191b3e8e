"""IPython start-up file for the perturbation pass (``make portable``): BLAS/LAPACK results move.

No stored output of the book may depend on which BLAS or LAPACK kernel a machine takes.  Loaded
into every notebook's kernel, this file wraps numpy's BLAS/LAPACK-backed functions so that each
floating-point result moves, deterministically, by one to three units in the last place of its
natural magnitude: an exact zero moves too.  A notebook whose printed text changes under this
wrapping prints digits that some other machine would print differently.

What is wrapped: every ``numpy.linalg`` function that computes in floating point, and
``numpy.matmul``, ``dot``, ``vdot``, ``inner``, ``tensordot``, ``einsum`` and ``vecdot``, both as
attributes of ``numpy`` and wherever a numpy module holds them under its own name (``polyfit``
calls ``lstsq`` that way).  The ``@`` operator and ``ndarray.dot`` cannot be wrapped: a notebook
that prints what they compute must use ``np.matmul`` or ``horn``'s own kernels instead.

The magnitude of a product (``matmul`` and the like) is the product of its operands' largest
entries; of a determinant, the matrix's largest entry to the n-th power; of any other result,
its own largest entry.  For a stack of matrices (``matmul`` of two arrays of at least two axes, or
a ``numpy.linalg`` function of a stack), each member has its own magnitude, from its own entries:
a batched product or solve rounds each member on its own, so the error of a small member of the
stack is no larger for the large members beside it.  Each wrapped call that returns floats adds one to a count, written to
``$HORN_PERTURB_LOG/<pid>.json`` at start-up and as it grows (a kernel may be killed rather than
shut down), so that the pass can tell that the wrapping was in force.
"""
import json
import os
import sys

import numpy as np

EPS = np.finfo(np.float64).eps
PATTERN = np.array([1.0, -2.0, 3.0, -1.0, 2.0, -3.0])   # ulps, by flat index: never zero
#: ``HORN_PERTURB_SHIFT`` shifts the pattern along the flat index (a second machine's rounding)
SHIFT = int(os.environ.get("HORN_PERTURB_SHIFT", "0"))
COUNTS = {}

PRODUCTS = {"matmul", "dot", "vdot", "inner", "tensordot", "einsum", "vecdot", "multi_dot",
            "matrix_power"}
NOT_FLOAT = {"matrix_rank", "cross", "diagonal", "matrix_transpose", "outer", "trace",
             "LinAlgError", "test"}


def _largest(a):
    a = np.asarray(a)
    if a.dtype.kind not in "fciub" or a.size == 0:
        return 0.0
    return float(np.max(np.abs(a)))


def _member_largest(a, lead):
    """The largest ``|a|`` of each member of a stack with ``lead`` leading axes, shaped to broadcast."""
    a = np.abs(np.asarray(a))
    axes = tuple(range(lead, a.ndim))
    return np.max(a, axis=axes, keepdims=True, initial=0.0) if axes else a   # 0 for an empty member


def _stacked(y, a):
    """The number of stack axes that a result ``y`` shares with a stack of matrices ``a``, or 0."""
    a = np.asarray(a)
    if a.dtype.kind not in "fc" or a.ndim < 3 or not hasattr(y, "shape"):
        return 0
    lead = a.ndim - 2
    return lead if np.ndim(y) >= lead and np.shape(y)[:lead] == a.shape[:lead] else 0


def _own_magnitude(y, a):
    """A result's own largest entry: per member where ``y`` is a stack like the matrices ``a``."""
    lead = _stacked(y, a)
    if not lead:
        return _own(y)
    m = _member_largest(y, lead)
    return np.where(m > 0, m, 1.0)


def _nudge(y, magnitude, name):
    """``y`` moved by 1-3 ulps of ``magnitude`` (an array broadcasting against ``y``, or a float)."""
    if isinstance(y, (list, tuple)) or not hasattr(y, "dtype") and not isinstance(y, float):
        return y
    arr = np.asarray(y)
    if arr.dtype.kind not in "fc":
        return y
    COUNTS[name] = COUNTS.get(name, 0) + 1
    total = sum(COUNTS.values())
    if total & (total - 1) == 0:          # 1, 2, 4, 8, ...: cheap, and the kernel may be killed
        _report()
    k = (np.arange(arr.size) + COUNTS[name] + SHIFT) % len(PATTERN)
    with np.errstate(all="ignore"):
        moved = arr + (PATTERN[k].reshape(arr.shape) * EPS * magnitude).astype(arr.dtype)
    moved = np.where(np.isfinite(moved), moved, arr)     # inf and NaN stay what they were
    if arr.ndim == 0:
        return moved[()]
    return moved


def _own(y):
    m = _largest(y)
    return m if m > 0 else 1.0


def _wrap(name, f):
    def product(*args, **kwargs):
        y = f(*args, **kwargs)
        operands = [a for a in args if not isinstance(a, str)]
        if name == "einsum" and isinstance(args[0], str):
            operands = list(args[1:])
        if name == "multi_dot":
            operands = list(args[0])
        if name == "matmul" and len(operands) == 2 and min(np.ndim(a) for a in operands) >= 2 and np.ndim(y) > 2:
            lead = np.ndim(y) - 2                      # each member's product from its own operands
            A, B = (np.broadcast_to(np.abs(np.asarray(a)), np.shape(y)[:-2] + np.shape(a)[-2:]) for a in operands)
            magnitude = _member_largest(A, lead) * _member_largest(B, lead)
            return _nudge(y, np.where(magnitude > 0, magnitude, _own(y)), name)
        magnitude = 1.0
        for a in operands:
            magnitude *= _largest(a)
        if name == "matrix_power":
            magnitude = _largest(args[0]) ** abs(int(args[1])) if args[1] else 1.0
        return _nudge(y, magnitude if magnitude > 0 else _own(y), name)

    def determinant(a):
        y = f(a)
        a = np.asarray(a)
        n = a.shape[-1]
        m = np.max(np.abs(a), axis=(-2, -1)) ** n if a.size else 0.0
        return _nudge(y, np.where(m > 0, m, 1.0), name)

    def slogdet(a):
        y = f(a)
        return type(y)(y[0], _nudge(y[1], np.maximum(np.abs(y[1]), 1.0), name))

    def other(*args, **kwargs):
        y = f(*args, **kwargs)
        a = args[0] if args else None
        if isinstance(y, tuple):
            parts = [_nudge(p, _own_magnitude(p, a), name) for p in y]
            return type(y)(*parts) if hasattr(y, "_fields") else tuple(parts)
        return _nudge(y, _own_magnitude(y, a), name)

    wrapper = {"det": determinant, "slogdet": slogdet}.get(name, product if name in PRODUCTS else other)
    wrapper.__name__ = wrapper.__qualname__ = name
    wrapper.__doc__ = f.__doc__
    wrapper.__wrapped__ = f
    return wrapper


def install():
    """Wrap the functions in numpy and in every numpy module that holds them by name."""
    originals = {}
    for name in dir(np.linalg):
        f = getattr(np.linalg, name)
        if not name.startswith("_") and name not in NOT_FLOAT and callable(f):
            originals[id(f)] = (name, f)
    for name in ("matmul", "dot", "vdot", "inner", "tensordot", "einsum", "vecdot"):
        f = getattr(np, name, None)
        if f is not None:
            originals[id(f)] = (name, f)
    wrapped = {key: _wrap(name, f) for key, (name, f) in originals.items()}
    for modname, module in list(sys.modules.items()):
        if not (modname == "numpy" or modname.startswith("numpy.")) or module is None:
            continue
        for attr, value in list(vars(module).items()):
            if id(value) in wrapped and value is originals[id(value)][1]:
                setattr(module, attr, wrapped[id(value)])


def _report():
    folder = os.environ.get("HORN_PERTURB_LOG")
    if folder:
        with open(os.path.join(folder, f"{os.getpid()}.json"), "w", encoding="utf-8") as out:
            json.dump(COUNTS, out)


install()
_report()
