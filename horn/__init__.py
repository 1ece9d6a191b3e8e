"""horn: baseline and rotation from an essential matrix without an SVD (Horn 1990).

One module per chapter of the book, with the chapter's name:

===============================  =====================================================  ==========
module                           chapter                                                equations
===============================  =====================================================  ==========
``notation``                     01 Notation and conventions (OpenCV mapping)
``pixels_to_rays``               02 From pixels to rays (camera matrices, F)
``coplanarity``                  04 The coplanarity condition                           1-6
``essential_matrix``             05 The essential matrix and its constraints
``baseline``                     06 Recovering the baseline                             7-13
``baseline_columns``             07 An alternative way to the baseline                  14-18
``orientation``                  08 Recovering the orientation                          19-24
``solutions``                    09 The relationship between the solutions              25-29
``how_many_solutions``           10 How many solutions (positive solutions)             1, 2.5
``svd_method``                   11 Horn and the SVD method
``noisy_essential``              12 When E is not essential (eight-point method)
``least_squares``                13 Least-squares relative orientation                  2-5
``degenerate_configurations``    14 Degenerate configurations
``real_image_pair``              15 A real image pair (rectified truth)                 1
``scene``                        random poses, synthetic scenes, pose errors
``symbolic``                     symbolic helpers for the proofs (needs sympy)
===============================  =====================================================  ==========

Every function takes one matrix or a stack ``(..., 3, 3)`` and treats each member on its
own; bad input raises ``ValueError`` naming the member (``horn._validate``, the one
validation layer).  The formulas are written once, in ``horn._kernel``.
"""
from ._validate import DEFAULT_TOL
from .baseline import baseline_from_essential, baseline_outer
from .baseline_columns import baseline_from_columns, column_crosses
from .degenerate_configurations import (HomographyPoses, RotationOnly, critical_surface_points, eight_point_rank,
                                       eight_point_system, homography_from_rays, parallax, poses_from_homography,
                                       rotation_only, second_planar_pose)
from .coplanarity import coplanarity_residual, essential, skew, unskew
from .essential_matrix import Residual, det, essential_residual, is_essential
from .how_many_solutions import Depths, count_positive, depths, in_front, is_positive, positive_solution
from .noisy_essential import eight_point, nearest_essential, nearest_rotation, relative_pose
from .least_squares import (Adjustment, HornIteration, Orientation, baseline_from_rotation, bundle_adjust,
                            coplanarity_terms, horn_iterate,
                            horn_relative_orientation, horn_weights, icosahedral_rotations, pixel_weights,
                            relative_orientation, variance_terms)
from .notation import from_opencv, swap_cameras, to_opencv
from .orientation import cofactors, rotation_from_essential
from .real_image_pair import RectifiedTruth, rectified_truth
from .pixels_to_rays import essential_from_fundamental, fundamental_from_essential, pixels_from_rays, rays_from_pixels
from .scene import (Pose, Scene, baseline_error, random_essential, random_rotation, rotation_error,
                    rotation_from_quaternion, synthetic_scene)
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
    "depths", "in_front", "is_positive", "count_positive", "positive_solution", "Depths",
    "svd_decompose", "eight_point", "nearest_essential", "nearest_rotation", "relative_pose",
    "relative_orientation", "horn_weights", "coplanarity_terms", "variance_terms", "Orientation",
    "horn_relative_orientation", "horn_iterate", "baseline_from_rotation", "pixel_weights",
    "icosahedral_rotations", "HornIteration", "bundle_adjust", "Adjustment",
    "eight_point_system", "eight_point_rank", "parallax", "critical_surface_points", "rotation_only", "RotationOnly",
    "homography_from_rays", "poses_from_homography", "HomographyPoses", "second_planar_pose",
    "rectified_truth", "RectifiedTruth",
    "to_opencv", "from_opencv", "swap_cameras",
    "rays_from_pixels", "pixels_from_rays", "fundamental_from_essential", "essential_from_fundamental",
    "random_rotation", "random_essential", "synthetic_scene", "rotation_from_quaternion", "Pose", "Scene",
    "rotation_error", "baseline_error",
]
