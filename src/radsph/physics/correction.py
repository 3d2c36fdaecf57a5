"""Kernel correction, Order -1 / 0 / 1 (radioss_sph_inout.md 2.6).

For every active ``i`` over its true neighbours ``j`` (ghosts included), with
``V_j = m_j / rho_j`` (current density) and ``g = grad_i W_ij``:

* Order -1: ``alpha = 1``, ``grad alpha = 0``, ``B = 0``.
* Order 0 (Shepard): ``S_i = V_i W(0, h_i) + sum_j V_j W_ij``, ``alpha_i = 1/S_i``,
  ``grad alpha_i = -alpha_i^2 sum_j V_j g``.
* Order 1: ``L_ab = sum_j V_j g_a (x_i - x_j)_b``, ``B_i = -L^-1`` (adjugate/determinant),
  ``alpha = 0``, ``grad alpha = 0``.  A singular ``L`` (``|det L| < 1e-8``, an isolated
  particle) falls back to Order -1.  The accumulators are zeroed first (decisions.md,
  defect 3); the smoothing coefficients ``WACOMP(2:4)`` are not formed because Order 1
  gives ``alpha = 0`` and so no smoothing.

The corrected gradient used everywhere is ``G_i = alpha_i g + W grad alpha_i + B_i g``
(B = 0 for orders -1 and 0).  Units: alpha [-], grad alpha [L^-1], B [-].
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kernel import FASTMATH, kernel_self
from .pairs import BLOCK, buffered_pair, gather_neighbours

DET_MIN = 1e-8


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def correction_kernel(nbr_start, nbr_end, nbr, rec, active, part, order_tab, nmax, alpha, dalpha,
                      bmat):
    """Neighbours read from the density records ``rec`` (density.py: x, v, h, V; V = 0 on
    inactive rows), packed with the current volumes ``m/rho``; ``nmax`` bounds a
    particle's neighbour count (blocks and buffer: pairs.py)."""
    n = alpha.shape[0]
    for blk in prange((n + BLOCK - 1) // BLOCK):
        buf = np.empty((8, max(nmax, 1)))
        jbuf = np.empty(max(nmax, 1), np.int64)
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if active[i] != 1:
                continue
            order = order_tab[part[i]]
            if dalpha.shape[0] == n:   # (else one shared zero row: no Order 0 part)
                for a in range(3):
                    dalpha[i, a] = 0.0
            if bmat.shape[0] == n:   # (else one shared zero row: no Order 1 part, backend)
                for a in range(9):
                    bmat[i, a] = 0.0
            alpha[i] = 1.0
            if order < 0:
                continue
            m = gather_neighbours(nbr_start, nbr_end, nbr, rec, i, buf, jbuf, 0)
            if order == 0:
                s = 0.0
                g0 = 0.0
                g1 = 0.0
                g2 = 0.0
                for k in range(m):
                    d0, d1, d2, _, _, _, _, _, w, dw = buffered_pair(buf, k)
                    vj = buf[7, k]
                    s += vj * w
                    g0 += vj * dw * d0
                    g1 += vj * dw * d1
                    g2 += vj * dw * d2
                al = 1.0 / (rec[i, 7] * kernel_self(rec[i, 6]) + s)
                alpha[i] = al
                dalpha[i, 0] = -al * al * g0
                dalpha[i, 1] = -al * al * g1
                dalpha[i, 2] = -al * al * g2
                continue
            l00 = 0.0
            l01 = 0.0
            l02 = 0.0
            l10 = 0.0
            l11 = 0.0
            l12 = 0.0
            l20 = 0.0
            l21 = 0.0
            l22 = 0.0
            for k in range(m):
                d0, d1, d2, _, _, _, _, _, w, dw = buffered_pair(buf, k)
                f = buf[7, k] * dw
                l00 += f * d0 * d0
                l01 += f * d0 * d1
                l02 += f * d0 * d2
                l10 += f * d1 * d0
                l11 += f * d1 * d1
                l12 += f * d1 * d2
                l20 += f * d2 * d0
                l21 += f * d2 * d1
                l22 += f * d2 * d2
            c00 = l11 * l22 - l12 * l21
            c01 = l12 * l20 - l10 * l22
            c02 = l10 * l21 - l11 * l20
            det = l00 * c00 + l01 * c01 + l02 * c02
            if abs(det) < DET_MIN:
                continue   # isolated particle: raw kernel
            inv = -1.0 / det   # B = -L^-1 = -adj(L)^T / det
            alpha[i] = 0.0
            bmat[i, 0] = inv * c00
            bmat[i, 1] = inv * (l02 * l21 - l01 * l22)
            bmat[i, 2] = inv * (l01 * l12 - l02 * l11)
            bmat[i, 3] = inv * c01
            bmat[i, 4] = inv * (l00 * l22 - l02 * l20)
            bmat[i, 5] = inv * (l02 * l10 - l00 * l12)
            bmat[i, 6] = inv * c02
            bmat[i, 7] = inv * (l01 * l20 - l00 * l21)
            bmat[i, 8] = inv * (l00 * l11 - l01 * l10)
