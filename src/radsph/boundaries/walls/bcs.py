"""``/BCS``: fixed translations in a skew (radioss_walls_outputs.md 4.2).

For each fixed direction e of a node: v.e = 0 and a.e = 0, every cycle, after gravity.
Also used for the kinematic codes of ``/SPHBCS`` groups (TIED: all three axes of the
frame, SLIDE: the plane normal).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from radsph.model import Model
from radsph.state import NodeState, ParticleState


@dataclass
class FixedDirections:
    """A node group with a set of fixed unit directions (rows of ``dirs``)."""

    group: np.ndarray  # internal node indices
    dirs: np.ndarray   # (k, 3) orthonormal directions

    def apply(self, state: ParticleState, nodes: NodeState) -> None:
        rows = nodes.particle_row[self.group]
        prow = rows[rows >= 0]
        other = self.group[rows < 0]
        for e in self.dirs:
            state.v[prow] -= np.outer(state.v[prow] @ e, e)
            state.a[prow] -= np.outer(state.a[prow] @ e, e)
            nodes.v[other] -= np.outer(nodes.v[other] @ e, e)
            nodes.a[other] -= np.outer(nodes.a[other] @ e, e)


def build_fixed_directions(model: Model) -> list[FixedDirections]:
    """All /BCS translations, and the /SPHBCS group codes, as FixedDirections."""
    out = []
    for b in model.bcs:
        axes = np.eye(3)
        if b.skew_ID:
            frame = model.skews.get(b.skew_ID) or model.frames.get(b.skew_ID)
            axes = np.asarray(frame.axes, float)
        dirs = [axes[k] for k, flag in enumerate((b.Tx, b.Ty, b.Tz)) if flag]
        if dirs and b.grnod_ID:
            out.append(FixedDirections(model.groups[b.grnod_ID].nodes, np.array(dirs)))
    for s in model.sphbcs:
        if not s.grnod_ID:
            continue
        if s.kind == "TIED":
            frame = model.frames.get(s.frame_ID)
            dirs = np.asarray(frame.axes, float) if frame is not None else np.eye(3)
        else:
            dirs = np.asarray(s.normal, float)[None, :]
        out.append(FixedDirections(model.groups[s.grnod_ID].nodes, dirs))
    return out
