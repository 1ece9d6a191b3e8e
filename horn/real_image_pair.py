"""Chapter *A real image pair*: the true correspondence and depth of a rectified pair, from its disparity.

A rectified pair has ``R = I`` and a baseline along the left camera's x axis, and both cameras share
the focal length ``f`` and the principal point's row; the right camera's principal point lies
``doffs`` pixels to the right of the left one's.  A point seen at the left pixel ``(u, v)`` is then
seen at the right pixel ``(u - d, v)``, ``d`` the disparity there, at the depth
``z = f |b| / (d + doffs)`` in the left camera (eq 1 with ``R = I`` and ``b = (|b|, 0, 0)``).
"""
from typing import NamedTuple

import numpy as np

from . import _validate as v


class RectifiedTruth(NamedTuple):
    """The true match and depth of each left pixel of a rectified pair (:func:`rectified_truth`)."""

    p_r: np.ndarray
    """Right pixels ``(u - d, v)``, shape (..., n, 2); NaN where ``valid`` is False."""
    depth: np.ndarray
    """Depths ``z = f |b| / (d + doffs)`` in the left camera, in the baseline's unit, shape (..., n); NaN where
    ``valid`` is False."""
    valid: np.ndarray
    """True where the disparity map has a ground truth at the pixel, shape (..., n)."""


def rectified_truth(p_l, disparity, f, baseline=1.0, doffs=0.0, invalid="raise"):
    """The right pixel ``(u - d, v)`` and the depth ``f |b| / (d + doffs)`` of each left pixel of a rectified pair.

    Parameters
    ----------
    p_l : array_like, shape (..., n, 2)
        Left pixels ``(u, v)``: column, then row.
    disparity : array_like
        The left image's map ``d = u_l - u_r`` of shape ``(h, w)``, read at the nearest pixel
        ``(floor(u + 1/2), floor(v + 1/2))``; NaN, inf or ``d + doffs <= 0`` where it has no ground truth.
    f, baseline, doffs : float
        The focal length of both cameras (px, > 0), which share ``c_y`` and zero skew (:ref:`real-pair-truth`);
        ``|b|`` (> 0, default 1), the unit of the depths; the right ``c_x`` less the left one (px, default 0).
    invalid : {"raise", "nan"}
        At a pixel with no ground truth: raise, naming it, or give NaN there and False in ``valid``.

    Returns
    -------
    RectifiedTruth

    Raises
    ------
    ValueError
        For a pixel outside the map (always), one with no ground truth (``invalid="raise"``), or a bad argument.

    Examples
    --------
    >>> disparity = np.full((3, 4), 40.0); disparity[2, 3] = np.inf   # a plane at z = 4: f |b| / z - doffs = 40
    >>> truth = rectified_truth([[1.2, 0.9], [3.4, 2.2]], disparity, 100.0, 2.0, 10.0, invalid="nan")
    >>> truth.p_r[0].tolist(), float(truth.depth[0]), truth.valid.tolist()
    ([-38.8, 0.9], 4.0, [True, False])
    """
    invalid = v.option(invalid, "invalid", v.INVALID)
    p_l = v.real_array(p_l, "p_l", (2,))
    if p_l.ndim < 2:
        raise ValueError(f"p_l must have shape (..., n, 2) with n >= 1 pixels, got {p_l.shape}")
    d_map = v.real_array(disparity, "disparity", finite=False)
    if d_map.ndim != 2 or 0 in d_map.shape:
        raise ValueError(f"disparity must be one map of shape (h, w), got {d_map.shape}")
    f = v.real_number(f, "f", 0.0, low_open=True)
    baseline = v.real_number(baseline, "baseline", 0.0, low_open=True)
    doffs = v.real_number(doffs, "doffs")
    return _rectified_truth(p_l, d_map, f, baseline, doffs, invalid)


def _rectified_truth(p_l, disparity, f, baseline=1.0, doffs=0.0, invalid="raise"):
    """:func:`rectified_truth` of validated float64 pixels (..., n, 2), an (h, w) map and checked numbers."""
    column, row = np.floor(p_l[..., 0] + 0.5), np.floor(p_l[..., 1] + 0.5)
    height, width = disparity.shape
    v.require((column < 0) | (column >= width) | (row < 0) | (row >= height),
              f"a pixel of p_l lies outside the disparity map of {height} rows and {width} columns{{at}}")
    d = disparity[row.astype(np.intp), column.astype(np.intp)]
    with np.errstate(all="ignore"):
        depth = f * baseline / (d + doffs)
    no_truth = ~np.isfinite(d) | ~(d + doffs > 0) | ~np.isfinite(depth)
    valid = v.settle([(no_truth, "the disparity map has no ground truth (NaN, inf, or d + doffs <= 0) "
                                 "at a pixel of p_l, or its depth is beyond float64's range{at}")], no_truth.shape, invalid)
    if valid is None:
        valid = np.ones(no_truth.shape, dtype=bool)
    u_r = np.where(valid, p_l[..., 0] - d, np.nan)
    return RectifiedTruth(np.stack([u_r, np.where(valid, p_l[..., 1], np.nan)], axis=-1),
                          np.where(valid, depth, np.nan), valid)
