import numpy as np
import pytest
import sympy as sp

import horn
from horn import symbolic as hs


def test_symbolic_rotation_is_a_rotation_for_every_quaternion():
    b, q, R = hs.general_pose()
    assert hs.is_zero(R * R.T - sp.eye(3))
    assert hs.is_zero(R.det() - 1)


def test_quaternion_form_reaches_half_turns_and_matches_the_numeric_one():
    q = (0, 1, -2, 3)  # w = 0: a half-turn about (1, -2, 3)
    R = hs.rotation_from_quaternion(q)
    assert R.trace() == -1
    assert np.allclose(np.array(R.tolist(), dtype=float), horn.rotation_from_quaternion(q))
    assert np.allclose(np.array(R.tolist(), dtype=float), horn.flip([1, -2, 3]))


def test_is_zero_decides_exactly():
    x, y = sp.symbols("x y", real=True)
    assert hs.is_zero((x + y) ** 2 - x**2 - 2 * x * y - y**2)
    assert hs.is_zero(x / (x**2 + y**2) - x**3 / (x**2 + y**2) ** 2 - x * y**2 / (x**2 + y**2) ** 2)
    assert not hs.is_zero(x * y - y * x + 1 / sp.Integer(10) ** 30)
    assert hs.equal(hs.skew(hs.vector("v")).T, -hs.skew(hs.vector("v")))


def test_is_zero_refuses_floats():
    x = sp.Symbol("x")
    with pytest.raises(ValueError, match="floating-point"):
        hs.is_zero(x - 0.5 * x)


def test_symbolic_skew_matches_numeric_skew():
    v = (1, -2, 5)
    assert np.array_equal(np.array(hs.skew(v).tolist(), dtype=float), horn.skew(v))


_x, _y, _z = sp.symbols("x y z", real=True)


def _rational_expressions():
    """Rational expressions of x, y, z built from small integers by sums, products, quotients and powers."""
    from hypothesis import strategies as st
    leaves = st.sampled_from([_x, _y, _z]) | st.integers(-3, 3).map(sp.Integer)

    def grow(children):
        pair = st.tuples(children, children)
        return (pair.map(lambda ab: ab[0] + ab[1]) | pair.map(lambda ab: ab[0] * ab[1])
                | pair.map(lambda ab: ab[0] - ab[1])
                | st.tuples(children, st.integers(1, 3)).map(lambda ep: ep[0] ** ep[1])
                | pair.filter(lambda ab: sp.expand(ab[1]) != 0).map(lambda ab: ab[0] / (ab[1] + _x**2 + 1)))
    return st.recursive(leaves, grow, max_leaves=12)


def test_is_zero_agrees_with_together_and_expand_on_rational_expressions():
    """The sparse-ring numerator of is_zero is zero exactly when the numerator of sympy's ``together``,
    expanded, is: drawn expressions, each also compared with itself rewritten (``cancel``), which must
    be zero, and with itself plus a non-zero polynomial, which must not."""
    from hypothesis import given, settings

    @settings(max_examples=150, deadline=None)
    @given(_rational_expressions())
    def check(e):
        e = sp.sympify(e)
        if e.has(sp.zoo, sp.nan) or not e.free_symbols:
            return
        assert hs.is_zero(e) == (sp.expand(sp.fraction(sp.together(e))[0]) == 0)
        assert hs.is_zero(e - sp.cancel(e)) and not hs.is_zero(e - sp.cancel(e) + _x * _y + 1)
    check()


def test_is_zero_refuses_a_zero_denominator_hidden_in_a_product_or_a_sum_of_fractions():
    zero = (_x + _y) ** 2 - _x**2 - 2 * _x * _y - _y**2
    with pytest.raises(ValueError, match="identically zero"):
        hs.is_zero(sp.Matrix([_x / (zero * _y)]))
    # a denominator whose own fractions sum to zero: only the common denominator shows it
    with pytest.raises(ValueError, match="common denominator .* is identically zero"):
        hs.is_zero(1 / (1 / (_x + 1) + 1 / (_x - 1) - 2 * _x / (_x**2 - 1)))


def test_is_zero_decides_numbers_written_unevaluated():
    assert hs.is_zero(sp.Matrix([sp.Add(1, -1, evaluate=False), sp.Rational(0)]))
    assert not hs.is_zero(sp.Add(1, 1, evaluate=False))
