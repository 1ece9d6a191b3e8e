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
