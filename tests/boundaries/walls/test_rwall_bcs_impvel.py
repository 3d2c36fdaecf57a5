"""Kinematic walls and conditions: /RWALL/PLANE, /BCS, /IMPVEL, /GRAV on particles."""

import numpy as np

from radsph.boundaries.walls.bcs import FixedDirections
from radsph.boundaries.walls.impvel import ImposedVelocity
from radsph.boundaries.walls.rwall import RigidWall
from radsph.model import Function, ImpVel, Model, RWallPlane
from radsph.state import NodeState, ParticleState


def _setup(n=50, seed=0):
    rng = np.random.default_rng(seed)
    s = ParticleState.allocate(n)
    s.active[:] = 1
    s.mass[:] = rng.uniform(0.5, 2.0, n)
    s.x[:] = rng.uniform(0.0, 1.0, (n, 3))
    nodes = NodeState(x=s.x.copy(), v=np.zeros((n, 3)), a=np.zeros((n, 3)), mass=np.zeros(n),
                      x0=s.x.copy(), particle_row=np.arange(n))
    return s, nodes


def _wall(slide=0, fric=0.0, n=50):
    w = RWallPlane(1, "floor", 0, slide, 0, 0, 0, 0.0, fric, 0.0, 0.0, 0,
                   M=np.zeros(3), M1=np.array([0.0, 0.0, 1.0]))
    w.normal = np.array([0.0, 0.0, 1.0])
    w.secondary_nodes = np.arange(n)
    return RigidWall(w, w.normal, np.zeros(3), -1)


def test_particles_falling_on_sliding_wall_never_cross_it():
    s, nodes = _setup()
    wall = _wall()
    dt = 1e-3
    g = np.array([0.3, 0.0, -9.81])
    for _ in range(3000):
        s.a[:] = g
        wall.apply(s, nodes, dt, dt)
        s.v += s.a * dt
        s.x += s.v * dt
        assert np.all(s.x[:, 2] >= -1e-12)
    # at rest on the wall: normal velocity zero, tangential motion free (slide)
    assert np.allclose(s.v[:, 2], 0.0, atol=1e-12)
    assert np.all(s.v[:, 0] > 0.5)
    # the force on the wall is the weight of the resting particles, pointing down
    assert np.isclose(wall.reaction[2], -9.81 * s.mass.sum(), rtol=1e-9)


def test_tied_wall_stops_all_motion_and_friction_sticks_slow_particles():
    s, nodes = _setup(seed=1)
    s.x[:, 2] = 1e-4
    s.v[:] = [0.01, 0.0, -1.0]
    tied = _wall(slide=1)
    s.a[:] = 0.0
    tied.apply(s, nodes, 1e-3, 1e-3)
    assert np.allclose(s.v + s.a * 1e-3, 0.0)
    s2, nodes2 = _setup(seed=1)
    s2.x[:, 2] = 1e-4
    s2.v[:] = [0.01, 0.0, -1.0]
    s2.a[:] = 0.0
    fric = _wall(slide=2, fric=0.5)
    fric.apply(s2, nodes2, 1e-3, 1e-3)
    vt = s2.v + s2.a * 1e-3
    assert np.allclose(vt, 0.0, atol=1e-12)  # |Ft| = 0.01 m <= 0.5 |Fn| = 0.5 m: stick


def test_bcs_zeroes_velocity_and_acceleration_components_in_skew():
    s, nodes = _setup(seed=2)
    s.v[:] = np.random.default_rng(3).normal(size=(50, 3))
    s.a[:] = 1.0
    e = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    FixedDirections(np.arange(10), e[None, :]).apply(s, nodes)
    assert np.allclose(s.v[:10] @ e, 0.0) and np.allclose(s.a[:10] @ e, 0.0)
    assert not np.allclose(s.v[10:] @ e, 0.0)


def test_impvel_gives_target_velocity_after_update():
    s, nodes = _setup(seed=4)
    model = Model(path="x")
    model.functions[7] = Function(7, "ramp", np.array([0.0, 1.0]), np.array([0.0, 2.0]))
    iv = ImpVel(1, "ramp", 7, "Y", 0, 0, 0, 0, 0, 1.0, 3.0, 0.0, np.inf)
    imp = ImposedVelocity(iv, np.array([0.0, 1.0, 0.0]), np.arange(5), model)
    s.a[:] = 0.7
    t, dt = 0.25, 1e-2
    imp.apply(s, nodes, t, dt, dt)
    vy = s.v[:5, 1] + s.a[:5, 1] * dt
    assert np.allclose(vy, 3.0 * 2.0 * (t + 0.5 * dt))
    assert np.allclose(s.a[5:], 0.7)
