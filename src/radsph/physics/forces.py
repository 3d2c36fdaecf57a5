"""Internal forces (radioss_sph_inout.md 2.9; ghosts: radioss_walls_outputs.md 1.5).

For every active ``i`` and true neighbour ``j`` (``g = grad_i W_ij``, ``h_ij = (h_i+h_j)/2``,
``V = m/rho`` with the current density):

    G_i = alpha_i g + W grad alpha_i + B_i g
    G_j = -alpha_j g + W grad alpha_j - B_j g            (ghost: grad alpha', R B R)
    F_i += V_i V_j (sig_i G_i - sig_j G_j)                                 stress
    mu  = min(0, h_ij (v_i - v_j).(x_i - x_j)/(r^2 + 0.01 h_ij^2)) (f_i + f_j)/2,
          f = |div v| / (|div v| + |rot v|)
    Pi  = (qa mu^2 - qb c_bar mu) 2/(rho_i + rho_j),   c_bar = (c_i + c_j)/2
    F_v = -m_i m_j Pi (G_i - G_j)/2,    F_i += F_v                         viscosity
    P_vis,i += min(0, F_v.(v_i - v_j)/2)     viscous power [M L^2 T^-3]
    Xi_Stab > 0: F_i += V_i V_j w^4 (S_i + S_j)/2 (R_i G_i - R_j G_j),  w = W_ij h_ij^3,
          R = -sum_k max(0, sigma_k) e_k e_k^T,  S = Xi_Stab / W1(dp)^4 (W1: kernel at H = 1,
          dp = min_j r/h_ij, or 2/3 without neighbour)

Morris laminar viscosity (LAW6 with ``nu > 0``, ``CpuBackend.morris_viscosity``, default;
a deviation from Radioss, docs/differences_from_radioss.md; Morris et al. 1997)::

    mu  = rho nu                                     dynamic viscosity [M L^-1 T^-1]
    K   = m_i m_j (mu_i + mu_j)/(rho_i rho_j) (x_ij.g)/(r^2 + 0.01 h_ij^2)   (<= 0) [M T^-1]
    F_i += K (v_i - v'_j)                             v'_j: ghost -v (TIED), R v (SLIDE)
    P_mv,i += K |v_i - v'_j|^2 / 2                    viscous power (<= 0) [M L^2 T^-3]

and the stress of such a row enters ``F_i`` with its spherical part ``-P I`` only (the
deviatoric stress stays in ``sig`` for the outputs).  ``sum_i F_i.v_i = sum_i P_mv,i``
without walls; with -v or R v ghosts the mirrored pairs conserve energy too.

Wall reactions: for every ghost neighbour ``j'`` the kernels also add ``-F_{i <- j'}`` to
``wall[block of i, image of j']``, the force of the fluid on that mirror image, pair by
pair in a loop of their own (``wall_pair_force``, ``ghost_pairs_general``) so that the sums
of ``F_i`` keep their order and their bits; the backend turns the images into planes.
When an output asks for it (``/ANIM/VECT/CONT``), the same loop adds the normal part of
each ghost force to the row's wall force ``cont[i] += sum_k (F_{i <- j'}.n_k) n_k``
(planes ``k`` of the ghost's image), whose sum over the rows is minus the planes' normal
reactions.

``qa``, ``qb`` are the means of the two particles' part values (equal within a part; the
mean keeps the pair force antisymmetric across parts).  Output: forces [M L T^-2]
(``state.a`` is overwritten, not divided by m).  ``vol`` = m/rho and the switch ``sw`` = f
are passed precomputed (``switch_and_volume``).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kernel import FASTMATH, kernel_w, kernel_w_dw
from .neighbours import first_ghost
from .pairs import BLOCK, buffered_pair, gather_neighbours, gradient_matrix, shared_row


@njit(parallel=True, cache=True, error_model="numpy")
def switch_and_volume(mass, rho, divv, rotv, active, vol, sw):
    """``vol = m/rho`` and ``f = |div v|/(|div v| + |rot v|)`` (0 when both vanish)."""
    for i in prange(mass.shape[0]):
        if active[i] != 1:
            vol[i] = 0.0
            sw[i] = 0.0
            continue
        vol[i] = mass[i] / rho[i]
        a = abs(divv[i])
        den = a + rotv[i]
        sw[i] = a / den if den > 0.0 else 0.0


@njit(parallel=True, cache=True, error_model="numpy")
def volume(mass, rho, active, vol):
    """``vol = m/rho`` on active rows (0 elsewhere)."""
    for i in prange(mass.shape[0]):
        vol[i] = mass[i] / rho[i] if active[i] == 1 else 0.0


@njit(cache=True)
def _eig_sym3(s, vals, vecs):
    """Jacobi eigen-decomposition of a Voigt symmetric 3x3 (fixed sweeps, deterministic)."""
    a = np.empty((3, 3))
    a[0, 0] = s[0]
    a[1, 1] = s[1]
    a[2, 2] = s[2]
    a[0, 1] = a[1, 0] = s[3]
    a[1, 2] = a[2, 1] = s[4]
    a[0, 2] = a[2, 0] = s[5]
    for p in range(3):
        for q in range(3):
            vecs[p, q] = 1.0 if p == q else 0.0
    for _sweep in range(30):
        off = a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2
        scale = a[0, 0] ** 2 + a[1, 1] ** 2 + a[2, 2] ** 2
        if off <= 1e-30 * scale or off == 0.0:
            break
        for p in range(2):
            for q in range(p + 1, 3):
                if a[p, q] == 0.0:
                    continue
                theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
                t = np.sign(theta) / (abs(theta) + np.sqrt(theta * theta + 1.0))
                if theta == 0.0:
                    t = 1.0
                cs = 1.0 / np.sqrt(t * t + 1.0)
                sn = t * cs
                for k in range(3):
                    akp = a[k, p]
                    akq = a[k, q]
                    a[k, p] = cs * akp - sn * akq
                    a[k, q] = sn * akp + cs * akq
                for k in range(3):
                    apk = a[p, k]
                    aqk = a[q, k]
                    a[p, k] = cs * apk - sn * aqk
                    a[q, k] = sn * apk + cs * aqk
                for k in range(3):
                    vkp = vecs[k, p]
                    vkq = vecs[k, q]
                    vecs[k, p] = cs * vkp - sn * vkq
                    vecs[k, q] = sn * vkp + cs * vkq
    for k in range(3):
        vals[k] = a[k, k]


@njit(parallel=True, cache=True, error_model="numpy")
def stab_tensor_kernel(sig, active, part, xi_tab, dpnear, rstab, sstab):
    """Tensile-stability stress ``R_i`` (Voigt) and factor ``S_i`` (spstab.F)."""
    n = sig.shape[0]
    for i in prange(n):
        for a in range(6):
            rstab[i, a] = 0.0
        sstab[i] = 0.0
        xi = xi_tab[part[i]]
        if active[i] != 1 or xi <= 0.0:
            continue
        vals = np.empty(3)
        vecs = np.empty((3, 3))
        _eig_sym3(sig[i], vals, vecs)
        for k in range(3):
            lam = -max(0.0, vals[k])
            e0 = vecs[0, k]
            e1 = vecs[1, k]
            e2 = vecs[2, k]
            rstab[i, 0] += lam * e0 * e0
            rstab[i, 1] += lam * e1 * e1
            rstab[i, 2] += lam * e2 * e2
            rstab[i, 3] += lam * e0 * e1
            rstab[i, 4] += lam * e1 * e2
            rstab[i, 5] += lam * e0 * e2
        dp = dpnear[i] if dpnear[i] > 0.0 else 2.0 / 3.0
        w1 = kernel_w(dp, 1.0)
        sstab[i] = xi / (w1 * w1 * w1 * w1)


@njit(cache=True, inline="always")
def stress_times(s, g0, g1, g2):
    """``s . g`` for a symmetric tensor in Voigt order ``xx yy zz xy yz xz`` (an array row
    or a 6-tuple)."""
    return (s[0] * g0 + s[3] * g1 + s[5] * g2,
            s[3] * g0 + s[1] * g1 + s[4] * g2,
            s[5] * g0 + s[4] * g1 + s[2] * g2)


@njit(cache=True, inline="always")
def row_stress(sig, i, spherical):
    """Stress of row ``i`` as the force uses it (Voigt 6-tuple): its spherical part only
    for a Morris LAW6 part (``spherical``)."""
    s0, s1, s2, s3, s4, s5 = sig[i, 0], sig[i, 1], sig[i, 2], sig[i, 3], sig[i, 4], sig[i, 5]
    if spherical:
        s0 = (s0 + s1 + s2) / 3.0
        return s0, s0, s0, 0.0, 0.0, 0.0
    return s0, s1, s2, s3, s4, s5


@njit(cache=True, inline="always", error_model="numpy")
def morris_factor(mi, mj, mui, muj, rhoi, rhoj, dw, r2, hij):
    """``K = m_i m_j (mu_i + mu_j)/(rho_i rho_j) (W'/r) r^2/(r^2 + 0.01 h_ij^2)`` [M T^-1]."""
    return mi * mj * (mui + muj) / (rhoi * rhoj) * dw * r2 / (r2 + 0.01 * hij * hij)


@njit(cache=True, inline="always", error_model="numpy")
def viscosity_factor(mu, qa, qb, cb, rhoi, rhoj, mi, mj):
    """``-m_i m_j Pi / 2`` with ``Pi = (qa mu^2 - qb c_bar mu) 2/(rho_i + rho_j)``, ``mu``
    the switched ``mu_ij`` (<= 0): the artificial viscous force is this times
    ``G_i - G_j``."""
    pi_ij = (qa * mu * mu - qb * cb * mu) * 2.0 / (rhoi + rhoj)
    return -0.5 * mi * mj * pi_ij


@njit(cache=True, inline="always", error_model="numpy")
def general_gradients(g0, g1, g2, w, gm, dai0, dai1, dai2, aj, da, hb, bj):
    """Corrected gradients of a pair (``g = grad_i W``, ``gm = alpha_i I + B_i``):
    ``G_i = gm g + W grad alpha_i`` and ``G_j = W grad alpha_j - alpha_j g - B_j g`` (the
    last term only where ``hb``, the neighbour's B not zero)."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = gm
    gi0 = m00 * g0 + m01 * g1 + m02 * g2 + w * dai0
    gi1 = m10 * g0 + m11 * g1 + m12 * g2 + w * dai1
    gi2 = m20 * g0 + m21 * g1 + m22 * g2 + w * dai2
    gj0 = w * da[0] - aj * g0
    gj1 = w * da[1] - aj * g1
    gj2 = w * da[2] - aj * g2
    if hb != 0:
        gj0 -= bj[0] * g0 + bj[1] * g1 + bj[2] * g2
        gj1 -= bj[3] * g0 + bj[4] * g1 + bj[5] * g2
        gj2 -= bj[6] * g0 + bj[7] * g1 + bj[8] * g2
    return gi0, gi1, gi2, gj0, gj1, gj2


@njit(cache=True, inline="always")
def wall_contact_force(cont, i, pm, f0, f1, f2):
    """``cont[i] += pm f`` [M L T^-2]: the normal part ``sum_k (f.n_k) n_k`` of the force
    ``f`` of one ghost on particle ``i``, ``pm = sum_k n_k n_k^T`` over the planes of the
    ghost's image (``ghosts.normal_projectors``)."""
    cont[i, 0] += pm[0, 0] * f0 + pm[0, 1] * f1 + pm[0, 2] * f2
    cont[i, 1] += pm[1, 0] * f0 + pm[1, 1] * f1 + pm[1, 2] * f2
    cont[i, 2] += pm[2, 0] * f0 + pm[2, 1] * f1 + pm[2, 2] * f2


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def ghost_pairs_general(i, blk, n, nbr_start, nbr_end, nbr, x, v, gx, gv, gowner, h, rho, mass,
                        vol, sw, c, alpha, dalpha, bmat, has_b, sig, gdalpha, gb, gsig, part,
                        qa_tab, qb_tab, active, use_stab, rstab, grstab, sstab, nu_tab, gvm,
                        use_morris, gimage, wall, proj, cont):
    """``wall[blk, m] -= F_{i <- j'}`` for every ghost neighbour ``j'`` of row ``i``: the
    pair terms of ``forces_kernel`` (stress, Morris, Xi_Stab, artificial viscosity) for one
    pair at a time; with a ``cont`` of n rows also ``cont[i] += proj[m] F_{i <- j'}``
    (``wall_contact_force``)."""
    si = row_stress(sig, i, nu_tab[part[i]] > 0.0)
    mui = rho[i] * nu_tab[part[i]]
    al = alpha[i]
    gm = gradient_matrix(al, bmat, i)
    ia = shared_row(dalpha, i)
    vi = vol[i]
    for p in range(first_ghost(nbr, nbr_start[i], nbr_end[i], n), nbr_end[i]):
        gg = nbr[p] - n   # the true neighbours are ascending: real rows, then ghosts
        o = gowner[gg]
        if active[o] != 1:
            continue
        d0 = x[i, 0] - gx[gg, 0]
        d1 = x[i, 1] - gx[gg, 1]
        d2 = x[i, 2] - gx[gg, 2]
        u0 = v[i, 0] - gv[gg, 0]
        u1 = v[i, 1] - gv[gg, 1]
        u2 = v[i, 2] - gv[gg, 2]
        r2 = d0 * d0 + d1 * d1 + d2 * d2
        hij = 0.5 * (h[i] + h[o])
        w, dw = kernel_w_dw(np.sqrt(r2), hij)
        gi0, gi1, gi2, gj0, gj1, gj2 = general_gradients(
            dw * d0, dw * d1, dw * d2, w, gm, dalpha[ia, 0], dalpha[ia, 1], dalpha[ia, 2],
            alpha[o], gdalpha[gg], has_b[o], gb[min(gg, gb.shape[0] - 1)])
        vv = vi * vol[o]
        sj = gsig[gg]
        nuj = nu_tab[part[o]]
        if nuj > 0.0:
            sp = (sj[0] + sj[1] + sj[2]) / 3.0
            c0 = sp * gj0
            c1 = sp * gj1
            c2 = sp * gj2
        else:
            c0, c1, c2 = stress_times(sj, gj0, gj1, gj2)
        a0, a1, a2 = stress_times(si, gi0, gi1, gi2)
        f0 = vv * (a0 - c0)
        f1 = vv * (a1 - c1)
        f2 = vv * (a2 - c2)
        if use_morris:
            km = morris_factor(mass[i], mass[o], mui, rho[o] * nuj, rho[i], rho[o], dw, r2, hij)
            f0 += km * (v[i, 0] - gvm[gg, 0])
            f1 += km * (v[i, 1] - gvm[gg, 1])
            f2 += km * (v[i, 2] - gvm[gg, 2])
        if use_stab:
            ss = 0.5 * (sstab[i] + sstab[o])
            if ss > 0.0:
                ww = w * hij * hij * hij
                ww = ww * ww
                k = vv * ww * ww * ss
                a0, a1, a2 = stress_times(rstab[i], gi0, gi1, gi2)
                c0, c1, c2 = stress_times(grstab[gg], gj0, gj1, gj2)
                f0 += k * (a0 - c0)
                f1 += k * (a1 - c1)
                f2 += k * (a2 - c2)
        mu = hij * (u0 * d0 + u1 * d1 + u2 * d2) / (r2 + 0.01 * hij * hij)
        if mu < 0.0:
            kv = viscosity_factor(mu * (0.5 * (sw[i] + sw[o])),
                                  0.5 * (qa_tab[part[i]] + qa_tab[part[o]]),
                                  0.5 * (qb_tab[part[i]] + qb_tab[part[o]]), 0.5 * (c[i] + c[o]),
                                  rho[i], rho[o], mass[i], mass[o])
            f0 += kv * (gi0 - gj0)
            f1 += kv * (gi1 - gj1)
            f2 += kv * (gi2 - gj2)
        img = gimage[gg]
        wall[blk, img, 0] -= f0
        wall[blk, img, 1] -= f1
        wall[blk, img, 2] -= f2
        if cont.shape[0] > 0:
            wall_contact_force(cont, i, proj[img], f0, f1, f2)


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def forces_kernel(nbr_start, nbr_end, nbr, x, v, gx, gv, gowner, h, rho, mass, vol, sw, c,
                  alpha, dalpha, bmat, has_b, sig, gdalpha, gb, gsig, part, qa_tab, qb_tab,
                  active, use_stab, rstab, grstab, sstab, nu_tab, gvm, use_morris, force,
                  pvis, pmv, gimage, wall, proj, cont):
    """``sig_i`` and ``R_i`` are applied once to the sums of their gradients
    (``F_i = sig_i sum vv G_i - sum vv sig_j G_j``); ``has_b[j]`` = 1 when ``B_j`` is not
    zero (Order 1), so Order -1/0 neighbours skip the matrix product.

    ``nu_tab[part] > 0`` marks the LAW6 parts of the Morris viscosity: their stress enters
    with its spherical part only; ``gv`` are the ghost velocities of the artificial viscosity,
    ``gvm`` those of the Morris term; ``pmv`` its power (<= 0).  ``wall[blk, m]``: the
    force of the rows of block ``blk`` (``BLOCK`` rows) on the ghosts of image ``m``
    (``forces_records_kernel``), from a second loop over the row's ghosts that leaves the
    sums of the first one as they were; ``cont``: as in ``forces_records_kernel``."""
    n = x.shape[0]
    n_img = wall.shape[1]
    for blk in prange((n + BLOCK - 1) // BLOCK):
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            force[i, 0] = 0.0
            force[i, 1] = 0.0
            force[i, 2] = 0.0
            if cont.shape[0] > 0:
                cont[i, 0] = 0.0
                cont[i, 1] = 0.0
                cont[i, 2] = 0.0
            pvis[i] = 0.0
            pmv[i] = 0.0
            if active[i] != 1:
                continue
            # sums: sum vv G_i (t), sum vv sig_j G_j (q), stab sum k G_i (ts), sum k R_j G_j (qs),
            # viscous force (fv)
            t0 = 0.0
            t1 = 0.0
            t2 = 0.0
            q0 = 0.0
            q1 = 0.0
            q2 = 0.0
            ts0 = 0.0
            ts1 = 0.0
            ts2 = 0.0
            qs0 = 0.0
            qs1 = 0.0
            qs2 = 0.0
            fv0 = 0.0
            fv1 = 0.0
            fv2 = 0.0
            pw = 0.0
            fm0 = 0.0
            fm1 = 0.0
            fm2 = 0.0
            pm = 0.0
            mui = rho[i] * nu_tab[part[i]]
            vi = vol[i]
            al = alpha[i]
            gm = gradient_matrix(al, bmat, i)
            ia = shared_row(dalpha, i)
            dai0 = dalpha[ia, 0]
            dai1 = dalpha[ia, 1]
            dai2 = dalpha[ia, 2]
            qai = qa_tab[part[i]]
            qbi = qb_tab[part[i]]
            swi = sw[i]
            hi = h[i]
            ci = c[i]
            rhoi = rho[i]
            mi = mass[i]
            xi0 = x[i, 0]
            xi1 = x[i, 1]
            xi2 = x[i, 2]
            vi0 = v[i, 0]
            vi1 = v[i, 1]
            vi2 = v[i, 2]
            ssi = sstab[i]
            for p in range(nbr_start[i], nbr_end[i]):
                j = nbr[p]
                if j < n:
                    o = j
                    d0 = xi0 - x[j, 0]
                    d1 = xi1 - x[j, 1]
                    d2 = xi2 - x[j, 2]
                    u0 = vi0 - v[j, 0]
                    u1 = vi1 - v[j, 1]
                    u2 = vi2 - v[j, 2]
                    um0 = u0
                    um1 = u1
                    um2 = u2
                    da = dalpha[shared_row(dalpha, j)]
                    bj = bmat[shared_row(bmat, j)]
                    sj = sig[j]
                    rj = rstab[j]
                else:
                    g = j - n
                    o = gowner[g]
                    d0 = xi0 - gx[g, 0]
                    d1 = xi1 - gx[g, 1]
                    d2 = xi2 - gx[g, 2]
                    u0 = vi0 - gv[g, 0]
                    u1 = vi1 - gv[g, 1]
                    u2 = vi2 - gv[g, 2]
                    um0 = vi0 - gvm[g, 0]
                    um1 = vi1 - gvm[g, 1]
                    um2 = vi2 - gvm[g, 2]
                    da = gdalpha[g]
                    bj = gb[min(g, gb.shape[0] - 1)]
                    sj = gsig[g]
                    rj = grstab[g]
                if active[o] != 1:
                    continue
                r2 = d0 * d0 + d1 * d1 + d2 * d2
                hij = 0.5 * (hi + h[o])
                w, dw = kernel_w_dw(np.sqrt(r2), hij)
                gi0, gi1, gi2, gj0, gj1, gj2 = general_gradients(
                    dw * d0, dw * d1, dw * d2, w, gm, dai0, dai1, dai2, alpha[o], da, has_b[o], bj)
                vv = vi * vol[o]
                t0 += vv * gi0
                t1 += vv * gi1
                t2 += vv * gi2
                nuj = nu_tab[part[o]]
                if nuj > 0.0:   # Morris LAW6: spherical stress only
                    sp = (sj[0] + sj[1] + sj[2]) / 3.0
                    q0 += vv * (sp * gj0)
                    q1 += vv * (sp * gj1)
                    q2 += vv * (sp * gj2)
                else:
                    c0, c1, c2 = stress_times(sj, gj0, gj1, gj2)
                    q0 += vv * c0
                    q1 += vv * c1
                    q2 += vv * c2
                if use_morris:
                    km = morris_factor(mi, mass[o], mui, rho[o] * nuj, rhoi, rho[o], dw, r2, hij)
                    fm0 += km * um0
                    fm1 += km * um1
                    fm2 += km * um2
                    pm += 0.5 * km * (um0 * um0 + um1 * um1 + um2 * um2)
                if use_stab:
                    ss = 0.5 * (ssi + sstab[o])
                    if ss > 0.0:
                        ww = w * hij * hij * hij
                        ww = ww * ww
                        k = vv * ww * ww * ss
                        ts0 += k * gi0
                        ts1 += k * gi1
                        ts2 += k * gi2
                        c0, c1, c2 = stress_times(rj, gj0, gj1, gj2)
                        qs0 += k * c0
                        qs1 += k * c1
                        qs2 += k * c2
                mu = hij * (u0 * d0 + u1 * d1 + u2 * d2) / (r2 + 0.01 * hij * hij)
                if mu < 0.0:
                    k = viscosity_factor(mu * (0.5 * (swi + sw[o])), 0.5 * (qai + qa_tab[part[o]]),
                                         0.5 * (qbi + qb_tab[part[o]]), 0.5 * (ci + c[o]),
                                         rhoi, rho[o], mi, mass[o])
                    e0 = k * (gi0 - gj0)
                    e1 = k * (gi1 - gj1)
                    e2 = k * (gi2 - gj2)
                    fv0 += e0
                    fv1 += e1
                    fv2 += e2
                    pp = 0.5 * (e0 * u0 + e1 * u1 + e2 * u2)
                    if pp < 0.0:
                        pw += pp
            if n_img > 0:
                ghost_pairs_general(i, blk, n, nbr_start, nbr_end, nbr, x, v, gx, gv, gowner, h,
                                    rho, mass, vol, sw, c, alpha, dalpha, bmat, has_b, sig,
                                    gdalpha, gb, gsig, part, qa_tab, qb_tab, active, use_stab,
                                    rstab, grstab, sstab, nu_tab, gvm, use_morris, gimage, wall,
                                    proj, cont)
            s0, s1, s2, s3, s4, s5 = row_stress(sig, i, nu_tab[part[i]] > 0.0)
            f0 = (s0 * t0 + s3 * t1 + s5 * t2) - q0 + fv0
            f1 = (s3 * t0 + s1 * t1 + s4 * t2) - q1 + fv1
            f2 = (s5 * t0 + s4 * t1 + s2 * t2) - q2 + fv2
            if use_morris:
                f0 += fm0
                f1 += fm1
                f2 += fm2
            if use_stab:
                r0 = rstab[i, 0]
                r1 = rstab[i, 1]
                r2 = rstab[i, 2]
                r3 = rstab[i, 3]
                r4 = rstab[i, 4]
                r5 = rstab[i, 5]
                f0 += (r0 * ts0 + r3 * ts1 + r5 * ts2) - qs0
                f1 += (r3 * ts0 + r1 * ts1 + r4 * ts2) - qs1
                f2 += (r5 * ts0 + r4 * ts1 + r2 * ts2) - qs2
            force[i, 0] = f0
            force[i, 1] = f1
            force[i, 2] = f2
            pvis[i] = pw
            pmv[i] = pm


# ----------------------------------------------------------------- gather-record fast path
#
# The force sum reads some twenty values of every neighbour.  Gathered from separate
# arrays that is some twelve cache misses per pair; packed first into one contiguous
# record per extended index (real rows, then ghosts) it is two or three cache lines.  The
# fast path covers Order -1 and 0 (B = 0 on every row) without Xi_Stab; Order 1 and Xi_Stab
# use ``forces_kernel``.  Both give the same sums up to rounding (tests/physics/test_forces.py).
#
# A record holds only the fields the deck needs (``force_record_layout``): 12 fixed slots
# x(3) v(3) h vol sw c rho m, then, where needed, qa qb (parts with different artificial
# viscosities), the stress (1 slot when every stress is spherical, else 6), alpha and
# grad alpha (some part with Order 0), mu (Morris) and the Morris ghost velocity (TIED
# walls, where it differs from the artificial-viscosity one).  The kernel's neighbour
# buffer keeps one fixed row per field (``BUF_*``) whatever the record.

RECORD_FIXED = 12
# rows of the neighbour buffer (after pairs.py rows 0-7 and 8-11 = sw c rho m)
BUF_Q, BUF_SIG, BUF_COR, BUF_MU, BUF_VV, BUF_ROWS = 12, 14, 20, 24, 25, 28
# entries of a layout: offsets in the record (-1: absent) and the stress slot count
LAY_Q, LAY_SIG, LAY_NSIG, LAY_COR, LAY_MU, LAY_VV = range(6)


def force_record_layout(uniform_q: bool, isotropic: bool, corrected: bool, morris: bool,
                        own_visc_velocity: bool) -> tuple[np.ndarray, int]:
    """``(layout, width)`` of the force records for these flags (module comment above)."""
    lay = np.full(6, -1, np.int64)
    w = RECORD_FIXED
    if not uniform_q:
        lay[LAY_Q], w = w, w + 2
    lay[LAY_SIG] = w
    lay[LAY_NSIG] = 1 if isotropic else 6
    w += int(lay[LAY_NSIG])
    if corrected:
        lay[LAY_COR], w = w, w + 4
    if morris:
        lay[LAY_MU], w = w, w + 1
        if own_visc_velocity:
            lay[LAY_VV], w = w, w + 3
    return lay, w


@njit(parallel=True, cache=True, error_model="numpy")
def pack_force_records(x, v, gx, gv, gowner, h, vol, sw, c, rho, mass, part, qa_tab, qb_tab,
                       sig, gsig, alpha, dalpha, gdalpha, nu_tab, gvm, lay, rec):
    """One record per extended index ``j`` (ghost ``j >= N``: its own x, v, sig, grad alpha,
    the owner's scalars), laid out by ``lay`` (``force_record_layout``).  ``vol`` is 0 on
    inactive rows and marks them in the record.  ``gv``: ghost velocity of the artificial
    viscosity, ``gvm`` of the Morris term (a real row's own v).  Rows of a Morris LAW6 part
    (``nu_tab[part] > 0``) carry the spherical part of their stress and ``mu = rho nu``
    (0 elsewhere).  With one stress slot it holds sig_xx, the spherical stress of every
    row then."""
    n = x.shape[0]
    o_q = lay[LAY_Q]
    o_s = lay[LAY_SIG]
    n_s = lay[LAY_NSIG]
    o_c = lay[LAY_COR]
    o_mu = lay[LAY_MU]
    o_vv = lay[LAY_VV]
    for j in prange(n + gx.shape[0]):
        # a real row reads its own arrays, a ghost its mirrored ones and its owner's scalars
        if j < n:
            o = np.int64(j)
            r = o
            xs, vs, ds, ws, ss = x, v, dalpha, v, sig
        else:
            r = np.int64(j - n)
            o = np.int64(gowner[r])
            xs, vs, ds, ws, ss = gx, gv, gdalpha, gvm, gsig
        for a in range(3):
            rec[j, a] = xs[r, a]
            rec[j, 3 + a] = vs[r, a]
        if o_c >= 0:
            ra = shared_row(ds, r)
            for a in range(3):
                rec[j, o_c + 1 + a] = ds[ra, a]
        if o_vv >= 0:
            for a in range(3):
                rec[j, o_vv + a] = ws[r, a]
        s0 = ss[r, 0]
        s1 = ss[r, 1]
        s2 = ss[r, 2]
        s3 = ss[r, 3]
        s4 = ss[r, 4]
        s5 = ss[r, 5]
        nu = nu_tab[part[o]]
        if o_mu >= 0:
            rec[j, o_mu] = rho[o] * nu
        if nu > 0.0:
            sp = (s0 + s1 + s2) / 3.0
            s0 = sp
            s1 = sp
            s2 = sp
            s3 = 0.0
            s4 = 0.0
            s5 = 0.0
        rec[j, o_s] = s0
        if n_s == 6:
            rec[j, o_s + 1] = s1
            rec[j, o_s + 2] = s2
            rec[j, o_s + 3] = s3
            rec[j, o_s + 4] = s4
            rec[j, o_s + 5] = s5
        rec[j, 6] = h[o]
        rec[j, 7] = vol[o]
        rec[j, 8] = sw[o]
        rec[j, 9] = c[o]
        rec[j, 10] = rho[o]
        rec[j, 11] = mass[o]
        if o_q >= 0:
            rec[j, o_q] = qa_tab[part[o]]
            rec[j, o_q + 1] = qb_tab[part[o]]
        if o_c >= 0:
            rec[j, o_c] = alpha[o]


@njit(cache=True, inline="always", error_model="numpy")
def buffered_gradients(buf, k, al, dai0, dai1, dai2, corrected):
    """``buffered_pair`` of column ``k`` and the corrected gradients of the pair on the
    record path (B = 0): ``G_i = alpha_i g + W grad alpha_i``, ``G_j = W grad alpha_j -
    alpha_j g`` (``-g`` without Order 0)."""
    d0, d1, d2, u0, u1, u2, hij, r2, w, dw = buffered_pair(buf, k)
    g0 = dw * d0
    g1 = dw * d1
    g2 = dw * d2
    gi0 = al * g0 + w * dai0
    gi1 = al * g1 + w * dai1
    gi2 = al * g2 + w * dai2
    if corrected:
        aj = buf[BUF_COR, k]
        gj0 = w * buf[BUF_COR + 1, k] - aj * g0
        gj1 = w * buf[BUF_COR + 2, k] - aj * g1
        gj2 = w * buf[BUF_COR + 3, k] - aj * g2
    else:
        gj0 = -g0
        gj1 = -g1
        gj2 = -g2
    return d0, d1, d2, u0, u1, u2, hij, r2, w, dw, gi0, gi1, gi2, gj0, gj1, gj2


@njit(cache=True, inline="always", error_model="numpy")
def wall_pair_force(buf, k, row, uniform_q, isotropic, corrected, morris):
    """Force ``F_{i <- j}`` of the neighbour in buffer column ``k`` on row ``i``: the terms
    of ``forces_records_kernel`` for that one pair (stress, artificial viscosity, Morris),
    ``sig_i V_i V_j G_i - V_i V_j sig_j G_j + F_v + K (v_i - v'_j)`` [M L T^-2].  ``row``
    holds the row's ``alpha, grad alpha(3), V, f, c, rho, m, qa, qb, mu, sig(6)``."""
    (al, dai0, dai1, dai2, voli, swi, ci, rhoi, mi, qai, qbi, mui,
     s0, s1, s2, s3, s4, s5) = row
    (d0, d1, d2, u0, u1, u2, hij, r2, w, dw, gi0, gi1, gi2, gj0, gj1,
     gj2) = buffered_gradients(buf, k, al, dai0, dai1, dai2, corrected)
    vv = voli * buf[7, k]
    if isotropic:
        sj = buf[BUF_SIG, k]
        f0 = vv * (s0 * gi0 + s3 * gi1 + s5 * gi2 - sj * gj0)
        f1 = vv * (s3 * gi0 + s1 * gi1 + s4 * gi2 - sj * gj1)
        f2 = vv * (s5 * gi0 + s4 * gi1 + s2 * gi2 - sj * gj2)
    else:
        j0 = buf[BUF_SIG, k]
        j1 = buf[BUF_SIG + 1, k]
        j2 = buf[BUF_SIG + 2, k]
        j3 = buf[BUF_SIG + 3, k]
        j4 = buf[BUF_SIG + 4, k]
        j5 = buf[BUF_SIG + 5, k]
        f0 = vv * (s0 * gi0 + s3 * gi1 + s5 * gi2 - (j0 * gj0 + j3 * gj1 + j5 * gj2))
        f1 = vv * (s3 * gi0 + s1 * gi1 + s4 * gi2 - (j3 * gj0 + j1 * gj1 + j4 * gj2))
        f2 = vv * (s5 * gi0 + s4 * gi1 + s2 * gi2 - (j5 * gj0 + j4 * gj1 + j2 * gj2))
    rr = r2 + 0.01 * hij * hij
    mu = min(hij * (u0 * d0 + u1 * d1 + u2 * d2) / rr, 0.0) * 0.5 * (swi + buf[8, k])
    qa = qai if uniform_q else 0.5 * (qai + buf[BUF_Q, k])
    qb = qbi if uniform_q else 0.5 * (qbi + buf[BUF_Q + 1, k])
    cb = 0.5 * (ci + buf[9, k])
    kk = -0.5 * mi * buf[11, k] * (qa * mu * mu - qb * cb * mu) * 2.0 / (rhoi + buf[10, k])
    f0 += kk * (gi0 - gj0)
    f1 += kk * (gi1 - gj1)
    f2 += kk * (gi2 - gj2)
    if morris:
        km = mi * buf[11, k] * (mui + buf[BUF_MU, k]) / (rhoi * buf[10, k]) * dw * r2 / rr
        f0 += km * buf[BUF_VV, k]
        f1 += km * buf[BUF_VV + 1, k]
        f2 += km * buf[BUF_VV + 2, k]
    return f0, f1, f2


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def forces_records_kernel(nbr_start, nbr_end, nbr, rec, lay, qa0, qb0, active, nmax, force,
                          pvis, pmv, gimage, wall, proj, cont):
    """``forces_kernel`` for B = 0 and no Xi_Stab, reading neighbours from ``rec``
    (``pack_force_records``, laid out by ``lay``); blocks and neighbour buffer: pairs.py.
    The viscous term is branch-free: ``mu = min(0, .)`` makes ``Pi = 0`` for separating
    pairs, and ``P_vis += min(0, F_v.(v_i - v_j)/2)``.  With a mu slot the Morris term
    (module docstring) is added, its power in ``pmv``.  The layout says which fields the
    neighbours need: qa, qb (else ``qa0``, ``qb0`` for all parts), one spherical stress
    slot or six, alpha and grad alpha (some part with Order 0; else 1 and 0), the Morris
    ghost velocity (else the record's v).

    ``wall[blk, m]`` receives the force of the fluid rows of block ``blk`` on the ghosts of
    image ``m`` (``gimage[g]``: the image of ghost ``g``), i.e. minus the pair forces
    ``F_{i <- j'}`` of those ghosts (``wall_pair_force``); ``wall`` of zero images skips it.
    ``cont`` (n, 3), or 0 rows when no output asks for it: the normal wall force on each
    row, ``sum proj[m] F_{i <- j'}`` over its ghosts (``wall_contact_force``)."""
    n = force.shape[0]
    n_img = wall.shape[1]
    o_q = lay[LAY_Q]
    o_s = lay[LAY_SIG]
    o_c = lay[LAY_COR]
    o_mu = lay[LAY_MU]
    o_vv = lay[LAY_VV]
    uniform_q = o_q < 0
    isotropic = lay[LAY_NSIG] == 1
    corrected = o_c >= 0
    morris = o_mu >= 0
    for blk in prange((n + BLOCK - 1) // BLOCK):
        buf = np.empty((BUF_ROWS, max(nmax, 1)))
        jbuf = np.empty(max(nmax, 1), np.int64)
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            force[i, 0] = 0.0
            force[i, 1] = 0.0
            force[i, 2] = 0.0
            if cont.shape[0] > 0:
                cont[i, 0] = 0.0
                cont[i, 1] = 0.0
                cont[i, 2] = 0.0
            pvis[i] = 0.0
            pmv[i] = 0.0
            if active[i] != 1:
                continue
            m = gather_neighbours(nbr_start, nbr_end, nbr, rec, i, buf, jbuf, 4)   # + sw c rho m
            vi0 = rec[i, 3]
            vi1 = rec[i, 4]
            vi2 = rec[i, 5]
            for k in range(m):   # the other fields the neighbours need
                j = jbuf[k]
                if not uniform_q:
                    buf[BUF_Q, k] = rec[j, o_q]
                    buf[BUF_Q + 1, k] = rec[j, o_q + 1]
                if isotropic:
                    buf[BUF_SIG, k] = rec[j, o_s]
                else:
                    for f in range(6):
                        buf[BUF_SIG + f, k] = rec[j, o_s + f]
                if corrected:
                    for f in range(4):
                        buf[BUF_COR + f, k] = rec[j, o_c + f]
                if morris:
                    buf[BUF_MU, k] = rec[j, o_mu]
                    if o_vv >= 0:
                        buf[BUF_VV, k] = vi0 - rec[j, o_vv]
                        buf[BUF_VV + 1, k] = vi1 - rec[j, o_vv + 1]
                        buf[BUF_VV + 2, k] = vi2 - rec[j, o_vv + 2]
                    else:
                        buf[BUF_VV, k] = buf[3, k]
                        buf[BUF_VV + 1, k] = buf[4, k]
                        buf[BUF_VV + 2, k] = buf[5, k]
            voli = rec[i, 7]
            swi = rec[i, 8]
            ci = rec[i, 9]
            rhoi = rec[i, 10]
            mi = rec[i, 11]
            qai = qa0 if uniform_q else rec[i, o_q]
            qbi = qb0 if uniform_q else rec[i, o_q + 1]
            al = rec[i, o_c] if corrected else 1.0
            dai0 = rec[i, o_c + 1] if corrected else 0.0
            dai1 = rec[i, o_c + 2] if corrected else 0.0
            dai2 = rec[i, o_c + 3] if corrected else 0.0
            if n_img > 0:   # the ghosts' share, pair by pair, for the wall reactions
                # (before the sums: their loop reuses buffer row 0)
                ws0 = rec[i, o_s]
                if isotropic:
                    row = (al, dai0, dai1, dai2, voli, swi, ci, rhoi, mi, qai, qbi,
                           rec[i, o_mu] if morris else 0.0, ws0, ws0, ws0, 0.0, 0.0, 0.0)
                else:
                    row = (al, dai0, dai1, dai2, voli, swi, ci, rhoi, mi, qai, qbi,
                           rec[i, o_mu] if morris else 0.0, ws0, rec[i, o_s + 1],
                           rec[i, o_s + 2], rec[i, o_s + 3], rec[i, o_s + 4], rec[i, o_s + 5])
                # gathered in ascending extended index: real rows first, then ghosts
                for k in range(first_ghost(jbuf, 0, m, n), m):
                    p0, p1, p2 = wall_pair_force(buf, k, row, uniform_q, isotropic, corrected,
                                                 morris)
                    img = gimage[jbuf[k] - n]
                    wall[blk, img, 0] -= p0
                    wall[blk, img, 1] -= p1
                    wall[blk, img, 2] -= p2
                    if cont.shape[0] > 0:
                        wall_contact_force(cont, i, proj[img], p0, p1, p2)
            t0 = 0.0
            t1 = 0.0
            t2 = 0.0
            q0 = 0.0
            q1 = 0.0
            q2 = 0.0
            fv0 = 0.0
            fv1 = 0.0
            fv2 = 0.0
            pw = 0.0
            for k in range(m):
                (d0, d1, d2, u0, u1, u2, hij, r2, w, dw, gi0, gi1, gi2, gj0, gj1,
                 gj2) = buffered_gradients(buf, k, al, dai0, dai1, dai2, corrected)
                vv = voli * buf[7, k]
                t0 += vv * gi0
                t1 += vv * gi1
                t2 += vv * gi2
                if isotropic:
                    sp = vv * buf[BUF_SIG, k]
                    q0 += sp * gj0
                    q1 += sp * gj1
                    q2 += sp * gj2
                else:
                    s0 = buf[BUF_SIG, k]
                    s1 = buf[BUF_SIG + 1, k]
                    s2 = buf[BUF_SIG + 2, k]
                    s3 = buf[BUF_SIG + 3, k]
                    s4 = buf[BUF_SIG + 4, k]
                    s5 = buf[BUF_SIG + 5, k]
                    q0 += vv * (s0 * gj0 + s3 * gj1 + s5 * gj2)
                    q1 += vv * (s3 * gj0 + s1 * gj1 + s4 * gj2)
                    q2 += vv * (s5 * gj0 + s4 * gj1 + s2 * gj2)
                rr = r2 + 0.01 * hij * hij
                mu = hij * (u0 * d0 + u1 * d1 + u2 * d2) / rr
                mu = min(mu, 0.0) * 0.5 * (swi + buf[8, k])
                qa = qai if uniform_q else 0.5 * (qai + buf[BUF_Q, k])
                qb = qbi if uniform_q else 0.5 * (qbi + buf[BUF_Q + 1, k])
                cb = 0.5 * (ci + buf[9, k])
                pi_ij = (qa * mu * mu - qb * cb * mu) * 2.0 / (rhoi + buf[10, k])
                kk = -0.5 * mi * buf[11, k] * pi_ij
                e0 = kk * (gi0 - gj0)
                e1 = kk * (gi1 - gj1)
                e2 = kk * (gi2 - gj2)
                fv0 += e0
                fv1 += e1
                fv2 += e2
                pw += min(0.5 * (e0 * u0 + e1 * u1 + e2 * u2), 0.0)
                buf[0, k] = dw * r2 / rr   # the Morris loop's kernel factor
            fm0 = 0.0
            fm1 = 0.0
            fm2 = 0.0
            pm = 0.0
            if morris:
                mui = rec[i, o_mu]
                for k in range(m):
                    km = mi * buf[11, k] * (mui + buf[BUF_MU, k]) / (rhoi * buf[10, k]) * buf[0, k]
                    w0 = buf[BUF_VV, k]
                    w1 = buf[BUF_VV + 1, k]
                    w2 = buf[BUF_VV + 2, k]
                    fm0 += km * w0
                    fm1 += km * w1
                    fm2 += km * w2
                    pm += 0.5 * km * (w0 * w0 + w1 * w1 + w2 * w2)
            s0 = rec[i, o_s]
            if isotropic:
                s1 = s0
                s2 = s0
                s3 = 0.0
                s4 = 0.0
                s5 = 0.0
            else:
                s1 = rec[i, o_s + 1]
                s2 = rec[i, o_s + 2]
                s3 = rec[i, o_s + 3]
                s4 = rec[i, o_s + 4]
                s5 = rec[i, o_s + 5]
            f0 = (s0 * t0 + s3 * t1 + s5 * t2) - q0 + fv0 + fm0
            f1 = (s3 * t0 + s1 * t1 + s4 * t2) - q1 + fv1 + fm1
            f2 = (s5 * t0 + s4 * t1 + s2 * t2) - q2 + fv2 + fm2
            force[i, 0] = f0
            force[i, 1] = f1
            force[i, 2] = f2
            pvis[i] = pw
            pmv[i] = pm
