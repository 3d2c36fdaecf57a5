"""Small cubic B-spline kernel for the outlet velocity extrapolation (radioss_sph_inout.md 2.5).

Kept here so that /SPH/INOUT does not depend on the core kernel module; same formula:
with ``H = (h_i + h_j)/2`` and ``q = r/H``, ``W = (1 - 1.5 q^2 + 0.75 q^3)/(pi H^3)`` for
``q <= 1``, ``0.25 (2 - q)^3/(pi H^3)`` for ``1 < q <= 2``, else 0; ``W'/r`` as the spec.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def kernel_w(r, H):
    q = r / H
    if q <= 1.0:
        return (1.0 - 1.5 * q * q + 0.75 * q * q * q) / (math.pi * H ** 3)
    if q <= 2.0:
        return 0.25 * (2.0 - q) ** 3 / (math.pi * H ** 3)
    return 0.0


@njit(cache=True)
def kernel_dw_over_r(r, H):
    """W'(r)/r, so that grad_i W = W'/r (x_i - x_j)."""
    q = r / H
    if q <= 1.0:
        return (-3.0 + 2.25 * q) / (math.pi * H ** 5)
    if q <= 2.0:
        return -0.75 * (2.0 - q) ** 2 / (math.pi * H ** 4 * r)
    return 0.0
