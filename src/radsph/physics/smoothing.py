"""Conservative smoothing (radioss_sph_inout.md 2.10; ghosts: radioss_walls_outputs.md 1.5).

At this point ``a`` holds forces ``F``.  For every active ``i`` over its true neighbours::

    W~_ij = W(r, h_ij) (a_i + a_j)/2,   a = alpha (Order -1: 1, Order 0: Shepard),
                                        a = 0 for Order 1 (no smoothing between them)
    dF_i  = alpha_cs,i sum_j m_j 2 W~_ij/(rho_i + rho_j) [(F_j - F_i) + m_i (v_j - v_i)/DT12]

``F_j``, ``v_j`` of a ghost are mirrored (``R F``, ``R v`` for SLIDE; ``-F``, ``-v`` for
TIED).  ``dF`` is added to ``F``.  Units: force [M L T^-2].
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kernel import FASTMATH, kernel_w


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def smoothing_kernel(nbr_start, nbr_end, nbr, x, v, gx, gv, gowner, h, rho, mass, alpha, active,
                     part, order_tab, acs_tab, f_in, gf, dt12, force):
    n = x.shape[0]
    inv_dt = 1.0 / dt12
    for i in prange(n):
        if active[i] != 1:
            continue
        acs = acs_tab[part[i]]
        if acs == 0.0:
            continue
        ai = 0.0 if order_tab[part[i]] == 1 else alpha[i]
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for p in range(nbr_start[i], nbr_end[i]):
            j = nbr[p]
            if j < n:
                o = j
                d0 = x[i, 0] - x[j, 0]
                d1 = x[i, 1] - x[j, 1]
                d2 = x[i, 2] - x[j, 2]
                fj0 = f_in[j, 0]
                fj1 = f_in[j, 1]
                fj2 = f_in[j, 2]
                vj0 = v[j, 0]
                vj1 = v[j, 1]
                vj2 = v[j, 2]
            else:
                g = j - n
                o = gowner[g]
                d0 = x[i, 0] - gx[g, 0]
                d1 = x[i, 1] - gx[g, 1]
                d2 = x[i, 2] - gx[g, 2]
                fj0 = gf[g, 0]
                fj1 = gf[g, 1]
                fj2 = gf[g, 2]
                vj0 = gv[g, 0]
                vj1 = gv[g, 1]
                vj2 = gv[g, 2]
            if active[o] != 1:
                continue
            aj = 0.0 if order_tab[part[o]] == 1 else alpha[o]
            wt = kernel_w(np.sqrt(d0 * d0 + d1 * d1 + d2 * d2), 0.5 * (h[i] + h[o]))
            k = mass[o] * wt * (ai + aj) / (rho[i] + rho[o])
            mi = mass[i] * inv_dt
            s0 += k * ((fj0 - f_in[i, 0]) + mi * (vj0 - v[i, 0]))
            s1 += k * ((fj1 - f_in[i, 1]) + mi * (vj1 - v[i, 1]))
            s2 += k * ((fj2 - f_in[i, 2]) + mi * (vj2 - v[i, 2]))
        force[i, 0] = f_in[i, 0] + acs * s0
        force[i, 1] = f_in[i, 1] + acs * s1
        force[i, 2] = f_in[i, 2] + acs * s2
