"""Per-particle time step (radioss_sph_inout.md 2.12).

``q = qb c + qa mu_max + 2 nu/h`` (``nu``: kinematic viscosity of LAW6, else 0),
``dt_i = DTFAC h / (q + sqrt(q^2 + c^2))`` with ``DTFAC`` per part (``/DT/SPHCEL`` factor or
the global 0.9).  The minimum and its row are found by a serial scan (first row wins on
ties), so the result does not depend on the thread count.  Units: [T].
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True, error_model="numpy")
def dt_kernel(active, part, mat_of_part, nu_visc, qa_tab, qb_tab, dtfac, h, c, mumax, dt):
    n = h.shape[0]
    for i in prange(n):
        if active[i] != 1:
            dt[i] = np.inf
            continue
        p = part[i]
        q = qb_tab[p] * c[i] + qa_tab[p] * mumax[i] + 2.0 * nu_visc[mat_of_part[p]] / h[i]
        den = q + np.sqrt(q * q + c[i] * c[i])
        dt[i] = dtfac[p] * h[i] / den if den > 0.0 else np.inf


@njit(cache=True)
def argmin_serial(dt):
    best = np.inf
    row = -1
    for i in range(dt.shape[0]):
        if dt[i] < best:
            best = dt[i]
            row = i
    return best, row
