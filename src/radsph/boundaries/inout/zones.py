"""Zones of /SPH/INOUT conditions, recomputed every cycle (radioss_sph_inout.md 3.3).

* inlet zone: ``0 <= d < Dist``; outlet and NRF zones: ``-Dist < d < 0``, with ``d`` the
  signed distance to the condition's surface (``surfaces``);
* only active particles of the condition's part, inside the surface bounding box grown by
  the margin, are tested;
* ``state.zone[i] = 1 + k`` for the condition of index ``k`` (later conditions overwrite
  earlier ones; outlets, classified after the neighbour search, overwrite inlets);
* a particle is *non-outgoing* when it is active and its zone is 0 or an inlet zone.

``Condition`` is the common part of every condition: identification, part, surface,
accounting and flow attributes read by the outputs.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from radsph.boundaries.inout.surfaces import FAR, boxes, signed_distances


class Condition:
    """One /SPH/INOUT condition (common part).

    Attributes read by the outputs: ``inout_id``, ``Ityp``, ``title``, ``flow`` (filtered
    cumulated crossing mass, ``/TH/SPH_FLOW`` FLOW), ``flow_raw`` (unfiltered), ``mass_in``
    / ``n_in`` (mass and number of particles this condition injected), ``mass_out`` /
    ``n_out`` (mass and number it deactivated), ``external_work`` (its share).
    """

    def __init__(self, index: int, spec, part_index: int, part_id: int, surface):
        self.index = int(index)
        self.zone_flag = int(index) + 1
        self.spec = spec
        self.inout_id = int(spec.inout_id)
        self.Ityp = int(spec.Ityp)
        self.title = str(spec.title)
        self.part_index = int(part_index)
        self.part_id = int(part_id)
        self.surface = surface
        self.Dist = float(spec.Dist)
        self.flow = 0.0
        self.flow_raw = 0.0
        self.mass_in = 0.0
        self.mass_out = 0.0
        self.n_in = 0
        self.n_out = 0
        self.external_work = 0.0

    @property
    def type_name(self) -> str:
        return {1: "INLET", 2: "GENERAL OUTLET", 3: "NON-REFLECTIVE FRONTIER",
                4: "CONTROL SECTION"}.get(self.Ityp, "?")

    def distances(self, state, verts: np.ndarray, margin: float, x: np.ndarray | None = None,
                  rows: np.ndarray | None = None):
        """Candidate rows and their signed distance / nearest-segment normal.

        Candidates: active particles of the part strictly inside the bounding box of
        ``verts`` grown by ``margin`` (or the given ``rows``).  ``x`` replaces the
        positions (old positions for crossings).
        """
        if rows is None:
            rows = candidate_rows(state, self.part_index, verts, margin)
        pts = state.x[rows] if x is None else x
        lo, hi = boxes(verts)
        d, n = signed_distances(np.ascontiguousarray(pts), np.ascontiguousarray(verts),
                                np.ascontiguousarray(self.surface.is_tri), lo, hi)
        return rows, d, n

    # Rows of the zone as left by ``InOutSet.after_neighbours`` (zones, rows and activity
    # do not change until the next ``begin_cycle``, which clears it); None: recompute.
    cached_rows: np.ndarray | None = None

    def zone_rows(self, state) -> np.ndarray:
        """Rows currently flagged in this condition's zone (ascending)."""
        if self.cached_rows is not None:
            return self.cached_rows
        return np.flatnonzero(state.zone == self.zone_flag)


def set_end_velocity(state, rows: np.ndarray, v_end: np.ndarray, dt12: float) -> float:
    """Make ``v + a DT12 = v_end`` on ``rows`` through their acceleration (or set ``v``
    when ``DT12 = 0``); returns the work of the imposition, which is external work
    (``_end_row``)."""
    return float(_end_velocity(state.v, state.a, state.mass, np.asarray(rows, np.int64),
                               np.ascontiguousarray(v_end, np.float64), float(dt12)))


@njit(cache=True, inline="always")
def _end_row(v, a, mass, i, e0, e1, e2, dt12):
    """Row i ends the step at ``(e0, e1, e2)``: its acceleration becomes
    ``(v_end - v)/DT12`` (or ``v = v_end`` when ``DT12 = 0``).  Returns the work of the
    imposition [energy]: its impulse ``m (v_end - u)``, against the predicted
    ``u = v + a DT12``, times the mean velocity of the step ``(v + v_end)/2``.  That is
    the work the leapfrog update books for any force, so the energy balance of the listing
    closes: the kinetic-energy change ``m (|v_end|^2 - |u|^2)/2`` alone would miss
    ``m a.(u - v_end) DT12 / 2``, which is large where the imposed rows take large and
    opposite pair forces (an inlet zone next to its injection surface: OB-3a's listing
    showed an energy error of 62 % at L/dx = 200 and 19 % at 800)."""
    u0 = v[i, 0] + a[i, 0] * dt12
    u1 = v[i, 1] + a[i, 1] * dt12
    u2 = v[i, 2] + a[i, 2] * dt12
    work = 0.5 * mass[i] * (((e0 - u0) * (v[i, 0] + e0) + (e1 - u1) * (v[i, 1] + e1))
                            + (e2 - u2) * (v[i, 2] + e2))
    if dt12 > 0.0:
        a[i, 0] = (e0 - v[i, 0]) / dt12
        a[i, 1] = (e1 - v[i, 1]) / dt12
        a[i, 2] = (e2 - v[i, 2]) / dt12
    else:
        v[i, 0] = e0
        v[i, 1] = e1
        v[i, 2] = e2
        a[i, 0] = 0.0
        a[i, 1] = 0.0
        a[i, 2] = 0.0
    return work


@njit(cache=True)
def _end_velocity(v, a, mass, rows, v_end, dt12):
    """``set_end_velocity`` on the arrays; the work is summed serially in row order."""
    work = 0.0
    for q in range(rows.shape[0]):
        work += _end_row(v, a, mass, rows[q], v_end[q, 0], v_end[q, 1], v_end[q, 2], dt12)
    return work


@njit(cache=True)
def impose_normal_velocity(v, a, mass, zone_normal, rows, vn, dt12):
    """Normal velocity ``vn`` at the end of the step on ``rows`` (inlet, 3.8): with
    ``u = v + a DT12`` and the stored normal ``n``, ``v_end = u + (vn - u.n) n``, then
    ``_end_row``'s update and work (summed serially in row order)."""
    work = 0.0
    for q in range(rows.shape[0]):
        i = rows[q]
        u0 = v[i, 0] + a[i, 0] * dt12
        u1 = v[i, 1] + a[i, 1] * dt12
        u2 = v[i, 2] + a[i, 2] * dt12
        n0 = zone_normal[i, 0]
        n1 = zone_normal[i, 1]
        n2 = zone_normal[i, 2]
        dn = vn - ((u0 * n0 + u1 * n1) + u2 * n2)
        work += _end_row(v, a, mass, i, u0 + dn * n0, u1 + dn * n1, u2 + dn * n2, dt12)
    return work


def grown_box(verts: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Box (lo, hi) of ``verts`` grown by ``margin``."""
    return verts.reshape(-1, 3).min(axis=0) - margin, verts.reshape(-1, 3).max(axis=0) + margin


def candidate_rows(state, part_index: int, verts: np.ndarray, margin: float) -> np.ndarray:
    """Active rows of the part strictly inside the box of ``verts`` grown by ``margin``."""
    lo, hi = grown_box(verts, margin)
    return _rows_in_box(state.part, state.active, state.x, part_index, lo, hi)


def in_box(x: np.ndarray, rows: np.ndarray, verts: np.ndarray, margin: float) -> np.ndarray:
    """Mask of ``rows`` strictly inside the box of ``verts`` grown by ``margin`` (the test
    of ``candidate_rows``, on rows already known to be active rows of the part)."""
    lo, hi = grown_box(verts, margin)
    return _mask_in_box(x, rows, lo, hi)


@njit(cache=True)
def _mask_in_box(x, rows, lo, hi):
    keep = np.empty(rows.shape[0], np.bool_)
    for q in range(rows.shape[0]):
        i = rows[q]
        keep[q] = (lo[0] < x[i, 0] < hi[0] and lo[1] < x[i, 1] < hi[1]
                   and lo[2] < x[i, 2] < hi[2])
    return keep


ROW_CHUNK = 8192   # rows per chunk of part_speed_max


@njit(parallel=True, cache=True)
def _rows_in_box(part, active, x, p, lo, hi):
    """Ascending rows of part p, active, with lo < x < hi (blocks of rows in parallel:
    counts, then each block writes its rows at its offset)."""
    n = part.shape[0]
    nblk = max((n + 4095) // 4096, 1)
    keep = np.zeros(n, np.bool_)
    cnt = np.zeros(nblk + 1, np.int64)
    for b in prange(nblk):
        c = 0
        for i in range(b * 4096, min(n, b * 4096 + 4096)):
            if (part[i] == p and active[i] == 1 and lo[0] < x[i, 0] < hi[0]
                    and lo[1] < x[i, 1] < hi[1] and lo[2] < x[i, 2] < hi[2]):
                keep[i] = True
                c += 1
        cnt[b + 1] = c
    for b in range(nblk):
        cnt[b + 1] += cnt[b]
    rows = np.empty(cnt[nblk], np.int64)
    for b in prange(nblk):
        k = cnt[b]
        for i in range(b * 4096, min(n, b * 4096 + 4096)):
            if keep[i]:
                rows[k] = i
                k += 1
    return rows


@njit(parallel=True, cache=True)
def reset_zones(zone, part, of_condition):
    """``zone = 0`` on the rows of the parts with ``of_condition[part]``."""
    for i in prange(zone.shape[0]):
        if of_condition[part[i]]:
            zone[i] = 0


@njit(parallel=True, cache=True)
def _rows_by_zone(zone, nflags):
    """Ascending rows of each zone flag 1..nflags, as one array and offsets (one pass to
    count per block of rows, one to fill at the block's offset, blocks in parallel:
    ``rows[start[k]:start[k + 1]]`` are the rows of flag k + 1)."""
    n = zone.shape[0]
    nblk = max((n + 4095) // 4096, 1)
    cnt = np.zeros((nblk, nflags), np.int64)
    for b in prange(nblk):
        for i in range(b * 4096, min(n, b * 4096 + 4096)):
            z = zone[i]
            if 0 < z <= nflags:
                cnt[b, z - 1] += 1
    start = np.zeros(nflags + 1, np.int64)
    off = np.zeros((nblk, nflags), np.int64)
    for k in range(nflags):
        s = start[k]
        for b in range(nblk):
            off[b, k] = s
            s += cnt[b, k]
        start[k + 1] = s
    rows = np.empty(start[nflags], np.int64)
    for b in prange(nblk):
        fill = off[b].copy()
        for i in range(b * 4096, min(n, b * 4096 + 4096)):
            z = zone[i]
            if 0 < z <= nflags:
                rows[fill[z - 1]] = i
                fill[z - 1] += 1
    return rows, start


def rows_by_zone(zone, nflags: int) -> list[np.ndarray]:
    """``[np.flatnonzero(zone == k + 1) for k in range(nflags)]`` in one compiled pass."""
    rows, start = _rows_by_zone(zone, nflags)
    return [rows[start[k]:start[k + 1]] for k in range(nflags)]


@njit(parallel=True, cache=True)
def _non_outgoing(active, zone, is_inlet_flag, out):
    for i in prange(active.shape[0]):
        out[i] = 1 if active[i] == 1 and is_inlet_flag[zone[i]] else 0


@njit(cache=True, inline="always")
def in_inlet_zone(d, dist):
    """Signed distance ``d`` inside an inlet zone: ``0 <= d < Dist`` (``FAR``: none)."""
    return 0.0 <= d < dist and d < FAR


@njit(cache=True, inline="always")
def in_outflow_zone(d, dist):
    """Signed distance ``d`` inside an outlet / NRF zone: ``-Dist < d < 0``."""
    return d < 0.0 and d > -dist


@njit(cache=True)
def _zone_masks(d, dist):
    """Inlet and outlet / NRF zone masks of an array of distances."""
    inlet = np.empty(d.shape[0], np.bool_)
    outflow = np.empty(d.shape[0], np.bool_)
    for q in range(d.shape[0]):
        inlet[q] = in_inlet_zone(d[q], dist)
        outflow[q] = in_outflow_zone(d[q], dist)
    return inlet, outflow


def inlet_zone(d: np.ndarray, Dist: float) -> np.ndarray:
    """Mask of the inlet zone (``in_inlet_zone``) over an array of distances."""
    return _zone_masks(np.ascontiguousarray(d, np.float64), float(Dist))[0]


def outlet_zone(d: np.ndarray, Dist: float) -> np.ndarray:
    """Mask of the outlet / NRF zone (``in_outflow_zone``) over an array of distances."""
    return _zone_masks(np.ascontiguousarray(d, np.float64), float(Dist))[1]


def non_outgoing(state, is_inlet_flag: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """uint8 (n,): 1 for active rows whose zone is 0 or an inlet zone (into ``out`` when
    given, reused across cycles).

    ``is_inlet_flag[z]`` is True for zone value z = 0 and for inlet conditions.
    """
    if out is None or out.shape[0] != state.n:
        out = np.empty(state.n, np.uint8)
    _non_outgoing(state.active, state.zone, is_inlet_flag, out)
    return out


@njit(cache=True)
def _nearest_of_row(i, x, nbr_start, nbr_end, nbr, n, ghost_owner, nonout):
    best = math.inf
    nearest = -1
    has = 0
    for jj in range(nbr_start[i], nbr_end[i]):
        j = nbr[jj]
        if j == i:
            continue
        if j >= n:
            g = j - n
            if g < ghost_owner.shape[0] and nonout[ghost_owner[g]] == 1:
                has = 1
            continue
        if nonout[j] == 0:
            continue
        has = 1
        r2 = (x[j, 0] - x[i, 0]) ** 2 + (x[j, 1] - x[i, 1]) ** 2 + (x[j, 2] - x[i, 2]) ** 2
        if r2 < best:
            best = r2
            nearest = j
    return nearest, has


@njit(parallel=True, cache=True)
def _nearest_parallel(rows, x, nbr_start, nbr_end, nbr, n, ghost_owner, nonout):
    k = rows.shape[0]
    nearest = np.full(k, -1, np.int64)
    has = np.zeros(k, np.uint8)
    for q in prange(k):
        nearest[q], has[q] = _nearest_of_row(rows[q], x, nbr_start, nbr_end, nbr, n,
                                             ghost_owner, nonout)
    return nearest, has


@njit(cache=True)
def _nearest_serial(rows, x, nbr_start, nbr_end, nbr, n, ghost_owner, nonout):
    k = rows.shape[0]
    nearest = np.full(k, -1, np.int64)
    has = np.zeros(k, np.uint8)
    for q in range(k):
        nearest[q], has[q] = _nearest_of_row(rows[q], x, nbr_start, nbr_end, nbr, n,
                                             ghost_owner, nonout)
    return nearest, has


# rows below which the serial loop beats starting the threads (the outlet zone of the
# 100k channel bench, 2.5k rows, is faster in parallel: inout 13 -> 9-11 ms per step)
PARALLEL_MIN_ROWS = 1_000


def nearest_non_outgoing(rows, x, nbr_start, nbr_end, nbr, n, ghost_owner, nonout):
    """For each row: (nearest non-outgoing real true neighbour or -1, has any).

    Ghost neighbours (index >= n) count for "interacts with a non-outgoing particle"
    through their owner row, but only real rows can be the nearest one (their position
    is known).  Ties go to the lower index: lists are ascending and the test is strict.
    """
    kernel = _nearest_parallel if rows.shape[0] >= PARALLEL_MIN_ROWS else _nearest_serial
    return kernel(rows, x, nbr_start, nbr_end, nbr, n, ghost_owner, nonout)
