"""Per-cycle array updates of the cycle: a = F/m, leapfrog update, energy sums, NaN check.

radioss_sph_inout.md 2.13: ``v^{n+1/2} = v^{n-1/2} + a DT12``, ``x^{n+1} = x^n + v^{n+1/2} DT2``.
Sums are serial loops in row order, so they do not depend on the thread count; the
parallel loops write one row each or search with an order-independent result.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def acceleration_from_force(a, mass, active):
    """a = F / m on active rows [L T^-2]; 0 on inactive rows."""
    for i in prange(a.shape[0]):
        if active[i] == 1:
            inv = 1.0 / mass[i]
            for k in range(3):
                a[i, k] *= inv
        else:
            for k in range(3):
                a[i, k] = 0.0


@njit(parallel=True, cache=True)
def leapfrog(x, v, a, active, dt12, dt2):
    """v += a DT12, then x += v DT2, on active rows."""
    for i in prange(x.shape[0]):
        if active[i] == 1:
            for k in range(3):
                v[i, k] += a[i, k] * dt12
                x[i, k] += v[i, k] * dt2


@njit(cache=True)
def kinetic_energy_mid(v, a, mass, active, dt1):
    """Sum of 1/2 m |v + a DT1/2|^2 over active rows (the Radioss listing value) [energy]."""
    e = 0.0
    for i in range(v.shape[0]):
        if active[i] == 1:
            s = 0.0
            for k in range(3):
                w = v[i, k] + 0.5 * dt1 * a[i, k]
                s += w * w
            e += 0.5 * mass[i] * s
    return e


@njit(cache=True)
def power_of(v, mass, active, g):
    """Sum of m g . v over active rows [energy / time] (work rate of a uniform body force)."""
    p = 0.0
    for i in range(v.shape[0]):
        if active[i] == 1:
            p += mass[i] * (g[0] * v[i, 0] + g[1] * v[i, 1] + g[2] * v[i, 2])
    return p


@njit(parallel=True, cache=True)
def state_is_finite(active, x, v, a, rho, h, eint, sig):
    """True when every active row has finite x, v, a, rho, h, eint and sig: one parallel
    pass without a branch per value (``value * 0`` is 0 for a finite value, NaN for NaN or
    infinity), for the check of every cycle; ``first_non_finite`` then names the array."""
    n = active.shape[0]
    nblk = (n + 1023) // 1024
    ok = np.ones(max(nblk, 1), np.uint8)
    for b in prange(nblk):
        s = 0.0
        for i in range(b * 1024, min(n, b * 1024 + 1024)):
            if active[i] != 1:
                continue
            t = rho[i] * 0.0 + h[i] * 0.0 + eint[i] * 0.0
            for k in range(3):
                t += x[i, k] * 0.0 + v[i, k] * 0.0 + a[i, k] * 0.0
            for k in range(6):
                t += sig[i, k] * 0.0
            s += t
        ok[b] = 1 if s == 0.0 else 0
    for b in range(ok.shape[0]):
        if ok[b] == 0:
            return False
    return True


@njit(parallel=True, cache=True)
def first_non_finite(arr2d, active):
    """Row of the first active row of a (N, k) array holding NaN or infinity, or -1.  Blocks
    of rows are searched in parallel; the smallest hit wins, whatever the thread count."""
    n = arr2d.shape[0]
    nblk = (n + 1023) // 1024
    hit = np.full(max(nblk, 1), -1, np.int64)
    for b in prange(nblk):
        for i in range(b * 1024, min(n, b * 1024 + 1024)):
            if active[i] != 1:
                continue
            bad = False
            for k in range(arr2d.shape[1]):
                bad = bad or not np.isfinite(arr2d[i, k])
            if bad:
                hit[b] = i
                break
    for b in range(nblk):
        if hit[b] >= 0:
            return hit[b]
    return -1


@njit(parallel=True, cache=True)
def nodal_acceleration(a, mass, rows):
    """a = F / m on the nodes ``rows`` with mass, 0 on the others [L T^-2]."""
    for q in prange(rows.shape[0]):
        i = rows[q]
        m = mass[i]
        for k in range(3):
            a[i, k] = a[i, k] / m if m > 0.0 else 0.0


@njit(parallel=True, cache=True)
def add_to_active(a, active, g):
    """a += g on every active row [L T^-2] (a /GRAV on all nodes)."""
    for i in prange(a.shape[0]):
        if active[i] == 1:
            for k in range(3):
                a[i, k] += g[k]


@njit(cache=True)
def non_finite_rows(arr2d, active, out):
    """Write up to ``out.shape[0]`` active rows with NaN/inf into ``out``; return the count."""
    n = 0
    for i in range(arr2d.shape[0]):
        if active[i] == 1 and n < out.shape[0]:
            for k in range(arr2d.shape[1]):
                if not np.isfinite(arr2d[i, k]):
                    out[n] = i
                    n += 1
                    break
    return n
