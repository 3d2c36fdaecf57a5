"""General outlet, Ityp 2 (radioss_sph_inout.md 3.5-3.9; keyword comments 4, 16-18;
decisions.md defects 4 and 7).

After the neighbour search:

* zone particles ``-Dist < d < 0`` of the part are flagged, their outgoing normal ``-n``
  stored; ``SPHVELN = (v.(-n), p)`` is stored for zone particles at the first call and
  refreshed every cycle for upstream particles (``d >= 0``) near the surface;
* the crossing mass is counted (``section.CrossingCounter``, +m outwards);
* a zone particle with no non-outgoing true neighbour is switched off: its kinetic
  energy (not at t = 0) and internal energy ``eint V0`` leave the external work, it is
  parked at the reserve point and pushed on top of its part's reserve.  It stays in the
  neighbour lists of this cycle, where every reader skips it (``InOutSet.after_neighbours``).
  Otherwise its nearest non-outgoing true neighbour ``p`` is kept.

After the density: ``grad_v`` and ``div v`` copied from ``p``, ``rho = rho_old (1 - div v DT1)``.

After the material law: ``P = max(FscaleP f_P(t), Pmin)``, or with ``fct_IDP = 0`` (the
continuity outlet) the Shepard mean of the pressure around ``p``,
``sum_j V_j W_pj p_j / sum_j V_j W_pj`` over ``p`` and its non-outgoing real neighbours
(no clip; without ``p`` the particle keeps its own).  Radioss copies ``p``'s own pressure;
``OutletCondition.continuity_pressure = "nearest"`` does so too.  The copy is a positive
feedback: ``p`` sees its own pressure on its downstream side and the interior's on its
upstream side, so a pressure excess at ``p`` decelerates it, compresses it and grows (a
jet's sheet into such an outlet piles up and splashes, validation OB-8;
docs/differences_from_radioss.md).  In the mean, ``p`` weighs ``V_p W(0) / sum V W``.
Only the spherical part of the stress is replaced, ``sig_kk += P_current - P``, and
``(P - P_current)(m/rho - m/rho_old)`` is external work.

Velocity (after ``a = F/m``): ``v_i = u_p + grad(u)_p (x_i - x_p)`` with ``u = v + a DT12``
the predicted velocities and ``grad(u)_p`` the Shepard-normalised SPH gradient over ``p``'s
non-outgoing real neighbours (``p`` itself in the normalisation through ``W(0)``); an
incoming normal component (``v_i.(-n) < 0``) is removed; ``a = (v_i - v)/DT12`` and the
kinetic energy change is external work.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from radsph.boundaries.inout._kernel import kernel_dw_over_r, kernel_w
from radsph.boundaries.inout.flow_filter import ButterworthFilter
from radsph.boundaries.inout.functions import lookup
from radsph.boundaries.inout.section import CrossingCounter
from radsph.boundaries.inout.surfaces import FAR
from radsph.boundaries.inout.zones import (
    PARALLEL_MIN_ROWS,
    Condition,
    in_box,
    in_outflow_zone,
    set_end_velocity,
)


def pressure_of(sig: np.ndarray) -> np.ndarray:
    """p = -(sxx + syy + szz)/3."""
    return -(sig[..., 0] + sig[..., 1] + sig[..., 2]) / 3.0


@njit(parallel=True, cache=True)
def _mark_outflow_zone(rows, d, n, dist, flag, first, v, sig, zone, zone_normal, zone_dist,
                       veln_old):
    """Zone flag, outgoing normal ``-n`` and distance of the candidates ``rows`` inside the
    zone ``-Dist < d < 0``; SPHVELN ``(v . (-n), p)`` of those upstream (``0 <= d``, within
    reach) and, on the first call, of the zone ones (3.5).  ``rows`` are distinct."""
    for q in prange(rows.shape[0]):
        i = rows[q]
        dq = d[q]
        in_zone = in_outflow_zone(dq, dist)
        if in_zone:
            zone[i] = flag
            zone_dist[i] = dq
            for a in range(3):
                zone_normal[i, a] = -n[q, a]
        if (in_zone and first) or (dq >= 0.0 and dq < FAR):
            veln_old[i, 0] = (v[i, 0] * -n[q, 0] + v[i, 1] * -n[q, 1]) + v[i, 2] * -n[q, 2]
            veln_old[i, 1] = -(sig[i, 0] + sig[i, 1] + sig[i, 2]) / 3.0


@njit(cache=True)
def _copy_density_terms(rows, near, grad_v, divv, rho, rho_old, dt1):
    """Zone rows with a nearest particle p take its velocity gradient and div v, and
    ``rho = rho_old (1 - div v_p DT1)`` (3.6).  Every p is upstream (outside the zone),
    so no row reads a value written in this loop."""
    for q in range(rows.shape[0]):
        i = rows[q]
        p = near[i]
        if p < 0:
            continue
        for k in range(9):
            grad_v[i, k] = grad_v[p, k]
        divv[i] = divv[p]
        rho[i] = rho_old[i] * (1.0 - divv[p] * dt1)


def impose_pressure(state, rows: np.ndarray, p_new: np.ndarray) -> float:
    """Replace the spherical part of the stress of ``rows`` by ``-p_new``; returns the work."""
    if rows.size == 0:
        return 0.0
    p_cur = pressure_of(state.sig[rows])
    state.sig[rows, 0:3] += (p_cur - p_new)[:, None]
    m = state.mass[rows]
    dvol = m / state.rho[rows] - m / state.rho_old[rows]
    return float(np.sum((p_new - p_cur) * dvol))


@njit(cache=True)
def _neighbourhood_pressure_at(p, x, mass, rho, h, sig, nonout, nbr_start, nbr_end, nbr, n):
    """Shepard mean of the pressure [Pa] around row p: ``sum_j V_j W_pj p_j / sum_j V_j W_pj``
    over p (through ``W(0)``) and its non-outgoing real neighbours, ``V = m / rho``,
    ``p = -tr(sig)/3``; the same stencil as the velocity gradient of ``_gradient_at``."""
    w = mass[p] / rho[p] / (math.pi * h[p] ** 3)
    wsum = w
    psum = w * (-(sig[p, 0] + sig[p, 1] + sig[p, 2]) / 3.0)
    for jj in range(nbr_start[p], nbr_end[p]):
        j = nbr[jj]
        if j >= n or j == p or nonout[j] == 0:
            continue
        dx0, dx1, dx2 = x[p, 0] - x[j, 0], x[p, 1] - x[j, 1], x[p, 2] - x[j, 2]
        r = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        w = mass[j] / rho[j] * kernel_w(r, 0.5 * (h[p] + h[j]))
        wsum += w
        psum += w * (-(sig[j, 0] + sig[j, 1] + sig[j, 2]) / 3.0)
    return psum / wsum


@njit(parallel=True, cache=True)
def _neighbourhood_pressures(rows, x, mass, rho, h, sig, nonout, start, end, nbr, n):
    out = np.empty(rows.shape[0])
    for u in prange(rows.shape[0]):   # one gather per row: any thread count, same result
        out[u] = _neighbourhood_pressure_at(rows[u], x, mass, rho, h, sig, nonout, start, end,
                                            nbr, n)
    return out


def neighbourhood_pressures(state, near: np.ndarray, nonout: np.ndarray) -> np.ndarray:
    """Pressure [Pa] of the continuity outlet for zone rows whose nearest non-outgoing
    particles are ``near`` (all >= 0): ``_neighbourhood_pressure_at`` of each distinct
    particle once."""
    nl = state.neighbours
    uniq, which = _distinct(np.asarray(near, np.int64), state.x.shape[0])
    p_of = _neighbourhood_pressures(uniq, state.x, state.mass, state.rho, state.h, state.sig,
                                    nonout, np.asarray(nl.nbr_start, np.int64),
                                    np.asarray(nl.nbr_end, np.int64), np.asarray(nl.nbr),
                                    state.n)
    return p_of[which]


NGRAD = 18   # per nearest particle: u_p (3), limiter lo (3) and hi (3), grad u_p (9)


@njit(cache=True)
def _gradient_at(p, x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12, out):
    """What the extrapolation needs from the nearest non-outgoing particle p, into
    ``out`` (NGRAD,): its predicted velocity ``u_p = v + a DT12``, the range (lo, hi) of
    ``u`` over p and the non-outgoing neighbours that build the gradient, and the
    Shepard-normalised gradient of ``u`` at p (row-major)."""
    upx = v[p, 0] + a[p, 0] * dt12
    upy = v[p, 1] + a[p, 1] * dt12
    upz = v[p, 2] + a[p, 2] * dt12
    lox, loy, loz = upx, upy, upz
    hix, hiy, hiz = upx, upy, upz
    g00 = g01 = g02 = g10 = g11 = g12 = g20 = g21 = g22 = 0.0   # no (3, 3) per row
    wsum = mass[p] / rho[p] / (math.pi * h[p] ** 3)
    for jj in range(nbr_start[p], nbr_end[p]):
        j = nbr[jj]
        if j >= n or j == p or nonout[j] == 0:
            continue
        vj = mass[j] / rho[j]
        dx0, dx1, dx2 = x[p, 0] - x[j, 0], x[p, 1] - x[j, 1], x[p, 2] - x[j, 2]
        r = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        hh = 0.5 * (h[p] + h[j])
        wsum += vj * kernel_w(r, hh)
        if r > 0.0:
            f = vj * kernel_dw_over_r(r, hh)
            ujx = v[j, 0] + a[j, 0] * dt12
            ujy = v[j, 1] + a[j, 1] * dt12
            ujz = v[j, 2] + a[j, 2] * dt12
            lox, loy, loz = min(lox, ujx), min(loy, ujy), min(loz, ujz)
            hix, hiy, hiz = max(hix, ujx), max(hiy, ujy), max(hiz, ujz)
            du0 = ujx - upx
            du1 = ujy - upy
            du2 = ujz - upz
            g00 += f * du0 * dx0
            g01 += f * du0 * dx1
            g02 += f * du0 * dx2
            g10 += f * du1 * dx0
            g11 += f * du1 * dx1
            g12 += f * du1 * dx2
            g20 += f * du2 * dx0
            g21 += f * du2 * dx1
            g22 += f * du2 * dx2
    if wsum > 0.0:
        g00, g01, g02 = g00 / wsum, g01 / wsum, g02 / wsum
        g10, g11, g12 = g10 / wsum, g11 / wsum, g12 / wsum
        g20, g21, g22 = g20 / wsum, g21 / wsum, g22 / wsum
    out[0], out[1], out[2] = upx, upy, upz
    out[3], out[4], out[5] = lox, loy, loz
    out[6], out[7], out[8] = hix, hiy, hiz
    out[9], out[10], out[11] = g00, g01, g02
    out[12], out[13], out[14] = g10, g11, g12
    out[15], out[16], out[17] = g20, g21, g22


@njit(cache=True)
def _extrapolated_from(i, p, x, zone_normal, g):
    """Velocity of zone row i from the record ``g`` of its nearest particle p
    (``_gradient_at``): ``u_p + grad u_p (x_i - x_p)``, limited, no incoming part."""
    ex, ey, ez = x[i, 0] - x[p, 0], x[i, 1] - x[p, 1], x[i, 2] - x[p, 2]
    vx = g[0] + g[9] * ex + g[10] * ey + g[11] * ez
    vy = g[1] + g[12] * ex + g[13] * ey + g[14] * ez
    vz = g[2] + g[15] * ex + g[16] * ey + g[17] * ez
    vx = min(max(vx, g[3]), g[6])
    vy = min(max(vy, g[4]), g[7])
    vz = min(max(vz, g[5]), g[8])
    nx, ny, nz = zone_normal[i, 0], zone_normal[i, 1], zone_normal[i, 2]
    vout = vx * nx + vy * ny + vz * nz
    if vout < 0.0:
        vx, vy, vz = vx - vout * nx, vy - vout * ny, vz - vout * nz
    return vx, vy, vz


@njit(cache=True)
def _extrapolated(i, p, x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12,
                  zone_normal):
    """Velocity of zone row i extrapolated from its nearest non-outgoing particle p,
    ``v_i = v_p + grad v_p (x_i - x_p)``, each component limited to the range of the
    predicted velocities of p and the non-outgoing neighbours that build the gradient (a
    min-max limiter, beyond Radioss: docs/differences_from_radioss.md)."""
    g = np.empty(NGRAD)
    _gradient_at(p, x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12, g)
    return _extrapolated_from(i, p, x, zone_normal, g)


@njit(cache=True)
def _distinct(near, n):
    """Distinct values of ``near`` (0 <= near < n) in order of first appearance, and the
    index of each entry's value among them."""
    slot = np.full(n, -1, np.int64)
    which = np.empty(near.shape[0], np.int64)
    uniq = np.empty(near.shape[0], np.int64)
    k = 0
    for q in range(near.shape[0]):
        p = near[q]
        if slot[p] < 0:
            slot[p] = k
            uniq[k] = p
            k += 1
        which[q] = slot[p]
    return uniq[:k].copy(), which


@njit(parallel=True, cache=True)
def _extrapolate_parallel(rows, near, x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr,
                          n, dt12, zone_normal):
    uniq, which = _distinct(near, x.shape[0])
    g = np.empty((uniq.shape[0], NGRAD))
    for u in prange(uniq.shape[0]):
        _gradient_at(uniq[u], x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12, g[u])
    out = np.zeros((rows.shape[0], 3))
    for q in prange(rows.shape[0]):
        out[q, 0], out[q, 1], out[q, 2] = _extrapolated_from(rows[q], near[q], x,
                                                             zone_normal, g[which[q]])
    return out


@njit(cache=True)
def _extrapolate_serial(rows, near, x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12,
                        zone_normal):
    uniq, which = _distinct(near, x.shape[0])
    g = np.empty((uniq.shape[0], NGRAD))
    for u in range(uniq.shape[0]):
        _gradient_at(uniq[u], x, v, a, mass, rho, h, nonout, nbr_start, nbr_end, nbr, n, dt12, g[u])
    out = np.zeros((rows.shape[0], 3))
    for q in range(rows.shape[0]):
        out[q, 0], out[q, 1], out[q, 2] = _extrapolated_from(rows[q], near[q], x,
                                                             zone_normal, g[which[q]])
    return out


def extrapolate_velocity(rows, near, *args):
    """Extrapolated velocity of each zone row from its nearest non-outgoing particle
    (module doc): the gradient record of each distinct nearest particle is built once
    (zone rows share them), then applied per row; serial below ``PARALLEL_MIN_ROWS`` rows,
    same result either way."""
    kernel = _extrapolate_parallel if rows.shape[0] >= PARALLEL_MIN_ROWS else _extrapolate_serial
    return kernel(rows, near, *args)


class OutletCondition(Condition):
    """/SPH/INOUT Ityp 2 (see module doc)."""

    positive_along_normal = False

    def __init__(self, index, spec, part_index, part_id, surface, model, state):
        super().__init__(index, spec, part_index, part_id, surface)
        scale = spec.FscaleP
        if spec.fct_IDP and scale == 0.0:
            scale = 1.0
        self.pressure = lookup(model, spec.fct_IDP, scale, "fct_IDP")
        self.pmin = float(state.materials.pmin[state.parts.mat[part_index]])
        self.crossing = CrossingCounter(positive_along_normal=self.positive_along_normal)
        self.filter = ButterworthFilter(spec.Fcut)
        self.first_call = True
        self.n_crossed = 0

    # ------------------------------------------------------------------ after neighbours
    def classify(self, state, nodes) -> None:
        """Zone flags, outgoing normals and SPHVELN (3.5)."""
        near = self.near_surface
        self.near_surface = None
        if near is None:
            verts = self.surface.vertices(state, nodes)
            rows, d, n = self.distances(state, verts, self.Dist)
        else:   # the crossing count's candidates contain ours, measured the same way
            verts, rows, d, n = near
            keep = in_box(state.x, rows, verts, self.Dist)
            rows, d, n = rows[keep], d[keep], n[keep]
        _mark_outflow_zone(rows, d, n, float(self.Dist), self.zone_flag, self.first_call,
                           state.v, state.sig, state.zone, state.zone_normal, state.zone_dist,
                           state.veln_old)
        self.first_call = False

    # (verts, rows, d, n) left by the crossing count for ``classify`` of the same cycle
    near_surface = None

    def count_crossings(self, state, nodes, dt_old: float, vmax: float | None = None) -> None:
        """Crossing mass of the last step; keeps the candidates' distances for
        ``classify`` (its search box, grown by ``Dist``, is inside the crossing's, grown by
        ``max(Dist, ...)``; positions and surface do not change in between)."""
        dm, dn = self.crossing.count(self, state, nodes, dt_old, extra_margin=self.Dist,
                                     keep=True, vmax=vmax)
        self.flow_raw += dm
        self.n_crossed += dn

    # ------------------------------------------------------------------ after density
    def after_density(self, state, near_of_row: np.ndarray, dt1: float) -> None:
        rows = self.zone_rows(state)
        if rows.size:
            _copy_density_terms(np.asarray(rows, np.int64), near_of_row, state.grad_v,
                                state.divv, state.rho, state.rho_old, float(dt1))

    # ------------------------------------------------------------------ after material
    # fct_IDP = 0: "neighbourhood" (the Shepard mean around the nearest non-outgoing
    # particle, radsph) or "nearest" (that particle's own pressure, Radioss); module doc
    continuity_pressure = "neighbourhood"

    def pressure_rule(self) -> str:
        """The zone pressure in words, for the starter listing."""
        if self.spec.fct_IDP:
            return f"FscaleP f_P(t), function {self.spec.fct_IDP}, not below Pmin {self.pmin:.6g}"
        if self.continuity_pressure == "nearest":
            return "continuity (fct_IDP = 0), the closest interior particle's (Radioss rule)"
        return ("continuity (fct_IDP = 0), Shepard mean around the closest interior particle"
                " (docs/differences_from_radioss.md)")

    def new_pressure(self, state, rows, near, t: float, dt1: float,
                     nonout: np.ndarray | None = None) -> np.ndarray:
        """Zone pressure [Pa] of ``rows`` (module doc); ``nonout`` (uint8 per row, 1 for
        non-outgoing) is needed by the neighbourhood mean."""
        if self.spec.fct_IDP:
            return np.full(rows.size, max(self.pressure(t), self.pmin))
        p_new = pressure_of(state.sig[rows])
        ok = near >= 0
        if not ok.any():
            return p_new
        if self.continuity_pressure == "nearest":
            p_new[ok] = pressure_of(state.sig[near[ok]])
        elif self.continuity_pressure == "neighbourhood":
            p_new[ok] = neighbourhood_pressures(state, near[ok], nonout)
        else:
            raise ValueError("continuity_pressure is 'neighbourhood' or 'nearest', not "
                             f"{self.continuity_pressure!r}")
        return p_new

    def after_material(self, state, near_of_row: np.ndarray, t: float, dt1: float,
                       nonout: np.ndarray | None = None) -> float:
        rows = self.zone_rows(state)
        if rows.size == 0:
            return 0.0
        p_new = self.new_pressure(state, rows, near_of_row[rows], t, dt1, nonout)
        work = impose_pressure(state, rows, p_new)
        self.external_work += work
        return work

    # ------------------------------------------------------------------ velocity
    def impose_velocity(self, state, near_of_row, nonout, dt12: float) -> float:
        rows = self.zone_rows(state)
        p = near_of_row[rows]
        ok = p >= 0
        rows, p = rows[ok], p[ok]
        if rows.size == 0:
            return 0.0
        nl = state.neighbours
        vi = extrapolate_velocity(rows, p, state.x, state.v, state.a, state.mass, state.rho,
                                  state.h, nonout, np.asarray(nl.nbr_start, np.int64),
                                  np.asarray(nl.nbr_end, np.int64), np.asarray(nl.nbr),
                                  state.n, dt12, state.zone_normal)
        work = set_end_velocity(state, rows, vi, dt12)
        self.external_work += work
        return work

    def measure(self, dt2: float) -> None:
        self.flow = self.filter.step(self.flow_raw, dt2)
