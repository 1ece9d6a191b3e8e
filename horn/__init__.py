"""horn: baseline and rotation from an essential matrix without an SVD (Horn 1990).

One module per chapter of the book:

=================  ===========================================  ==========
module             chapter                                      equations
=================  ===========================================  ==========
``notation``       Notation and conventions (OpenCV mapping)
``coplanarity``    The coplanarity condition                    1-6
``constraints``    The essential matrix and its constraints
``baseline``       Recovering the baseline                      7-13
``columns``        An alternative way to the baseline           14-18
``orientation``    Recovering the orientation                   19-24
``solutions``      The relationship between the solutions       25-29
``positive``       How many solutions (positive solutions)      1, 2.5
``svd``            Horn and the SVD method
``noisy``          When E is not essential (eight-point method)
``scene``          Random poses and synthetic scenes
``symbolic``       Symbolic helpers for proofs (needs sympy)
=================  ===========================================  ==========

Every function takes one matrix or a stack ``(..., 3, 3)`` and treats each
member on its own; bad input raises ``ValueError``.
"""
from ._array import DEFAULT_TOL
from .baseline import baseline, baseline_outer
from .columns import column_crosses
from .constraints import Residual, det, essential_residual, is_essential
from .coplanarity import coplanarity, essential, skew, unskew
from .notation import from_opencv, swap_cameras, to_opencv
from .noisy import eight_point, nearest_essential, nearest_rotation, relative_pose
from .orientation import cofactors, rotation
from .positive import Depths, count_positive, depths, is_positive, positive_solution
from .scene import Pose, Scene, random_essential, random_rotation, rotation_from_quaternion, synthetic_scene
from .solutions import Solutions, decompose, flip, rodrigues, solutions
from .svd import svd_decompose

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_TOL",
    "skew", "unskew", "essential", "coplanarity",
    "det", "essential_residual", "is_essential", "Residual",
    "baseline", "baseline_outer", "column_crosses",
    "cofactors", "rotation",
    "decompose", "solutions", "flip", "rodrigues", "Solutions",
    "depths", "is_positive", "count_positive", "positive_solution", "Depths",
    "svd_decompose", "eight_point", "nearest_essential", "nearest_rotation", "relative_pose",
    "to_opencv", "from_opencv", "swap_cameras",
    "random_rotation", "random_essential", "synthetic_scene", "rotation_from_quaternion", "Pose", "Scene",
]
