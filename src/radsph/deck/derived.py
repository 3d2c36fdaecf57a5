"""Quantities derived from the model for checks and the summary (h, areas, time step)."""

from __future__ import annotations

import numpy as np

from radsph.model import Model, SPHInOut


def particle_h(m: Model) -> np.ndarray:
    """Starter smoothing length [L] of every particle row of ``m.sph`` (nan if undefined).

    Flag 1: V = m / rho_ref; Flag 2: V given; Flag 0: property h, or V = mp / rho_ref;
    then h = (sqrt(2) V)^(1/3).
    """
    sph = m.sph
    h = np.full(len(sph.node), np.nan)
    for pid in np.unique(sph.part_id):
        sel = sph.part_id == pid
        prop, mat = m.prop_of_part(int(pid)), m.material_of_part(int(pid))
        rho = mat.RHO_0 if (mat is not None and mat.RHO_0 > 0) else np.nan
        flag = sph.Flag[sel]
        vol = np.where(flag == 2, sph.MASS[sel], sph.MASS[sel] / rho)
        if prop is not None:
            v0 = prop.mp / rho
            vol = np.where(flag == 0, v0, vol)
        else:
            vol = np.where(flag == 0, np.nan, vol)
        with np.errstate(invalid="ignore"):
            hp = np.where(vol > 0, np.cbrt(np.sqrt(2.0) * vol), np.nan)
        if prop is not None and prop.h > 0:
            hp = np.where(flag == 0, prop.h, hp)
        h[sel] = hp
    return h


def sound_speed(m: Model, part_id: int) -> float:
    """c = sqrt(K / rho_ref) with K = EOS C1 or the linear bulk modulus [L/T]."""
    mat = m.material_of_part(part_id)
    if mat is None or mat.RHO_0 <= 0:
        return float("nan")
    return float(np.sqrt(max(mat.bulk_modulus, 0.0) / mat.RHO_0))


def first_time_step(m: Model) -> tuple[float, int]:
    """First SPH step estimate (mu_max = 0) and the particle (node) ID that gives it.

    dt = DTFAC h / (q + sqrt(q^2 + c^2)), q = qb c + 2 nu / h.
    """
    if m.sph is None or not len(m.sph.node):
        return float("nan"), 0
    eng = m.engine
    dtfac = eng.sph_DTFAC if eng.sph_DTFAC > 0 else (eng.DTFAC or 0.9)
    h = particle_h(m)
    best, who = np.inf, 0
    for r in np.nonzero(~m.sph.reserve)[0]:
        pid = int(m.sph.part_id[r])
        prop, mat = m.prop_of_part(pid), m.material_of_part(pid)
        c = sound_speed(m, pid)
        if prop is None or mat is None or not np.isfinite(h[r]) or not c > 0:
            continue
        q = prop.qb * c + 2.0 * mat.Nu / h[r]
        dt = dtfac * h[r] / (q + np.sqrt(q * q + c * c))
        if dt < best:
            best, who = dt, int(m.node_ids[m.sph.node[r]])
    return (float(best) if np.isfinite(best) else float("nan")), who


def segment_area(xyz: np.ndarray, seg: np.ndarray) -> float:
    """Area of a quad (half the cross product of its diagonals) or triangle (n4 = n3)."""
    p = xyz[seg]
    return 0.5 * float(np.linalg.norm(np.cross(p[2] - p[0], p[3] - p[1])))


def inout_polygons(m: Model, io: SPHInOut) -> list[np.ndarray]:
    """The surface of a condition as a list of (4, 3) corner arrays at starter positions."""
    if io.surface_mode == 0:
        return [m.node_xyz[s] for s in io.segments]
    M, M1, M2 = io.M, io.M1, io.M2
    return [np.array([M, M1, M1 + M2 - M, M2])]


def inout_area(m: Model, io: SPHInOut) -> float:
    if io.surface_mode == 0:
        return sum(segment_area(m.node_xyz, s) for s in io.segments)
    return float(np.linalg.norm(np.cross(io.M1 - io.M, io.M2 - io.M)))


def polygon_normal(p: np.ndarray) -> np.ndarray:
    """Right-hand normal (not normalised, length = area) of corners n1..n4."""
    return 0.5 * np.cross(p[2] - p[0], p[3] - p[1])
