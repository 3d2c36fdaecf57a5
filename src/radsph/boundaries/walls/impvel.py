"""``/IMPVEL``: imposed velocity component (radioss_walls_outputs.md 4.6).

For Tstart <= t <= Tstop: v_target = Fscale_Y f((t + dt2/2) / Ascale_x), the velocity at
mid-step, and a.e = (v_target - v.e) / dt12, so that after v += a dt12 the component is
v_target.  Runs after /BCS (it wins on a node with both).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from radsph.functions import interp_extrap
from radsph.model import ImpVel, Model
from radsph.state import NodeState, ParticleState

AXIS = {"X": 0, "Y": 1, "Z": 2}


@dataclass
class ImposedVelocity:
    impvel: ImpVel
    direction: np.ndarray
    group: np.ndarray
    model: Model

    @classmethod
    def from_model(cls, model: Model, iv: ImpVel) -> ImposedVelocity:
        axis = AXIS[iv.Dir.strip().upper()[:1]]
        axes = np.eye(3)
        sk = iv.skew_ID or iv.frame_ID
        if sk:
            frame = model.skews.get(sk) or model.frames.get(sk)
            axes = np.asarray(frame.axes, float)
        return cls(iv, axes[axis], model.groups[iv.grnod_ID].nodes, model)

    def target(self, t_mid: float) -> float:
        iv = self.impvel
        return iv.Fscale_Y * interp_extrap(self.model.functions[iv.funct_IDT], t_mid / iv.Ascale_x)

    def apply(self, state: ParticleState, nodes: NodeState, t: float, dt2: float,
              dt12: float) -> float:
        """Impose the component; return the work (kinetic energy) it added [energy]."""
        iv = self.impvel
        if not (iv.Tstart <= t <= iv.Tstop) or dt12 <= 0:
            return 0.0
        vt = self.target(t + 0.5 * dt2)
        e = self.direction
        rows = nodes.particle_row[self.group]
        prow = rows[rows >= 0]
        prow = prow[state.active[prow] == 1]
        other = self.group[rows < 0]
        work = 0.0
        for v, a, m, sel in ((state.v, state.a, state.mass, prow),
                             (nodes.v, nodes.a, nodes.mass, other)):
            if sel.shape[0] == 0:
                continue
            vfree = v[sel] + a[sel] * dt12
            da = (vt - v[sel] @ e) / dt12 - a[sel] @ e
            a[sel] += np.outer(da, e)
            vnew = v[sel] + a[sel] * dt12
            work += 0.5 * float(np.sum(m[sel] * (np.sum(vnew**2, 1) - np.sum(vfree**2, 1))))
        return work


def build_imposed_velocities(model: Model) -> list[ImposedVelocity]:
    return [ImposedVelocity.from_model(model, iv) for iv in model.impvels]
