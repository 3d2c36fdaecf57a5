"""Elastic shell time step of wall shells that are still computed (radioss_walls_outputs.md
sec. 5.2, item 1): shells fixed only by ``/BCS`` keep their element time step in Radioss::

    dt_shell = DTFAC L_c / sqrt(E/rho)                               [T]
    quad:     L_c = sqrt(max(A^2/d_max^2, l_min^2))                  [L]
    triangle: L_c = 2 A / l_max (the smallest altitude)              [L]

``A`` the element area, ``d_max`` its longest diagonal, ``l_min`` (``l_max``) its shortest
(longest) edge, ``E`` Young's modulus and ``rho`` the reference density of its
``/MAT/ELAST``; damping and plasticity factors are omitted (elastic shells).  Shells of a
``/RBODY`` are switched off and excluded (``exclude`` masks of
``rbody.deactivated_shells``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from radsph.model import Model


class ShellTimeStep(NamedTuple):
    dt: float        # [T], inf without computed shells
    elem_id: int     # user ID of the controlling shell (0 if none)
    warning: str     # non-empty when a shell controls the step


def characteristic_lengths(xyz: np.ndarray, conn: np.ndarray) -> np.ndarray:
    """L_c [L] of shells ``conn`` (ne, 4) node rows of ``xyz`` (triangles: n4 = n3)."""
    x = xyz[conn]  # (ne, 4, 3)
    tri = conn[:, 3] == conn[:, 2]
    edges = np.linalg.norm(np.roll(x, -1, axis=1) - x, axis=2)  # (ne, 4): 12 23 34 41
    # quads
    d13 = x[:, 2] - x[:, 0]
    d24 = x[:, 3] - x[:, 1]
    area_q = 0.5 * np.linalg.norm(np.cross(d13, d24), axis=1)
    dmax = np.maximum(np.linalg.norm(d13, axis=1), np.linalg.norm(d24, axis=1))
    lmin = edges.min(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        lq = np.sqrt(np.maximum(area_q**2 / dmax**2, lmin**2))
        # triangles: edges 12, 23, 31
        e3 = np.stack([edges[:, 0], edges[:, 1], np.linalg.norm(x[:, 0] - x[:, 2], axis=1)], 1)
        area_t = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
        lt = 2.0 * area_t / e3.max(axis=1)
    return np.where(tri, lt, lq)


def shell_time_step(model: Model, xyz: np.ndarray | None = None,
                    exclude: list[np.ndarray] | None = None, dtfac: float | None = None,
                    dt_other: float = np.inf) -> ShellTimeStep:
    """Minimum elastic shell time step over the shells not switched off.

    ``xyz``: current node positions (default the starter ones); ``exclude``: one mask per
    ``model.shells`` entry (True = skip); ``dtfac``: default ``/DT`` factor of the engine
    (0.9 when not given); ``dt_other``: the other time steps (SPH, interfaces): the warning
    is given only when a shell controls, i.e. ``dt <= dt_other``.
    """
    xyz = model.node_xyz if xyz is None else xyz
    if dtfac is None:
        dtfac = model.engine.DTFAC if model.engine.DTFAC > 0 else 0.9
    best, best_id, best_part, best_kw = np.inf, 0, 0, "SHELL"
    for k, sh in enumerate(model.shells):
        if sh.nodes.shape[0] == 0:
            continue
        part = model.parts.get(sh.part_id)
        mat = model.materials.get(part.mat_id) if part is not None else None
        if mat is None or mat.E <= 0:
            continue
        rho = mat.RHO_0 if mat.RHO_0 > 0 else mat.RHO_I
        if rho <= 0:
            continue
        c = np.sqrt(mat.E / rho)
        dt = dtfac * characteristic_lengths(xyz, sh.nodes) / c
        if exclude is not None and k < len(exclude):
            dt = np.where(exclude[k], np.inf, dt)
        j = int(np.argmin(dt))
        if dt[j] < best:
            best, best_id, best_part = float(dt[j]), int(sh.elem_id[j]), sh.part_id
            best_kw = sh.keyword
    warning = ""
    if np.isfinite(best) and best <= dt_other:
        warning = (f"WARNING: /{best_kw} element {best_id} of part {best_part}"
                   f" controls the time step (dt = {best:.4g}): wall shells fixed only by /BCS"
                   " are computed as in Radioss. To remove this limit, put the wall shells in a"
                   " /RBODY (grnd_ID = all wall nodes) with /BCS 111 111 (fixed) or /IMPVEL"
                   " (moving) on its main node, or lower E / raise rho of the wall material.")
    return ShellTimeStep(best, best_id, warning)

