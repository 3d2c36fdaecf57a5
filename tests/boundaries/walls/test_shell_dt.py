"""Elastic shell time step of wall shells (walls spec sec. 5.2)."""

import numpy as np
import pytest

from radsph.boundaries.walls.rbody import RigidBody, deactivated_shells
from radsph.boundaries.walls.shell_dt import characteristic_lengths, shell_time_step
from radsph.model import BCS, Material, Model, NodeGroup, Part, PropShell, RBody, ShellElements
from radsph.state import NodeState

E, RHO, L = 2.1e11, 7850.0, 0.05


def plate_model(tri=False, n=2):
    """n x n squares of side L (quads, or two triangles each), part 1, /MAT/ELAST 1."""
    xs = np.arange(n + 1) * L
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    xyz = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], 1)
    conn = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = i * (n + 1) + j, (i + 1) * (n + 1) + j, (i + 1) * (n + 1) + j + 1, \
                i * (n + 1) + j + 1
            conn += [[a, b, c, c], [a, c, d, d]] if tri else [[a, b, c, d]]
    conn = np.array(conn, np.int64)
    nn = xyz.shape[0] + 1  # + a main node for the rigid body
    model = Model(path="x.rad", node_ids=np.arange(1, nn + 1),
                  node_xyz=np.concatenate([xyz, [[0.5 * L, 0.5 * L, 0.1]]]))
    model.node_index = {i + 1: i for i in range(nn)}
    model.parts[1] = Part(1, "wall", prop_id=1, mat_id=1)
    model.props_shell[1] = PropShell(1, "p", Thick=0.001)
    model.materials[1] = Material(1, "steel", "ELAST", 1, RHO_I=RHO, RHO_0=RHO, E=E, nu=0.3)
    model.shells.append(ShellElements(1, "SH3N" if tri else "SHELL",
                                      np.arange(1, len(conn) + 1) + 100, conn,
                                      np.zeros(len(conn)), np.zeros(len(conn))))
    return model


def test_square_shell_dt():
    model = plate_model(n=1)
    model.engine.DTFAC = 0.9
    res = shell_time_step(model)
    assert res.dt == pytest.approx(0.9 * L / np.sqrt(E / RHO), rel=1e-14)
    assert res.elem_id == 101
    assert "/RBODY" in res.warning and "101" in res.warning
    dt, elem, warning = shell_time_step(model, dtfac=0.5, dt_other=1e-9)
    assert dt == pytest.approx(0.5 * L / np.sqrt(E / RHO), rel=1e-14) and warning == ""


def test_lengths_of_distorted_and_triangular_shells():
    xyz = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0], [0.1, 0.0, 0]], float)
    # rectangle 2 x 1: A/d_max = 2/sqrt(5) < l_min = 1 -> L_c = 1
    # thin quad 0-4-2-3: l_min = 0.1
    conn = np.array([[0, 1, 2, 3], [0, 4, 2, 3], [0, 1, 2, 2]], np.int64)
    lc = characteristic_lengths(xyz, conn)
    assert lc[0] == pytest.approx(1.0)
    a = 0.5 * np.linalg.norm(np.cross(xyz[2] - xyz[0], xyz[3] - xyz[4]))
    assert lc[1] == pytest.approx(np.sqrt(max(a**2 / np.linalg.norm(xyz[2] - xyz[0]) ** 2,
                                              0.1**2)))
    assert lc[2] == pytest.approx(2 * 1.0 / np.sqrt(5.0))  # 2 A / l_max


def test_rigid_body_shells_are_switched_off():
    model = plate_model(tri=True, n=2)
    nn = model.n_nodes
    model.groups[3] = NodeGroup(3, "NODE", "wall", np.arange(nn - 1, dtype=np.int64))
    model.groups[4] = NodeGroup(4, "NODE", "main", np.array([nn - 1], np.int64))
    model.bcs.append(BCS(1, "fix", 1, 1, 1, 1, 1, 1, 0, 4))
    model.rbodies.append(RBody(1, "rb", node_ID=nn, sens_ID=0, Skew_ID=0, Ispher=0, Mass=0.0,
                               grnd_ID=3, Ikrem=0, ICoG=0, surf_ID=0))
    nodes = NodeState(x=model.node_xyz.copy(), v=np.zeros((nn, 3)), a=np.zeros((nn, 3)),
                      mass=np.zeros(nn), x0=model.node_xyz.copy(),
                      particle_row=np.full(nn, -1, np.int64))
    body = RigidBody.from_model(model, model.rbodies[0], nodes)
    masks = deactivated_shells(model, [body])
    assert masks[0].all()
    res = shell_time_step(model, exclude=masks)
    assert res.dt == np.inf and res.elem_id == 0 and res.warning == ""
    # with one node outside the body, the shells holding it stay computed
    model.groups[3].nodes = np.arange(1, nn - 1, dtype=np.int64)
    body = RigidBody.from_model(model, model.rbodies[0], nodes)
    masks = deactivated_shells(model, [body])
    assert masks[0].sum() == len(masks[0]) - 2  # node 0 is in both triangles of square 1
    res = shell_time_step(model, exclude=masks)
    assert res.elem_id == 101 and np.isfinite(res.dt)
