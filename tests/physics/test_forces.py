"""Forces and density: symmetry, determinism, and a pure-numpy reference (sec. 2.6-2.10)."""

import numba
import numpy as np
import pytest
from sph_cases import backend_pass, lattice, make_state

from radsph.physics.backend import CpuBackend
from radsph.physics.ghosts import SymmetryPlanes
from radsph.physics.kernel import dw_over_r_numpy, w_numpy

ORDER9 = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2), (1, 0), (2, 1), (2, 0)]


def _cloud(order=-1, n_side=6, seed=5, planes=None, **kw):
    dx = 0.1
    x = lattice(n_side, n_side, n_side, dx)
    rng = np.random.default_rng(seed)
    x += rng.uniform(-0.25 * dx, 0.25 * dx, x.shape)
    h = 1.3 * dx * rng.uniform(0.9, 1.1, x.shape[0])
    kw.setdefault("eos", (0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
    st = make_state(x, h, dx=dx, order=order, qa=2.0, qb=1.0, nu=1e-3, **kw)
    st.rho[:] *= rng.uniform(0.98, 1.02, st.n)
    st.v[:] = rng.normal(0, 1.0, st.v.shape)
    st.c[:] = 40.0
    be = CpuBackend(st, None, planes)
    return st, be


def _cycle(st, be, dt=1e-4):
    backend_pass(st, be, dt)


def test_pair_forces_conserve_momentum_order_minus1():
    st, be = _cloud(order=-1, xi_stab=0.2, eos=(-1e4, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
    _cycle(st, be)
    assert np.any(st.sig[:, 0] > 0)       # some tension: the Xi_Stab term is exercised
    total = st.a.sum(axis=0)
    scale = np.abs(st.a).sum()
    assert np.all(np.abs(total) < 1e-12 * scale)
    assert np.all(be.pvis <= 0.0)


@pytest.mark.parametrize("order", [0, 1])
def test_thread_count_does_not_change_results(order):
    planes = SymmetryPlanes(origin=[[0, 0, 0.02]], normal=[[0, 0, 1]], tied=[False], ilev=[1])
    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        st, be = _cloud(order=order, planes=planes, alpha_cs=0.1, xi_stab=0.1)
        _cycle(st, be)
        be.conservative_smoothing(st, 1e-4)
        results.append({k: getattr(st, k).copy() for k in
                        ("alpha", "dalpha", "B", "grad_v", "rho", "rotv", "mumax", "sig",
                         "eint", "c", "a")})
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for k in results[0]:
        assert np.array_equal(results[0][k], results[1][k]), k


def _reference(st, dt, morris=True):
    """Pure numpy: correction, density and forces from brute-force pairs (one cycle); with
    ``morris`` the LAW6 Morris viscosity (forces.py) replaces the deviatoric stress."""
    n = st.n
    act = st.active == 1
    x, v, h, m = st.x, st.v, st.h, st.mass
    order = st.parts.order[0]
    rho0 = st.rho_old            # the density before this cycle
    d = x[:, None, :] - x[None, :, :]
    r = np.linalg.norm(d, axis=2)
    hij = 0.5 * (h[:, None] + h[None, :])
    nbr = (r < 2 * hij) & act[None, :] & act[:, None]
    np.fill_diagonal(nbr, False)
    w = np.where(nbr, w_numpy(r, hij), 0.0)
    g = np.where(nbr[..., None], dw_over_r_numpy(r, hij)[..., None] * d, 0.0)
    vol = m / rho0
    alpha = np.ones(n)
    dalpha = np.zeros((n, 3))
    B = np.zeros((n, 3, 3))
    if order == 0:
        s = vol / (np.pi * h**3) + w @ vol
        alpha = 1 / s
        dalpha = -(alpha**2)[:, None] * np.einsum("j,ija->ia", vol, g)
    elif order == 1:
        L = np.einsum("j,ija,ijb->iab", vol, g, d)
        B = -np.linalg.inv(L)
        alpha = np.zeros(n)
    Gi = (alpha[:, None, None] * g + w[..., None] * dalpha[:, None, :]
          + np.einsum("iab,ijb->ija", B, g))
    u = v[None, :, :] - v[:, None, :]                       # v_j - v_i
    ell = vol[None, :, None, None] * u[..., :, None] * Gi[..., None, :]
    E = ell - 0.5 * dt * np.einsum("ijka,ijkb->ijab", ell, ell)
    E = np.where(nbr[..., None, None], E, 0.0)
    Et = E.sum(axis=1)
    grad_v = np.stack([Et[:, a, b] for a, b in ORDER9], axis=1)
    divv = np.trace(Et, axis1=1, axis2=2)
    rot = -np.einsum("j,ijk->ik", vol, np.cross(u, Gi))
    rotv = np.linalg.norm(rot, axis=1)
    mu = np.where(nbr, hij * np.einsum("ija,ija->ij", u, d) / (r**2 + 0.01 * hij**2), 0.0)
    mumax = np.maximum(mu.max(axis=1), 0.0)
    rho = np.maximum(rho0 * (1 - divv * dt), 1e-20)
    dens = dict(alpha=alpha, dalpha=dalpha, B=B.reshape(n, 9), grad_v=grad_v, divv=divv,
                rotv=rotv, mumax=mumax, rho=rho)
    # forces, with the state's stress and sound speed after the material law
    sig = np.zeros((n, 3, 3))
    for k, (a, b) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)]):
        sig[:, a, b] = sig[:, b, a] = st.sig[:, k]
    nu = st.materials.nu_visc[0]
    if morris and nu > 0:   # LAW6 Morris: the spherical stress only, plus the pair term
        sig = np.trace(sig, axis1=1, axis2=2)[:, None, None] / 3 * np.eye(3)
    vol = m / rho
    Gj = (-alpha[None, :, None] * g + w[..., None] * dalpha[None, :, :]
          - np.einsum("jab,ijb->ija", B, g))
    Fs = np.einsum("i,j,iab,ijb->ija", vol, vol, sig, Gi) - np.einsum(
        "i,j,jab,ijb->ija", vol, vol, sig, Gj)
    sw = np.abs(divv) / (np.abs(divv) + rotv)
    muv = np.minimum(-mu, 0.0) * 0.5 * (sw[:, None] + sw[None, :])
    qa, qb = st.parts.qa[0], st.parts.qb[0]
    cb = 0.5 * (st.c[:, None] + st.c[None, :])
    Pi = (qa * muv**2 - qb * cb * muv) * 2 / (rho[:, None] + rho[None, :])
    Fv = -(m[:, None] * m[None, :] * Pi)[..., None] * (Gi - Gj) / 2
    Fm = 0.0
    if morris and nu > 0:
        mu_ = rho * nu
        km = (m[:, None] * m[None, :] * (mu_[:, None] + mu_[None, :]) / np.outer(rho, rho)
              * np.einsum("ija,ija->ij", d, g) / (r**2 + 0.01 * hij**2))
        Fm = km[..., None] * -u
    F = np.where(nbr[..., None], Fs + Fv + Fm, 0.0).sum(axis=1)
    return dens, F


@pytest.mark.parametrize("morris", [True, False])
@pytest.mark.parametrize("order", [-1, 0, 1])
def test_numba_kernels_match_numpy_reference(order, morris):
    st, be = _cloud(order=order, n_side=6)   # 216 particles
    be.morris_viscosity = morris
    dt = 2e-4
    be.resort(st)
    be.classify(st)
    st.rho_old[:] = st.rho
    dens_ref, F_ref = None, None
    # the correction uses the current density (= rho_old at this point)
    be.correction(st)
    be.density(st, dt)
    be.material(st, dt)
    be.forces(st)
    dens_ref, F_ref = _reference(st, dt, morris)
    for k, ref in dens_ref.items():
        got = getattr(st, k)
        scale = max(np.abs(ref).max(), 1e-300)
        assert np.max(np.abs(got - ref)) <= 1e-12 * scale, k
    assert np.max(np.abs(st.a - F_ref)) <= 1e-12 * np.abs(F_ref).max()


def test_neighbour_deactivated_after_classification_is_ignored():
    """An outlet may deactivate a particle between classify and correction: the kernels then
    skip it, exactly as if the classification had not listed it."""
    results = []
    for reclassify in (False, True):
        st, be = _cloud(order=0)
        be.resort(st)
        be.classify(st)
        st.active[[5, 77, 140]] = 0
        if reclassify:
            be.classify(st)
        be.correction(st)
        be.density(st, 1e-4)
        be.material(st, 1e-4)
        be.forces(st)
        results.append((st.alpha.copy(), st.rho.copy(), st.a.copy()))
    for a, b in zip(*results, strict=True):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("order,tied", [(-1, False), (0, False), (0, True)])
def test_gather_records_match_per_array_kernels(order, tied):
    """The force record fast path (Order -1/0, no Xi_Stab) gives the per-array kernel's
    forces and viscous power up to rounding, with ghosts of a SLIDE or TIED plane and one
    particle deactivated after the classification."""
    planes = SymmetryPlanes(origin=[[0, 0, 0.02]], normal=[[0, 0, 1]], tied=[tied], ilev=[1])
    results = []
    for use_records in (False, True):
        st, be = _cloud(order=order, planes=planes)
        be.use_records = use_records
        be.resort(st)
        be.classify(st)
        st.active[7] = 0
        be.update_ghosts(st)
        be.correction(st)
        be.density(st, 1e-4)
        be.material(st, 1e-4)
        be.mirror_ghost_stress(st)
        be.forces(st)
        results.append({"a": st.a.copy(), "pvis": be.pvis.copy(), "pmv": be.pmv.copy()})
    assert st.ghosts.n > 0 and np.any(results[0]["pvis"] < 0.0)
    assert np.any(results[0]["pmv"] < 0.0)   # the Morris viscosity is exercised
    for k, ref in results[0].items():
        scale = np.abs(ref).max()
        assert np.max(np.abs(results[1][k] - ref)) <= 1e-12 * scale, k


@pytest.mark.parametrize("order", [-1, 0])
def test_force_record_shortcuts_match_the_general_copy(order):
    """The force kernel copies fewer neighbour fields for a fluid with one qa, qb (spherical
    stress, the particle's own qa, qb) and for Order -1 (alpha = 1): the forces equal those
    of the full copy to rounding."""
    results = []
    for shortcuts in (True, False):
        st, be = _cloud(order=order)
        if not shortcuts:
            be.uniform_q = be._fluid_only = False
            be.any_correction = True
        _cycle(st, be)
        results.append({"a": st.a.copy(), "pvis": be.pvis.copy(), "pmv": be.pmv.copy()})
    assert np.any(results[0]["pvis"] < 0.0) and np.any(results[0]["pmv"] < 0.0)
    for k, ref in results[0].items():
        assert np.max(np.abs(results[1][k] - ref)) <= 1e-12 * np.abs(ref).max(), k


@pytest.mark.parametrize("xi_stab", [0.0, 0.2])
def test_shared_zero_rows_equal_full_arrays(xi_stab):
    """Under Order -1 the backend keeps B and grad alpha as one shared zero row (72 + 24 B
    per particle less); the kernels read row 0 for every particle.  The step gives the same
    bits as with full zero arrays, on the record path and on the general one (Xi_Stab), with
    a SLIDE plane's ghosts."""
    planes = SymmetryPlanes(origin=[[0, 0, 0.02]], normal=[[0, 0, 1]], tied=[False], ilev=[1])
    results = []
    for shared in (True, False):
        st, be = _cloud(order=-1, planes=planes, xi_stab=xi_stab)
        assert st.B.shape == (1, 9) and st.dalpha.shape == (1, 3)
        if not shared:
            st.B = np.zeros((st.n, 9))
            st.dalpha = np.zeros((st.n, 3))
        _cycle(st, be)
        results.append({k: getattr(st, k).copy() for k in ("a", "rho", "grad_v", "sig")})
    assert np.any(results[0]["a"] != 0.0)
    for k in results[0]:
        assert np.array_equal(results[0][k], results[1][k]), k
