"""The neighbour buffer of the pair loops (correction, density, forces).

The pair kernels work on blocks of ``BLOCK`` particles.  For each particle the active
neighbours' records are first copied into a small buffer with one row per field, then a
loop without branches sums over the buffer, which the compiler turns into SIMD code.  A
particle's sum order depends only on its own neighbour list, never on the thread that runs
its block, so results stay bit-identical for any thread count.

Rows 0-7 of the buffer, from records whose slots 0-7 are ``x(3) v(3) h V`` (density.py and
forces.py records)::

    0-2  d = x_i - x_j   [L]        3-5  u = v_i - v_j   [L/T]
    6    h_ij = (h_i + h_j)/2 [L]   7    V_j (0 marks an inactive row, never copied)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernel import kernel_w_dw_flat

BLOCK = 64


@njit(cache=True, inline="always")
def gather_neighbours(nbr_start, nbr_end, nbr, rec, i, buf, jbuf, extra):
    """Copy rows 0-7 of the active neighbours of ``i`` into the columns of ``buf``, and
    record fields ``8 .. 7 + extra`` as they are into rows ``8 .. 7 + extra`` (the force
    records' sw c rho m: one pass over the neighbours' records), their indices into
    ``jbuf``; return their number.  Rows deactivated after the classification (``V = 0``)
    are left out, as if not listed."""
    xi0 = rec[i, 0]
    xi1 = rec[i, 1]
    xi2 = rec[i, 2]
    vi0 = rec[i, 3]
    vi1 = rec[i, 4]
    vi2 = rec[i, 5]
    hi = rec[i, 6]
    m = 0
    for p in range(nbr_start[i], nbr_end[i]):
        j = nbr[p]
        if rec[j, 7] == 0.0:
            continue
        buf[0, m] = xi0 - rec[j, 0]
        buf[1, m] = xi1 - rec[j, 1]
        buf[2, m] = xi2 - rec[j, 2]
        buf[3, m] = vi0 - rec[j, 3]
        buf[4, m] = vi1 - rec[j, 4]
        buf[5, m] = vi2 - rec[j, 5]
        buf[6, m] = 0.5 * (hi + rec[j, 6])
        buf[7, m] = rec[j, 7]
        for f in range(8, 8 + extra):
            buf[f, m] = rec[j, f]
        jbuf[m] = j
        m += 1
    return m


@njit(cache=True, inline="always")
def shared_row(arr, i):
    """Row of particle ``i`` in ``arr``, or row 0 when ``arr`` is one row shared by every
    particle (the zero B of decks without Order 1, the zero grad alpha of decks without
    Order 0: CpuBackend)."""
    return min(np.int64(i), arr.shape[0] - 1)


@njit(cache=True, inline="always")
def gradient_matrix(al, bmat, i):
    """``alpha_i I + B_i`` (row-major 9-tuple), the matrix of the corrected gradient
    ``G_i = (alpha_i I + B_i) g + W grad alpha_i`` (correction.py).  ``bmat`` may be one
    shared zero row, when no part uses Order 1 (CpuBackend): row ``min(i, 0)`` is read."""
    ib = shared_row(bmat, i)
    return (al + bmat[ib, 0], bmat[ib, 1], bmat[ib, 2],
            bmat[ib, 3], al + bmat[ib, 4], bmat[ib, 5],
            bmat[ib, 6], bmat[ib, 7], al + bmat[ib, 8])


@njit(cache=True, inline="always", error_model="numpy")
def buffered_pair(buf, k):
    """``(d, u, h_ij, r^2, W, W'/r)`` of buffer column ``k`` (kernel.py)."""
    d0 = buf[0, k]
    d1 = buf[1, k]
    d2 = buf[2, k]
    hij = buf[6, k]
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    w, dw = kernel_w_dw_flat(np.sqrt(r2), hij)
    return d0, d1, d2, buf[3, k], buf[4, k], buf[5, k], hij, r2, w, dw
