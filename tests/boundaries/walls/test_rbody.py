"""/RBODY: forces gathered on the main node, secondary velocities from it (sec. 5.2)."""

import numpy as np
import pytest

from radsph.boundaries.walls.rbody import RigidBody
from radsph.model import BCS, Model, NodeGroup, RBody
from radsph.state import NodeState, ParticleState


def body_and_nodes(seed=0, n=7):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (n + 1, 3))
    nodes = NodeState(x=x.copy(), v=np.zeros((n + 1, 3)), a=np.zeros((n + 1, 3)),
                      mass=rng.uniform(1, 2, n + 1), x0=x.copy(),
                      particle_row=np.full(n + 1, -1, np.int64))
    body = RigidBody(1, 0, np.arange(1, n + 1), mass=float(nodes.mass.sum()))
    return body, nodes, rng


def test_rotating_main_node_gives_rigid_velocities():
    body, nodes, _ = body_and_nodes()
    body.omega = np.array([0.3, -1.2, 2.0])
    nodes.v[0] = (1.0, 2.0, -0.5)
    body.set_velocities(nodes, None)
    r = nodes.x[1:] - nodes.x[0]
    expected = nodes.v[0] + np.cross(body.omega, r)
    np.testing.assert_allclose(nodes.v[1:], expected, rtol=1e-14, atol=1e-14)
    # rigid: no relative velocity along any secondary-secondary segment
    dv = nodes.v[2:] - nodes.v[1]
    dx = nodes.x[2:] - nodes.x[1]
    np.testing.assert_allclose(np.sum(dv * dx, axis=1), 0.0, atol=1e-13)


def test_cycle_form_gives_rigid_velocity_after_integration():
    body, nodes, rng = body_and_nodes(1)
    body.omega = np.array([0.0, 0.0, 3.0])
    nodes.v[:] = rng.standard_normal(nodes.v.shape)  # secondaries anywhere before
    nodes.a[0] = (0.5, 0.0, 0.0)  # main acceleration (e.g. from /IMPVEL)
    dt12 = 1e-3
    body.moment = np.zeros(3)
    body.set_velocities(nodes, None, dt12=dt12)
    vm = nodes.v[0] + nodes.a[0] * dt12
    v_after = nodes.v + nodes.a * dt12
    # omega changes only by the gyroscopic term (zero moment)
    r = nodes.x[1:] - nodes.x[0]
    np.testing.assert_allclose(v_after[1:], vm + np.cross(body.omega, r), atol=1e-12)


def test_gathered_force_and_moment_equal_the_sums():
    body, nodes, rng = body_and_nodes(2)
    f = rng.standard_normal(nodes.a.shape)
    nodes.a[:] = f
    body.gather_forces(nodes, None)
    r = nodes.x[1:] - nodes.x[0]
    np.testing.assert_allclose(body.force, f.sum(axis=0), rtol=1e-13)
    np.testing.assert_allclose(nodes.a[0], f.sum(axis=0), rtol=1e-13)
    np.testing.assert_allclose(body.moment, np.cross(r, f[1:]).sum(axis=0), rtol=1e-13)
    assert np.all(nodes.a[1:] == 0)


def test_particle_secondaries_are_gathered_too():
    body, nodes, rng = body_and_nodes(3, n=4)
    nodes.particle_row[4] = 1
    state = ParticleState.allocate(2)
    state.x[1] = nodes.x[4]
    state.a[1] = (1.0, 2.0, 3.0)
    nodes.a[1:4] = 1.0
    body.gather_forces(nodes, state)
    assert np.allclose(body.force, [4.0, 5.0, 6.0]) and np.all(state.a == 0)
    body.omega = np.array([1.0, 0.0, 0.0])
    body.set_velocities(nodes, state)
    np.testing.assert_allclose(state.v[1], np.cross(body.omega, nodes.x[4] - nodes.x[0]))


def test_fixed_main_node_makes_a_fixed_wall():
    n = 5
    rng = np.random.default_rng(4)
    xyz = rng.uniform(-1, 1, (n, 3))
    model = Model(path="x.rad", node_ids=np.arange(1, n + 1), node_xyz=xyz)
    model.node_index = {i + 1: i for i in range(n)}
    model.groups[1] = NodeGroup(1, "NODE", "sec", np.arange(1, n, dtype=np.int64))
    model.groups[2] = NodeGroup(2, "NODE", "main", np.array([0], np.int64))
    model.bcs.append(BCS(1, "fix", 1, 1, 1, 1, 1, 1, 0, 2))
    model.rbodies.append(RBody(3, "rb", node_ID=1, sens_ID=0, Skew_ID=0, Ispher=0, Mass=2.5,
                               grnd_ID=1, Ikrem=0, ICoG=0, surf_ID=0))
    nodes = NodeState(x=xyz.copy(), v=np.zeros((n, 3)), a=np.zeros((n, 3)),
                      mass=np.full(n, 0.5), x0=xyz.copy(), particle_row=np.full(n, -1, np.int64))
    body = RigidBody.from_model(model, model.rbodies[0], nodes)
    assert nodes.mass[0] == pytest.approx(2.5 + 5 * 0.5) and body.fixed_rotations.shape == (3, 3)
    nodes.a[1:] = rng.standard_normal((n - 1, 3))  # contact reactions
    body.gather_forces(nodes, None)
    assert body.moment.any()
    nodes.a[0] = 0.0  # what /BCS 111 does to the main node
    nodes.v[0] = 0.0
    body.omega[:] = 0.7
    body.set_velocities(nodes, None, dt12=1e-3)
    assert np.all(body.omega == 0)
    np.testing.assert_allclose(nodes.v + nodes.a * 1e-3, 0.0, atol=1e-15)
