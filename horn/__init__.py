"""horn: baseline and rotation from an essential matrix without an SVD (Horn 1990).

One module per chapter of the book, with the chapter's name:

=======================  =================================================  ==========
module                   chapter                                            equations
=======================  =================================================  ==========
``notation``             01 Notation and conventions (OpenCV mapping)
``coplanarity``          03 The coplanarity condition                       1-6
``essential_matrix``     04 The essential matrix and its constraints
``baseline``             05 Recovering the baseline                         7-13
``baseline_columns``     06 An alternative way to the baseline              14-18
``orientation``          07 Recovering the orientation                      19-24
``solutions``            08 The relationship between the solutions          25-29
``how_many_solutions``   09 How many solutions (positive solutions)         1, 2.5
``svd_method``           10 Horn and the SVD method
``noisy_essential``      11 When E is not essential (eight-point method)
``scene``                random poses and synthetic scenes for every chapter
``symbolic``             symbolic helpers for the proofs (needs sympy)
=======================  =================================================  ==========

Every function takes one matrix or a stack ``(..., 3, 3)`` and treats each member on its
own; bad input raises ``ValueError`` naming the member (``horn._validate``, the one
validation layer).  The formulas are written once, in ``horn._kernel``.
"""
from ._validate import DEFAULT_TOL
from .baseline import baseline_from_essential, baseline_outer
from .baseline_columns import baseline_from_columns, column_crosses
from .coplanarity import coplanarity_residual, essential, skew, unskew
from .essential_matrix import Residual, det, essential_residual, is_essential
from .how_many_solutions import Depths, count_positive, depths, is_positive, positive_solution
from .noisy_essential import eight_point, nearest_essential, nearest_rotation, relative_pose
from .notation import from_opencv, swap_cameras, to_opencv
from .orientation import cofactors, rotation_from_essential
from .scene import Pose, Scene, random_essential, random_rotation, rotation_from_quaternion, synthetic_scene
from .solutions import MaskedSolutions, Solutions, decompose, flip, four_solutions, rodrigues
from .svd_method import svd_decompose

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_TOL",
    "skew", "unskew", "essential", "coplanarity_residual",
    "det", "essential_residual", "is_essential", "Residual",
    "baseline_from_essential", "baseline_outer", "baseline_from_columns", "column_crosses",
    "cofactors", "rotation_from_essential",
    "decompose", "four_solutions", "flip", "rodrigues", "Solutions", "MaskedSolutions",
    "depths", "is_positive", "count_positive", "positive_solution", "Depths",
    "svd_decompose", "eight_point", "nearest_essential", "nearest_rotation", "relative_pose",
    "to_opencv", "from_opencv", "swap_cameras",
    "random_rotation", "random_essential", "synthetic_scene", "rotation_from_quaternion", "Pose", "Scene",
]
