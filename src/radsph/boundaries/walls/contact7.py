"""``/INTER/TYPE7``: node-to-surface penalty contact between SPH particles (secondary nodes)
and shell segments (main surface), radioss_walls_outputs.md sec. 3.

Geometry
--------
A main segment is 4 node rows ``(n1, n2, n3, n4)`` of ``NodeState.x`` (triangle: n4 = n3).
A quad is split into 4 triangles around its centre ``c = (x1 + x2 + x3 + x4)/4``; a
triangle is one triangle.  For a secondary particle at ``x_s`` the closest point ``q`` of the
segment (the closest over its triangles) gives the distance ``d = |x_s - q|`` [L], the
penetration ``p = max(0, g - d)`` [L] and the unit normal ``N = (x_s - q)/d``, which points
from the segment to the particle on *whichever side* of the shell the particle is (both sides
active).  The shape weights ``H_k`` of ``q`` (barycentric weights, the centre weight shared
as 1/4 per node) distribute the reaction to the segment nodes; ``sum_k H_k = 1``.

(The source combines the normals of the 4 sub-triangles weighted by p_k/d_k; radsph takes the
normal of the closest point, which is the gradient of the distance, so that the force derives
from the contact energy and a planar quad gives the same force as its two triangles.)

Force law (explicit, sec. 3.3), per penetrating pair, with ``FAC = g/(g - p)``::

    K   = K0 FAC                         [M T^-2]   K0 = 1/2 K_m (Istf 0), Stfac (Istf 1)
    K_m = Stfac t E                      [M T^-2]   shell thickness t, Young's modulus E
    v_n = (v_s - sum_k H_k v_k) . N      [L/T]      negative when closing
    VIS2 = 2 K m_s, divided by (g - p)/g when v_n < 0
    C   = VIS_S sqrt(VIS2) + 0.16 2 m_s max(0, -v_n)/(g - p)      [M/T]
    F_n = max(0, K p - C v_n)            [M L T^-2] on the particle along +N (no adhesion)

so ``|F_n| = 1/2 K_m p g/(g - p)`` at rest, stiffening without bound as p -> g; a pair with
``(g - p)/g < 1e-10`` removes the node from the interface (warning).  The damping opposes
the normal relative velocity (it increases the push while closing).

Coulomb friction (``Fric``, viscous part ``VIS_F``), on the tangential relative velocity
``v_t = v_rel - v_n N``::

    |F_t| = min(Fric F_n, VIS_F sqrt(2 K m_s) |v_t|, m_s |v_t| / dt),  F_t = -|F_t| v_t/|v_t|

(the last bound keeps an explicit step from reversing the sliding direction).

Assembly: ``+F`` on the particle force ``state.a`` (before a = F/m), ``-H_k F`` on the
segment nodes' ``nodes.a``; ``reaction`` = the force of the fluid on the wall,
``-sum F`` [M L T^-2].  Elastic contact energy of a pair ``K0 g^2 (u - 1 - ln u)`` with
``u = (g - p)/g`` [M L^2 T^-2].

Time step: ``dt <= 1/2 d/max(1e-30, -v_n)`` over the candidate pairs (d = g - p on the
penetrating ones, the Radioss bound; radsph also applies it to approaching candidates just
outside the gap, so that no particle can reach the mid-surface in one step), and the
penalty stability estimate ``sqrt(2 m_s/K)`` over the penetrating pairs.

Search: a sparse cell grid of the segments, each segment inserted in every cell its
bounding box inflated by ``g + margin`` overlaps; a particle looks only in its own cell.
Candidates (pairs with ``d < g + margin``) are kept until the sum of the largest particle
displacement and the largest segment-node displacement since the build exceeds ``margin``
(or the set of active secondaries changes), so that no pair with ``d < g`` is ever missed.

Determinism: candidates are a CSR over secondaries with ascending segment indices, forces
are computed in a ``prange`` over secondaries (one writer per particle), and the reaction on
the segment nodes is reduced serially in the fixed candidate order, so results are
bit-identical for any thread count.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from radsph.model import InterType7, Model
from radsph.state import NodeState, ParticleState

REMOVE_RATIO = 1e-10  # (g - p)/g below which a node is removed from the interface
PARALLEL_MIN = 512  # fewer secondaries: the serial twin of the force kernel (no thread start)


# --------------------------------------------------------------------------- geometry


@njit(cache=True, inline="always")
def _closest_on_triangle(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Closest point of triangle (a, b, c) to p and its barycentric weights (wa, wb, wc)."""
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return 1.0, 0.0, 0.0
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return 0.0, 1.0, 0.0
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        den = d1 - d3
        v = d1 / den if den > 0.0 else 0.0
        return 1.0 - v, v, 0.0
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return 0.0, 0.0, 1.0
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        den = d2 - d6
        w = d2 / den if den > 0.0 else 0.0
        return 1.0 - w, 0.0, w
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        den = (d4 - d3) + (d5 - d6)
        w = (d4 - d3) / den if den > 0.0 else 0.0
        return 0.0, 1.0 - w, w
    den = va + vb + vc
    if den <= 0.0:
        return 1.0, 0.0, 0.0
    v = vb / den
    w = vc / den
    return 1.0 - v - w, v, w


@njit(cache=True)
def segment_closest(px, py, pz, seg, xn, H):
    """Closest point of segment ``seg`` (4 node rows of ``xn``) to p.

    Writes the shape weights of the closest point in ``H`` (4,) and returns
    (d^2 [L^2], qx, qy, qz).  Quads: 4 triangles around the centre; triangles (n4 = n3):
    the triangle (n1, n2, n3).  Ties go to the first sub-triangle.
    """
    n1, n2, n3, n4 = seg[0], seg[1], seg[2], seg[3]
    if n4 == n3:
        wa, wb, wc = _closest_on_triangle(px, py, pz,
                                          xn[n1, 0], xn[n1, 1], xn[n1, 2],
                                          xn[n2, 0], xn[n2, 1], xn[n2, 2],
                                          xn[n3, 0], xn[n3, 1], xn[n3, 2])
        qx = wa * xn[n1, 0] + wb * xn[n2, 0] + wc * xn[n3, 0]
        qy = wa * xn[n1, 1] + wb * xn[n2, 1] + wc * xn[n3, 1]
        qz = wa * xn[n1, 2] + wb * xn[n2, 2] + wc * xn[n3, 2]
        H[0] = wa
        H[1] = wb
        H[2] = wc
        H[3] = 0.0
        return (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2, qx, qy, qz
    cx = 0.25 * (xn[n1, 0] + xn[n2, 0] + xn[n3, 0] + xn[n4, 0])
    cy = 0.25 * (xn[n1, 1] + xn[n2, 1] + xn[n3, 1] + xn[n4, 1])
    cz = 0.25 * (xn[n1, 2] + xn[n2, 2] + xn[n3, 2] + xn[n4, 2])
    best = np.inf
    bqx = bqy = bqz = 0.0
    bk = 0
    bwc = bwa = bwb = 0.0
    for k in range(4):
        na = seg[k]
        nb = seg[(k + 1) % 4]
        wc, wa, wb = _closest_on_triangle(px, py, pz, cx, cy, cz,
                                          xn[na, 0], xn[na, 1], xn[na, 2],
                                          xn[nb, 0], xn[nb, 1], xn[nb, 2])
        qx = wc * cx + wa * xn[na, 0] + wb * xn[nb, 0]
        qy = wc * cy + wa * xn[na, 1] + wb * xn[nb, 1]
        qz = wc * cz + wa * xn[na, 2] + wb * xn[nb, 2]
        d2 = (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2
        if d2 < best:
            best = d2
            bqx, bqy, bqz = qx, qy, qz
            bk = k
            bwc, bwa, bwb = wc, wa, wb
    for m in range(4):
        H[m] = 0.25 * bwc
    H[bk] += bwa
    H[(bk + 1) % 4] += bwb
    return best, bqx, bqy, bqz


# --------------------------------------------------------------------------- search


@njit(cache=True)
def _segment_boxes(segs, xn, reach):
    """Bounding boxes (nseg, 6) = (min xyz, max xyz) inflated by reach[s] [L]."""
    ns = segs.shape[0]
    box = np.empty((ns, 6))
    for s in range(ns):
        for d in range(3):
            lo = np.inf
            hi = -np.inf
            for k in range(4):
                v = xn[segs[s, k], d]
                lo = min(lo, v)
                hi = max(hi, v)
            box[s, d] = lo - reach[s]
            box[s, 3 + d] = hi + reach[s]
    return box


@njit(cache=True)
def _build_grid(box, origin, cs, dims):
    """Sparse cell grid: sorted unique cell keys, CSR starts, segment indices per cell."""
    ns = box.shape[0]
    total = 0
    for s in range(ns):
        n = 1
        for d in range(3):
            lo = int(math.floor((box[s, d] - origin[d]) / cs))
            hi = int(math.floor((box[s, 3 + d] - origin[d]) / cs))
            lo = max(lo, 0)
            hi = min(hi, dims[d] - 1)
            n *= max(hi - lo + 1, 0)
        total += n
    keys = np.empty(total, np.int64)
    segs = np.empty(total, np.int64)
    m = 0
    for s in range(ns):
        lo0 = max(int(math.floor((box[s, 0] - origin[0]) / cs)), 0)
        hi0 = min(int(math.floor((box[s, 3] - origin[0]) / cs)), dims[0] - 1)
        lo1 = max(int(math.floor((box[s, 1] - origin[1]) / cs)), 0)
        hi1 = min(int(math.floor((box[s, 4] - origin[1]) / cs)), dims[1] - 1)
        lo2 = max(int(math.floor((box[s, 2] - origin[2]) / cs)), 0)
        hi2 = min(int(math.floor((box[s, 5] - origin[2]) / cs)), dims[2] - 1)
        for i in range(lo0, hi0 + 1):
            for j in range(lo1, hi1 + 1):
                for k in range(lo2, hi2 + 1):
                    keys[m] = (i * dims[1] + j) * dims[2] + k
                    segs[m] = s
                    m += 1
    order = np.argsort(keys, kind="mergesort")  # stable: segments ascending in a cell
    keys = keys[order]
    segs = segs[order]
    nu = 0
    for m in range(total):
        if m == 0 or keys[m] != keys[m - 1]:
            nu += 1
    ukeys = np.empty(nu, np.int64)
    start = np.empty(nu + 1, np.int64)
    u = 0
    for m in range(total):
        if m == 0 or keys[m] != keys[m - 1]:
            ukeys[u] = keys[m]
            start[u] = m
            u += 1
    start[nu] = total
    return ukeys, start, segs


@njit(cache=True, inline="always")
def _cell_lookup(px, py, pz, origin, cs, dims, ukeys):
    """Index in ``ukeys`` of the cell holding p, or -1."""
    i = int(math.floor((px - origin[0]) / cs))
    j = int(math.floor((py - origin[1]) / cs))
    k = int(math.floor((pz - origin[2]) / cs))
    if i < 0 or j < 0 or k < 0 or i >= dims[0] or j >= dims[1] or k >= dims[2]:
        return -1
    key = (i * dims[1] + j) * dims[2] + k
    pos = np.searchsorted(ukeys, key)
    if pos < ukeys.shape[0] and ukeys[pos] == key:
        return pos
    return -1


@njit(parallel=True, cache=True)
def _search(xs, live, segs, xn, reach, origin, cs, dims, ukeys, start, cellsegs):
    """Candidate CSR: for each live secondary, segments with d < reach[s], ascending."""
    nsec = xs.shape[0]
    count = np.zeros(nsec, np.int64)
    for i in prange(nsec):
        if live[i] == 0:
            continue
        c = _cell_lookup(xs[i, 0], xs[i, 1], xs[i, 2], origin, cs, dims, ukeys)
        if c < 0:
            continue
        H = np.empty(4)
        n = 0
        for m in range(start[c], start[c + 1]):
            s = cellsegs[m]
            d2, qx, qy, qz = segment_closest(xs[i, 0], xs[i, 1], xs[i, 2], segs[s], xn, H)
            if d2 < reach[s] * reach[s]:
                n += 1
        count[i] = n
    cstart = np.zeros(nsec + 1, np.int64)
    for i in range(nsec):
        cstart[i + 1] = cstart[i] + count[i]
    cand = np.empty(cstart[nsec], np.int64)
    for i in prange(nsec):
        if count[i] == 0:
            continue
        c = _cell_lookup(xs[i, 0], xs[i, 1], xs[i, 2], origin, cs, dims, ukeys)
        H = np.empty(4)
        n = cstart[i]
        for m in range(start[c], start[c + 1]):
            s = cellsegs[m]
            d2, qx, qy, qz = segment_closest(xs[i, 0], xs[i, 1], xs[i, 2], segs[s], xn, H)
            if d2 < reach[s] * reach[s]:
                cand[n] = s
                n += 1
    return cstart, cand


# --------------------------------------------------------------------------- force law


@njit(cache=True, inline="always")
def pair_normal_force(p, g, K0, m_s, v_n):
    """Normal force magnitude on the particle along +N for one penetrating pair.

    ``FAC = g/(g-p)``, ``K = K0 FAC``, ``VIS2 = 2 K m_s`` (/ ((g-p)/g) when closing),
    ``C = VIS_S sqrt(VIS2) + 0.16 2 m_s max(0, -v_n)/(g-p)`` is applied by the caller as
    ``F_n = max(0, K p - C v_n)``; returns (K [M T^-2], K p [M L T^-2], VIS2 [M^2 T^-2]).
    """
    fac = g / (g - p)
    K = K0 * fac
    vis2 = 2.0 * K * m_s
    if v_n < 0.0:
        vis2 = vis2 * fac
    return K, K * p, vis2


@njit(cache=True)
def _one_secondary(i, xs, vs, ms, live, removed, cstart, cand, segs, xn, vn_nodes, gap, K0,
                   vis_s, fric, vis_f, dt, Fsec, pF, pH, pE, pOn, dt_kin, dt_pen):
    """Pair forces of secondary ``i`` (it writes only its own rows and candidates).

    Outputs: Fsec (nsec, 3) total force on each particle; pF (ncand, 3) force of each pair
    on the particle (0 if not in contact); pH (ncand, 4) shape weights; pE (ncand,)
    elastic energy; pOn (ncand,) 1 for a pair in contact; dt_kin, dt_pen (nsec,) the
    time-step bounds [T]; ``removed[i]`` is set to 1 for a node that leaves the interface.
    """
    Fsec[i, 0] = 0.0
    Fsec[i, 1] = 0.0
    Fsec[i, 2] = 0.0
    dt_kin[i] = np.inf
    dt_pen[i] = np.inf
    for c in range(cstart[i], cstart[i + 1]):
        pF[c, 0] = 0.0
        pF[c, 1] = 0.0
        pF[c, 2] = 0.0
        pE[c] = 0.0
        pOn[c] = 0
    if live[i] == 0 or removed[i] != 0:
        return
    px, py, pz = xs[i, 0], xs[i, 1], xs[i, 2]
    m_s = ms[i]
    for c in range(cstart[i], cstart[i + 1]):
        s = cand[c]
        H = pH[c]
        d2, qx, qy, qz = segment_closest(px, py, pz, segs[s], xn, H)
        g = gap[s]
        d = math.sqrt(d2)
        if d <= REMOVE_RATIO * g:
            removed[i] = 1
            break
        nx = (px - qx) / d
        ny = (py - qy) / d
        nz = (pz - qz) / d
        # relative velocity against the segment (shape-weighted node velocities)
        rvx = vs[i, 0]
        rvy = vs[i, 1]
        rvz = vs[i, 2]
        for k in range(4):
            if H[k] != 0.0:
                nk = segs[s, k]
                rvx -= H[k] * vn_nodes[nk, 0]
                rvy -= H[k] * vn_nodes[nk, 1]
                rvz -= H[k] * vn_nodes[nk, 2]
        v_n = rvx * nx + rvy * ny + rvz * nz
        if v_n < 0.0:
            dt_kin[i] = min(dt_kin[i], 0.5 * d / max(1e-30, -v_n))
        p = g - d
        if p <= 0.0:
            continue
        K, Kp, vis2 = pair_normal_force(p, g, K0[s], m_s, v_n)
        C = vis_s * math.sqrt(vis2) + 0.16 * 2.0 * m_s * max(0.0, -v_n) / (g - p)
        fn = max(0.0, Kp - C * v_n)
        fx = fn * nx
        fy = fn * ny
        fz = fn * nz
        if fric > 0.0 and fn > 0.0:
            tx = rvx - v_n * nx
            ty = rvy - v_n * ny
            tz = rvz - v_n * nz
            vt = math.sqrt(tx * tx + ty * ty + tz * tz)
            if vt > 0.0:
                ft = fric * fn
                if vis_f > 0.0:
                    ft = min(ft, vis_f * math.sqrt(2.0 * K * m_s) * vt)
                if dt > 0.0:
                    ft = min(ft, m_s * vt / dt)
                fx -= ft * tx / vt
                fy -= ft * ty / vt
                fz -= ft * tz / vt
        pF[c, 0] = fx
        pF[c, 1] = fy
        pF[c, 2] = fz
        pOn[c] = 1
        u = (g - p) / g
        pE[c] = K0[s] * g * g * (u - 1.0 - math.log(u))
        Fsec[i, 0] += fx
        Fsec[i, 1] += fy
        Fsec[i, 2] += fz
        if K > 0.0:
            dt_pen[i] = min(dt_pen[i], math.sqrt(2.0 * m_s / K))
    if removed[i] != 0:
        Fsec[i, 0] = 0.0
        Fsec[i, 1] = 0.0
        Fsec[i, 2] = 0.0
        for c in range(cstart[i], cstart[i + 1]):
            pF[c, 0] = 0.0
            pF[c, 1] = 0.0
            pF[c, 2] = 0.0
            pE[c] = 0.0
            pOn[c] = 0


@njit(parallel=True, cache=True)
def _contact_forces_par(xs, vs, ms, live, removed, cstart, cand, segs, xn, vn_nodes, gap, K0,
                        vis_s, fric, vis_f, dt, Fsec, pF, pH, pE, pOn, dt_kin, dt_pen):
    """``_one_secondary`` for every secondary, in a prange (one writer per secondary)."""
    for i in prange(xs.shape[0]):
        _one_secondary(i, xs, vs, ms, live, removed, cstart, cand, segs, xn, vn_nodes, gap,
                       K0, vis_s, fric, vis_f, dt, Fsec, pF, pH, pE, pOn, dt_kin, dt_pen)


@njit(cache=True)
def _contact_forces_ser(xs, vs, ms, live, removed, cstart, cand, segs, xn, vn_nodes, gap, K0,
                        vis_s, fric, vis_f, dt, Fsec, pF, pH, pE, pOn, dt_kin, dt_pen):
    """Serial twin of ``_contact_forces_par`` for small interfaces (same results)."""
    for i in range(xs.shape[0]):
        _one_secondary(i, xs, vs, ms, live, removed, cstart, cand, segs, xn, vn_nodes, gap,
                       K0, vis_s, fric, vis_f, dt, Fsec, pF, pH, pE, pOn, dt_kin, dt_pen)


@njit(cache=True)
def _scatter_reaction(cand, segs, pF, pH, pE, pOn, node_a, reaction):
    """Serial, fixed order: node_a[n_k] -= H_k F; reaction -= F; returns (energy, n_pairs)."""
    energy = 0.0
    n = 0
    for c in range(cand.shape[0]):
        if pOn[c] == 0:
            continue
        fx, fy, fz = pF[c, 0], pF[c, 1], pF[c, 2]
        s = cand[c]
        for k in range(4):
            h = pH[c, k]
            if h != 0.0:
                nk = segs[s, k]
                node_a[nk, 0] -= h * fx
                node_a[nk, 1] -= h * fy
                node_a[nk, 2] -= h * fz
        reaction[0] -= fx
        reaction[1] -= fy
        reaction[2] -= fz
        energy += pE[c]
        n += 1
    return energy, n


@njit(cache=True)
def _gather_secondaries(sec_nodes, particle_row, active, x, v, mass, rows, live, xs, vs, ms):
    """Particle row, activity, position, velocity and mass of every secondary (serial: a
    memory-bound copy, and no thread start for the small interfaces)."""
    for i in range(sec_nodes.shape[0]):
        r = particle_row[sec_nodes[i]]
        rows[i] = r
        if r < 0:
            live[i] = 0
            continue
        live[i] = 1 if active[r] == 1 else 0
        for d in range(3):
            xs[i, d] = x[r, d]
            vs[i, d] = v[r, d]
        ms[i] = mass[r]


@njit(cache=True)
def _max_displacement(x, x_ref, idx, live):
    """max |x[idx[k]] - x_ref[k]| over k with live[k] (all when live is empty) [L]."""
    best = 0.0
    for k in range(idx.shape[0]):
        if live.shape[0] and live[k] == 0:
            continue
        j = idx[k]
        d2 = (x[j, 0] - x_ref[k, 0]) ** 2 + (x[j, 1] - x_ref[k, 1]) ** 2 \
            + (x[j, 2] - x_ref[k, 2]) ** 2
        best = max(best, d2)
    return math.sqrt(best)


@njit(cache=True)
def _add_forces(rows, live, Fsec, a):
    """a[rows[i]] += Fsec[i] for the live secondaries (rows are distinct)."""
    for i in range(rows.shape[0]):
        if live[i] == 1:
            r = rows[i]
            for d in range(3):
                a[r, d] += Fsec[i, d]


# --------------------------------------------------------------------------- the interface


def _segment_key(nodes4) -> tuple[int, ...]:
    return tuple(sorted({int(n) for n in nodes4}))


def shell_segment_properties(model: Model) -> dict[tuple[int, ...], tuple[float, float, int]]:
    """Map sorted node set of every shell -> (thickness t [L], Young's modulus E, elem_id).

    Thickness: the element's, else the part's, else the property's.
    """
    out: dict[tuple[int, ...], tuple[float, float, int]] = {}
    for sh in model.shells:
        part = model.parts.get(sh.part_id)
        prop = model.props_shell.get(part.prop_id) if part is not None else None
        mat = model.materials.get(part.mat_id) if part is not None else None
        t_def = 0.0
        if part is not None and part.Thick > 0:
            t_def = part.Thick
        elif prop is not None:
            t_def = prop.Thick
        E = float(mat.E) if mat is not None else 0.0
        for e in range(sh.nodes.shape[0]):
            t = float(sh.Thick[e]) if sh.Thick[e] > 0 else t_def
            out.setdefault(_segment_key(sh.nodes[e]), (t, E, int(sh.elem_id[e])))
    return out


class Contact7:
    """One ``/INTER/TYPE7`` between SPH particle nodes and shell segments.

    Attributes read by the outputs: ``inter_id``, ``reaction`` (3,) force of the particles
    on the wall [M L T^-2], ``energy`` elastic contact energy [M L^2 T^-2], ``n_contacts``
    (pairs in contact),
    ``dt_kinematic``, ``dt_penalty`` [T], ``warnings`` (list of str).
    """

    def __init__(self, inter_id: int, sec_nodes: np.ndarray, segments: np.ndarray,
                 gap: np.ndarray, K0: np.ndarray, VIS_S: float = 0.05, Fric: float = 0.0,
                 VIS_F: float = 0.0, Tstart: float = 0.0, Tstop: float = 1e30,
                 margin: float | None = None, node_ids: np.ndarray | None = None):
        """``sec_nodes``: internal node indices of the secondary particles (sorted);
        ``segments`` (nseg, 4) node rows; ``gap`` (nseg,) [L]; ``K0`` (nseg,) [M T^-2] the
        stiffness factor (K = K0 g/(g-p)); ``margin`` [L] of the search (default: max gap).
        """
        self.inter_id = int(inter_id)
        self.sec_nodes = np.ascontiguousarray(sec_nodes, np.int64)
        self.segments = np.ascontiguousarray(segments, np.int64).reshape(-1, 4)
        self.gap = np.ascontiguousarray(gap, np.float64)
        self.K0 = np.ascontiguousarray(K0, np.float64)
        self.VIS_S = float(VIS_S)
        self.Fric = float(Fric)
        self.VIS_F = float(VIS_F)
        self.Tstart = float(Tstart)
        self.Tstop = float(Tstop) if Tstop > 0 else 1e30
        gmax = float(self.gap.max()) if self.gap.size else 0.0
        self.margin = float(margin) if margin else max(gmax, 1e-30)
        self.node_ids = node_ids
        self.main_nodes = np.unique(self.segments)
        nsec = self.sec_nodes.shape[0]
        self.removed = np.zeros(nsec, np.uint8)
        self.reaction = np.zeros(3)
        self._applied = None   # (rows, live) of the last compute_forces that applied forces
        self.energy = 0.0
        self.n_contacts = 0
        self.dt_kinematic = np.inf
        self.dt_penalty = np.inf
        self.n_builds = 0
        self.warnings: list[str] = []
        self._built = False
        self.cand_start = np.zeros(nsec + 1, np.int64)
        self.cand = np.zeros(0, np.int64)
        self._dt_kin = np.full(nsec, np.inf)
        self._dt_pen = np.full(nsec, np.inf)
        self._Fsec = np.zeros((nsec, 3))
        self._xs = np.zeros((0, 3))

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_model(cls, model: Model, inter: InterType7, state: ParticleState,
                   nodes: NodeState, margin: float | None = None) -> Contact7:
        """Build the interface from the deck: secondaries = the particle nodes of
        ``grnd_IDs`` (reserve particles included), main = segments of ``surf_IDm``,
        gap (sec. 3.2), main stiffness ``K_m = Stfac t E`` (Istf 0) or Stfac (Istf 1).
        """
        warnings: list[str] = []
        group = model.groups[inter.grnd_IDs].nodes
        prow = nodes.particle_row[group]
        sec = np.asarray(group[prow >= 0], np.int64)
        if np.any(prow < 0):
            warnings.append(
                f"/INTER/TYPE7/{inter.inter_id}: {int(np.sum(prow < 0))} secondary nodes of "
                f"/GRNOD {inter.grnd_IDs} are not SPH particles and are ignored")
        segs = np.asarray(model.surfaces[inter.surf_IDm].segments, np.int64).reshape(-1, 4)
        props = shell_segment_properties(model)
        nseg = segs.shape[0]
        t = np.zeros(nseg)
        E = np.zeros(nseg)
        missing = 0
        for s in range(nseg):
            tp = props.get(_segment_key(segs[s]))
            if tp is None:
                missing += 1
            else:
                t[s], E[s] = tp[0], tp[1]
        stfac = inter.Stfac if inter.Stfac != 0 else 1.0
        istf = inter.Istf
        if istf == 1:
            K0 = np.full(nseg, abs(stfac))
        else:
            if istf not in (0, 1000):
                warnings.append(f"/INTER/TYPE7/{inter.inter_id}: Istf={istf} is not available "
                                "with SPH secondaries; main stiffness Stfac t E used")
            K0 = 0.5 * stfac * t * E
            if missing:
                warnings.append(
                    f"/INTER/TYPE7/{inter.inter_id}: {missing} main segments of /SURF "
                    f"{inter.surf_IDm} belong to no shell element: stiffness 0 (no contact)")
        # gap
        lmin = _min_segment_size(segs, model.node_xyz)
        if inter.Igap == 0:
            if inter.Gapmin > 0:
                g = inter.Gapmin
            else:
                tt = t[t > 0]
                g = min(float(tt.mean()), 0.5 * lmin) if tt.size else 0.1 * lmin
            gap = np.full(nseg, g)
        else:
            fs = inter.Fscalegap if inter.Fscalegap > 0 else 1.0
            gap = np.maximum(fs * 0.5 * t, inter.Gapmin)
            if inter.Gap_max > 0:
                gap = np.minimum(gap, inter.Gap_max)
        if nseg and gap.max() > 0.5 * lmin:
            warnings.append(f"/INTER/TYPE7/{inter.inter_id}: gap {gap.max():.4g} larger than "
                            f"half the smallest main segment size {lmin:.4g}")
        if nseg and gap.min() <= 0:
            warnings.append(f"/INTER/TYPE7/{inter.inter_id}: zero gap on some segments")
        vis_s = inter.VIS_S if inter.VIS_S > 0 else 0.05
        vis_f = inter.VIS_F if inter.VIS_F > 0 else (1.0 if inter.Fric != 0 else 0.0)
        obj = cls(inter.inter_id, sec, segs, gap, K0, VIS_S=vis_s, Fric=inter.Fric,
                  VIS_F=vis_f, Tstart=inter.Tstart, Tstop=inter.Tstop, margin=margin,
                  node_ids=model.node_ids)
        obj.warnings.extend(warnings)
        return obj

    # ------------------------------------------------------------------ search

    def _gather(self, state: ParticleState, nodes: NodeState):
        n = self.sec_nodes.shape[0]
        if self._xs.shape[0] != n:
            self._rows = np.empty(n, np.int64)
            self._live = np.empty(n, np.uint8)
            self._xs = np.empty((n, 3))
            self._vs = np.empty((n, 3))
            self._ms = np.empty(n)
            self._idx = np.arange(n, dtype=np.int64)
        _gather_secondaries(self.sec_nodes, nodes.particle_row, state.active, state.x, state.v,
                            state.mass, self._rows, self._live, self._xs, self._vs, self._ms)
        return self._rows, self._live, self._xs, self._vs, self._ms

    def build(self, xs: np.ndarray, live: np.ndarray, xn: np.ndarray) -> None:
        """Rebuild the cell grid and the candidate pairs (d < gap + margin)."""
        reach = self.gap + self.margin
        segs = self.segments
        nsec = xs.shape[0]
        if segs.shape[0] == 0 or nsec == 0:
            self.cand_start = np.zeros(nsec + 1, np.int64)
            self.cand = np.zeros(0, np.int64)
        else:
            box = _segment_boxes(segs, xn, reach)
            lo = box[:, :3].min(axis=0)
            hi = box[:, 3:].max(axis=0)
            ext = np.median(np.max(box[:, 3:] - box[:, :3], axis=1))
            cs = max(float(ext), 1e-12 * max(1.0, float(np.max(hi - lo))))
            dims = np.maximum(np.ceil((hi - lo) / cs).astype(np.int64), 1)
            while float(dims[0]) * float(dims[1]) * float(dims[2]) > 4e18:  # int64 keys
                cs *= 2.0
                dims = np.maximum(np.ceil((hi - lo) / cs).astype(np.int64), 1)
            ukeys, start, cellsegs = _build_grid(box, lo, cs, dims)
            self.cand_start, self.cand = _search(xs, live, segs, xn, reach, lo, cs, dims,
                                                 ukeys, start, cellsegs)
        ncand = self.cand.shape[0]
        self._pF = np.zeros((ncand, 3))
        self._pH = np.zeros((ncand, 4))
        self._pE = np.zeros(ncand)
        self._pOn = np.zeros(ncand, np.uint8)
        self._x_build = xs.copy()
        self._live_build = live.copy()
        self._xn_build = xn[self.main_nodes].copy()
        self._built = True
        self.n_builds += 1

    def need_build(self, xs: np.ndarray, live: np.ndarray, xn: np.ndarray) -> bool:
        """True when max particle + max segment-node displacement since the build > margin,
        or when the set of active secondaries changed."""
        if not self._built or not np.array_equal(live, self._live_build):
            return True
        dp = _max_displacement(xs, self._x_build, self._idx, live)
        dn = _max_displacement(xn, self._xn_build, self.main_nodes, live[:0])
        return dp + dn > self.margin

    # ------------------------------------------------------------------ forces

    def active_at(self, t: float) -> bool:
        return self.Tstart <= t <= self.Tstop

    def compute_forces(self, state: ParticleState, nodes: NodeState, t: float | None = None,
                       dt: float | None = None) -> None:
        """Add the contact forces to ``state.a`` (particles) and ``nodes.a`` (segment nodes),
        both still *forces* (before a = F/m); update ``reaction``, ``energy`` and the
        time-step bounds.  ``t`` defaults to ``state.time``; ``dt`` (for the friction bound)
        to ``state.dt1``.
        """
        t = state.time if t is None else t
        dt = state.dt1 if dt is None else dt
        self.reaction = np.zeros(3)
        self.energy = 0.0
        self.n_contacts = 0
        self.dt_kinematic = np.inf
        self.dt_penalty = np.inf
        self._applied = None
        if not self.active_at(t) or self.sec_nodes.size == 0:
            return
        rows, live, xs, vs, ms = self._gather(state, nodes)
        xn = np.ascontiguousarray(nodes.x)
        if self.need_build(xs, live, xn):
            self.build(xs, live, xn)
        n_removed = int(self.removed.sum())
        prev = self.removed.copy() if n_removed else None
        kernel = _contact_forces_par if xs.shape[0] >= PARALLEL_MIN else _contact_forces_ser
        kernel(xs, vs, ms, live, self.removed, self.cand_start, self.cand, self.segments, xn,
               np.ascontiguousarray(nodes.v), self.gap, self.K0, self.VIS_S, self.Fric,
               self.VIS_F, float(dt or 0.0), self._Fsec, self._pF, self._pH, self._pE,
               self._pOn, self._dt_kin, self._dt_pen)
        if int(self.removed.sum()) != n_removed:
            self._warn_removed(prev)
        _add_forces(rows, live, self._Fsec, state.a)
        self._applied = (rows, live)
        reaction = np.zeros(3)
        self.energy, self.n_contacts = _scatter_reaction(self.cand, self.segments, self._pF,
                                                         self._pH, self._pE, self._pOn,
                                                         nodes.a, reaction)
        self.reaction = reaction
        self.dt_kinematic = float(np.min(self._dt_kin))  # inf on the non-live rows
        self.dt_penalty = float(np.min(self._dt_pen))

    def add_contact_forces(self, cont: np.ndarray) -> None:
        """``cont[row] +=`` the contact force of this cycle on each secondary particle
        [M L T^-2] (``/ANIM/VECT/CONT``); nothing when the interface was not active."""
        if self._applied is not None:
            rows, live = self._applied
            _add_forces(rows, live, self._Fsec, cont)

    def _warn_removed(self, prev: np.ndarray | None) -> None:
        new = self.removed != 0 if prev is None else (self.removed != 0) & (prev == 0)
        for i in np.nonzero(new)[0]:
            node = int(self.sec_nodes[i])
            nid = int(self.node_ids[node]) if self.node_ids is not None else node
            self.warnings.append(f"NODE {nid} DE-ACTIVATED FROM INTERFACE {self.inter_id}")

    def time_step(self) -> float:
        """Interface time-step bound [T]: min(1/2 d/max(1e-30, -v_n), sqrt(2 m_s/K)) from the
        last ``compute_forces`` (inf when nothing approaches or touches)."""
        return min(self.dt_kinematic, self.dt_penalty)

    def contacts(self) -> list[tuple[int, int]]:
        """(secondary index, segment index) of the pairs in contact at the last call."""
        out = []
        for i in range(self.sec_nodes.shape[0]):
            for c in range(self.cand_start[i], self.cand_start[i + 1]):
                if self._pOn[c]:
                    out.append((i, int(self.cand[c])))
        return out


def _min_segment_size(segs: np.ndarray, xyz: np.ndarray) -> float:
    """Smallest non-zero edge length over the segments [L] (L_min of the gap rules)."""
    if segs.shape[0] == 0:
        return np.inf
    e = np.linalg.norm(xyz[np.roll(segs, -1, axis=1)] - xyz[segs], axis=2)
    e = e[e > 0]
    return float(e.min()) if e.size else np.inf


def build_contacts(model: Model, state: ParticleState, nodes: NodeState) -> list[Contact7]:
    """All ``/INTER/TYPE7`` of the model."""
    return [Contact7.from_model(model, inter, state, nodes) for inter in model.inter7]


__all__ = ["Contact7", "build_contacts", "segment_closest", "shell_segment_properties"]
