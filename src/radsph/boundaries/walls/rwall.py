"""``/RWALL/PLANE``: kinematic rigid wall (radioss_walls_outputs.md 2.3).

For each secondary node with predicted velocity v~ = v + a dt12 and predicted position
x~ = x + v~ dt2: the node is free when (x~ - x_w).n > 0 or (v~ - v_w).n > 0; otherwise
its relative normal velocity is removed (Slide 0), its whole relative velocity (Slide 1),
or the normal one with Coulomb friction on the tangential impulse (Slide 2).  A node so
corrected stops approaching where it is, so no particle crosses the wall.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from radsph.model import Model, RWallPlane
from radsph.state import NodeState, ParticleState


@dataclass
class RigidWall:
    wall: RWallPlane
    normal: np.ndarray
    point: np.ndarray
    main_node: int  # internal node index, -1 for a fixed wall
    reaction: np.ndarray = field(default_factory=lambda: np.zeros(3))
    # (rows, impulse) of the particles the last ``apply`` stopped, None when none
    _hit: tuple | None = field(default=None, repr=False)

    @classmethod
    def from_model(cls, model: Model, wall: RWallPlane) -> RigidWall:
        main = model.node_index.get(wall.node_ID, -1) if wall.node_ID else -1
        point = model.node_xyz[main] if main >= 0 else np.asarray(wall.M, float)
        return cls(wall, np.asarray(wall.normal, float), np.array(point, float), main)

    def apply(self, state: ParticleState, nodes: NodeState, dt2: float, dt12: float) -> float:
        """Correct v and a of the secondary particles in contact; return the work added."""
        n = self.normal
        if self.main_node >= 0:
            vw = nodes.v[self.main_node] + nodes.a[self.main_node] * dt12
            xw = nodes.x[self.main_node] + vw * dt2
        else:
            vw = np.zeros(3)
            xw = self.point
        rows = nodes.particle_row[self.wall.secondary_nodes]
        rows = rows[rows >= 0]
        rows = rows[state.active[rows] == 1]
        self.reaction[:] = 0.0
        self._hit = None
        if rows.shape[0] == 0 or dt12 <= 0:
            return 0.0
        v, a, m = state.v[rows], state.a[rows], state.mass[rows]
        vt = v + a * dt12
        xt = state.x[rows] + vt * dt2
        hit = ((xt - xw) @ n <= 0.0) & ((vt - vw) @ n <= 0.0)
        if not np.any(hit):
            return 0.0
        r = rows[hit]
        v, a, m, vt = v[hit], a[hit], m[hit], vt[hit]
        dv = (v - vw) @ n
        da = a @ n
        fn = (m * (dv + da * dt12))[:, None] * n  # normal impulse
        if self.wall.Slide == 1:
            anew = np.zeros_like(a)
            vnew_mid = np.broadcast_to(vw, v.shape).copy()
            impulse = m[:, None] * (vt - vw)
        else:
            anew = a - da[:, None] * n
            vnew_mid = v - dv[:, None] * n
            impulse = fn
            if self.wall.Slide == 2 and self.wall.fric > 0:
                ft = m[:, None] * ((v - vw) + a * dt12) - fn
                ftn = np.linalg.norm(ft, axis=1)
                fnn = np.linalg.norm(fn, axis=1)
                stick = ftn <= self.wall.fric * fnn
                scale = np.where(stick, 1.0, self.wall.fric * fnn / np.maximum(ftn, 1e-300))
                ft = ft * scale[:, None]
                anew = anew - ft / (m[:, None] * dt12)
                anew[stick] = 0.0
                vnew_mid[stick] = vw
                impulse = fn + ft
        state.a[r] = anew
        state.v[r] = vnew_mid
        self.reaction[:] = impulse.sum(axis=0) / dt12
        self._hit = (r, impulse)
        vafter = vnew_mid + anew * dt12
        return 0.5 * float(np.sum(m * (np.sum(vafter**2, 1) - np.sum(vt**2, 1))))

    def add_contact_forces(self, cont: np.ndarray, dt12: float) -> None:
        """``cont[row] -= impulse / DT12``: the wall's force on each particle it stopped
        in the last ``apply`` [M L T^-2] (``/ANIM/VECT/CONT``)."""
        if self._hit is not None and dt12 > 0:
            r, impulse = self._hit
            cont[r] -= impulse / dt12


def build_rigid_walls(model: Model) -> list[RigidWall]:
    return [RigidWall.from_model(model, w) for w in model.rwalls]
