"""Cubic B-spline kernel, 3-D normalisation (radioss_sph_inout.md 2.5).

With ``H = h_ij = (h_i + h_j)/2`` and ``q = r/H`` (support ``r < 2H = h_i + h_j``)::

    W(r, H) = (1 - 1.5 q^2 + 0.75 q^3) / (pi H^3)      q <= 1
            = 0.25 (2 - q)^3 / (pi H^3)                 1 < q <= 2
            = 0                                          q > 2

    grad_i W = (W'(r)/r) (x_i - x_j),
    W'/r = (-3 + 2.25 q) / (pi H^5)                      q <= 1  (finite at r = 0)
         = -0.75 (2 - q)^2 / (pi H^4 r)                  1 < q <= 2

Units: ``W`` [L^-3], ``W'/r`` [L^-5].  The self value ``W(0, h_i) = 1/(pi h_i^3)`` uses
``h_i`` alone.  There is no 1-D or 2-D normalisation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

INV_PI = 1.0 / math.pi

# LLVM fast-math flags of the neighbour-sum kernels: reassociation, fused multiply-add and
# reciprocal approximation, but no "no NaN / no Inf" assumption (the NaN checks stay
# valid).  The compiled loop body of a particle is the same whatever thread runs it, so
# results stay bit-identical for any thread count and from run to run; they differ from
# a strict-IEEE build only in the last bits.
FASTMATH = {"reassoc", "contract", "arcp"}


@njit(cache=True, inline="always", error_model="numpy")
def kernel_w_dw(r, hij):
    """Return ``(W, W'/r)`` of the cubic spline for distance ``r`` and ``H = hij``."""
    ih = 1.0 / hij
    q = r * ih
    c3 = ih * ih * ih * INV_PI
    if q <= 1.0:
        w = (1.0 - 1.5 * q * q + 0.75 * q * q * q) * c3
        dw = (-3.0 + 2.25 * q) * c3 * ih * ih
    elif q <= 2.0:
        t = 2.0 - q
        w = 0.25 * t * t * t * c3
        dw = -0.75 * t * t * c3 * ih / r
    else:
        w = 0.0
        dw = 0.0
    return w, dw


@njit(cache=True, inline="always", error_model="numpy")
def kernel_w_dw_flat(r, hij):
    """``kernel_w_dw`` without branches, for loops over neighbours that the compiler turns
    into SIMD code: with ``t1 = max(1 - q, 0)`` and ``t2 = max(2 - q, 0)``,
    ``W = (t2^3 / 4 - t1^3) / (pi H^3)`` on the whole support, and ``W'/r`` is the select
    of the two branches.  Equal to ``kernel_w_dw`` up to rounding (tests/physics)."""
    ih = 1.0 / hij
    q = r * ih
    c3 = ih * ih * ih * INV_PI
    t1 = max(1.0 - q, 0.0)
    t2 = max(2.0 - q, 0.0)
    w = (0.25 * t2 * t2 * t2 - t1 * t1 * t1) * c3
    dw_inner = (-3.0 + 2.25 * q) * c3 * ih * ih
    dw_outer = -0.75 * t2 * t2 * c3 * ih / r
    dw = dw_inner if q <= 1.0 else dw_outer
    return w, dw


@njit(cache=True, inline="always", error_model="numpy")
def kernel_w(r, hij):
    """``W(r, H)`` only."""
    ih = 1.0 / hij
    q = r * ih
    c3 = ih * ih * ih * INV_PI
    if q <= 1.0:
        return (1.0 - 1.5 * q * q + 0.75 * q * q * q) * c3
    if q <= 2.0:
        t = 2.0 - q
        return 0.25 * t * t * t * c3
    return 0.0


@njit(cache=True, inline="always")
def kernel_self(h):
    """Self value ``W(0, h_i) = 1/(pi h_i^3)`` (spcompl.F, sec. 2.6)."""
    return INV_PI / (h * h * h)


def w_numpy(r: np.ndarray, hij: np.ndarray | float) -> np.ndarray:
    """Vectorised ``W(r, H)`` (reference implementation for tests and tools)."""
    r = np.asarray(r, dtype=float)
    q = r / hij
    h3 = np.asarray(hij, dtype=float) ** 3
    out = np.where(q <= 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3,
                   np.where(q <= 2.0, 0.25 * np.clip(2.0 - q, 0.0, None) ** 3, 0.0))
    return out / (math.pi * h3)


def dw_over_r_numpy(r: np.ndarray, hij: np.ndarray | float) -> np.ndarray:
    """Vectorised ``W'(r)/r`` (reference implementation for tests and tools)."""
    r = np.asarray(r, dtype=float)
    hij = np.asarray(hij, dtype=float)
    q = r / hij
    rs = np.where(r > 0, r, 1.0)
    inner = (-3.0 + 2.25 * q) / (math.pi * hij**5)
    outer = -0.75 * np.clip(2.0 - q, 0.0, None) ** 2 / (math.pi * hij**4 * rs)
    return np.where(q <= 1.0, inner, np.where(q <= 2.0, outer, 0.0))
