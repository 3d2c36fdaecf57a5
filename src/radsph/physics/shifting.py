"""Particle shifting (a radsph extension, not in Radioss: ``/SPH/SHIFT``).

A Lagrangian particle arrangement that a shear flow stretches (the fluid a uniform inlet
feeds into a channel) loses the near-isotropy that the SPH sums rely on; the zeroth moment
``sum_j V_j grad_i W_ij`` no longer vanishes and the pressure force gains a spurious part.
Shifting moves every particle a little, each cycle, down the gradient of the particle
concentration ``C_i = sum_j V_j W_ij`` (Fickian shifting, with the tensile-instability
term of the delta-plus form)::

    grad C_i = sum_j V_j (1 + R (W_ij / W(dx_i, h_i))^4) grad_i W_ij          [1/L]
    dr_i     = -A (2 h_i)^2 grad C_i,   |dr_i| <= DRMAX h_i                     [L]
    v_i     += (grad v)_i . dr_i,       (grad v)_ab = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b

with ``dx_i = V_i^(1/3)``.  The velocity is carried to the new position by its first-order
Taylor expansion, so the shift moves the particles and not the flow.  A particle is not
shifted when it is inactive, in an /SPH/INOUT zone (the condition drives it) or when its
kernel support is not full (``sum_j V_j W_ij + V_i W_ii < GAMMA_MIN``: a free surface).
For one particle displaced by ``e`` from a site of a cubic lattice (h = 1.3 dx) the shift
is ``dr = -3.4 A e`` (tests/physics/test_shifting.py), so ``0 < A <= 0.25`` relaxes the
arrangement without overshoot; A = 0.01 takes back 3 % of a displacement per cycle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kernel import FASTMATH, kernel_self, kernel_w
from .pairs import BLOCK, buffered_pair, gather_neighbours

R_TENSILE = 0.2     # weight of the (W / W(dx))^4 term
DRMAX = 0.05        # largest shift per cycle, in units of h_i
GAMMA_MIN = 0.9     # smallest kernel sum of a particle that is shifted


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def shift_kernel(nbr_start, nbr_end, nbr, rec, o_vv, active, zone, coef, nmax, dr, dv):
    """``dr`` [L] and ``dv`` [L/T] of every row (module docstring) from the force records
    ``rec`` (forces.pack_force_records: x v h V in slots 0-7; ``o_vv >= 0``: the slot of
    the viscous ghost velocity, used for grad v)."""
    n = dr.shape[0]
    for blk in prange((n + BLOCK - 1) // BLOCK):
        buf = np.empty((8, max(nmax, 1)))
        jbuf = np.empty(max(nmax, 1), np.int64)
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            for a in range(3):
                dr[i, a] = 0.0
                dv[i, a] = 0.0
            if active[i] != 1 or zone[i] != 0:
                continue
            m = gather_neighbours(nbr_start, nbr_end, nbr, rec, i, buf, jbuf, 0)
            hi = rec[i, 6]
            vi = rec[i, 7]
            dxi = vi ** (1.0 / 3.0)
            inv_wdx = 1.0 / kernel_w(dxi, hi)
            gam = vi * kernel_self(hi)
            c0 = 0.0
            c1 = 0.0
            c2 = 0.0
            for k in range(m):
                d0, d1, d2, u0, u1, u2, hij, r2, w, dw = buffered_pair(buf, k)
                vj = buf[7, k]
                gam += vj * w
                q = w * inv_wdx
                q2 = q * q
                f = vj * (1.0 + R_TENSILE * q2 * q2) * dw
                c0 += f * d0
                c1 += f * d1
                c2 += f * d2
                buf[6, k] = dw   # kept for the velocity loop (h_ij is not needed again)
            if gam < GAMMA_MIN:
                continue
            s = -coef * 4.0 * hi * hi
            e0 = s * c0
            e1 = s * c1
            e2 = s * c2
            size = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
            cap = DRMAX * hi
            if size > cap:
                e0 *= cap / size
                e1 *= cap / size
                e2 *= cap / size
            dr[i, 0] = e0
            dr[i, 1] = e1
            dr[i, 2] = e2
            # (grad v) . dr = sum_j V_j (v_j - v_i) (g_j . dr)
            o = o_vv if o_vv >= 0 else 3
            w0 = rec[i, o]
            w1 = rec[i, o + 1]
            w2 = rec[i, o + 2]
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            for k in range(m):
                j = jbuf[k]
                t = buf[7, k] * buf[6, k] * (buf[0, k] * e0 + buf[1, k] * e1 + buf[2, k] * e2)
                a0 += t * (rec[j, o] - w0)
                a1 += t * (rec[j, o + 1] - w1)
                a2 += t * (rec[j, o + 2] - w2)
            dv[i, 0] = a0
            dv[i, 1] = a1
            dv[i, 2] = a2


@njit(parallel=True, cache=True)
def apply_shift(x, v, dr, dv, active):
    """x += dr, v += dv on active rows."""
    for i in prange(x.shape[0]):
        if active[i] == 1:
            for a in range(3):
                x[i, a] += dr[i, a]
                v[i, a] += dv[i, a]
