"""Chapter *Least-squares relative orientation*: the fit the paper recommends, on the rays themselves.

The note's advice for noisy data (its section 1, after Horn's *Relative orientation*) is not to
decompose a fitted matrix at all, but to choose the unit baseline ``b`` and the rotation ``R``
that minimise the weighted sum of squared coplanarity residuals ``t_k = l_k . (b x R r_k)``
(eqs 2-5), each weighted by the inverse of its variance.  The chapter keeps three estimators
apart, and so does this package, one module for each and one for what they share:

=====================  =============================================================================
module                 what it holds
=====================  =============================================================================
``terms``              the residuals and their derivatives, Horn's and Sampson's weights, the result
                       type of the ray fits, the four poses of equal cost
``steps``              steps that keep ``|b| = 1`` and ``R`` a rotation, and the Levenberg-Marquardt rule
``horn_method``        Horn's method: the closed-form baseline for a rotation, and his iteration with
                       the weights held at the current pose, from the 60 icosahedral rotations
``exact_cost``         the exact cost ``sum_k t_k^2 / D_k`` from the closed-form starts
``bundle_adjustment``  two-view bundle adjustment in pixels, the maximum-likelihood estimate
=====================  =============================================================================

Each public function checks its arguments once and hands them to a private core (``_name``), which
the others call.
"""
from .bundle_adjustment import Adjustment, _positive_definite, bundle_adjust
from .exact_cost import STARTS, WEIGHTS, relative_orientation
from .horn_method import (HORN_WEIGHTS, HornIteration, baseline_from_rotation, horn_iterate, horn_relative_orientation,
                          icosahedral_rotations)
from .steps import _judge
from .terms import Orientation, coplanarity_terms, horn_weights, pixel_weights, variance_terms

__all__ = ["relative_orientation", "horn_weights", "coplanarity_terms", "variance_terms", "Orientation",
           "horn_relative_orientation", "horn_iterate", "baseline_from_rotation", "pixel_weights",
           "icosahedral_rotations", "HornIteration", "bundle_adjust", "Adjustment", "WEIGHTS", "STARTS",
           "HORN_WEIGHTS"]
