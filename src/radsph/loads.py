"""Loads on particles and nodes: ``/GRAV`` (radioss_walls_outputs.md 4.4).

Reserve particles never receive gravity (decisions.md 3): only active rows are loaded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from radsph.functions import interp_extrap
from radsph.model import Grav, Model
from radsph.physics.integration import add_to_active
from radsph.state import NodeState, ParticleState

AXIS = {"X": 0, "Y": 1, "Z": 2}


@dataclass
class Gravity:
    """One /GRAV: a += g(t) e on the group, g(t) = Fscale_Y f(t / Ascale_x) [L T^-2]."""

    grav: Grav
    direction: np.ndarray  # unit vector (global axis or skew axis DIR)
    group: np.ndarray | None  # internal node indices, None = every node
    model: Model

    @classmethod
    def from_model(cls, model: Model, grav: Grav) -> Gravity:
        axis = AXIS.get(grav.DIR.strip().upper()[:1], 2)
        if grav.skew_ID:
            frame = model.skews.get(grav.skew_ID) or model.frames.get(grav.skew_ID)
            direction = np.array(frame.axes[axis], float)
        else:
            direction = np.eye(3)[axis]
        group = model.groups[grav.grnod_ID].nodes if grav.grnod_ID else None
        return cls(grav, direction, group, model)

    def value(self, t: float) -> float:
        g = self.grav
        if not g.funct_IDT:
            return g.Fscale_Y
        return g.Fscale_Y * interp_extrap(self.model.functions[g.funct_IDT], t / g.Ascale_x)

    def particle_rows(self, state: ParticleState, nodes: NodeState) -> np.ndarray:
        if self.group is None:
            return np.flatnonzero(state.active == 1)
        rows = nodes.particle_row[self.group]
        rows = rows[rows >= 0]
        return rows[state.active[rows] == 1]

    def apply(self, state: ParticleState, nodes: NodeState, t: float) -> np.ndarray:
        """Add g(t) to the accelerations of active particles; return the vector g."""
        gvec = self.value(t) * self.direction
        if self.group is None:
            add_to_active(state.a, state.active, gvec)
        else:
            state.a[self.particle_rows(state, nodes)] += gvec
        return gvec


def build_gravities(model: Model) -> list[Gravity]:
    return [Gravity.from_model(model, g) for g in model.gravs]
