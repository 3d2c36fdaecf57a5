"""Neighbour search (radioss_sph_inout.md 2.4; ghosts: radioss_walls_outputs.md 1.4).

* Re-sort: active rows are permuted into cell order (cells of side
  ``>= sqrt(1 + Alpha_sort) * 2 h_max``, lexicographic z, y, x), reserve rows after them.
  Candidates of ``i``: active ``j != i`` with ``|x_i - x_j| <= sqrt(1 + Alpha_sort)(h_i + h_j)``,
  found in the 27 surrounding cells, so that each list comes out ascending.  More than
  ``Nneigh`` candidates: the ``Nneigh`` nearest by ``d^2/(h_i + h_j)^2`` are kept.
  Ghost candidates (extended indices ``>= N``) follow the real ones: the own ghost and the
  ghosts of the real candidates, kept if ``|x_i - x'_j|^2 <= (1 + alpha)(h_i + h_j)^2``.
* Every cycle: true neighbours = candidates with an active (owner) row and
  ``|x_i - x_j| < h_i + h_j``, moved to the front of the row's candidates (both parts
  ascending), so the true list is a prefix of the candidate list; a particle with more
  than ``Lneigh`` of them has its ``h`` reduced to ``h_i d_L/(h_i + h_L)`` (``L``: its
  ``Lneigh``-th nearest by that ratio).
* Re-sort criterion: ``MAJORD = |max dx - min dx|/2`` over active rows,
  ``dx = x - x_sort``; re-sort when ``sqrt(1 + alpha) h_sort - MAJORD <= h`` for a row, or
  when a row is active that was not at the last sort.

All lists are CSR, sorted ascending; all loops are gathers over ``i``.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from radsph.physics.ghosts import plane_distance
from radsph.physics.kernel import FASTMATH

MAX_CELLS_PER_PARTICLE = 4


def cell_grid(x, h, active, alpha):
    """Cell size, grid origin and dims for the active rows; keys (-1 for inactive rows)."""
    n_act, lo, hi, hmax = _active_box(x, h, active)
    keys = np.full(x.shape[0], -1, np.int64)
    if n_act == 0:
        return 1.0, np.zeros(3), np.ones(3, np.int64), keys
    size = float(np.sqrt(1.0 + alpha) * 2.0 * hmax) * (1.0 + 1e-12)
    ext = np.maximum(hi - lo, 0.0)
    while True:   # coarsen until the grid is not much larger than the particle count
        dims = np.floor(ext / size).astype(np.int64) + 1
        if int(np.prod(dims)) <= max(MAX_CELLS_PER_PARTICLE * n_act, 64):
            break
        size *= 1.25
    _cell_keys(x, active, lo, size, dims, keys)
    return size, lo, dims, keys


@njit(parallel=True, cache=True)
def _active_box(x, h, active):
    """``(count, lo, hi, h_max)`` of the active rows (min and max: exact in any order)."""
    n = x.shape[0]
    nblk = (n + 4095) // 4096
    cnt = np.zeros(nblk, np.int64)
    lo = np.full((nblk, 3), np.inf)
    hi = np.full((nblk, 3), -np.inf)
    hm = np.full(nblk, -np.inf)
    for b in prange(nblk):
        for i in range(b * 4096, min(n, (b + 1) * 4096)):
            if active[i] != 1:
                continue
            cnt[b] += 1
            hm[b] = max(hm[b], h[i])
            for a in range(3):
                lo[b, a] = min(lo[b, a], x[i, a])
                hi[b, a] = max(hi[b, a], x[i, a])
    out_lo = np.empty(3)
    out_hi = np.empty(3)
    for a in range(3):
        out_lo[a] = lo[:, a].min()
        out_hi[a] = hi[:, a].max()
    return cnt.sum(), out_lo, out_hi, hm.max()


@njit(parallel=True, cache=True)
def _cell_keys(x, active, lo, size, dims, keys):
    """``keys[i] = (k_z dims_y + k_y) dims_x + k_x``, ``k_a = min(floor((x_a - lo_a) /
    size), dims_a - 1)``, for the active rows."""
    for i in prange(x.shape[0]):
        if active[i] != 1:
            continue
        k0 = min(np.int64(np.floor((x[i, 0] - lo[0]) / size)), dims[0] - 1)
        k1 = min(np.int64(np.floor((x[i, 1] - lo[1]) / size)), dims[1] - 1)
        k2 = min(np.int64(np.floor((x[i, 2] - lo[2]) / size)), dims[2] - 1)
        keys[i] = (k2 * dims[1] + k1) * dims[0] + k0


def cell_permutation(keys):
    """Rows in cell order (active, stable by key), then the inactive rows in their order."""
    act = np.flatnonzero(keys >= 0)
    rest = np.flatnonzero(keys < 0)
    order = act[np.argsort(keys[act], kind="stable")]
    return np.concatenate([order, rest]).astype(np.int64)


@njit(parallel=True, cache=True)
def _take_1d(a, perm, out):
    for k in prange(perm.shape[0]):
        out[k] = a[perm[k]]


@njit(parallel=True, cache=True)
def _take_2d(a, perm, out):
    for k in prange(perm.shape[0]):
        for c in range(a.shape[1]):
            out[k, c] = a[perm[k], c]


def take_rows(a: np.ndarray, perm: np.ndarray) -> np.ndarray:
    """``a[perm]`` (a new C-contiguous array), gathered in parallel for 1-D and 2-D arrays
    (the re-sort permutes some twenty particle arrays)."""
    if a.ndim not in (1, 2) or a.shape[0] != perm.shape[0]:
        return np.ascontiguousarray(a[perm])
    a = np.ascontiguousarray(a)
    out = np.empty_like(a)
    (_take_1d if a.ndim == 1 else _take_2d)(a, perm, out)
    return out


@njit(cache=True)
def _cell_coords(key, dims):
    ix = key % dims[0]
    t = key // dims[0]
    return ix, t % dims[1], t // dims[1]


@njit(cache=True, inline="always")
def _cell_rows(cell_start, dims, ix, cy, cz):
    """Rows ``[c0, c1)`` of the cells ``ix - 1 .. ix + 1`` of the x row ``(cy, cz)``
    (contiguous: rows are in cell order, x fastest)."""
    k0 = (cz * dims[1] + cy) * dims[0]
    return (cell_start[k0 + max(ix - 1, 0)],
            cell_start[k0 + min(ix + 1, dims[0] - 1) + 1])


@njit(cache=True, inline="always")
def _row_head(xt, h, keys, dims, i):
    """``(cell ix, iy, iz, x_i, y_i, z_i, h_i)`` of row i for a scan of the cells (``xt``:
    the positions by coordinate, ``(3, n)``, so that a scan reads them contiguously)."""
    ix, iy, iz = _cell_coords(keys[i], dims)
    return ix, iy, iz, xt[0, i], xt[1, i], xt[2, i], h[i]


@njit(cache=True, inline="always")
def _gap(xi0, xi1, xi2, hi, xt, h, j):
    """``(|x_i - x_j|^2, h_i + h_j)``."""
    return (xi0 - xt[0, j]) ** 2 + (xi1 - xt[1, j]) ** 2 + (xi2 - xt[2, j]) ** 2, hi + h[j]


@njit(parallel=True, cache=True, error_model="numpy")
def _count_real(xt, h, n_act, keys, cell_start, dims, fac2, nneigh, count):
    """Candidates of each active row among the 27 cells around it.  Branch-free: every row
    of the cells adds its test, and the row itself (distance 0, always within) is taken
    off at the end, so the compiler vectorises the loop over a cell's rows."""
    for i in prange(n_act):
        ix, iy, iz, xi0, xi1, xi2, hi = _row_head(xt, h, keys, dims, i)
        c = 0
        for cz in range(max(iz - 1, 0), min(iz + 2, dims[2])):
            for cy in range(max(iy - 1, 0), min(iy + 2, dims[1])):
                c0, c1 = _cell_rows(cell_start, dims, ix, cy, cz)
                for j in range(np.uint64(c0), np.uint64(c1)):   # unsigned: see _fill_real
                    d2, s = _gap(xi0, xi1, xi2, hi, xt, h, j)
                    c += d2 <= fac2 * s * s
        count[i] = c - 1


@njit(parallel=True, cache=True, error_model="numpy")
def _fill_real(xt, h, n_act, keys, cell_start, dims, fac2, nneigh, full, start, out,
               strip_max):
    """Candidates of each active row (ascending: cells in order, rows of a cell in order)
    at ``out[start[i]:]``; more than ``nneigh`` of them: the ``nneigh`` nearest by
    ``d^2/(h_i + h_j)^2``, ascending.  Per strip of three cells (at most ``strip_max``
    rows) the tests go first into a flag buffer (a loop the compiler vectorises), then a
    branch-free compaction stores the rows that pass.  The scans index with unsigned
    integers: a signed index may be negative (counted from the end), and the select that
    handles it turns the contiguous loads of ``xt`` into gathers (2.8x slower)."""
    for blk in prange((n_act + 63) // 64):
        flag = np.empty(max(strip_max, 1), np.uint8)
        scan = np.empty(max(9 * strip_max, 1), np.int32)   # nine strips
        for i in range(blk * 64, min(n_act, (blk + 1) * 64)):
            ix, iy, iz, xi0, xi1, xi2, hi = _row_head(xt, h, keys, dims, i)
            fi = full[i]
            if fi == 0:
                continue
            p = start[i]
            c = 0
            last = np.int64(0)   # the last row that passed
            ui = np.uint64(i)
            for cz in range(max(iz - 1, 0), min(iz + 2, dims[2])):
                for cy in range(max(iy - 1, 0), min(iy + 2, dims[1])):
                    c0, c1 = _cell_rows(cell_start, dims, ix, cy, cz)
                    u0 = np.uint64(c0)
                    for j in range(u0, np.uint64(c1)):
                        d2, s = _gap(xi0, xi1, xi2, hi, xt, h, j)
                        flag[j - u0] = (d2 <= fac2 * s * s) & (j != ui)
                    if fi > nneigh:
                        for j in range(c0, c1):
                            scan[c] = j
                            c += flag[j - c0]
                    else:
                        # straight into the list, branch-free: a row that fails lands at
                        # out[p + c], which the next row that passes overwrites; the slot
                        # index is held inside the row's own fi slots, so after the last
                        # row that passes, a failing one may overwrite the last slot: it
                        # is written again after the scan
                        for j in range(c0, c1):
                            f = np.int64(flag[j - c0])
                            out[p + min(c, fi - 1)] = j
                            last = j if f else last
                            c += f
            if fi <= nneigh:
                out[p + fi - 1] = last
            else:
                rat = np.empty(c)
                for q in range(c):
                    d2, s = _gap(xi0, xi1, xi2, hi, xt, h, scan[q])
                    rat[q] = d2 / (s * s)
                keep = np.sort(scan[:c][np.argsort(rat, kind="mergesort")[:nneigh]])
                for q in range(nneigh):
                    out[p + q] = keep[q]


@njit(cache=True)
def _prefix(count, start):
    start[0] = 0
    for i in range(count.shape[0]):
        start[i + 1] = start[i] + count[i]


@njit(cache=True, inline="always")
def _box_gap2(box, k, x, i):
    """Squared distance from ``x_i`` to the box of the ghosts of image ``k`` (inf: none)."""
    if box[k, 0, 0] > box[k, 1, 0]:
        return np.inf
    e2 = 0.0
    for a in range(3):
        e = max(box[k, 0, a] - x[i, a], x[i, a] - box[k, 1, a], 0.0)
        e2 += e * e
    return e2


@njit(cache=True, inline="always")
def _ghost_within(x, h, i, g, gx, gowner, n, fac2):
    """Ghost ``g`` (extended index) is a candidate of row i: ``d^2 <= fac2 (h_i + h_o)^2``."""
    o = gowner[g - n]
    d2 = ((x[i, 0] - gx[g - n, 0]) ** 2 + (x[i, 1] - gx[g - n, 1]) ** 2
          + (x[i, 2] - gx[g - n, 2]) ** 2)
    s = h[i] + h[o]
    return d2 <= fac2 * s * s


@njit(parallel=True, cache=True, error_model="numpy")
def _count_ghosts(x, xt, h, n, n_act, keys, cell_start, dims, fac2, ghost_of, gx, gowner,
                  box, hmax, count):
    """Ghost candidates of each active row, counted from the cells (no candidate list
    needed): the ghosts of image ``k`` of the row itself and of its real candidates (the
    27 cells, the test of ``_count_real``) within ``sqrt(fac2) (h_i + h_o)``.  Images whose
    ghost box is out of reach of row i are skipped, so rows far from every plane only
    test the boxes.  For a row with more than ``nneigh`` real candidates this counts the
    ghosts of all of them, an upper bound of what the capped list keeps."""
    kp = ghost_of.shape[0]
    for i in prange(n_act):
        ix, iy, iz, xi0, xi1, xi2, hi = _row_head(xt, h, keys, dims, i)
        reach = hi + hmax
        reach2 = fac2 * reach * reach
        c = 0
        for k in range(kp):
            if _box_gap2(box, k, x, i) > reach2:
                continue
            for cz in range(max(iz - 1, 0), min(iz + 2, dims[2])):
                for cy in range(max(iy - 1, 0), min(iy + 2, dims[1])):
                    c0, c1 = _cell_rows(cell_start, dims, ix, cy, cz)
                    # branch-free, so that the compiler vectorises it: a row without a
                    # ghost of image k reads ghost 0 and its test is masked out
                    for j in range(np.uint64(c0), np.uint64(c1)):
                        g = np.int64(ghost_of[k, j])
                        d2, s = _gap(xi0, xi1, xi2, hi, xt, h, j)
                        gq = np.uint64(max(g - n, 0))
                        o = gowner[gq]
                        e2 = ((xi0 - gx[gq, 0]) ** 2 + (xi1 - gx[gq, 1]) ** 2
                              + (xi2 - gx[gq, 2]) ** 2)
                        t = hi + h[o]
                        c += (g >= 0) & (d2 <= fac2 * s * s) & (e2 <= fac2 * t * t)
        count[i] = c


@njit(parallel=True, cache=True, error_model="numpy")
def _fill_ghosts(x, h, n, n_act, start, rcount, cand, ghost_of, gx, gowner, fac2, box,
                 hmax, count):
    """Store the ghost candidates of each active row after its real block
    ``cand[start[i]:start[i] + rcount[i]]`` (ascending), image by image, the ghosts of the
    real candidates and of the row itself in ascending row order; ``count[i]`` = how many.

    ``box[k]`` = (lo, hi) of the ghosts of image ``k`` (lo > hi when it has none): an image
    whose box is farther from ``x_i`` than ``sqrt(fac2) (h_i + h_max)`` holds no candidate
    of ``i`` and is skipped without looking at ``i``'s list (the same candidates)."""
    kp = ghost_of.shape[0]
    for i in prange(n_act):
        c = 0
        p0 = start[i]
        p1 = start[i] + rcount[i]
        reach = h[i] + hmax
        reach2 = fac2 * reach * reach
        for k in range(kp):
            if _box_gap2(box, k, x, i) > reach2:
                continue
            own_done = False
            q = p0
            while q < p1 or not own_done:
                if not own_done and (q >= p1 or cand[q] > i):
                    j = np.int64(i)
                    own_done = True
                else:
                    j = np.int64(cand[q])
                    q += 1
                g = ghost_of[k, j]
                if g < 0:
                    continue
                if _ghost_within(x, h, i, g, gx, gowner, n, fac2):
                    cand[p1 + c] = g
                    c += 1
        count[i] = c


@njit(cache=True)
def _close_gaps(start, used, cand):
    """Move each row's ``used[i]`` leading entries from ``start[i]`` to the prefix sum of
    ``used`` (never to the right: row by row from the first, each block from its start),
    and return that prefix sum."""
    m = start.shape[0] - 1
    new = np.zeros(m + 1, np.int64)
    for i in range(m):
        new[i + 1] = new[i] + used[i]
        shift = start[i] - new[i]
        if shift == 0:
            continue
        for q in range(used[i]):
            cand[new[i] + q] = cand[start[i] + q]
    return new


@njit(cache=True)
def ghost_boxes(ghost_of, gx, n):
    """``box[k] = (lo, hi)`` corners of the ghosts of image ``k``; lo > hi (inf, -inf)
    for none."""
    kp = ghost_of.shape[0]
    box = np.empty((kp, 2, 3))
    for k in range(kp):
        for a in range(3):
            box[k, 0, a] = np.inf
            box[k, 1, a] = -np.inf
        for j in range(ghost_of.shape[1]):
            g = ghost_of[k, j]
            if g < 0:
                continue
            for a in range(3):
                box[k, 0, a] = min(box[k, 0, a], gx[g - n, a])
                box[k, 1, a] = max(box[k, 1, a], gx[g - n, a])
    return box


def build_candidates(x, h, active, alpha, nneigh, ghost_of, gx, gowner, grid=None):
    """Candidate CSR (``cand_start``, ``cand``) over extended indices.

    Rows must already be in cell order with the active rows first (``cell_permutation``).
    """
    n = x.shape[0]
    size, lo, dims, keys = grid if grid is not None else cell_grid(x, h, active, alpha)
    n_act = int((keys >= 0).sum())
    if n_act and not np.all(keys[:n_act] >= 0):
        raise ValueError("build_candidates: active rows must come first (cell order)")
    ncell = int(np.prod(dims))
    cell_start = np.searchsorted(keys[:n_act], np.arange(ncell + 1)).astype(np.int64)
    fac2 = 1.0 + alpha
    full = np.zeros(n, np.int64)
    xt = np.ascontiguousarray(x[:n_act].T)   # (3, n_act): the scans read it contiguously
    _count_real(xt, h, n_act, keys, cell_start, dims, fac2, nneigh, full)
    rcount = np.minimum(full, nneigh)
    gcount = np.zeros(n, np.int64)
    if gowner.shape[0]:
        box = ghost_boxes(ghost_of, gx, n)
        hmax = float(h[gowner].max())
        _count_ghosts(x, xt, h, n, n_act, keys, cell_start, dims, fac2, ghost_of, gx,
                      gowner, box, hmax, gcount)
    # the list is allocated once, at its final size: real block then ghosts per row
    # (growing a real-only list would copy it: some 270 B per particle more at the peak
    # of a re-sort)
    start = np.zeros(n + 1, np.int64)
    _prefix(rcount + gcount, start)
    cand = np.zeros(int(start[-1]), np.int32)
    _fill_real(xt, h, n_act, keys, cell_start, dims, fac2, nneigh, full, start, cand,
               3 * int(np.diff(cell_start).max(initial=0)))
    del xt
    if gowner.shape[0] == 0:
        return start, cand
    used = gcount
    _fill_ghosts(x, h, n, n_act, start, rcount, cand, ghost_of, gx, gowner, fac2, box, hmax,
                 used)
    used += rcount
    if start[-1] != used.sum():
        # rows beyond nneigh real candidates keep fewer ghosts than were counted
        start = _close_gaps(start, used, cand)
        cand = cand[:start[-1]].copy()
    return start, cand


# --------------------------------------------------------------------------- classification


@njit(cache=True, inline="always")
def _candidate_offset(x, h, gx, gowner, n, i, j):
    """``(owner row, x_i - x_j, squared support (h_i + h_o)^2)`` of candidate ``j``."""
    if j < n:
        o = np.int64(j)
        dx0 = x[i, 0] - x[j, 0]
        dx1 = x[i, 1] - x[j, 1]
        dx2 = x[i, 2] - x[j, 2]
    else:
        o = np.int64(gowner[j - n])
        dx0 = x[i, 0] - gx[j - n, 0]
        dx1 = x[i, 1] - gx[j - n, 1]
        dx2 = x[i, 2] - gx[j - n, 2]
    s = h[i] + h[o]
    return o, dx0 * dx0 + dx1 * dx1 + dx2 * dx2, s * s


@njit(cache=True, inline="always")
def first_ghost(cand, a, b, n):
    """First position in the ascending ``cand[a:b]`` holding a ghost (index >= n), or b."""
    lo = a
    hi = b
    while lo < hi:
        mid = (lo + hi) // 2
        if cand[mid] < n:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _flag_block(x, h, active, gx, gowner, n, cand, i, a, b, p0, flag, want_dp, ghosts):
    """True-neighbour flags of the candidates ``cand[a:b]`` of row i into ``flag[p - p0]``:
    all real rows, or (``ghosts``) all ghosts (extended index >= n: the ghost's position,
    its owner's h and activity).  Returns their count and ``min r^2/(h_i + h_j)^2``
    (1e300: none, or not ``want_dp``).  ``ghosts`` does not change inside the loop, which
    the compiler splits in two loops without a branch."""
    c = 0
    best = 1e300
    xi0 = x[i, 0]
    xi1 = x[i, 1]
    xi2 = x[i, 2]
    hi = h[i]
    for p in range(np.uint64(a), np.uint64(b)):   # unsigned: contiguous loads (_fill_real)
        if ghosts:
            g = cand[p] - n
            o = gowner[g]
            d0 = xi0 - gx[g, 0]
            d1 = xi1 - gx[g, 1]
            d2 = xi2 - gx[g, 2]
        else:
            o = cand[p]
            d0 = xi0 - x[o, 0]
            d1 = xi1 - x[o, 1]
            d2 = xi2 - x[o, 2]
        s = hi + h[o]
        r2 = d0 * d0 + d1 * d1 + d2 * d2
        s2 = s * s
        true = (r2 < s2) & (active[o] == 1)
        flag[p - np.uint64(p0)] = 1 if true else 0
        c += 1 if true else 0
        if want_dp:
            best = min(best, r2 / s2 if true else 1e300)
    return c, best


@njit(parallel=True, cache=True, error_model="numpy", fastmath=FASTMATH)
def classify_pass(cand_start, cand, nbr_end, x, h, active, gx, gowner, lneigh, nmax, count,
                  hred, dpnear, want_dp):
    """Sort each active row's candidates into its true neighbours first, the others after,
    both ascending, in place: the true neighbours of ``i`` are then
    ``cand[cand_start[i]:nbr_end[i]]`` (``count[i]`` of them), the list the pair loops
    read, with no second copy of it.  ``nbr_end[i]`` on entry marks the previous split
    (``cand_start[i + 1]`` right after a re-sort); ``nmax`` bounds a row's candidates.

    ``hred[i]`` = h after the ``Lneigh`` reduction (or h); ``dpnear[i] = min_j r/h_ij`` (0
    without neighbour; only computed when ``want_dp``, for Xi_Stab)."""
    n = x.shape[0]
    nblk = (n + 63) // 64
    for blk in prange(nblk):
        flag = np.empty(max(nmax, 1), np.uint8)
        seg = np.empty(max(nmax, 1), np.int32)
        rest = np.empty(max(nmax, 1), np.int32)
        for i in range(blk * 64, min(n, (blk + 1) * 64)):
            count[i] = 0
            hred[i] = h[i]
            dpnear[i] = 0.0
            p0 = cand_start[i]
            p1 = cand_start[i + 1]
            if active[i] != 1:
                continue
            pe = nbr_end[i]
            # flag the candidates in their present order (most rows keep their split): each
            # block is ascending, its real rows (< n) before its ghosts, so four loops
            # without a branch on the index
            pr = first_ghost(cand, p0, pe, n)
            pg = first_ghost(cand, pe, p1, n)
            c0, b0 = _flag_block(x, h, active, gx, gowner, n, cand, i, p0, pr, p0, flag,
                                 want_dp, False)
            c1, b1 = _flag_block(x, h, active, gx, gowner, n, cand, i, pr, pe, p0, flag,
                                 want_dp, True)
            c2, b2 = _flag_block(x, h, active, gx, gowner, n, cand, i, pe, pg, p0, flag,
                                 want_dp, False)
            c3, b3 = _flag_block(x, h, active, gx, gowner, n, cand, i, pg, p1, p0, flag,
                                 want_dp, True)
            c = c0 + c1 + c2 + c3
            moved = (pe - p0) - (c0 + c1) + (c2 + c3)   # true ones that left + new ones
            best = min(min(b0, b1), min(b2, b3))
            if moved and pe == p1:
                # one ascending block (right after a re-sort): split it in place, true
                # neighbours to the front, the others after, both ascending.  Branch-free
                # (the flags are unpredictable): a false one also lands at cand[p0 + t]
                # (t <= q: already read), where the next true one or rest[0] overwrites it
                t = 0
                r = 0
                for q in range(p1 - p0):
                    f = np.int64(flag[q])
                    e = cand[p0 + q]
                    cand[p0 + t] = e
                    rest[r] = e
                    t += f
                    r += 1 - f
                for q in range(r):
                    cand[p0 + t + q] = rest[q]
            elif moved:
                # merge the two ascending blocks back into one ascending list and split it
                # again in the same way
                for q in range(p1 - p0):
                    seg[q] = cand[p0 + q]
                na = pe - p0
                ia = 0
                ib = na
                t = 0
                r = 0
                for _ in range(p1 - p0):
                    if ib >= p1 - p0 or (ia < na and seg[ia] < seg[ib]):
                        k = ia
                        ia += 1
                    else:
                        k = ib
                        ib += 1
                    f = np.int64(flag[k])
                    cand[p0 + t] = seg[k]
                    rest[r] = seg[k]
                    t += f
                    r += 1 - f
                for q in range(r):
                    cand[p0 + t + q] = rest[q]
            nbr_end[i] = p0 + c
            count[i] = c
            if want_dp and c > 0:
                dpnear[i] = 2.0 * np.sqrt(best)
            if lneigh > 0 and c > lneigh:
                rat = np.empty(c)
                for k in range(c):
                    o, r2, s2 = _candidate_offset(x, h, gx, gowner, n, i, cand[p0 + k])
                    rat[k] = np.sqrt(r2 / s2)
                rat.sort()
                hred[i] = h[i] * rat[lneigh - 1]


# ------------------------------------------------------------------------ re-sort criterion
#
# The candidates of a re-sort stay valid while no pair can have come within its support
# without having been a candidate: ``|dx_i - dx_j| < sqrt(1 + alpha) (h_i^s + h_j^s) -
# (h_i + h_j)`` for every pair now closer than ``h_i + h_j`` (``dx`` the displacement since
# the re-sort, ``h^s`` the h of then).  Radioss bounds ``|dx_i - dx_j|`` by the spread of
# all displacements (``MAJORD``, half the diagonal of their box) and refines it by voxels
# (sec. 2.4, step 4).  Here every particle is tested against the spread of its own
# neighbourhood: voxels of side at least ``2 h_max`` (so that a particle's neighbours lie in
# its voxel and the 26 around it), the displacement box of each voxel, and for voxel ``V``
# ``M_V`` = half the diagonal of the union of the boxes of ``V`` and its neighbours.  A pair
# (i in A, j in B) has both displacements in that union for A and for B, so
# ``|dx_i - dx_j| <= min(2 M_A, 2 M_B) <= M_A + M_B``, and the test per particle
# ``sqrt(1 + alpha) h_i^s - M_V(i) > h_i`` keeps every pair valid.  Ghosts take part with
# their own displacement ``A dx_o`` (the image of the owner's) in the voxel of their
# current position, and their owner is tested against that voxel too: a particle running
# towards a wall closes on its ghosts twice as fast as a uniform flow shows.  A particle
# that has come within ``h_i + h_max`` of every plane of an image it has no ghost for
# (the ghosts are chosen at the re-sort) also asks for a re-sort.  The voxels are only
# built when the spread of all displacements (Radioss' MAJORD, ghosts included) fails the
# test, so a flow with no relative motion costs one parallel pass.  Every step is a min, a
# max or a flag: the answer does not depend on the thread count.

VOXELS_MAX = 1 << 17   # the voxel side grows beyond 2 h_max rather than exceed this count
RESORT_BLOCK = 4096    # rows per parallel task


@njit(cache=True, inline="always")
def _voxel_of(p0, p1, p2, lo, size, dims):
    i0 = min(max(int((p0 - lo[0]) / size), 0), dims[0] - 1)
    i1 = min(max(int((p1 - lo[1]) / size), 0), dims[1] - 1)
    i2 = min(max(int((p2 - lo[2]) / size), 0), dims[2] - 1)
    return (i0 * dims[1] + i1) * dims[2] + i2


@njit(cache=True, inline="always")
def _ghost_point(A, b, m, x, o):
    """``A_m x_o + b_m``."""
    return (A[m, 0, 0] * x[o, 0] + A[m, 0, 1] * x[o, 1] + A[m, 0, 2] * x[o, 2] + b[m, 0],
            A[m, 1, 0] * x[o, 0] + A[m, 1, 1] * x[o, 1] + A[m, 1, 2] * x[o, 2] + b[m, 1],
            A[m, 2, 0] * x[o, 0] + A[m, 2, 1] * x[o, 1] + A[m, 2, 2] * x[o, 2] + b[m, 2])


@njit(cache=True, inline="always")
def _ghost_shift(A, m, x, x_sort, o):
    """``A_m (x_o - x_o^s)``, the ghost's displacement since the re-sort."""
    d0 = x[o, 0] - x_sort[o, 0]
    d1 = x[o, 1] - x_sort[o, 1]
    d2 = x[o, 2] - x_sort[o, 2]
    return (A[m, 0, 0] * d0 + A[m, 0, 1] * d1 + A[m, 0, 2] * d2,
            A[m, 1, 0] * d0 + A[m, 1, 1] * d1 + A[m, 1, 2] * d2,
            A[m, 2, 0] * d0 + A[m, 2, 1] * d1 + A[m, 2, 2] * d2)


@njit(cache=True, inline="always")
def _widen(box, v, d0, d1, d2):
    box[v, 0] = min(box[v, 0], d0)
    box[v, 1] = min(box[v, 1], d1)
    box[v, 2] = min(box[v, 2], d2)
    box[v, 3] = max(box[v, 3], d0)
    box[v, 4] = max(box[v, 4], d1)
    box[v, 5] = max(box[v, 5], d2)


@njit(parallel=True, cache=True)
def need_resort_kernel(x, x_sort, h, h_sort, active, sorted_flag, fac, g_owner, g_image, A, b,
                       members, image_used, p_origin, p_normal, own_images):
    """Re-sort test (comment above; sec. 2.4): a new row, an image missing, or the spread
    of the displacements (Radioss' MAJORD; the ghosts' through the box of their images),
    and where that asks for a re-sort, the voxel test (``_voxel_test``) decides.
    ``sorted_flag[i]`` is 1 for rows active at the last sort; it is cleared here for rows
    found inactive, so a row deactivated then reused forces a re-sort.  ``g_owner`` /
    ``g_image`` are the ghosts of the last sort, ``A``, ``b``, ``members`` the images
    (ghosts.Images), ``image_used[m]`` 1 when image m has ghosts, ``own_images[i, m // 64]``
    bit ``m % 64`` set when row i has a ghost of image m (``image_bits``)."""
    n = x.shape[0]
    nblk = max((n + RESORT_BLOCK - 1) // RESORT_BLOCK, 1)
    lo = np.full((nblk, 3), np.inf)
    hi = np.full((nblk, 3), -np.inf)
    dbox = np.empty((nblk, 6))
    hmx = np.zeros(nblk)
    hsmx = np.zeros(nblk)
    slack = np.full(nblk, np.inf)
    new_row = np.zeros(nblk, np.uint8)
    for blk in prange(nblk):
        for a in range(3):
            dbox[blk, a] = np.inf
            dbox[blk, 3 + a] = -np.inf
        for i in range(blk * RESORT_BLOCK, min(n, (blk + 1) * RESORT_BLOCK)):
            if active[i] != 1:
                sorted_flag[i] = 0   # deactivated: its lists are stale if it comes back
                continue
            if sorted_flag[i] != 1:
                new_row[blk] = 1
            hmx[blk] = max(hmx[blk], h[i])
            hsmx[blk] = max(hsmx[blk], h_sort[i])
            slack[blk] = min(slack[blk], fac * h_sort[i] - h[i])
            for a in range(3):
                lo[blk, a] = min(lo[blk, a], x[i, a])
                hi[blk, a] = max(hi[blk, a], x[i, a])
            _widen(dbox, blk, x[i, 0] - x_sort[i, 0], x[i, 1] - x_sort[i, 1],
                   x[i, 2] - x_sort[i, 2])
    if new_row.any():
        return True
    hmax = hmx.max()
    if not hmax > 0.0:
        return False   # no active particle
    dlo = np.empty(3)
    dhi = np.empty(3)
    for a in range(3):
        dlo[a] = dbox[:, a].min()
        dhi[a] = dbox[:, 3 + a].max()
    # the ghosts' displacements A_m dx lie in the boxes of the images of (dlo, dhi)
    ulo = dlo.copy()
    uhi = dhi.copy()
    for m in range(members.shape[0]):
        if image_used[m] == 0:
            continue
        for a in range(3):
            s_lo = 0.0
            s_hi = 0.0
            for c in range(3):
                s_lo += min(A[m, a, c] * dlo[c], A[m, a, c] * dhi[c])
                s_hi += max(A[m, a, c] * dlo[c], A[m, a, c] * dhi[c])
            ulo[a] = min(ulo[a], s_lo)
            uhi[a] = max(uhi[a], s_hi)
    e2 = 0.0
    for a in range(3):
        e2 += (uhi[a] - ulo[a]) ** 2
    majord = 0.5 * np.sqrt(e2)
    # a particle without the ghost of a plane had d > sqrt(1 + alpha) (h^s + h_max^s) at
    # the re-sort and needs it below h + h_max: no particle can have come that close
    # when no displacement reaches the smallest such slack towards any plane
    margin = slack.min() + fac * hsmx.max() - hmax
    kp = p_origin.shape[0]
    test_images = False
    for k in range(kp):
        towards = 0.0
        for a in range(3):
            towards -= min(p_normal[k, a] * dlo[a], p_normal[k, a] * dhi[a])
        if towards >= margin:
            test_images = True
    hit = np.zeros(nblk, np.uint8)
    missing = np.zeros(nblk, np.uint8)
    nimg = members.shape[0]
    for blk in prange(nblk):
        near = np.zeros(max(kp, 1), np.uint8)
        for i in range(blk * RESORT_BLOCK, min(n, (blk + 1) * RESORT_BLOCK)):
            if active[i] != 1:
                continue
            if fac * h_sort[i] - majord <= h[i]:
                hit[blk] = 1
            if not test_images:
                continue
            # an image it has no ghost for, now within reach of all its planes
            any_near = False
            for k in range(kp):
                d = plane_distance(x, i, p_origin, p_normal, k)
                near[k] = d < h[i] + hmax
                if near[k]:
                    any_near = True
            if not any_near:
                continue
            for m in range(nimg):
                if (own_images[i, m // 64] >> np.uint64(m % 64)) & np.uint64(1):
                    continue
                need = True
                for slot in range(3):
                    k = members[m, slot]
                    if k >= 0 and near[k] == 0:
                        need = False
                if need:
                    missing[blk] = 1
    if missing.any():
        return True
    if not hit.any():
        return False
    return _voxel_test(x, x_sort, h, h_sort, active, fac, g_owner, g_image, A, b, hmax,
                       lo, hi)


@njit(parallel=True, cache=True)
def _voxel_test(x, x_sort, h, h_sort, active, fac, g_owner, g_image, A, b, hmax, lo, hi):
    """The per-voxel test of the comment above (``lo``, ``hi``: per-block boxes of the
    active positions): True when some particle or ghost owner fails it."""
    n = x.shape[0]
    ng = g_owner.shape[0]
    glo = np.empty(3)
    ghi = np.empty(3)
    for a in range(3):
        glo[a] = lo[:, a].min()
        ghi[a] = hi[:, a].max()
    for g in range(ng):   # the grid holds the ghosts too
        o = g_owner[g]
        if active[o] != 1:
            continue
        p0, p1, p2 = _ghost_point(A, b, g_image[g], x, o)
        glo[0] = min(glo[0], p0)
        glo[1] = min(glo[1], p1)
        glo[2] = min(glo[2], p2)
        ghi[0] = max(ghi[0], p0)
        ghi[1] = max(ghi[1], p1)
        ghi[2] = max(ghi[2], p2)
    for a in range(3):
        if not (np.isfinite(glo[a]) and np.isfinite(ghi[a])):
            return False   # NaN or infinite positions: the cycle's finite check stops the run
    size = 2.0 * hmax * (1.0 + 1e-9)
    dims = np.ones(3, np.int64)
    while True:
        for a in range(3):
            dims[a] = int((ghi[a] - glo[a]) / size) + 1
        if dims[0] * dims[1] * dims[2] <= VOXELS_MAX:
            break
        size *= 1.26
    nvox = dims[0] * dims[1] * dims[2]
    box = np.empty((nvox, 6))
    for v in prange(nvox):
        for a in range(3):
            box[v, a] = np.inf
            box[v, 3 + a] = -np.inf
    # (serial: one writer per voxel; min and max in any order give the same box)
    for i in range(n):
        if active[i] == 1:
            v = _voxel_of(x[i, 0], x[i, 1], x[i, 2], glo, size, dims)
            _widen(box, v, x[i, 0] - x_sort[i, 0], x[i, 1] - x_sort[i, 1],
                   x[i, 2] - x_sort[i, 2])
    for g in range(ng):
        o = g_owner[g]
        m = g_image[g]
        if active[o] != 1:
            continue
        p0, p1, p2 = _ghost_point(A, b, m, x, o)
        d0, d1, d2 = _ghost_shift(A, m, x, x_sort, o)
        _widen(box, _voxel_of(p0, p1, p2, glo, size, dims), d0, d1, d2)
    # M_V: half the diagonal of the union of the 27 boxes around V
    reach = np.zeros(nvox)
    for v in prange(nvox):
        if not box[v, 0] <= box[v, 3]:
            continue   # empty voxel: nobody is tested against it
        i0 = v // (dims[1] * dims[2])
        i1 = (v // dims[2]) % dims[1]
        i2 = v % dims[2]
        u = np.empty(6)
        for a in range(3):
            u[a] = np.inf
            u[3 + a] = -np.inf
        for j0 in range(max(i0 - 1, 0), min(i0 + 2, dims[0])):
            for j1 in range(max(i1 - 1, 0), min(i1 + 2, dims[1])):
                for j2 in range(max(i2 - 1, 0), min(i2 + 2, dims[2])):
                    w = (j0 * dims[1] + j1) * dims[2] + j2
                    for a in range(3):
                        u[a] = min(u[a], box[w, a])
                        u[3 + a] = max(u[3 + a], box[w, 3 + a])
        e0 = u[3] - u[0]
        e1 = u[4] - u[1]
        e2 = u[5] - u[2]
        reach[v] = 0.5 * np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    nblk = max((n + RESORT_BLOCK - 1) // RESORT_BLOCK, 1)
    hit = np.zeros(nblk, np.uint8)
    for blk in prange(nblk):
        for i in range(blk * RESORT_BLOCK, min(n, (blk + 1) * RESORT_BLOCK)):
            if active[i] != 1:
                continue
            v = _voxel_of(x[i, 0], x[i, 1], x[i, 2], glo, size, dims)
            if fac * h_sort[i] - reach[v] <= h[i]:
                hit[blk] = 1
                break
    if hit.any():
        return True
    gblk = max((ng + RESORT_BLOCK - 1) // RESORT_BLOCK, 1)
    ghit = np.zeros(gblk, np.uint8)
    for blk in prange(gblk):
        for g in range(blk * RESORT_BLOCK, min(ng, (blk + 1) * RESORT_BLOCK)):
            o = g_owner[g]
            if active[o] != 1:
                continue
            p0, p1, p2 = _ghost_point(A, b, g_image[g], x, o)
            if fac * h_sort[o] - reach[_voxel_of(p0, p1, p2, glo, size, dims)] <= h[o]:
                ghit[blk] = 1
                break
    return ghit.any()


def image_bits(n: int, owner: np.ndarray, image: np.ndarray, n_images: int) -> np.ndarray:
    """``bits[i, m // 64]`` bit ``m % 64`` set when row i owns a ghost of image m."""
    bits = np.zeros((n, max((n_images + 63) // 64, 1)), np.uint64)
    if owner.size:
        np.bitwise_or.at(bits, (owner, image // 64),
                         np.left_shift(np.uint64(1), (image % 64).astype(np.uint64)))
    return bits
