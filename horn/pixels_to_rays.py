"""Chapter *From pixels to rays*: camera matrices, normalised coordinates and the fundamental matrix.

A camera matrix ``K = [[fx, s, cx], [0, fy, cy], [0, 0, 1]]`` takes a ray ``(x, y, z)`` in camera
coordinates to the pixel ``(u, v)`` with ``(u, v, 1) ~ K (x, y, z)``.  The rays of the paper are
the ``K^-1 (u, v, 1)``; with them ``l^T E r = 0``, and with pixels ``p_l^T F p_r = 0`` for the
fundamental matrix ``F = K_l^-T E K_r^-1``.  Everything here is written elementwise (by
back-substitution, not by inverting ``K`` numerically), so a result does not depend on the
machine's linear algebra.
"""
import numpy as np

from . import _elementwise as ew
from . import _validate as v


def rays_from_pixels(p, K):
    """The rays ``K^-1 (u, v, 1)`` of pixels ``p = (u, v)``, in the paper's camera coordinates.

    Parameters
    ----------
    p : array_like, shape (..., 2)
        Pixel coordinates ``(u, v)``: ``u`` to the right, ``v`` down, as OpenCV has them.
    K : array_like, shape (..., 3, 3)
        Camera matrix ``[[fx, s, cx], [0, fy, cy], [0, 0, 1]]`` with ``fx, fy > 0``; its stack
        shape broadcasts against ``p.shape[:-1]`` (for a stack of ray sets pass ``K[..., None, :, :]``).

    Returns
    -------
    rays : ndarray, shape (..., 3)
        Normalised coordinates ``(x, y, 1)``: ``y = (v - cy) / fy`` and ``x = (u - cx - s y) / fx``.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, or a matrix that is not a camera matrix, naming the member.

    Examples
    --------
    >>> K = [[1000, 0, 320], [0, 1000, 240], [0, 0, 1]]
    >>> rays_from_pixels([[320, 240], [1320, 740]], K)
    array([[0. , 0. , 1. ],
           [1. , 0.5, 1. ]])
    """
    p = v.real_array(p, "p", (2,))
    return _rays_from_pixels(p, v.calibrations(K))


def _rays_from_pixels(p, K):
    """:func:`rays_from_pixels` of validated finite float64 pixels (..., 2) and camera matrices (..., 3, 3)."""
    with np.errstate(over="ignore", invalid="ignore"):
        y = (p[..., 1] - K[..., 1, 2]) / K[..., 1, 1]
        x = (p[..., 0] - K[..., 0, 2] - K[..., 0, 1] * y) / K[..., 0, 0]
        rays = ew.vector((x, y, np.ones_like(x)))
    return v.unscaled(rays, 0, "a ray", (-1,))


def pixels_from_rays(rays, K):
    """The pixels ``(u, v)`` where rays meet the image: ``(u, v, 1) ~ K (x, y, z)`` (eq 1's rays).

    Parameters
    ----------
    rays : array_like, shape (..., 3)
        Rays in camera coordinates, of any length, pointing into the camera's field (``z > 0``).
    K : array_like, shape (..., 3, 3)
        Camera matrix, as in :func:`rays_from_pixels`.

    Returns
    -------
    p : ndarray, shape (..., 2)
        ``u = fx x/z + s y/z + cx`` and ``v = fy y/z + cy``.

    Raises
    ------
    ValueError
        For a ray with ``z <= 0`` (it meets no pixel of the image), NaN or inf, a matrix that is
        not a camera matrix, or a pixel too large for float64; the message names the member.

    Examples
    --------
    >>> K = [[1000, 0, 320], [0, 1000, 240], [0, 0, 1]]
    >>> pixels_from_rays([[2.0, 1.0, 2.0]], K)
    array([[1320.,  740.]])
    """
    rays = v.vectors(rays, "rays")
    K = v.calibrations(K)
    v.require(~(rays[..., 2] > 0), "a ray has z <= 0{at}: it points away from the image and meets no pixel")
    return _pixels_from_rays(rays, K)


def _pixels_from_rays(rays, K):
    """:func:`pixels_from_rays` of validated float64 rays (..., 3) with ``z > 0`` and camera matrices (..., 3, 3)."""
    with np.errstate(over="ignore", invalid="ignore"):
        x, y = rays[..., 0] / rays[..., 2], rays[..., 1] / rays[..., 2]
        p = np.stack(np.broadcast_arrays(K[..., 0, 0] * x + K[..., 0, 1] * y + K[..., 0, 2],
                                         K[..., 1, 1] * y + K[..., 1, 2]), axis=-1)
    return v.unscaled(p, 0, "a pixel", (-1,))


def _inverse(K):
    """``K^-1`` of camera matrices, written out (upper triangular, so by back-substitution)."""
    fx, s, cx, fy, cy = K[..., 0, 0], K[..., 0, 1], K[..., 0, 2], K[..., 1, 1], K[..., 1, 2]
    zero, one = np.zeros_like(fx), np.ones_like(fx)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        return ew.matrix((1 / fx, -s / fx / fy, (s * cy / fy - cx) / fx,
                          zero, 1 / fy, -cy / fy,
                          zero, zero, one))


def _sandwich(A, M, B, name):
    """``A M B`` for stacks of 3x3 matrices, ``M`` scaled by a power of two first; raises if float64 cannot hold it."""
    M, e = v.scaled(M, (-2, -1))
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        out = ew.matmul(ew.matmul(A, M), B)
    out = v.unscaled(out, 0, name, (-2, -1))
    return v.unscaled(out, e, name, (-2, -1))


def fundamental_from_essential(E, K_l, K_r=None):
    """The fundamental matrix ``F = K_l^-T E K_r^-1``, with ``p_l^T F p_r = 0`` for pixels.

    ``l^T E r = 0`` (eq 5) with ``l = K_l^-1 p_l`` and ``r = K_r^-1 p_r`` for homogeneous pixels ``p = (u, v, 1)``.
    OpenCV's ``findFundamentalMat(p_r, p_l)`` estimates the same matrix.  Chapter 02: :ref:`pixels-fundamental`.

    Parameters
    ----------
    E : array_like, shape (..., 3, 3)
        Essential matrix (any matrix is accepted; the map is linear).
    K_l, K_r : array_like, shape (..., 3, 3)
        Camera matrices of the left and the right camera; ``K_r`` defaults to ``K_l``.

    Returns
    -------
    F : ndarray, shape (..., 3, 3)
        Not rescaled, so that :func:`essential_from_fundamental` gives ``E`` back.

    Raises
    ------
    ValueError
        For a wrong shape, NaN or inf, a matrix that is not a camera matrix, or an ``F`` too large
        for float64, naming the member.

    Examples
    --------
    >>> K = np.array([[2.0, 0, 1], [0, 2, 1], [0, 0, 1]])
    >>> fundamental_from_essential(skew([0, 0, 1]), K)
    array([[ 0.  , -0.25,  0.25],
           [ 0.25,  0.  , -0.25],
           [-0.25,  0.25,  0.  ]])
    """
    K_l = v.calibrations(K_l, "K_l")
    K_r = K_l if K_r is None else v.calibrations(K_r, "K_r")
    return _fundamental_from_essential(v.matrices(E, "E"), K_l, K_r)


def _fundamental_from_essential(E, K_l, K_r):
    """:func:`fundamental_from_essential` of validated finite float64 ``E`` and camera matrices ``K_l``, ``K_r``."""
    return _sandwich(ew.transpose(_inverse(K_l)), E, _inverse(K_r), "F")


def essential_from_fundamental(F, K_l, K_r=None):
    """The essential matrix ``E = K_l^T F K_r`` of a fundamental matrix (the inverse of :func:`fundamental_from_essential`).

    Parameters
    ----------
    F : array_like, shape (..., 3, 3)
        Fundamental matrix with ``p_l^T F p_r = 0`` (left pixels on the left).
    K_l, K_r : array_like, shape (..., 3, 3)
        Camera matrices; ``K_r`` defaults to ``K_l``.

    Returns
    -------
    E : ndarray, shape (..., 3, 3)
        With the scale (and sign) ``F`` has; an estimated ``F`` gives an ``E`` that is essential only
        up to its errors (see :func:`horn.nearest_essential`).

    Raises
    ------
    ValueError
        As :func:`fundamental_from_essential`.

    Examples
    --------
    >>> K = np.array([[2.0, 0, 1], [0, 2, 1], [0, 0, 1]])
    >>> E = skew([0, 0, 1])
    >>> bool(np.allclose(essential_from_fundamental(fundamental_from_essential(E, K), K), E))
    True
    """
    K_l = v.calibrations(K_l, "K_l")
    K_r = K_l if K_r is None else v.calibrations(K_r, "K_r")
    return _essential_from_fundamental(v.matrices(F, "F"), K_l, K_r)


def _essential_from_fundamental(F, K_l, K_r):
    """:func:`essential_from_fundamental` of validated finite float64 ``F`` and camera matrices ``K_l``, ``K_r``."""
    return _sandwich(ew.transpose(K_l), F, K_r, "E")
