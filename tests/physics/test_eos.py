"""Polynomial EOS, energy-implicit update, material laws (sec. 1.10-1.12, 2.8)."""

import numpy as np
import pytest
from sph_cases import make_state

from radsph.physics.backend import CpuBackend

GAMMA = 1.4
IDEAL = (0.0, 0.0, 0.0, 0.0, GAMMA - 1, GAMMA - 1, 0.0, 0.0, 0.0)


def _one(rho_ref=1.0, **kw):
    st = make_state(np.zeros((1, 3)), 0.1, rho=rho_ref, dx=0.1, rho_ref=rho_ref, **kw)
    return st, CpuBackend(st, None, None)


def test_ideal_gas_as_polynomial():
    st, be = _one(eos=IDEAL)
    st.rho[:] = 1.3
    st.rho_old[:] = 1.3
    e_spec = 2.5                       # per unit mass
    st.eint[:] = e_spec * 1.0          # per unit initial volume: rho_ref e
    be.material(st, 0.0)
    p = -st.sig[0, :3].mean()
    assert p == pytest.approx((GAMMA - 1) * 1.3 * e_spec, rel=1e-14)
    assert st.sig[0, 0] == st.sig[0, 1] == st.sig[0, 2]
    assert st.c[0] == pytest.approx(np.sqrt(GAMMA * p / 1.3), rel=1e-12)


def test_energy_implicit_uniform_compression_conserves_energy():
    st, be = _one(eos=IDEAL)
    st.eint[:] = 2.5
    st.sig[0, :3] = -(GAMMA - 1) * 2.5
    v0 = st.vol0[0]
    rate = -2.0                                   # div v [1/T]
    dt = 1e-4
    work = 0.0
    e_start = st.eint[0] * v0
    for _ in range(2000):
        p_old = -st.sig[0, :3].mean()
        st.rho_old[:] = st.rho
        st.rho[:] = st.rho_old * (1 - rate * dt)
        st.grad_v[0, :3] = rate / 3
        be.material(st, dt)
        p_new = -st.sig[0, :3].mean()
        vol_old = v0 / st.rho_old[0]
        vol_new = v0 / st.rho[0]
        work += -0.5 * (p_old + p_new) * (vol_new - vol_old)   # work done on the particle
    e_end = st.eint[0] * v0
    assert e_end - e_start == pytest.approx(work, rel=1e-12)
    # and it follows the adiabat p V^gamma = const to the scheme's accuracy
    p0 = (GAMMA - 1) * 2.5
    p_end = -st.sig[0, :3].mean()
    assert p_end / st.rho[0] ** GAMMA == pytest.approx(p0, rel=1e-6)


def test_psh_pmin_and_linear_eos():
    eos = (1e5, 2.0e9, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e5)   # C0 = Psh: no initial stress
    st, be = _one(rho_ref=1000.0, eos=eos, pmin=-5e4)
    st.rho[:] = 1000.0 * (1 - 1e-3)                         # tension mu = -1e-3
    st.rho_old[:] = st.rho
    be.material(st, 0.0)
    assert -st.sig[0, :3].mean() == -5e4                     # clipped at Pmin
    st.rho[:] = 1000.0 * (1 + 1e-4)
    st.rho_old[:] = st.rho
    be.material(st, 0.0)
    assert -st.sig[0, 0] == pytest.approx(2.0e9 * 1e-4, rel=1e-9)
    assert st.c[0] == pytest.approx(np.sqrt(2.0e9 / 1000.0), rel=1e-9)


def test_law6_viscous_deviatoric_stress():
    st, be = _one(rho_ref=1000.0, nu=1e-3)
    st.rho_old[:] = st.rho
    st.grad_v[0] = [1.0, -0.5, -0.5, 0.2, 0.0, 0.0, 0.4, 0.0, 0.0]
    be.material(st, 0.0)
    k = 2 * 1000.0 * 1e-3
    assert st.sig[0, 0] == pytest.approx(k * 1.0)
    assert st.sig[0, 1] == pytest.approx(k * -0.5)
    assert st.sig[0, 3] == pytest.approx(k * 0.3)
    assert st.sig[0, 4] == 0.0


def test_law1_elastic_shear_and_law3_yield():
    st, be = _one(rho_ref=7800.0, law=1, shear=80e9,
                  eos=(0, 160e9, 0, 0, 0, 0, 0, 0, 0))
    st.rho_old[:] = st.rho
    st.grad_v[0] = [0, 0, 0, 1.0, 0, 0, 1.0, 0, 0]   # pure shear D_xy = 1
    be.material(st, 1e-6)
    assert st.sig[0, 3] == pytest.approx(2 * 80e9 * 1e-6, rel=1e-12)
    # rotation preserves the invariants of a rotated stress
    st.sig[0] = [1e6, 0, 0, 0, 0, 0]
    st.grad_v[0] = [0, 0, 0, -1.0, 0, 0, 1.0, 0, 0]  # spin about z
    be.material(st, 1e-3)
    assert st.sig[0, 3] == pytest.approx(1e6 * 1e-3, rel=1e-9)
    st3, be3 = _one(rho_ref=7800.0, law=3, shear=80e9, yield_a=1e8,
                    eos=(0, 160e9, 0, 0, 0, 0, 0, 0, 0))
    st3.rho_old[:] = st3.rho
    st3.grad_v[0] = [0, 0, 0, 1.0, 0, 0, 1.0, 0, 0]
    be3.material(st3, 1e-3)          # elastic trial 1.6e8 shear >> yield
    seq = np.sqrt(3.0) * abs(st3.sig[0, 3])
    assert seq == pytest.approx(1e8, rel=1e-12)
