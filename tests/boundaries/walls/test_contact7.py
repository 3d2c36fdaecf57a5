"""/INTER/TYPE7 between SPH particles and shell segments (walls spec sec. 3.3)."""

import math

import numba
import numpy as np
import pytest

from radsph.boundaries.walls import contact7
from radsph.boundaries.walls.contact7 import Contact7, segment_closest
from radsph.model import (
    InterType7,
    Material,
    Model,
    NodeGroup,
    Part,
    PropShell,
    ShellElements,
    Surface,
)
from radsph.state import NodeState, ParticleState

GRAV = 9.81


def make_nodes(wall_xyz, particle_xyz):
    """NodeState with wall nodes first, then one node per particle (particle row k)."""
    wall_xyz = np.asarray(wall_xyz, float).reshape(-1, 3)
    nw, npart = wall_xyz.shape[0], len(particle_xyz)
    n = nw + npart
    x = np.zeros((n, 3))
    x[:nw] = wall_xyz
    x[nw:] = particle_xyz
    prow = np.full(n, -1, np.int64)
    prow[nw:] = np.arange(npart)
    nodes = NodeState(x=x.copy(), v=np.zeros((n, 3)), a=np.zeros((n, 3)), mass=np.zeros(n),
                      x0=x.copy(), particle_row=prow)
    state = ParticleState.allocate(npart)
    state.x[:] = particle_xyz
    state.active[:] = 1
    state.node_id[:] = np.arange(nw, n) + 1
    return nodes, state, np.arange(nw, n, dtype=np.int64)


def floor_mesh(nx, ny, lx, ly, z=0.0, tri=False, rng=None, dz=0.0):
    """Quads (or pairs of triangles) on [0, lx] x [0, ly] at height z (+ random dz)."""
    xs = np.linspace(0, lx, nx + 1)
    ys = np.linspace(0, ly, ny + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    Z = np.full_like(X, z)
    if rng is not None:
        Z = Z + dz * rng.standard_normal(X.shape)
    xyz = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)

    def nid(i, j):
        return i * (ny + 1) + j

    segs = []
    for i in range(nx):
        for j in range(ny):
            a, b, c, d = nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)
            if tri:
                segs += [[a, b, c, c], [a, c, d, d]]
            else:
                segs.append([a, b, c, d])
    return xyz, np.array(segs, np.int64)


def step(state, nodes, contact, dt, gravity=True):
    """One leapfrog step of independent particles: contact force, a = F/m, gravity."""
    state.a[:] = 0.0
    nodes.a[:] = 0.0
    contact.compute_forces(state, nodes, t=0.0, dt=dt)
    state.a /= state.mass[:, None]
    if gravity:
        state.a[:, 2] -= GRAV
    state.v += state.a * dt
    state.x += state.v * dt


# --------------------------------------------------------------------------- falling particles


def test_particles_rest_on_floor_and_reaction_equals_weight():
    xyz, segs = floor_mesh(4, 4, 0.04, 0.04)
    # over a segment interior, an edge, a mesh node, near the border
    pts = np.array([[0.013, 0.017, 0.008], [0.020, 0.015, 0.010], [0.010, 0.030, 0.009],
                    [0.031, 0.004, 0.006], [0.025, 0.025, 0.007]])
    nodes, state, sec = make_nodes(xyz, pts)
    state.mass[:] = 1e-3
    g = 0.005
    K0 = 0.5 * 1.0 * 1e-3 * 1e7  # 1/2 Stfac t E
    c = Contact7(7, sec, segs, np.full(len(segs), g), np.full(len(segs), K0))
    dt = 1e-4  # contact period 2 pi sqrt(m/K) = 4 ms; 20,000 steps = 2 s to settle
    zmin = np.inf
    for _ in range(20000):
        step(state, nodes, c, dt)
        assert c.time_step() > dt
        zmin = min(zmin, float(state.x[:, 2].min()))
    assert zmin > 0.0  # nobody crossed the floor (mid-surface z = 0)
    weight = float(state.mass.sum()) * GRAV
    assert c.reaction[2] == pytest.approx(-weight, rel=1e-2)
    assert abs(c.reaction[0]) < 1e-6 * weight and abs(c.reaction[1]) < 1e-6 * weight
    # the reaction on the nodes is the same force
    assert nodes.a[:, 2].sum() == pytest.approx(-weight, rel=1e-2)
    assert np.all(state.x[:, 2] < g) and np.all(np.abs(state.v) < 1e-3)
    assert c.n_builds < 100


def test_both_sides_of_a_shell_push_away():
    xyz, segs = floor_mesh(1, 1, 1.0, 1.0)
    pts = np.array([[0.4, 0.3, 0.02], [0.6, 0.7, -0.02]])
    nodes, state, sec = make_nodes(xyz, pts)
    state.mass[:] = 1.0
    c = Contact7(1, sec, segs, np.array([0.05]), np.array([1e3]))
    c.compute_forces(state, nodes, t=0.0, dt=1e-4)
    assert state.a[0, 2] > 0 and state.a[1, 2] < 0
    assert state.a[0, 2] == pytest.approx(-state.a[1, 2], rel=1e-13)
    assert np.allclose(state.a[:, :2], 0.0, atol=1e-12 * abs(state.a[0, 2]))
    assert np.allclose(c.reaction, 0.0, atol=1e-9)  # equal and opposite pushes


@pytest.mark.parametrize("p", [(0.3, 0.6, 0.01), (0.8, 0.1, -0.02), (0.5, 0.5, 0.015),
                               (1.02, 0.5, 0.01)])
def test_triangles_and_quad_give_same_force(p):
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    results = []
    for segs in (np.array([[0, 1, 2, 3]]), np.array([[0, 1, 2, 2], [0, 2, 3, 3]])):
        nodes, state, sec = make_nodes(quad, np.array([p]))
        state.mass[:] = 2.0
        state.v[0] = (0.1, -0.2, -0.3)
        c = Contact7(1, sec, segs, np.full(len(segs), 0.03), np.full(len(segs), 500.0),
                     Fric=0.2, VIS_F=1.0)
        c.compute_forces(state, nodes, t=0.0, dt=1e-4)
        results.append((state.a[0].copy(), c.reaction.copy(), nodes.a[:4].sum(axis=0)))
    (fq, rq, nq), (ft, rt, nt) = results
    assert np.linalg.norm(fq) > 0
    # the two triangles share the diagonal: a particle near it sees both, as Radioss does,
    # so compare only where one triangle alone holds the closest point
    if abs(p[0] - p[1]) > 0.05:
        np.testing.assert_allclose(ft, fq, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(rt, rq, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(nq, -fq, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(nt, -ft, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("vn", [-0.3, 0.0, 0.2])
def test_force_law_and_damping_sign(vn):
    quad = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
    g, p, K0, m, vis_s = 0.01, 0.004, 2000.0, 0.5, 0.05
    nodes, state, sec = make_nodes(quad, np.array([[0.1, 0.2, g - p]]))
    state.mass[:] = m
    state.v[0] = (0.0, 0.0, vn)
    c = Contact7(3, sec, np.array([[0, 1, 2, 3]]), np.array([g]), np.array([K0]),
                 VIS_S=vis_s)
    c.compute_forces(state, nodes, t=0.0, dt=1e-5)
    fac = g / (g - p)
    K = K0 * fac
    vis2 = 2 * K * m * (fac if vn < 0 else 1.0)
    C = vis_s * math.sqrt(vis2) + 0.16 * 2 * m * max(0.0, -vn) / (g - p)
    expected = K * p - C * vn
    assert state.a[0, 2] == pytest.approx(expected, rel=1e-13)
    if vn < 0:
        assert state.a[0, 2] > K * p  # closing: damping adds to the push
    elif vn > 0:
        assert state.a[0, 2] < K * p  # opening: damping reduces it
    else:
        assert state.a[0, 2] == pytest.approx(0.5 * 2 * K0 * p * g / (g - p), rel=1e-13)
    u = (g - p) / g
    assert c.energy == pytest.approx(K0 * g * g * (u - 1 - math.log(u)), rel=1e-12)
    assert c.reaction[2] == pytest.approx(-expected, rel=1e-13)
    # reaction spread on the nodes with the shape weights: sum equals -F
    assert nodes.a[:4, 2].sum() == pytest.approx(-expected, rel=1e-12)
    # time-step bounds
    if vn < 0:
        assert c.dt_kinematic == pytest.approx(0.5 * (g - p) / -vn, rel=1e-13)
    assert c.dt_penalty == pytest.approx(math.sqrt(2 * m / K), rel=1e-13)


def test_friction_decelerates_a_sliding_particle():
    xyz, segs = floor_mesh(8, 2, 0.8, 0.2)
    nodes, state, sec = make_nodes(xyz, np.array([[0.05, 0.1, 0.005 - 2e-6]]))
    state.mass[:] = 1e-3
    state.v[0] = (1.0, 0.0, 0.0)
    fric = 0.3
    c = Contact7(1, sec, segs, np.full(len(segs), 0.005), np.full(len(segs), 5e3),
                 Fric=fric, VIS_F=1.0)
    dt = 1e-5
    for _ in range(3000):  # settle the bounce, then measure the deceleration
        step(state, nodes, c, dt)
    v0 = state.v[0, 0]
    for _ in range(5000):
        step(state, nodes, c, dt)
    decel = (v0 - state.v[0, 0]) / (5000 * dt)
    assert decel == pytest.approx(fric * GRAV, rel=2e-2)


def test_inactive_and_removed_particles_get_nothing():
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    nodes, state, sec = make_nodes(quad, np.array([[0.5, 0.5, 0.01], [0.5, 0.4, 0.01],
                                                   [0.2, 0.2, 1e-14]]))
    state.mass[:] = 1.0
    state.active[1] = 0
    c = Contact7(1, sec, np.array([[0, 1, 2, 3]]), np.array([0.02]), np.array([1.0]))
    c.compute_forces(state, nodes, t=0.0, dt=1e-4)
    assert state.a[0, 2] > 0 and np.all(state.a[1:] == 0)
    assert c.removed.tolist() == [0, 0, 1] and "DE-ACTIVATED" in c.warnings[-1]
    state.a[:] = 0
    c.compute_forces(state, nodes, t=2e30, dt=1e-4)  # after Tstop
    assert np.all(state.a == 0) and np.all(c.reaction == 0)


# --------------------------------------------------------------------------- search


@numba.njit
def _all_pairs(x, rows, active, segs, xn, gap):
    out = np.zeros((rows.shape[0], segs.shape[0]), np.uint8)
    H = np.empty(4)
    for i in range(rows.shape[0]):
        if active[rows[i]] != 1:
            continue
        for s in range(segs.shape[0]):
            d2, qx, qy, qz = segment_closest(x[rows[i], 0], x[rows[i], 1], x[rows[i], 2],
                                             segs[s], xn, H)
            if d2 < gap[s] ** 2:
                out[i, s] = 1
    return out


def brute_force(c, state, nodes):
    """Every (secondary, segment) pair with d < gap, by testing all pairs."""
    rows = nodes.particle_row[c.sec_nodes]
    hit = _all_pairs(state.x, rows, state.active, c.segments, nodes.x, c.gap)
    return {(int(i), int(s)) for i, s in zip(*np.nonzero(hit), strict=True)}


def test_search_matches_brute_force():
    rng = np.random.default_rng(5)
    xyz, quads = floor_mesh(7, 6, 1.0, 0.8, rng=rng, dz=0.02)
    _, tris = floor_mesh(7, 6, 1.0, 0.8, tri=True)
    segs = np.concatenate([quads[::2], tris[1::2]])
    # a second, tilted sheet crossing the first
    xyz2, q2 = floor_mesh(5, 5, 0.8, 0.8, rng=rng, dz=0.01)
    xyz2 = xyz2[:, [0, 2, 1]] + [0.1, 0.4, -0.2]
    segs = np.concatenate([segs, q2 + len(xyz)])
    wall = np.concatenate([xyz, xyz2])
    n = 3000
    pts = rng.uniform([-0.1, -0.1, -0.3], [1.1, 0.9, 0.3], (n, 3))
    nodes, state, sec = make_nodes(wall, pts)
    state.mass[:] = 1.0
    state.active[rng.random(n) < 0.1] = 0
    gap = rng.uniform(0.02, 0.06, len(segs))
    c = Contact7(1, sec, segs, gap, np.full(len(segs), 1.0), margin=0.02)
    for it in range(4):
        c.compute_forces(state, nodes, t=0.0, dt=1e-4)
        got = set(c.contacts())
        ref = brute_force(c, state, nodes)
        assert len(ref) > 100
        assert got == ref, it
        state.x += rng.uniform(-0.012, 0.012, (n, 3))  # forces rebuilds now and then
        nodes.x[: len(wall)] += rng.uniform(-0.003, 0.003, (len(wall), 3))
    assert 1 < c.n_builds <= 4


def test_bit_identical_for_any_thread_count(monkeypatch):
    rng = np.random.default_rng(1)
    xyz, segs = floor_mesh(10, 10, 1.0, 1.0, rng=rng, dz=0.01)
    n = 4000
    pts = rng.uniform([0, 0, -0.04], [1, 1, 0.04], (n, 3))
    out = []
    nthreads = numba.get_num_threads()
    try:
        for nt, serial in ((1, False), (min(2, numba.config.NUMBA_NUM_THREADS), False),
                           (1, True)):
            numba.set_num_threads(nt)
            monkeypatch.setattr(contact7, "PARALLEL_MIN", 10**9 if serial else 1)
            nodes, state, sec = make_nodes(xyz, pts)
            state.mass[:] = 1.0 + 0.5 * np.cos(np.arange(n))
            state.v[:] = np.sin(np.arange(3 * n)).reshape(n, 3)
            nodes.v[:] = 0.01
            c = Contact7(1, sec, segs, np.full(len(segs), 0.03), np.full(len(segs), 100.0),
                         Fric=0.2, VIS_F=1.0)
            c.compute_forces(state, nodes, t=0.0, dt=1e-4)
            out.append((state.a.copy(), nodes.a.copy(), c.reaction.copy(), c.time_step()))
    finally:
        numba.set_num_threads(nthreads)
    (a1, n1, r1, t1) = out[0]
    for a2, n2, r2, t2 in out[1:]:  # 2 threads, then the serial twin of the kernel
        assert np.array_equal(a1, a2) and np.array_equal(n1, n2)
        assert np.array_equal(r1, r2) and t1 == t2
    assert np.count_nonzero(a1) > 100


# --------------------------------------------------------------------------- from the model


def small_model(t_elem=0.0, Igap=0, Gapmin=0.0, Istf=0, Stfac=1.0):
    xyz, segs = floor_mesh(2, 2, 0.2, 0.2)
    pts = np.array([[0.05, 0.05, 0.001], [0.15, 0.12, 0.5]])
    allxyz = np.concatenate([xyz, pts])
    n = len(allxyz)
    model = Model(path="x.rad", node_ids=np.arange(1, n + 1), node_xyz=allxyz)
    model.parts[2] = Part(2, "wall", prop_id=5, mat_id=6)
    model.props_shell[5] = PropShell(5, "shell", Thick=0.002)
    model.materials[6] = Material(6, "steel", "ELAST", 1, RHO_I=7800.0, RHO_0=7800.0,
                                  E=2e11, nu=0.3)
    model.shells.append(ShellElements(2, "SHELL", np.arange(101, 105), segs, np.zeros(4),
                                      np.full(4, t_elem)))
    model.surfaces[9] = Surface(9, "PART", "wall", segs[:, [0, 1, 2, 3]])
    model.groups[8] = NodeGroup(8, "NODE", "fluid", np.array([9, 10], np.int64))
    inter = InterType7(1, "contact", grnd_IDs=8, surf_IDm=9, Igap=Igap, Gapmin=Gapmin,
                       Istf=Istf, Stfac=Stfac)
    nodes, state, _ = make_nodes(xyz, pts)
    return model, inter, state, nodes


def test_from_model_stiffness_and_gap():
    model, inter, state, nodes = small_model()
    c = Contact7.from_model(model, inter, state, nodes)
    assert c.sec_nodes.tolist() == [9, 10]
    np.testing.assert_allclose(c.K0, 0.5 * 0.002 * 2e11)
    np.testing.assert_allclose(c.gap, min(0.002, 0.5 * 0.1))  # min(mean t, L_min/2)
    model, inter, state, nodes = small_model(t_elem=0.004, Igap=1, Gapmin=0.001)
    c = Contact7.from_model(model, inter, state, nodes)
    np.testing.assert_allclose(c.gap, 0.002)  # max(t/2, Gapmin)
    np.testing.assert_allclose(c.K0, 0.5 * 0.004 * 2e11)
    model, inter, state, nodes = small_model(Gapmin=0.01, Istf=1, Stfac=3e4)
    c = Contact7.from_model(model, inter, state, nodes)
    np.testing.assert_allclose(c.gap, 0.01)
    np.testing.assert_allclose(c.K0, 3e4)
    state.mass[:] = 1.0
    c.compute_forces(state, nodes, t=0.0, dt=1e-6)
    assert state.a[0, 2] == pytest.approx(3e4 * 0.009 * 0.01 / 0.001, rel=1e-12)
    assert state.a[1, 2] == 0.0


def test_rows_permuted_by_a_resort_keep_the_same_contacts():
    rng = np.random.default_rng(3)
    xyz, segs = floor_mesh(3, 3, 0.3, 0.3)
    pts = rng.uniform([0, 0, -0.02], [0.3, 0.3, 0.02], (50, 3))
    nodes, state, sec = make_nodes(xyz, pts)
    state.mass[:] = 1.0
    state.active[::7] = 0  # reserve particles: in the group, not treated
    c = Contact7(1, sec, segs, np.full(len(segs), 0.03), np.full(len(segs), 10.0))
    c.compute_forces(state, nodes, t=0.0, dt=1e-4)
    by_node = state.a[nodes.particle_row[sec]].copy()
    reaction = c.reaction.copy()
    perm = rng.permutation(state.n)
    state.permute(perm)
    inverse = np.empty_like(perm)
    inverse[perm] = np.arange(perm.size)
    nodes.particle_row[sec] = inverse[nodes.particle_row[sec]]
    state.a[:] = 0.0
    c.compute_forces(state, nodes, t=0.0, dt=1e-4)
    np.testing.assert_array_equal(state.a[nodes.particle_row[sec]], by_node)
    np.testing.assert_array_equal(c.reaction, reaction)
    assert np.all(by_node[::7] == 0) and c.n_builds == 1
