"""General inlet, Ityp 1 (radioss_sph_inout.md 3.4, 3.9; keyword comments 3, 11-15).

At the beginning of each cycle, with ``Vn = f_Vn(t - DT1/2)`` (no scale),
``rho_in = Fscaler f_r(t)`` (or ``Fscaler``) and ``e_in = FscaleE f_E(t)`` (or ``FscaleE``,
energy per unit volume):

1. zone particles (``0 <= d < Dist``, part ``part_ID``) get ``v = Vn n``; the kinetic
   energy change ``m (Vn^2 - |v_old|^2)/2`` is external work;
2. each segment J accumulates ``M_J += rho_in A_J |Vn| DT1`` (``A_J`` the starter area);
3. every segment with ``M_J >= mp`` takes one reserve particle (at most one per segment and
   cycle, surplus carried: ``M_J -= mp``), placed at the segment centroid with
   ``v = Vn n``, ``rho = rho_old = rho_in``, ``eint = e_in rho_ref / rho_in``, ``h = h_new``,
   ``a = 0``, its stress as it was (0 for reserve particles), flagged in the zone; the
   external work gains ``m Vn^2/2 + eint V0``;
4. not enough reserve particles for the segments due: ``SolverStop`` naming the condition,
   the time, and how many particles the inlet needs until Tstop at the current rate.

The comparison ``M_J >= mp`` allows a relative rounding of 1e-9 so that exact multiples
of ``mp`` accumulated in floating point inject on time.

After the forces (``impose_velocity``) the normal velocity of zone particles is set to
``f_Vn(t + DT2/2)`` through their acceleration, the tangential part left to the dynamics.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from radsph.boundaries.inout import reserve as reserve_ops
from radsph.boundaries.inout.functions import lookup
from radsph.boundaries.inout.surfaces import segment_centroids, segment_normals
from radsph.boundaries.inout.zones import Condition, impose_normal_velocity, in_inlet_zone
from radsph.errors import SolverStop

_INJECT_TOL = 1e-9


@njit(cache=True)
def _set_zone_velocity(rows, d, n, vn, dist, flag, v, mass, zone, zone_normal, zone_dist):
    """Step 1 on the candidate ``rows`` (signed distance ``d``, nearest normal ``n``): the
    rows of the zone ``0 <= d < Dist`` get ``v = Vn n`` and the zone flag, normal and
    distance.  Returns, in row order, the work ``m (Vn^2 - |v_old|^2)/2`` of each zone row
    (summed by the caller)."""
    work = np.empty(rows.shape[0])
    k = 0
    for q in range(rows.shape[0]):
        dq = d[q]
        if not in_inlet_zone(dq, dist):
            continue
        i = rows[q]
        v2 = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2]
        work[k] = 0.5 * mass[i] * (vn * vn - v2)
        k += 1
        for a in range(3):
            v[i, a] = vn * n[q, a]
            zone_normal[i, a] = n[q, a]
        zone[i] = flag
        zone_dist[i] = dq
    return work[:k]


class InletCondition(Condition):
    """/SPH/INOUT Ityp 1 (see module doc).

    ``placement``: ``"flux"`` (the default; keyword comment 11: the particle enters the
    centroid at the time ``t*`` the flux integral reaches ``mp`` and has moved
    ``|Vn| (t - t*) = (M_J - mp) / (rho_in A_J)`` along its velocity by the end of the
    cycle, at most ``|Vn| DT1``) or ``"centroid"`` (the OpenRadioss source: on the segment
    centroid at the end of the cycle, up to ``|Vn| DT1`` behind its place;
    docs/differences_from_radioss.md, validation/FINDINGS.md OB-8).
    """

    placement = "flux"

    def __init__(self, index, spec, part_index, part_id, surface, model, state, tstop: float):
        super().__init__(index, spec, part_index, part_id, surface)
        self.rho = lookup(model, spec.fct_IDr, spec.Fscaler, "fct_IDr")
        self.energy = lookup(model, spec.fct_IDE, spec.FscaleE, "fct_IDE")
        self.vn = lookup(model, spec.fct_IDVn, 1.0, "fct_IDVn") if spec.fct_IDVn \
            else lookup(model, 0, 0.0, "fct_IDVn")
        self.tstop = float(tstop)
        parts, mats = state.parts, state.materials
        self.mp = float(parts.mp[part_index])
        self.rho_ref = float(mats.rho_ref[parts.mat[part_index]])
        h_new = float(parts.h_new[part_index]) if parts.h_new is not None else 0.0
        if h_new <= 0.0:
            h_new = (math.sqrt(2.0) * self.mp / self.rho_ref) ** (1.0 / 3.0)
        self.h_new = h_new
        self.accumulated = np.zeros(surface.n_segments)    # M_J
        self.injected_per_segment = np.zeros(surface.n_segments, np.int64)

    def set_areas(self, verts: np.ndarray) -> None:
        from radsph.boundaries.inout.surfaces import segment_areas
        self.surface.area0 = segment_areas(verts, self.surface.is_tri)

    @property
    def areas(self) -> np.ndarray:
        return self.surface.area0

    def rate(self, t: float, dt1: float) -> float:
        """Current injection rate in particles per unit time."""
        return float(self.rho(t) * np.sum(self.areas) * abs(self.vn(t - 0.5 * dt1)) / self.mp)

    def begin_cycle(self, state, nodes, t: float, dt1: float) -> tuple[int, float, float]:
        """Zone velocity, flux accumulation, injection.  Returns (n injected, mass, work)."""
        vn = self.vn(t - 0.5 * dt1)
        rho_in = self.rho(t)
        e_in = self.energy(t)
        verts = self.surface.vertices(state, nodes)
        seg_n = segment_normals(verts)
        work = 0.0

        # 1. zone particles: whole velocity set to Vn n
        rows, d, n = self.distances(state, verts, self.Dist)
        row_work = _set_zone_velocity(rows, d, n, float(vn), self.Dist, self.zone_flag,
                                      state.v, state.mass, state.zone, state.zone_normal,
                                      state.zone_dist)
        if row_work.size:
            work += float(np.sum(row_work))

        # 2. mass flux accumulated per segment
        self.accumulated += rho_in * self.areas * abs(vn) * dt1

        # 3. injection, one particle per due segment
        due = np.flatnonzero(self.accumulated >= self.mp * (1.0 - _INJECT_TOL))
        k = int(due.size)
        if k == 0:
            self.external_work += work
            return 0, 0.0, work
        stock = reserve_ops.available(state, self.part_index)
        if stock < k:
            raise self._empty_reserve(state, t, dt1, k, stock)
        new = reserve_ops.take(state, self.part_index, k)
        centres = segment_centroids(verts, self.surface.is_tri)[due]
        nn = seg_n[due]
        e_per_v0 = e_in * self.rho_ref / rho_in if rho_in != 0.0 else 0.0
        if self.placement == "flux" and rho_in > 0.0:
            surplus = self.accumulated[due] - self.mp
            run = np.minimum(np.maximum(surplus, 0.0) / (rho_in * self.areas[due]),
                             abs(vn) * dt1)
            centres = centres + (math.copysign(1.0, vn) * run)[:, None] * nn
        state.active[new] = 1
        state.x[new] = centres
        state.v[new] = vn * nn
        state.a[new] = 0.0
        state.rho[new] = rho_in
        state.rho_old[new] = rho_in
        state.eint[new] = e_per_v0
        state.h[new] = self.h_new
        state.zone[new] = self.zone_flag
        state.zone_normal[new] = nn
        state.zone_dist[new] = 0.0
        state.veln_old[new] = 0.0
        m = state.mass[new]
        work += float(np.sum(0.5 * m * vn * vn + e_per_v0 * state.vol0[new]))
        self.accumulated[due] -= self.mp
        self.injected_per_segment[due] += 1
        mass = float(np.sum(m))
        self.n_in += k
        self.mass_in += mass
        self.external_work += work
        return k, mass, work

    def _empty_reserve(self, state, t, dt1, k, stock) -> SolverStop:
        rate = self.rate(t, dt1)
        remaining = max(self.tstop - t, 0.0)
        needed = k + int(math.ceil(rate * remaining * (1.0 - 1e-12)))
        return SolverStop(
            reason=(f"not enough reserve particles for /SPH/INOUT/{self.inout_id} "
                    f"'{self.title}' (inlet of part {self.part_id})"),
            time=float(t), cycle=int(state.cycle),
            details=[
                f"{k} inlet segments need a particle now, {stock} reserve particles are left",
                f"at the current rate ({rate:.6g} particles per unit time) the inlet needs "
                f"{needed} more particles until Tstop = {self.tstop:.6g}",
                f"add at least {needed - stock} particles to /SPH/RESERVE/{self.part_id}",
            ])

    def impose_velocity(self, state, t: float, dt2: float, dt12: float) -> float:
        """Normal velocity of zone particles set to ``f_Vn(t + DT2/2)``; returns the work."""
        rows = self.zone_rows(state)
        if rows.size == 0:
            return 0.0
        vn = self.vn(t + 0.5 * dt2)
        work = float(impose_normal_velocity(state.v, state.a, state.mass, state.zone_normal,
                                            np.asarray(rows, np.int64), float(vn),
                                            float(dt12)))
        self.external_work += work
        return work
