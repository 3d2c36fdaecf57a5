"""/SPHBCS ghost particles (radioss_walls_outputs.md 1.4-1.6)."""

import numpy as np
import pytest
from sph_cases import backend_pass, lattice, make_state

from radsph.physics.backend import CpuBackend
from radsph.physics.ghosts import SymmetryPlanes


def _rows(st, name):
    """Per-row values of a state array (B is one shared zero row without Order 1)."""
    arr = getattr(st, name)
    return np.broadcast_to(arr, (st.n,) + arr.shape[1:]) if arr.shape[0] != st.n else arr


def _plane(tied=False, ilev=1, z0=0.0):
    return SymmetryPlanes(origin=[[0, 0, z0]], normal=[[0, 0, 1]], tied=[tied], ilev=[ilev])


@pytest.mark.parametrize("tied", [False, True])
def test_particle_near_plane_sees_its_mirrored_ghost(tied):
    x = np.array([[0.3, 0.2, 0.04], [0.3, 0.2, 0.5]])
    st = make_state(x, 0.1, dx=0.1)
    st.v[:2] = [[1.0, 2.0, -3.0], [0.5, 0.5, 0.5]]
    be = CpuBackend(st, None, _plane(tied))
    be.resort(st)
    be.classify(st)
    be.update_ghosts(st)
    g = st.ghosts
    assert g.n == 1                               # only the particle near the plane
    i = int(g.owner[0])
    assert np.allclose(st.x[i], [0.3, 0.2, 0.04])
    assert np.allclose(g.x[0], [0.3, 0.2, -0.04])
    expect_v = [-1.0, -2.0, 3.0] if tied else [1.0, 2.0, 3.0]
    assert np.array_equal(g.v[0], expect_v)
    nb = st.neighbours
    assert st.n + 0 in nb.nbr[nb.nbr_start[i]:nb.nbr_start[i + 1]]
    st.sig[i] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    be.mirror_ghost_stress(st)
    expect_s = [1, 2, 3, 4, 5, 6] if tied else [1, 2, 3, 4, -5, -6]
    assert np.array_equal(g.sig[0], expect_s)


def _lattice_pair(order, nu=0.0):
    """A disordered cloud symmetric about z = 0 and its upper half with a SLIDE plane."""
    dx = 0.1
    top = lattice(6, 6, 4, dx)
    top += np.random.default_rng(11).uniform(-0.2 * dx, 0.2 * dx, top.shape)
    full = np.concatenate([top, top * [1.0, 1.0, -1.0]])
    ids = np.arange(1, full.shape[0] + 1)
    upper = ids <= top.shape[0]
    out = []
    for x, idx, planes in ((full, ids, None), (full[upper], ids[upper], _plane())):
        st = make_state(x, 1.3 * dx, dx=dx, order=order, qa=2.0, qb=1.0, nu=nu,
                        eos=(0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
        st.node_id[:] = idx
        X, Y, Z = x.T
        # v_x, v_y even in z, v_z odd: the field a SLIDE plane reproduces
        st.v[:] = np.stack([0.3 * X + 0.5 * Z**2, -0.2 * Y + 0.1 * X * Z**2,
                            -0.7 * Z + 2.0 * Z**3 + 0.3 * X * Z], axis=1)
        st.c[:] = 40.0
        be = CpuBackend(st, None, planes)
        backend_pass(st, be, 1e-4)
        out.append(st)
    return out


@pytest.mark.parametrize("order", [-1, 0, 1])
def test_cut_lattice_with_ghosts_equals_full_lattice(order):
    full, half = _lattice_pair(order, nu=1e-2)
    assert half.ghosts.n > 0
    row = {int(k): i for i, k in enumerate(full.node_id)}
    fr = np.array([row[int(k)] for k in half.node_id])
    for name in ("alpha", "dalpha", "B", "divv", "rho", "grad_v", "rotv", "mumax", "sig", "a"):
        a = _rows(half, name)
        b = _rows(full, name)[fr]
        scale = max(np.abs(b).max(), 1e-300)
        assert np.max(np.abs(a - b)) <= 1e-11 * scale, name
    # the layer next to the plane does see a density rate (the test is not trivial)
    assert np.abs(half.divv).max() > 0.1


@pytest.mark.parametrize("ilev", [0, 1])
def test_crossed_particle_rebounds(ilev):
    x = np.array([[0.3, 0.2, 0.3], [0.3, 0.2, 0.5]])
    st = make_state(x, 0.1, dx=0.1)
    be = CpuBackend(st, None, _plane(ilev=ilev))
    be.resort(st)
    be.classify(st)
    i = int(np.flatnonzero(np.isclose(st.x[:, 2], 0.3))[0])
    st.x[i, 2] = -0.01
    st.v[i] = [1.0, 0.0, -2.0]
    st.sig[i] = [0, 0, 0, 0, 0, 7.0]
    be.need_resort(st)
    assert st.x[i, 2] == pytest.approx(0.01)
    assert np.array_equal(st.v[i], [1.0, 0.0, 2.0])
    assert st.sig[i, 5] == -7.0


def _hydrostatic_column_forces(dx, nx, nz, g, body_force=False, wall_contact=False, K=2e5):
    """Forces on an nx x nx x nz column at its hydrostatic pressure (Order 0, linear EOS of
    bulk modulus K) between five SLIDE planes: the floor z = 0 and four sides."""
    L, H = nx * dx, nz * dx
    x = lattice(nx, nx, nz, dx)
    st = make_state(x, 1.1225 * dx, dx=dx, order=0, eos=(0, K, 0, 0, 0, 0, 0, 0, 0))
    planes = SymmetryPlanes(origin=[[0, 0, 0], [0, 0, 0], [L, 0, 0], [0, 0, 0], [0, L, 0]],
                            normal=[[0, 0, 1], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]],
                            tied=[False] * 5, ilev=[1] * 5)
    p = 1000 * g * (H - x[:, 2])
    st.rho[:] = 1000 * (1 + p / K)
    st.sig[:, :3] = -p[:, None]
    be = CpuBackend(st, None, planes)
    be.wall_contact = wall_contact
    if body_force:
        be.body_force = np.array([0.0, 0.0, -g])
    be.resort(st)
    be.classify(st)
    be.correction(st)
    be.mirror_ghost_stress(st)
    be.forces(st)
    return st, be


def test_hydrostatic_state_in_a_box_of_planes_is_balanced():
    """A column at its hydrostatic pressure between five SLIDE planes: the pressure force
    balances the weight in the interior (Order 0).  The first layer gets half the support
    force, a property of mirror ghosts (the ghost carries the particle's own pressure)."""
    dx, nz, g = 0.01, 20, 9.81
    st, _ = _hydrostatic_column_forces(dx, 6, nz, g)
    support = st.a[:, 2] / (st.mass * g)
    layer = np.rint(st.x[:, 2] / dx - 0.5).astype(int)
    assert np.all(np.abs(st.a[:, :2]) < 1e-9 * np.abs(st.a[:, 2]).max())   # no side force
    inner = (layer >= 1) & (layer <= nz - 3)
    assert np.all(np.abs(support[inner] - 1.0) < 0.035)
    assert np.allclose(support[layer == 0], 0.48, atol=0.02)


@pytest.mark.parametrize("order", [0, 1])
def test_corner_of_three_planes_equals_the_full_cloud(order):
    """An octant with three SLIDE planes (single, edge and corner images) reproduces the
    cloud made of the octant and its seven mirror images."""
    dx = 0.1
    octant = lattice(4, 4, 4, dx)
    octant += np.random.default_rng(5).uniform(-0.2 * dx, 0.2 * dx, octant.shape)
    signs = np.array([[sx, sy, sz] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)])
    full = np.concatenate([octant * s for s in signs])
    ids = np.arange(1, full.shape[0] + 1)
    planes = SymmetryPlanes(origin=np.zeros((3, 3)), normal=np.eye(3), tied=[False] * 3,
                            ilev=[1] * 3)
    out = []
    for x, idx, pl in ((full, ids, None), (octant, ids[:octant.shape[0]], planes)):
        st = make_state(x, 1.3 * dx, dx=dx, order=order, qa=2.0, qb=1.0, nu=1e-2,
                        eos=(0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
        st.node_id[:] = idx
        X, Y, Z = x.T
        # each component odd in its own coordinate, even in the others
        st.v[:] = np.stack([0.3 * X + 0.5 * X * Z**2, -0.2 * Y + 0.1 * Y * X**2,
                            -0.7 * Z + 0.3 * Z * X**2 * Y**2], axis=1)
        st.c[:] = 40.0
        be = CpuBackend(st, None, pl)
        backend_pass(st, be, 1e-4)
        out.append(st)
    full_st, oct_st = out
    row = {int(k): i for i, k in enumerate(full_st.node_id)}
    fr = np.array([row[int(k)] for k in oct_st.node_id])
    for name in ("alpha", "dalpha", "B", "divv", "rho", "grad_v", "rotv", "sig", "a"):
        a = _rows(oct_st, name)
        b = _rows(full_st, name)[fr]
        scale = max(np.abs(b).max(), 1e-300)
        assert np.max(np.abs(a - b)) <= 1e-11 * scale, name


def test_plane_reactions_give_edge_and_corner_images_their_normal_parts():
    """A single-plane image hands its plane the whole force; an edge or corner image hands
    each of its planes the component along that plane's normal."""
    from radsph.physics.ghosts import plane_reactions

    normals = np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 1.0]])   # plane 1 not unit
    members = np.array([[0, -1, -1], [1, -1, -1], [0, 1, -1], [0, 1, 2]])
    image_force = np.array([[1.0, 2.0, 3.0], [0.5, -4.0, 0.25], [10.0, 20.0, 30.0],
                            [100.0, 200.0, 300.0]])
    out = plane_reactions(image_force, members, normals)
    assert np.allclose(out[0], [1.0 + 10.0 + 100.0, 2.0, 3.0])
    assert np.allclose(out[1], [0.5, -4.0 + 20.0 + 200.0, 0.25])
    assert np.allclose(out[2], [0.0, 0.0, 300.0])


@pytest.mark.parametrize("order,xi_stab,tied", [(-1, 0.0, False), (0, 0.0, True),
                                                (1, 0.0, False), (0, 0.2, False)])
def test_wall_reactions_balance_the_forces_on_the_fluid(order, xi_stab, tied):
    """The force of the fluid on the ghosts of every image (planes, edge, corner) is
    minus the sum of the SPH forces on the particles, to rounding: pairs between particles
    cancel, so the ghosts are all that push the fluid.  Both force kernels (the record path
    of Order -1/0, the general one of Order 1 and Xi_Stab), SLIDE and TIED, with
    artificial and Morris viscosity.  A ghost pair left out of the reaction, counted twice
    or with another sign, breaks the balance."""
    dx = 0.1
    x = lattice(4, 4, 4, dx)
    x += np.random.default_rng(7).uniform(-0.2 * dx, 0.2 * dx, x.shape)
    planes = SymmetryPlanes(origin=np.zeros((3, 3)), normal=np.eye(3), tied=[tied] * 3,
                            ilev=[1] * 3)
    st = make_state(x, 1.3 * dx, dx=dx, order=order, qa=2.0, qb=1.0, nu=1e-2, xi_stab=xi_stab,
                    eos=(0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
    X, Y, Z = x.T
    st.v[:] = np.stack([-0.3 * X + 0.5 * Y, -0.2 * Y + 0.1 * Z, -0.7 * Z + 0.3 * X], axis=1)
    st.c[:] = 40.0
    be = CpuBackend(st, None, planes)

    def varying_pressure(s):   # a pressure that varies, in tension nowhere
        s.sig[:, :3] -= 1e4 * (1.0 + X)[:, None]

    backend_pass(st, be, 1e-4, after_material=varying_pressure)
    assert be.images.n == 7 and st.ghosts.n > 0
    fluid = st.a[st.active == 1].sum(axis=0)
    walls = be.image_force.sum(axis=0)
    scale = np.abs(st.a).sum()
    assert np.max(np.abs(walls + fluid)) <= 1e-12 * scale
    # each plane is pushed outwards (-n) by the compressed fluid
    assert np.all(np.einsum("kd,kd->k", be.wall_force, np.eye(3)) < 0.0)


@pytest.mark.parametrize("order, xi_stab, tied", [(0, 0.0, False), (0, 0.0, True),
                                                (1, 0.0, False), (0, 0.2, False)])
def test_wall_contact_force_sums_to_minus_the_normal_reactions(order, xi_stab, tied):
    """``/ANIM/VECT/CONT`` (``wall_contact``): the normal part of the ghost forces on each
    particle.  Summed over the particles, its component along each plane's normal is
    minus that plane's normal reaction (to rounding), for single, edge and corner images
    and both force kernels; asking for it leaves the forces as they were, bit for bit.
    Particles out of reach of every plane get none."""
    dx = 0.1
    x = lattice(5, 5, 5, dx)
    x += np.random.default_rng(3).uniform(-0.2 * dx, 0.2 * dx, x.shape)
    planes = SymmetryPlanes(origin=np.zeros((3, 3)), normal=np.eye(3), tied=[tied] * 3,
                            ilev=[1] * 3)
    forces = {}
    for want in (False, True):
        st = make_state(x, 1.3 * dx, dx=dx, order=order, qa=2.0, qb=1.0, nu=1e-2,
                        xi_stab=xi_stab, eos=(0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
        X, Y, Z = x.T
        st.v[:] = np.stack([-0.3 * X + 0.5 * Y, -0.2 * Y + 0.1 * Z, -0.7 * Z + 0.3 * X], axis=1)
        st.c[:] = 40.0
        be = CpuBackend(st, None, planes)
        be.wall_contact = want

        def varying_pressure(s, x_row=X):
            s.sig[:, :3] -= 1e4 * (1.0 + x_row)[:, None]

        backend_pass(st, be, 1e-4, after_material=varying_pressure)
        forces[want] = (st.a.copy(), be.wall_force.copy())
    assert np.array_equal(forces[False][0], forces[True][0])
    assert np.array_equal(forces[False][1], forces[True][1])
    cont = be.contact_force
    assert cont.shape == (st.n, 3)
    normal_reaction = np.einsum("kd,kd->k", be.wall_force, np.eye(3))
    scale = np.abs(cont).sum()
    assert np.max(np.abs(cont.sum(axis=0) + normal_reaction)) <= 1e-12 * scale
    far = np.all(st.x > 2.0 * 1.3 * dx + 0.2 * dx, axis=1)   # beyond 2 h of every plane
    assert far.any() and np.all(cont[far] == 0.0)
    near = np.any(st.x < 1.3 * dx, axis=1)   # within h of a plane
    assert near.any() and np.all(np.abs(cont[near]).sum(axis=1) > 0.0)


def test_floor_pressure_from_the_wall_contact_force_is_hydrostatic():
    """A column at its hydrostatic pressure between five SLIDE planes, with the ghosts'
    hydrostatic pressure (body force): the floor's share of ``/ANIM/VECT/CONT`` over its
    area is rho g H within 3 % (the free surface's top layers are not balanced), the side
    walls' normal forces cancel, and the whole is the net force on the fluid (pairs
    between particles cancel)."""
    dx, nx, nz, g = 0.01, 6, 20, 9.81
    st, be = _hydrostatic_column_forces(dx, nx, nz, g, body_force=True, wall_contact=True)
    L, H = nx * dx, nz * dx
    cont = be.contact_force
    floor_p = cont[:, 2].sum() / L**2
    assert floor_p == pytest.approx(1000 * g * H, rel=0.03)
    assert abs(cont[:, 0].sum()) <= 1e-12 * np.abs(cont[:, 0]).sum()
    assert abs(cont[:, 1].sum()) <= 1e-12 * np.abs(cont[:, 1]).sum()
    assert np.allclose(cont.sum(axis=0), st.a.sum(axis=0), rtol=1e-12,
                       atol=1e-12 * np.abs(st.a).sum())
