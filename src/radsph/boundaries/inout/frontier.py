"""Non-reflective frontier (NRF), Ityp 3 (keyword comments 19-21; decisions.md 1;
radioss_sph_inout.md 3.8).

The documented law ``dP/dt = rho c dVn/dt + c (P_inf - P)/(2 lc)`` with
``P_inf = FscaleP f_P(t)`` (or ``FscaleP``), the far-field static pressure, is applied to
every particle of the frontier zone as
``P_new = P_old + (1 - alpha) rho c (Vn - Vn_old) + alpha (P_inf - P_old)``,
``alpha = c DT1 / (2 lc)``, with ``Vn = v.(-n)`` (velocity at the start of the step),
``(Vn_old, P_old) = SPHVELN`` (a particle entering the zone brings its last upstream
values), ``c`` the particle's sound speed and ``rho`` its current density; then
``P_new = max(P_new, Pmin)`` and ``SPHVELN <- (Vn, P_new)``.  ``alpha`` is capped at 1
(``lc = 0`` or a huge step would otherwise overshoot).  Without a forcing, ``P - P_inf``
decays with the time constant ``2 lc / c``; the cutoff frequency is ``fc = c / (4 pi lc)``.
Zone flags, density copy, deactivation and velocity extrapolation are those of the outlet.
"""

from __future__ import annotations

import math

import numpy as np

from radsph.boundaries.inout.outlet import OutletCondition


def nrf_pressure(p_old, vn_old, vn, rho, c, p_inf, dt, lc, pmin):
    """The discrete NRF law (module doc), vectorised over particles."""
    alpha = np.minimum(c * dt / (2.0 * lc), 1.0) if lc > 0.0 else np.ones_like(c)
    p = p_old + (1.0 - alpha) * rho * c * (vn - vn_old) + alpha * (p_inf - p_old)
    return np.maximum(p, pmin)


def cutoff_frequency(c: float, lc: float) -> float:
    """fc = c / (4 pi lc) (keyword comment 21); inf for lc <= 0."""
    return c / (4.0 * math.pi * lc) if lc > 0.0 else math.inf


class FrontierCondition(OutletCondition):
    """/SPH/INOUT Ityp 3 (see module doc)."""

    def __init__(self, index, spec, part_index, part_id, surface, model, state):
        super().__init__(index, spec, part_index, part_id, surface, model, state)
        self.lc = float(spec.lc)
        mats, mat = state.materials, state.parts.mat[part_index]
        c1 = float(mats.eos[mat, 1]) if mats.eos.ndim == 2 else 0.0
        rho_ref = float(mats.rho_ref[mat])
        self.c0 = math.sqrt(c1 / rho_ref) if c1 > 0.0 and rho_ref > 0.0 else 0.0

    @property
    def fc(self) -> float:
        """Cutoff frequency with the reference sound speed sqrt(C1/rho_ref)."""
        return cutoff_frequency(self.c0, self.lc)

    def new_pressure(self, state, rows, near, t: float, dt1: float, nonout=None) -> np.ndarray:
        p_inf = self.pressure(t)
        vn = np.sum(state.v[rows] * state.zone_normal[rows], axis=1)
        vn_old = state.veln_old[rows, 0]
        p_old = state.veln_old[rows, 1]
        p = nrf_pressure(p_old, vn_old, vn, state.rho[rows], state.c[rows], p_inf, dt1,
                         self.lc, self.pmin)
        state.veln_old[rows, 0] = vn
        state.veln_old[rows, 1] = p
        return p
