"""Morris et al. (1997) laminar viscosity for LAW6 (docs/differences_from_radioss.md).

* ``morris_viscosity = False`` gives Radioss' operator: the forces, stresses and energies of
  a few cycles equal those recorded (``data/radioss_viscous_ref.npz``) with the code before
  the Morris term existed (regression guard; regenerate only from that code), to 1e-12 of
  each field's largest value: the pair sums were since rewritten as SIMD loops, which
  changes their rounding (measured: at most 4e-14).
* With it on: the pair forces conserve momentum without walls, the viscous power is booked
  as heat, and a decaying shear wave loses kinetic energy at the analytic viscous rate
  ``exp(-2 nu k^2 t)`` while the total energy stays constant.
"""

from pathlib import Path

import numba
import numpy as np
import pytest
from sph_cases import backend_pass, lattice, make_state

from radsph.physics.backend import CpuBackend
from radsph.physics.ghosts import SymmetryPlanes

REF = Path(__file__).parent / "data" / "radioss_viscous_ref.npz"
KEYS = ("x", "v", "a", "sig", "eint", "rho", "wfvis")
CASES = {"order-1_tied": (-1, 0.0, True), "order0_slide": (0, 0.0, False),
         "order0_tied": (0, 0.0, True), "order1_tied": (1, 0.0, True),
         "order0_stab_tied": (0, 0.1, True)}


def _cloud(order, xi_stab, tied, morris=None):
    dx = 0.1
    x = lattice(6, 6, 6, dx)
    rng = np.random.default_rng(11)
    x += rng.uniform(-0.2 * dx, 0.2 * dx, x.shape)
    h = 1.3 * dx * rng.uniform(0.95, 1.05, x.shape[0])
    st = make_state(x, h, dx=dx, order=order, qa=1.0, qb=0.5, nu=2e-2, xi_stab=xi_stab,
                    eos=(0.0, 2.2e5, 0, 0, 0, 0, 0, 0, 0))
    st.rho[:] *= rng.uniform(0.995, 1.005, st.n)
    st.v[:] = rng.normal(0, 1.0, st.v.shape)
    st.c[:] = 15.0
    planes = SymmetryPlanes(origin=[[0, 0, 0.02], [0.02, 0, 0]],
                            normal=[[0, 0, 1], [1, 0, 0]], tied=[tied, False], ilev=[1, 1])
    be = CpuBackend(st, None, planes)
    if morris is not None:
        be.morris_viscosity = morris
    return st, be


def _steps(st, be, n=3, dt=2e-5):
    for _ in range(n):
        backend_pass(st, be, dt)
        be.conservative_smoothing(st, dt)
        st.v += st.a / st.mass[:, None] * dt
        st.x += st.v * dt
    return {k: getattr(st, k).copy() for k in KEYS}


def _write_reference():   # run with the Radioss operator only (before the Morris term)
    out = {}
    for name, (order, xi, tied) in CASES.items():
        for k, val in _steps(*_cloud(order, xi, tied)).items():
            out[f"{name}/{k}"] = val
    np.savez_compressed(REF, **out)


@pytest.mark.parametrize("name", list(CASES))
def test_morris_off_is_radioss_operator(name):
    """``morris_viscosity = False``: the Radioss operator before the change to rounding
    (records path Order -1/0, per-array path Order 1 and Xi_Stab, TIED and SLIDE ghosts)."""
    ref = np.load(REF)
    out = _steps(*_cloud(*CASES[name], morris=False))
    for k in KEYS:
        r = ref[f"{name}/{k}"]
        assert np.abs(out[k] - r).max() <= 1e-12 * np.abs(r).max(), k


def test_morris_on_changes_the_viscous_force():
    ref = np.load(REF)
    out = _steps(*_cloud(*CASES["order0_tied"], morris=True))
    assert not np.array_equal(out["a"], ref["order0_tied/a"])


def _one_pass(order, morris=True, qa=1.0, qb=0.5, stress=None, dt=1e-5):
    """One force evaluation on a random cloud without walls; ``stress``: 'dev' keeps the
    deviatoric stress only, 'zero' clears the stress (Morris force alone with qa = qb = 0)."""
    dx = 0.1
    x = lattice(6, 6, 6, dx)
    rng = np.random.default_rng(3)
    x += rng.uniform(-0.2 * dx, 0.2 * dx, x.shape)
    h = 1.3 * dx * rng.uniform(0.95, 1.05, x.shape[0])
    st = make_state(x, h, dx=dx, order=order, qa=qa, qb=qb, nu=2e-2,
                    eos=(0.0, 2.2e5, 0, 0, 0, 0, 0, 0, 0))
    st.rho[:] *= rng.uniform(0.995, 1.005, st.n)
    st.v[:] = rng.normal(0, 1.0, st.v.shape)
    be = CpuBackend(st, None, None)
    be.morris_viscosity = morris

    def set_stress(st):
        if stress == "dev":
            st.sig[:, :3] -= (st.sig[:, :3].sum(1) / 3.0)[:, None]
        elif stress == "zero":
            st.sig[:] = 0.0

    backend_pass(st, be, dt, set_stress)
    return st, be


@pytest.mark.parametrize("order", [-1, 0, 1])
def test_morris_pair_forces_conserve_momentum(order):
    st, be = _one_pass(order)
    assert st.ghosts.n == 0 and be.pmv.sum() < 0.0
    assert np.all(np.abs(st.a.sum(axis=0)) < 1e-12 * np.abs(st.a).sum())
    st, be = _one_pass(order, qa=0.0, qb=0.0, stress="zero")
    assert np.all(np.abs(st.a.sum(axis=0)) < 1e-12 * np.abs(st.a).sum())


@pytest.mark.parametrize("order", [-1, 0, 1])
def test_deviatoric_stress_does_not_enter_the_morris_force(order):
    st, be = _one_pass(order, qa=0.0, qb=0.0, stress="dev")
    assert np.abs(st.sig[:, 3:]).max() > 0.0      # computed (outputs), but not in the force
    f_dev = st.a.copy()
    st, be = _one_pass(order, qa=0.0, qb=0.0, stress="zero")
    assert np.max(np.abs(f_dev - st.a)) <= 1e-12 * np.abs(st.a).max()
    st, be = _one_pass(order, morris=False, qa=0.0, qb=0.0, stress="dev")
    assert np.max(np.abs(f_dev - st.a)) > 1e-3 * np.abs(st.a).max()   # Radioss: it does


def test_morris_power_is_the_kinetic_loss_and_heats_the_particles():
    """sum_i F_i.v_i = sum_i P_mv,i < 0 (each P_mv,i <= 0), and EINT V0 gains -P_mv DT12."""
    dt = 1e-5
    st, be = _one_pass(0, qa=0.0, qb=0.0, stress="zero", dt=dt)
    assert np.all(be.pmv <= 0.0)
    assert np.isclose(np.sum(st.a * st.v), be.pmv.sum(), rtol=1e-10)
    e0 = st.eint * st.vol0
    be.conservative_smoothing(st, dt)
    assert np.allclose(st.eint * st.vol0 - e0, -be.pmv * dt, rtol=1e-9, atol=0.0)
    assert np.all(st.wfvis == 0.0)                   # WFVIS is the artificial viscosity's


def test_no_deviatoric_work_in_the_material_law_with_morris():
    """LAW6 with Morris: the energy equation has the PdV work only."""
    eint = []
    for morris in (False, True):
        st, be = _one_pass(0, morris=morris, qa=0.0, qb=0.0)
        # second material call: sig holds a deviatoric stress, D is not zero
        e0 = st.eint.copy()
        be.material(st, 1e-5)
        eint.append(st.eint - e0)
    assert not np.allclose(eint[0], eint[1], rtol=1e-6, atol=0.0)


@pytest.mark.parametrize("use_records", [True, False])
def test_morris_thread_count_does_not_change_results(use_records):
    out = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        st, be = _cloud(0, 0.0, True, morris=True)
        be.use_records = use_records
        out.append(_steps(st, be, n=2))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for k in KEYS:
        assert np.array_equal(out[0][k], out[1][k]), k


def test_shear_wave_decays_at_the_viscous_rate_and_conserves_energy():
    """v_x = U cos(pi z / L) between SLIDE planes z = 0, L and y = 0, W (their ghosts carry
    the exact continuation of v_x; their pairs conserve energy), free at the x ends.  The
    kinetic energy of the core (6 dx from the x ends, out of reach of the slower decay there
    within one e-fold, sqrt(nu t) = 2.7 dx) decays as exp(-2 nu k^2 t), and its heat equals
    the analytic loss; the total energy (kinetic + internal) is conserved.  Measured: core
    KE 1.034 x analytic after one e-fold (the instantaneous rate on this lattice, h = 1.2
    dx, is 0.966 nu k^2), heat 0.985 x the analytic loss, total drift 0.56 % of the loss."""
    dx, nx, ny, nz, nu, u0 = 0.01, 24, 4, 12, 1e-3, 0.01
    L = nz * dx
    k = np.pi / L
    x = lattice(nx, ny, nz, dx)
    st = make_state(x, 1.2 * dx, dx=dx, order=-1, qa=0.0, qb=0.0, nu=nu,
                    eos=(0.0, 1000.0 * 0.05**2, 0, 0, 0, 0, 0, 0, 0))
    st.c[:] = 0.05
    st.v[:, 0] = u0 * np.cos(k * st.x[:, 2])
    planes = SymmetryPlanes(origin=[[0, 0, 0], [0, 0, L], [0, 0, 0], [0, ny * dx, 0]],
                            normal=[[0, 0, 1], [0, 0, -1], [0, 1, 0], [0, -1, 0]],
                            tied=[False] * 4, ilev=[1] * 4)
    be = CpuBackend(st, None, planes)
    ids = st.node_id[(st.x[:, 0] > 6 * dx) & (st.x[:, 0] < (nx - 6) * dx)]

    def energies():
        c = np.isin(st.node_id, ids)
        ke = 0.5 * st.mass * (st.v**2).sum(1)
        ei = st.eint * st.vol0
        return ke[c].sum(), ei[c].sum(), ke.sum() + ei.sum()

    ke0, ei0, e0 = energies()
    t, dt = 0.0, None
    t_end = 1.0 / (2.0 * nu * k * k)       # one e-fold of the kinetic energy
    while t < t_end:
        be.need_resort(st)
        be.resort(st)
        be.classify(st)
        be.update_ghosts(st)
        be.correction(st)
        dt = min(be.time_step(st, 0.25)[0], t_end - t) if dt is not None else 1e-3
        be.density(st, dt)
        be.material(st, dt)
        be.mirror_ghost_stress(st)
        be.forces(st)
        be.conservative_smoothing(st, dt)
        st.v += st.a / st.mass[:, None] * dt
        st.x += st.v * dt
        t += dt
    ke, ei, e = energies()
    decay = np.exp(-2.0 * nu * k * k * t)
    loss = ke0 * (1.0 - decay)                  # analytic kinetic energy loss of the core
    print(f"core KE / analytic {ke / (ke0 * decay):.4f}, core heat / analytic loss "
          f"{(ei - ei0) / loss:.4f}, total energy drift / loss {(e - e0) / loss:.2e}")
    assert abs(ke / (ke0 * decay) - 1.0) < 0.05   # 1.034: the lattice Laplacian at h = 1.2 dx
    assert abs((ei - ei0) / loss - 1.0) < 0.05
    assert abs(e - e0) < 0.01 * loss
