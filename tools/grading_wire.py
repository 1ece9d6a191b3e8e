"""What crosses between the kernel that runs a submission and the course's grader: data, never objects.

This file is copied into the course directory as ``grading/wire.py``.  The grader imports it, and
sends its source into the kernel that runs a submission, where :func:`answer` writes the answers it
is asked for, or a function answer's result, as JSON text in one display output of the type
:data:`MIME`.  Both sides write with :func:`encode` and read with :func:`decode`.  Nothing in the
kernel is trusted: whatever the student's code makes that output say, the grader reads it as data
(``json.loads``, and sympy's ``srepr`` text through :func:`sympy_from_text`, which builds only
sympy's own classes), so a forged answer is still only an answer.

What travels: ``None``, booleans, integers, floats, complex numbers, strings, numpy scalars and
arrays of numbers or booleans (as ``dtype``, ``shape`` and the numbers), sympy expressions and
matrices (as ``srepr`` text), lists, tuples, named tuples, sets and dicts of those; a top-level
function as its name, which the grader calls back through the kernel.  Anything else travels as
its type's name alone, and the grader reports it as an answer it cannot read.
"""
import ast

MIME = "text/x-horn-grading"
#: Nesting deeper than this is not an answer the exercises ask for.
DEPTH = 30


def encode(x, name=None, depth=0):
    """``x`` as JSON-ready data (see the module's docstring); ``name``: a top-level name, whose
    function travels as that name."""
    import numbers
    import sys

    import numpy as np
    sympy = sys.modules.get("sympy")
    if depth > DEPTH:
        return {"unsupported": f"nesting deeper than {DEPTH}"}
    if x is None:
        return None
    if sympy is not None and isinstance(x, (sympy.Basic, sympy.MatrixBase)):
        return {"sympy": sympy.srepr(x)}
    if isinstance(x, (bool, np.bool_)):
        return {"bool": bool(x)}
    if isinstance(x, np.generic) and x.dtype.kind in "iuf":
        return {"scalar": np.dtype(x.dtype).str, "value": x.item()}
    if isinstance(x, numbers.Integral):
        return {"int": str(int(x))}
    if isinstance(x, numbers.Real):
        return {"float": float(x)}
    if isinstance(x, numbers.Complex):
        return {"complex": [float(x.real), float(x.imag)]}
    if isinstance(x, str):
        return {"str": str.__str__(x)}
    if isinstance(x, np.ndarray):
        a = np.array(x, subok=False)
        if a.dtype.kind in "biuf":
            return {"array": a.dtype.str, "shape": list(a.shape), "data": a.ravel().tolist()}
        return {"objects": list(a.shape), "items": [encode(e, depth=depth + 1) for e in a.ravel().tolist()]}
    if isinstance(x, tuple) and isinstance(getattr(type(x), "_fields", None), tuple):
        return {"record": type(x).__name__, "fields": [str(f) for f in type(x)._fields],
                "values": [encode(e, depth=depth + 1) for e in tuple.__iter__(x)]}
    if isinstance(x, (list, tuple, set, frozenset, range)):
        kind = "tuple" if isinstance(x, tuple) else "set" if isinstance(x, (set, frozenset)) else "list"
        return {kind: [encode(e, depth=depth + 1) for e in (list.__iter__(x) if isinstance(x, list) else x)]}
    if isinstance(x, dict):
        return {"dict": [[encode(k, depth=depth + 1), encode(v, depth=depth + 1)] for k, v in dict.items(x)]}
    if callable(x) and name is not None:
        return {"function": name}
    return {"unsupported": type(x).__name__}


#: The most nodes an expression may have, and the largest integer it may write.
LARGEST_EXPRESSION, LARGEST_INTEGER = 200_000, 10**300


# ----------------------------------------------------------------------------- reading answers
#: sympy's classes and constants that an answer's ``srepr`` text may name, and those that may take text.
SYMPY_CLASSES = {
    "Symbol", "Dummy", "Integer", "Rational", "Float", "Add", "Mul", "Pow", "Function", "Tuple",
    "sin", "cos", "tan", "cot", "sec", "csc", "asin", "acos", "atan", "atan2", "exp", "log", "Abs", "sign",
    "re", "im", "conjugate", "Max", "Min", "floor", "ceiling", "Piecewise", "ExprCondPair",
    "Equality", "Unequality", "StrictLessThan", "LessThan", "StrictGreaterThan", "GreaterThan", "And", "Or", "Not",
    "ImmutableDenseMatrix", "MutableDenseMatrix", "ImmutableSparseMatrix", "MutableSparseMatrix"}
SYMPY_CONSTANTS = {"pi", "E", "I", "oo", "zoo", "nan", "true", "false", "EulerGamma"}
SYMPY_TEXT = {"Symbol", "Dummy", "Float", "Function"}
#: The assumptions a symbol's ``srepr`` may state.
ASSUMPTIONS = {"real", "positive", "negative", "nonnegative", "nonpositive", "nonzero", "zero", "integer", "rational",
               "irrational", "finite", "infinite", "complex", "extended_real", "commutative", "even", "odd", "prime",
               "imaginary", "algebraic", "transcendental", "hermitian", "antihermitian", "extended_positive",
               "extended_negative", "extended_nonnegative", "extended_nonpositive", "extended_nonzero", "composite"}


def sympy_from_text(text):
    """The sympy object that sympy's ``srepr`` text ``text`` writes, built without ``eval``: only the
    classes of :data:`SYMPY_CLASSES` are called, with numbers, booleans, lists and (for a symbol's or
    a float's name) text; anything else raises ``ValueError``."""
    import sympy as sp
    tree = ast.parse(text, mode="eval").body
    count = 0

    def build(node, text_ok=False):
        nonlocal count
        count += 1
        if count > LARGEST_EXPRESSION:
            raise ValueError(f"an expression of more than {LARGEST_EXPRESSION} parts")
        if isinstance(node, ast.Constant) and type(node.value) in (bool, int, float):
            if type(node.value) is int and abs(node.value) > LARGEST_INTEGER:
                raise ValueError("an integer larger than the grader reads")
            return node.value
        if isinstance(node, ast.Constant) and type(node.value) is str and text_ok:
            return node.value
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) \
                and isinstance(node.operand, ast.Constant) and type(node.operand.value) in (int, float):
            return -build(node.operand)
        if isinstance(node, (ast.List, ast.Tuple)):
            items = [build(e) for e in node.elts]
            return items if isinstance(node, ast.List) else tuple(items)
        if isinstance(node, ast.Name) and node.id in SYMPY_CONSTANTS:
            return getattr(sp, node.id)
        if isinstance(node, ast.Call):
            if isinstance(node.func, ast.Name) and node.func.id in SYMPY_CLASSES:
                head, named = getattr(sp, node.func.id), node.func.id
            elif isinstance(node.func, ast.Call):                # Function('f')(x): an undefined function
                head, named = build(node.func), None
                if not isinstance(head, sp.core.function.UndefinedFunction):
                    raise ValueError("a call of something other than a function symbol")
            else:
                raise ValueError(f"a call sympy's srepr does not write: {ast.unparse(node.func)[:60]}")
            args = [build(a, text_ok=named in SYMPY_TEXT and k == 0) for k, a in enumerate(node.args)]
            kwargs = {}
            for keyword in node.keywords:
                value = keyword.value.value if isinstance(keyword.value, ast.Constant) else None
                assumption = named in ("Symbol", "Dummy") and keyword.arg in ASSUMPTIONS and type(value) is bool
                index = named == "Dummy" and keyword.arg == "dummy_index" and type(value) is int
                precision = named == "Float" and keyword.arg == "precision" and type(value) is int and 0 < value <= 1000
                if not (assumption or index or precision):
                    raise ValueError("a keyword argument sympy's srepr does not write")
                kwargs[keyword.arg] = value
            if named == "Float" and len(args) > 1:
                raise ValueError("a float with a precision given other than by name")
            if named == "Pow" and len(args) == 2 and isinstance(args[0], (int, sp.Rational)) \
                    and isinstance(args[1], (int, sp.Integer)):
                base = sp.Rational(args[0])
                if max(abs(base.p).bit_length(), base.q.bit_length()) * abs(int(args[1])) > 100_000:
                    raise ValueError("a power of a number too large to evaluate")
            return head(*args, **kwargs)
        raise ValueError(f"text sympy's srepr does not write: {ast.unparse(node)[:60]}")

    return build(tree)


class Unreadable(Exception):
    """An answer that is not data the grader reads (an object of the student's own type)."""


#: Array types an answer may have: booleans, integers and floats of at most 8 bytes.
def _dtype(text):
    import numpy as np
    dtype = np.dtype(text)
    if dtype.kind not in "biuf" or dtype.itemsize > 8:
        raise Unreadable(f"an array of {dtype}")
    return dtype


def decode(data, function=None):
    """The value that ``data`` (:func:`encode`'s) describes, built from data alone: sympy's text by
    :func:`sympy_from_text`, never by ``eval``.  ``function(name)`` gives what a function answer
    becomes (``None``: it is refused).  Whatever the data, the result is a value or :class:`Unreadable`:
    the grader reads the kernel's replies with it, and the kernel the grader's inputs."""
    try:
        return _decode(data, function)
    except Unreadable:
        raise
    except Exception as error:          # a forged reply: malformed, unhashable, nested too deep
        raise Unreadable(f"a reply the grader does not read ({type(error).__name__})") from None


def _decode(data, function):
    import collections

    import numpy as np
    if data is None:
        return None
    if not isinstance(data, dict) or not data:
        raise Unreadable("a reply the grader does not read")
    kind = next(iter(data))
    value = data[kind]
    if kind == "bool":
        return bool(value)
    if kind == "int":
        if len(str(value)) > 300:
            raise Unreadable("an integer larger than the grader reads")
        return int(str(value))
    if kind == "float":
        return float(value)
    if kind == "complex":
        return complex(float(value[0]), float(value[1]))
    if kind == "str":
        return str(value)
    if kind == "scalar":
        return _dtype(value).type(data["value"])
    if kind == "array":
        dtype, shape = _dtype(value), [int(n) for n in data["shape"]]
        array = np.array(data["data"], dtype=dtype)
        if array.ndim != 1 or array.size != int(np.prod(shape, dtype=np.int64)):
            raise Unreadable("an array whose numbers do not fill its shape")
        return array.reshape(shape)
    if kind == "objects":
        items = [_decode(e, function) for e in data["items"]]
        array = np.empty(len(items), dtype=object)
        array[:] = items
        return array.reshape([int(n) for n in value])
    if kind == "sympy":
        try:
            return sympy_from_text(str(value))
        except (ValueError, SyntaxError, TypeError, RecursionError) as error:
            raise Unreadable(f"a sympy object the grader does not read ({str(error)[:80]})") from None
    if kind == "record":
        fields = [str(f) for f in data["fields"]]
        if not str(value).isidentifier() or not all(f.isidentifier() and not f.startswith("_") for f in fields):
            raise Unreadable("a named tuple with names the grader does not read")
        return collections.namedtuple(str(value), fields)(*(_decode(e, function) for e in data["values"]))
    if kind in ("list", "tuple", "set"):
        items = [_decode(e, function) for e in value]
        return items if kind == "list" else tuple(items) if kind == "tuple" else set(items)
    if kind == "dict":
        return {_decode(k, function): _decode(v, function) for k, v in value}
    if kind == "function" and function is not None:
        return function(str(value))
    if kind == "unsupported":
        raise Unreadable(f"an object of type {str(value)[:60]}")
    raise Unreadable("a reply the grader does not read")


def answer(request):
    """Run in the kernel: show the grader, as one :data:`MIME` output, the answers it asks for
    (``{"get": [names]}``) or what a function answer returns for its inputs (``{"call": name,
    "args": [...], "without": [library functions]}``): while it runs, each library function named
    in ``without`` raises instead of running, so an answer that only calls it earns nothing."""
    import contextlib
    import importlib
    import json

    from IPython import get_ipython
    from IPython.display import display
    names = get_ipython().user_ns
    if "get" in request:
        reply = {name: encode(names[name], name=name) if name in names else {"missing": True}
                 for name in request["get"]}
    else:
        refused = []
        try:
            for dotted in request.get("without", []):
                module, _, attribute = dotted.rpartition(".")
                function = getattr(importlib.import_module(module), attribute)
                space = {}
                exec(f"def refused(*args, **kwargs):\n    raise RuntimeError({dotted + ' is not to be used here: the exercise asks you to write it'!r})",
                     space)
                if function.__code__.co_freevars:
                    continue
                refused.append((function, function.__code__))
                function.__code__ = space["refused"].__code__
            with contextlib.redirect_stdout(None):
                value = names[request["call"]](*map(decode, request["args"]))
            reply = {"value": encode(value)}
        except Exception as error:        # the answer's own error, said as data
            reply = {"raised": type(error).__name__, "message": str(error)[:300]}
        finally:
            for function, code in refused:
                function.__code__ = code
    display({MIME: json.dumps(reply)}, raw=True)
