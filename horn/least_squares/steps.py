"""Steps that keep the constraints, and the Levenberg-Marquardt rule that takes or refuses them (chapter 13,
*Steps that keep the constraints*), shared by the exact-cost fit and bundle adjustment.
"""
import numpy as np

from .. import _elementwise as ew
from .. import _validate as v
from ..scene import _rotation_from_quaternion

def _tangent(b):
    """Two unit vectors that with the unit ``b`` make a right-handed orthonormal basis."""
    axis = (np.arange(3) == np.argmin(np.abs(b), axis=-1)[..., None]).astype(float)
    u1 = v.unit(ew.cross(b, axis))
    return u1, ew.cross(b, u1)


def _step(b, R, delta):
    """The pose after a step ``delta = (db1, db2, omega)``: both constraints hold exactly."""
    u1, u2 = _tangent(b)
    b_new = v.unit(b + delta[..., 0, None] * u1 + delta[..., 1, None] * u2)
    q = np.concatenate([np.ones(delta.shape[:-1] + (1,)), 0.5 * delta[..., 2:]], axis=-1)
    return b_new, ew.matmul(_rotation_from_quaternion(q), R)


#: The units of rounding each residual is allowed, relative to the terms it is computed from, in
#: the rounding level of a cost (:func:`_rounding`): a residual is a handful of products and sums.
ROUNDING = 4


def _rounding(residuals, terms):
    """The rounding level of the cost ``sum residuals^2`` of each member, (m,) for (m, ...) residuals:
    ``2 ROUNDING eps sqrt(sum (|residual| terms)^2)``, ``terms`` (broadcasting against ``residuals``)
    the size of what each residual is computed from, so that its rounding is about ``ROUNDING eps
    terms``.  The roundings of the residuals have random signs, so they add as a root sum of
    squares, not as a sum (which is hundreds of times larger than what a float64 cost differs from
    a long double one, measured on 50-point problems).  Two costs closer than this differ by their
    rounding: :func:`_judge` counts a fit whose decrease and predicted decrease are both within it
    as converged."""
    axes = tuple(range(1, np.ndim(residuals)))
    return 2 * ROUNDING * np.finfo(float).eps * np.sqrt(np.sum((np.abs(residuals) * terms) ** 2, axis=axes))


def _more_damping(members, lam, nu):
    """Nielsen's growth of the damping after a refusal, in place: ``lam`` by ``nu``, which doubles."""
    lam[members] *= nu[members]
    nu[members] *= 2.0


def _judge(a, actual, predicted, cost, floor, size, lam, nu, status, active, ftol, xtol):
    """The Levenberg-Marquardt rule of :func:`_fit` and :func:`_adjust` for the trial steps of members ``a``:
    which to take (the mask returned), the damping's change (``lam`` and ``nu``, in place) and which members
    have settled or are stuck (``status`` and ``active``, in place).  ``actual`` is the decrease of the
    cost (``-inf`` where the trial pose has no cost), ``predicted`` the decrease the linear model
    predicts, ``floor`` the rounding level of the cost (:func:`_rounding`) and ``size`` the step's
    largest component.

    A member has settled when the step is at most ``xtol``, or when the decrease and the predicted
    decrease are both at most ``max(ftol cost, floor)`` in size, whether or not the step lowered the
    cost (as MINPACK's ftol test, which takes ``|actual|``): a step that raises the cost by no more
    than that, where the model predicted no more, leaves nothing to gain that the cost could show,
    and the pose stays where it was.  Within ``floor`` two costs differ only by their rounding, so a
    fit that has reached it ends as converged on every machine, however its last digits fall.  A
    member is stuck (status 3) when the damping passes 1e16 and no step has lowered the cost or
    settled."""
    q = actual / np.where(predicted > 0, predicted, np.inf)
    lower = actual >= 0
    level = np.maximum(ftol * cost, floor)
    settled = (np.abs(actual) <= level) & (predicted <= level) | (size <= xtol)
    take = lower & ((q > 1e-4) | settled)
    t = a[take]
    lam[t] *= np.maximum(1 / 3, 1 - (2 * np.minimum(q[take], 1.0) - 1) ** 3)
    nu[t] = 2.0
    _more_damping(a[~take], lam, nu)
    status[a[settled]] = 0
    active[a[settled]] = False
    stuck = ~take & ~settled & (lam[a] > 1e16)
    status[a[stuck]] = 3
    active[a[stuck]] = False
    return take
