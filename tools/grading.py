"""The course's graded checks, as an instructor's course directory holds them (``grading/``).

``tools/course.py`` copies this file into the course directory as ``grading/__init__.py`` and writes
beside it ``grading/checks.py``: for each exercise, the part of the book's check cell that only a right
answer passes (the *values*).  Neither is ever released: a student's notebook has only the visible
tests (the *properties* any right answer has), and its hidden test cell calls :func:`failure`::

    import grading
    failure = grading.failure("ex-base-rect", globals())
    assert failure is None, failure

:func:`failure` runs the exercise's values on a copy of the student's names and returns the failed
assert's message, and nothing else: no expected value, no line of the check, no traceback into it.
The feedback then shows that message under the cell, and teaches without giving the answer away.

Symbolic answers are accepted in any exact form.  ``hs.is_zero`` decides rational functions only; an
answer that writes a rotation with ``sp.cos`` and ``sp.sin`` is first made rational by the half-angle
substitution cos a = (1 - t^2)/(1 + t^2), sin a = 2t/(1 + t^2), t = tan(a/2), after ``expand_trig``.
That is exact: an expression that vanishes for every real t vanishes for every angle (the one angle
t misses, a = pi, follows by continuity), so no wrong answer can pass by it.

The hidden test imports this module in the kernel that grades, so it imports nothing heavy; nbgrader's
side of the course is ``grading/cells.py`` (``tools/grading_cells.py``).
"""


def _checks():
    from .checks import CHECKS
    return CHECKS


def _half_angle(value, symbols):
    """``value`` with every sine and cosine replaced by its rational half-angle form (exact)."""
    import sympy as sp
    if not isinstance(value, (sp.Basic, sp.MatrixBase)) or not value.has(sp.sin, sp.cos):
        return value
    value = sp.expand_trig(value)
    subs = {}
    for f in value.atoms(sp.sin, sp.cos):
        t = symbols.setdefault(f.args[0], sp.Symbol(f"t_{len(symbols)}", real=True))
        subs[f] = 2 * t / (1 + t**2) if f.func is sp.sin else (1 - t**2) / (1 + t**2)
    return value.subs(subs)


def failure(label, namespace):
    """What is wrong with the answer to exercise ``label``, or ``None``: its graded values run on a
    copy of ``namespace`` (the student's ``globals()``), and a failed assert gives its message only."""
    symbols = {}
    scope = {name: _half_angle(value, symbols) for name, value in namespace.items()}
    try:
        exec(compile(_checks()[label], f"<graded values of {label}>", "exec"), scope)
    except AssertionError as error:
        return str(error) or f"{label}: a graded check fails"
    except Exception as error:          # the student's code failed inside the check: say how, not where
        said = str(error).splitlines()[0][:200] if str(error) else ""
        return (f"{label}: your answer could not be checked ({type(error).__name__}: {said}); define each "
                "name listed at the top of the answer cell, in the form the exercise asks for")
    return None
