"""Conservative smoothing, smoothing length, time step, energies (sec. 2.10-2.12)."""

import numpy as np
import pytest
from sph_cases import lattice, make_state

from radsph.errors import SolverStop
from radsph.physics.backend import CpuBackend


def _prepared(**kw):
    dx = 0.1
    x = lattice(6, 6, 6, dx)
    x += np.random.default_rng(4).uniform(-0.2 * dx, 0.2 * dx, x.shape)
    st = make_state(x, 1.3 * dx, dx=dx, **kw)
    be = CpuBackend(st, None, None)
    be.resort(st)
    be.classify(st)
    be.correction(st)
    return st, be


def test_conservative_smoothing_uniform_field_unchanged_and_momentum_kept():
    st, be = _prepared(order=0, alpha_cs=0.3)
    st.a[:] = [1.0, -2.0, 0.5]
    st.v[:] = [0.3, 0.2, 0.1]
    be.conservative_smoothing(st, 1e-3)
    assert np.allclose(st.a, [1.0, -2.0, 0.5], rtol=0, atol=1e-13)
    rng = np.random.default_rng(0)
    st.a[:] = rng.normal(size=st.a.shape)
    st.v[:] = rng.normal(size=st.v.shape)
    p_before = st.a.sum(axis=0) + st.mass @ st.v / 1e-3
    be.conservative_smoothing(st, 1e-3)
    # equal masses: the smoothing exchanges momentum only between particles
    assert np.allclose(st.a.sum(axis=0) + st.mass @ st.v / 1e-3, p_before, rtol=1e-12)
    st1, be1 = _prepared(order=1, alpha_cs=0.3)   # Order 1: alpha = 0, no smoothing
    st1.a[:] = rng.normal(size=st1.a.shape)
    a0 = st1.a.copy()
    be1.conservative_smoothing(st1, 1e-3)
    assert np.array_equal(st1.a, a0)


def test_smoothing_length_update_and_bounds():
    st, be = _prepared(h_dil=1.0 / 3.0)
    h0 = st.h.copy()
    st.divv[:] = -3.0
    be.smoothing_length(st, 0.01)
    assert np.allclose(st.h, h0 * (1 - 0.01))
    st3, be3 = _prepared(h_1D=3, hmin=0.9, hmax=1.05)
    st3.h0[:] = st3.h
    st3.divv[:] = 30.0
    be3.smoothing_length(st3, 0.01)
    assert np.allclose(st3.h, 1.05 * st3.h0)
    st3.divv[:] = -300.0
    be3.smoothing_length(st3, 0.01)
    assert np.allclose(st3.h, 0.9 * st3.h0)
    st.divv[:] = -400.0
    with pytest.raises(SolverStop):
        be.smoothing_length(st, 0.01)


def test_time_step_formula_and_argmin():
    st, be = _prepared(qa=2.0, qb=1.0, nu=1e-2)
    st.c[:] = 10.0
    st.mumax[:] = 0.0
    st.mumax[17] = 5.0
    dt, row = be.time_step(st, 0.9)
    assert row == 17
    q = 1.0 * 10.0 + 2.0 * 5.0 + 2 * 1e-2 / st.h[17]
    assert dt == pytest.approx(0.9 * st.h[17] / (q + np.sqrt(q * q + 100.0)), rel=1e-14)
    dt2, _ = be.time_step(st, np.array([0.45]))
    assert dt2 == pytest.approx(dt / 2, rel=1e-14)


def test_energies_over_active_rows():
    st, be = _prepared()
    st.eint[:] = 2.0
    st.v[:] = [1.0, 2.0, 2.0]
    st.active[0] = 0
    act = st.active == 1
    assert be.internal_energy(st) == pytest.approx(2.0 * st.vol0[act].sum(), rel=1e-13)
    assert be.kinetic_energy(st) == pytest.approx(4.5 * st.mass[act].sum(), rel=1e-13)
