"""Velocity gradient with the midpoint correction, div v, |rot v|, mu_max and the
continuity density (radioss_sph_inout.md 2.7; ghosts: radioss_walls_outputs.md 1.5).

For every active ``i`` and true neighbour ``j`` (ghost ``j'``: mirrored x and v), with
``V_j = m_j / rho_j^old`` and the corrected gradient of ``i``
``G = alpha_i g + W grad alpha_i + B_i g`` (``g = grad_i W_ij``, ``h_ij = (h_i + h_j)/2``):

    l^j_ab = V_j (v_j - v_i)_a G_b
    E^j_ab = l^j_ab - (DT1/2) sum_k l^j_ka l^j_kb                 (per pair, then summed)
    grad_v = sum_j E^j   in the order xx yy zz xy yz xz yx zy zx  (E_ab ~ dv_a/dx_b) [1/T]
    div v  = E_xx + E_yy + E_zz                                            [1/T]
    |rot v| = |sum_j V_j (v_i - v_j) x G|                                  [1/T]
    mu_max = max(0, max_j -h_ij (v_i - v_j).(x_i - x_j)/(r^2 + 0.01 h_ij^2))   [L/T]
    rho_new = max(1e-20, rho_old (1 - div v DT1))                          [M L^-3]

``vol_old`` = m/rho_old is passed precomputed.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kernel import kernel_w_dw


@njit(parallel=True, cache=True, error_model="numpy")
def density_kernel(nbr_start, nbr, x, v, gx, gv, gowner, h, rho_old, vol_old, active,
                   alpha, dalpha, bmat, dt1, grad_v, divv, rotv, mumax, rho):
    n = x.shape[0]
    half = 0.5 * dt1
    for i in prange(n):
        if active[i] != 1:
            continue
        e0 = 0.0
        e1 = 0.0
        e2 = 0.0
        e3 = 0.0
        e4 = 0.0
        e5 = 0.0
        e6 = 0.0
        e7 = 0.0
        e8 = 0.0
        rx = 0.0
        ry = 0.0
        rz = 0.0
        mum = 0.0
        al = alpha[i]
        da0 = dalpha[i, 0]
        da1 = dalpha[i, 1]
        da2 = dalpha[i, 2]
        b = bmat[i]
        for p in range(nbr_start[i], nbr_start[i + 1]):
            j = nbr[p]
            if j < n:
                o = j
                d0 = x[i, 0] - x[j, 0]
                d1 = x[i, 1] - x[j, 1]
                d2 = x[i, 2] - x[j, 2]
                u0 = v[j, 0] - v[i, 0]
                u1 = v[j, 1] - v[i, 1]
                u2 = v[j, 2] - v[i, 2]
            else:
                g = j - n
                o = gowner[g]
                d0 = x[i, 0] - gx[g, 0]
                d1 = x[i, 1] - gx[g, 1]
                d2 = x[i, 2] - gx[g, 2]
                u0 = gv[g, 0] - v[i, 0]
                u1 = gv[g, 1] - v[i, 1]
                u2 = gv[g, 2] - v[i, 2]
            r2 = d0 * d0 + d1 * d1 + d2 * d2
            hij = 0.5 * (h[i] + h[o])
            w, dw = kernel_w_dw(np.sqrt(r2), hij)
            g0 = dw * d0
            g1 = dw * d1
            g2 = dw * d2
            c0 = al * g0 + w * da0 + b[0] * g0 + b[1] * g1 + b[2] * g2
            c1 = al * g1 + w * da1 + b[3] * g0 + b[4] * g1 + b[5] * g2
            c2 = al * g2 + w * da2 + b[6] * g0 + b[7] * g1 + b[8] * g2
            vj = vol_old[o]
            # l_ab = V_j u_a c_b
            l00 = vj * u0 * c0
            l01 = vj * u0 * c1
            l02 = vj * u0 * c2
            l10 = vj * u1 * c0
            l11 = vj * u1 * c1
            l12 = vj * u1 * c2
            l20 = vj * u2 * c0
            l21 = vj * u2 * c1
            l22 = vj * u2 * c2
            # E_ab = l_ab - DT1/2 sum_k l_ka l_kb
            e0 += l00 - half * (l00 * l00 + l10 * l10 + l20 * l20)
            e1 += l11 - half * (l01 * l01 + l11 * l11 + l21 * l21)
            e2 += l22 - half * (l02 * l02 + l12 * l12 + l22 * l22)
            e3 += l01 - half * (l00 * l01 + l10 * l11 + l20 * l21)
            e4 += l12 - half * (l01 * l02 + l11 * l12 + l21 * l22)
            e5 += l02 - half * (l00 * l02 + l10 * l12 + l20 * l22)
            e6 += l10 - half * (l01 * l00 + l11 * l10 + l21 * l20)
            e7 += l21 - half * (l02 * l01 + l12 * l11 + l22 * l21)
            e8 += l20 - half * (l00 * l02 + l10 * l12 + l20 * l22)
            # rot: V_j (v_i - v_j) x G = -V_j u x c
            rx -= vj * (u1 * c2 - u2 * c1)
            ry -= vj * (u2 * c0 - u0 * c2)
            rz -= vj * (u0 * c1 - u1 * c0)
            mu = hij * (u0 * d0 + u1 * d1 + u2 * d2) / (r2 + 0.01 * hij * hij)
            if mu > mum:
                mum = mu
        grad_v[i, 0] = e0
        grad_v[i, 1] = e1
        grad_v[i, 2] = e2
        grad_v[i, 3] = e3
        grad_v[i, 4] = e4
        grad_v[i, 5] = e5
        grad_v[i, 6] = e6
        grad_v[i, 7] = e7
        grad_v[i, 8] = e8
        dv = e0 + e1 + e2
        divv[i] = dv
        rotv[i] = np.sqrt(rx * rx + ry * ry + rz * rz)
        mumax[i] = mum
        r = rho_old[i] * (1.0 - dv * dt1)
        rho[i] = r if r > 1e-20 else 1e-20
