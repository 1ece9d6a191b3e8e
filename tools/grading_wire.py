"""What crosses between the kernel that runs a submission and the course's grader: data, never objects.

This file is copied into the course directory as ``grading/wire.py``.  The grader imports it for
:func:`encode` (the inputs it draws for a function answer), and sends its source into the kernel
that runs a submission, where :func:`answer` writes the answers it is asked for, or a function
answer's result, as JSON text in one display output of the type :data:`MIME`.  Nothing in the
kernel is trusted: whatever the student's code makes that output say, the grader reads it as data
(``json.loads``, and sympy's ``srepr`` text through a parser that builds only sympy's own classes;
``grading/__init__.py``), so a forged answer is still only an answer.

What travels: ``None``, booleans, integers, floats, complex numbers, strings, numpy scalars and
arrays of numbers or booleans (as ``dtype``, ``shape`` and the numbers), sympy expressions and
matrices (as ``srepr`` text), lists, tuples, named tuples, sets and dicts of those; a top-level
function as its name, which the grader calls back through the kernel.  Anything else travels as
its type's name alone, and the grader reports it as an answer it cannot read.
"""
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


def _decode(data):
    """The kernel's side: the grader's inputs (trusted: the grader wrote them) as values."""
    import collections

    import numpy as np
    if data is None:
        return None
    kind = next(iter(data))                       # the first key names the kind (see encode)
    value = data[kind]
    if kind in ("bool", "float", "str"):
        return value
    if kind == "int":
        return int(value)
    if kind == "complex":
        return complex(*value)
    if kind == "scalar":
        return np.dtype(value).type(data["value"])
    if kind == "array":
        return np.array(data["data"], dtype=value).reshape(data["shape"])
    if kind == "sympy":
        import sympy
        return eval(value, vars(sympy))           # sympy's srepr text, written by the grader
    if kind == "record":
        return collections.namedtuple(value, data["fields"])(*map(_decode, data["values"]))
    if kind in ("list", "tuple", "set"):
        return {"list": list, "tuple": tuple, "set": set}[kind](map(_decode, value))
    if kind == "dict":
        return {_decode(k): _decode(v) for k, v in value}
    raise ValueError(f"the grader sends no {kind!r}")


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
                value = names[request["call"]](*map(_decode, request["args"]))
            reply = {"value": encode(value)}
        except Exception as error:        # the answer's own error, said as data
            reply = {"raised": type(error).__name__, "message": str(error)[:300]}
        finally:
            for function, code in refused:
                function.__code__ = code
    display({MIME: json.dumps(reply)}, raw=True)
