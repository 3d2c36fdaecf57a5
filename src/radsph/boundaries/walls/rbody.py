"""``/RBODY``: rigid bodies used as walls (radioss_walls_outputs.md sec. 5.2, item 2).

A main node ``m`` and a secondary node group ``S`` move as one rigid body:

* ``gather_forces`` (Radioss ``RBYFOR``, before a = F/m): the forces of the secondaries
  (contact reactions) are summed on the main node, ``F_m += sum_s F_s`` [M L T^-2], with the
  moment about the main node ``M = sum_s (x_s - x_m) x F_s`` [M L^2 T^-2]; the secondary
  force rows are then zeroed (their motion is kinematic).
* ``set_velocities`` (Radioss ``RBYVIT``, after ``/BCS`` and ``/IMPVEL`` on the main node):
  ``v_s = v_m + omega x (x_s - x_m)`` [L/T].  With ``dt12`` given, it is the velocity at
  t^{n+1/2}: the angular velocity is advanced, ``omega += dt12 I^-1 (M - omega x I omega)``
  (fixed rotations of the main node's ``/BCS`` removed), and the secondaries get the
  acceleration ``a_s = (v_m + a_m dt12 + omega x (x_s - x_m) - v_s)/dt12`` so that the
  integration ``v += a dt12`` gives the rigid velocity exactly.

A main node fixed by ``/BCS 111 111`` therefore makes a fixed wall, an ``/IMPVEL`` on it a
moving one.  The body's mass ``Mass + m_main + sum_s m_s`` [M] is put on the main node
(``nodes.mass[main]``) so that the cycle's a = F/m gives its translation; the inertia about
the main node is ``J + sum_s m_s (|r|^2 1 - r r^T)`` [M L^2] (``J`` from the card, global
frame).  With ``Ioptoff = 0`` and no sensor, every shell whose nodes are all in the body is
switched off (``deactivated``): no structural solve and no shell time step; it remains a
valid ``/INTER/TYPE7`` main segment.
"""

from __future__ import annotations

import numpy as np

from radsph.model import Model, RBody
from radsph.state import NodeState, ParticleState


class RigidBody:
    """One ``/RBODY``.  ``omega`` (3,) angular velocity [1/T]; ``force`` (3,) and ``moment``
    (3,) gathered at the last ``gather_forces``; ``deactivated``: one boolean mask per
    ``model.shells`` entry (True = shell switched off)."""

    def __init__(self, rbody_id: int, main: int, secondary: np.ndarray, mass: float = 0.0,
                 J: np.ndarray | None = None, fixed_rotations: np.ndarray | None = None):
        self.rbody_id = int(rbody_id)
        self.main = int(main)
        sec = np.unique(np.asarray(secondary, np.int64))
        self.secondary = sec[sec != self.main]
        self.mass = float(mass)
        self.J = np.zeros((3, 3)) if J is None else np.asarray(J, float).reshape(3, 3)
        fr = np.zeros((0, 3)) if fixed_rotations is None else np.asarray(fixed_rotations, float)
        self.fixed_rotations = fr.reshape(-1, 3)
        self.omega = np.zeros(3)
        self.force = np.zeros(3)
        self.moment = np.zeros(3)
        self.deactivated: list[np.ndarray] = []
        self.warnings: list[str] = []

    # ------------------------------------------------------------------ construction

    @classmethod
    def from_model(cls, model: Model, rbody: RBody, nodes: NodeState,
                   state: ParticleState | None = None) -> RigidBody:
        """Main node ``node_ID``, secondaries ``grnd_ID``; mass on the main node, fixed
        rotations from the ``/BCS`` of the main node, shells switched off (Ioptoff = 0)."""
        main = model.node_index[rbody.node_ID]
        sec = model.groups[rbody.grnd_ID].nodes if rbody.grnd_ID else np.zeros(0, np.int64)
        J = np.array([[rbody.Jxx, rbody.Jxy, rbody.Jxz],
                      [rbody.Jxy, rbody.Jyy, rbody.Jyz],
                      [rbody.Jxz, rbody.Jyz, rbody.Jzz]], float)
        fixed_rot, fixed_tra = _main_node_codes(model, main)
        body = cls(rbody.rbody_id, main, sec, J=J, fixed_rotations=fixed_rot)
        m_sec = _node_masses(body.secondary, nodes, state)
        body.mass = float(rbody.Mass + nodes.mass[main] + m_sec.sum())
        nodes.mass[main] = body.mass
        if body.mass <= 0 and fixed_tra < 3:
            body.warnings.append(f"/RBODY/{rbody.rbody_id}: no mass and main node not fixed "
                                 "in all translations: give Mass or /BCS on the main node")
        if rbody.Ioptoff == 0 and rbody.sens_ID == 0:
            inside = np.zeros(model.n_nodes, bool)
            inside[body.secondary] = True
            inside[main] = True
            body.deactivated = [inside[sh.nodes].all(axis=1) for sh in model.shells]
        else:
            body.deactivated = [np.zeros(sh.nodes.shape[0], bool) for sh in model.shells]
        return body

    # ------------------------------------------------------------------ helpers

    def _split(self, nodes: NodeState):
        rows = nodes.particle_row[self.secondary]
        return self.secondary[rows < 0], rows[rows >= 0]

    def inertia(self, nodes: NodeState, state: ParticleState | None = None) -> np.ndarray:
        """Inertia tensor about the main node [M L^2]: J + sum_s m_s (|r|^2 1 - r r^T)."""
        shell, prow = self._split(nodes)
        xm = nodes.x[self.main]
        r = nodes.x[shell] - xm
        m = nodes.mass[shell]
        if state is not None and prow.size:
            r = np.concatenate([r, state.x[prow] - xm])
            m = np.concatenate([m, state.mass[prow]])
        rr = np.einsum("k,ki,kj->ij", m, r, r)
        return self.J + np.trace(rr) * np.eye(3) - rr

    def _remove_fixed(self, w: np.ndarray) -> np.ndarray:
        for e in self.fixed_rotations:
            w = w - (w @ e) * e
        return w

    # ------------------------------------------------------------------ RBYFOR

    def gather_forces(self, nodes: NodeState, state: ParticleState | None = None) -> None:
        """Sum the secondary forces and moments on the main node (forces, before a = F/m).

        ``nodes.a[main] += sum_s F_s``; ``moment = sum_s (x_s - x_m) x F_s``; the secondary
        rows of ``nodes.a`` (and ``state.a`` for particle secondaries) are zeroed.
        """
        shell, prow = self._split(nodes)
        xm = nodes.x[self.main]
        f = nodes.a[shell]
        r = nodes.x[shell] - xm
        if state is not None and prow.size:
            f = np.concatenate([f, state.a[prow]])
            r = np.concatenate([r, state.x[prow] - xm])
            state.a[prow] = 0.0
        fsum = f.sum(axis=0) if f.shape[0] else np.zeros(3)
        self.moment = np.cross(r, f).sum(axis=0) if f.shape[0] else np.zeros(3)
        nodes.a[shell] = 0.0
        nodes.a[self.main] += fsum
        self.force = nodes.a[self.main].copy()

    # ------------------------------------------------------------------ RBYVIT

    def rigid_velocities(self, x: np.ndarray, xm: np.ndarray, vm: np.ndarray,
                         omega: np.ndarray | None = None) -> np.ndarray:
        """v = v_m + omega x (x - x_m) for the points x (k, 3) [L/T]."""
        w = self.omega if omega is None else omega
        return vm + np.cross(w, x - xm)

    def set_velocities(self, nodes: NodeState, state: ParticleState | None = None,
                       dt12: float = 0.0) -> None:
        """Secondary velocities from the main node (after /BCS and /IMPVEL on it).

        ``dt12 > 0`` (in the cycle, ``a`` already divided by the mass): omega is advanced
        to t^{n+1/2} with the gathered moment and the secondaries get the acceleration
        that makes ``v + a dt12 = v_m^{n+1/2} + omega^{n+1/2} x (x_s - x_m)``.
        ``dt12 = 0``: ``v_s = v_m + omega x (x_s - x_m)`` is set directly and
        ``a_s = a_m + omega x (omega x r)``.
        """
        shell, prow = self._split(nodes)
        xm = nodes.x[self.main]
        vm = nodes.v[self.main]
        am = nodes.a[self.main]
        self.omega = self._remove_fixed(self.omega)
        if dt12 > 0:
            inertia = self.inertia(nodes, state)
            torque = self.moment - np.cross(self.omega, inertia @ self.omega)
            alpha = np.zeros(3)
            if abs(np.linalg.det(inertia)) > 1e-300:
                alpha = np.linalg.solve(inertia, torque)
            self.omega = self._remove_fixed(self.omega + dt12 * alpha)
            vm_new = vm + am * dt12
            groups = [(nodes.x, nodes.v, nodes.a, shell)]
            if state is not None and prow.size:
                groups.append((state.x, state.v, state.a, prow))
            for x, v, a, idx in groups:
                target = self.rigid_velocities(x[idx], xm, vm_new)
                a[idx] = (target - v[idx]) / dt12
            return
        groups = [(nodes.x, nodes.v, nodes.a, shell)]
        if state is not None and prow.size:
            groups.append((state.x, state.v, state.a, prow))
        for x, v, a, idx in groups:
            r = x[idx] - xm
            v[idx] = vm + np.cross(self.omega, r)
            a[idx] = am + np.cross(self.omega, np.cross(self.omega, r))


def _node_masses(idx: np.ndarray, nodes: NodeState, state: ParticleState | None) -> np.ndarray:
    m = nodes.mass[idx].copy()
    rows = nodes.particle_row[idx]
    if state is not None:
        m[rows >= 0] = state.mass[rows[rows >= 0]]
    return m


def _main_node_codes(model: Model, main: int) -> tuple[np.ndarray, int]:
    """Fixed rotation directions (k, 3) of the main node's /BCS, and the number of fixed
    translations."""
    dirs = []
    ntra = 0
    for b in model.bcs:
        grp = model.groups.get(b.grnod_ID)
        if grp is None or not np.any(grp.nodes == main):
            continue
        axes = np.eye(3)
        if b.skew_ID:
            frame = model.skews.get(b.skew_ID) or model.frames.get(b.skew_ID)
            if frame is not None:
                axes = np.asarray(frame.axes, float)
        dirs += [axes[k] for k, flag in enumerate((b.Rx, b.Ry, b.Rz)) if flag]
        ntra += int(b.Tx) + int(b.Ty) + int(b.Tz)
    if not dirs:
        return np.zeros((0, 3)), ntra
    # orthonormal basis of the fixed rotation directions
    u, sv, _ = np.linalg.svd(np.array(dirs).T)
    return u[:, sv > 1e-12].T.copy(), ntra


def build_rigid_bodies(model: Model, nodes: NodeState,
                       state: ParticleState | None = None) -> list[RigidBody]:
    """All ``/RBODY`` of the model, in deck order."""
    return [RigidBody.from_model(model, rb, nodes, state) for rb in model.rbodies]


def deactivated_shells(model: Model, bodies: list[RigidBody]) -> list[np.ndarray]:
    """One mask per ``model.shells`` entry: True for shells switched off by a rigid body."""
    out = [np.zeros(sh.nodes.shape[0], bool) for sh in model.shells]
    for b in bodies:
        for k, mask in enumerate(b.deactivated):
            out[k] |= mask
    return out
