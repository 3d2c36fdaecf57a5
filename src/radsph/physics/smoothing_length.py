"""Smoothing-length evolution (radioss_sph_inout.md 2.11).

``h <- h (1 + div v DT1 k)``, ``k`` = ``PartTable.h_dil`` (1/3 for h_1D = 0 and 3, 1 for
h_1D = 1, 0 for h_1D = 2); for ``h_1D = 3`` the result is clipped to
``[hmin h0, hmax h0]``.  Returns the number of active rows with ``h < 1e-20`` (ERROR 174)
and writes the first such row to ``bad[0]``.  Units: [L].
"""

from __future__ import annotations

from numba import njit, prange


@njit(parallel=True, cache=True, error_model="numpy")
def h_update_kernel(active, part, h_dil, h_1d, hmin, hmax, h0, divv, dt1, h, flag):
    n = h.shape[0]
    for i in prange(n):
        flag[i] = 0
        if active[i] != 1:
            continue
        p = part[i]
        hn = h[i] * (1.0 + divv[i] * dt1 * h_dil[p])
        if h_1d[p] == 3:
            lo = hmin[p] * h0[i]
            hi = hmax[p] * h0[i]
            if hi > 0.0 and hn > hi:
                hn = hi
            if hn < lo:
                hn = lo
        h[i] = hn
        if hn < 1e-20:
            flag[i] = 1
