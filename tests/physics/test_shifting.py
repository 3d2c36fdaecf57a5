"""/SPH/SHIFT (physics/shifting.py): the shift restores a disturbed lattice, leaves a regular
one alone, carries the velocity by its gradient, and stops at zones and free surfaces."""

import numba
import numpy as np
from sph_cases import backend_pass, lattice, make_state

from radsph.physics.backend import CpuBackend
from radsph.physics.shifting import DRMAX

DX = 0.1


def _block(n_side=9, seed=None, amplitude=0.0):
    x = lattice(n_side, n_side, n_side, DX)
    if seed is not None:
        x += np.random.default_rng(seed).uniform(-amplitude * DX, amplitude * DX, x.shape)
    st = make_state(x, 1.3 * DX, dx=DX, eos=(0.0, 2.2e6, 0, 0, 0, 0, 0, 0, 0))
    st.c[:] = 40.0
    return st, CpuBackend(st, None, None)


def _shift(st, be, coef=0.05):
    st.shift = np.zeros((st.n, 3))
    backend_pass(st, be, 1e-4)
    be.shift(st, coef)
    return st.shift.copy(), be.shift_dv.copy()


def _inner(st, n_side=9, layers=3):
    """Rows at least ``layers`` spacings inside the block (a full kernel support)."""
    lo, hi = layers * DX, (n_side - layers) * DX
    return np.all((st.x > lo) & (st.x < hi), axis=1)


def test_regular_lattice_is_not_shifted():
    st, be = _block()
    dr, dv = _shift(st, be)
    inner = _inner(st)
    assert inner.sum() == 27
    assert np.max(np.abs(dr[inner])) < 1e-12 * DX
    assert np.max(np.abs(dv)) == 0.0          # v = 0 everywhere


def test_one_displaced_particle_is_pushed_back():
    """dr = -3.4 A e for a particle displaced by e (module docstring)."""
    st, be = _block()
    i = int(np.argmin(np.sum((st.x - 4.5 * DX) ** 2, axis=1)))    # the centre row
    e = np.array([0.04, -0.02, 0.01]) * DX
    st.x[i] += e
    nid = st.node_id[i]
    coef = 0.05
    dr, _ = _shift(st, be, coef)
    i = int(np.flatnonzero(st.node_id == nid)[0])      # rows are re-sorted
    ratio = dr[i] @ e / (e @ e)
    assert -3.8 * coef < ratio < -3.0 * coef
    # perpendicular to e: small
    assert np.linalg.norm(dr[i] - ratio * e) < 0.2 * np.linalg.norm(dr[i])


def test_shifting_reduces_the_disorder_of_a_random_lattice():
    """Ten shifts of A = 0.1 bring a lattice disturbed by 0.15 dx closer to uniform: the
    rms zeroth moment |sum_j V_j grad W| of the inner rows falls."""
    st, be = _block(seed=3, amplitude=0.15)
    inner = _inner(st)
    first = None
    for _ in range(10):
        dr, _ = _shift(st, be, 0.1)
        size = np.sqrt(np.mean(np.sum(dr[inner] ** 2, axis=1)))
        first = size if first is None else first
        st.x += dr
    assert size < 0.5 * first


def test_velocity_is_carried_by_its_gradient():
    """A linear shear u = G z: dv_x = G dr_z within a few per cent on the inner rows."""
    st, be = _block(seed=4, amplitude=0.1)
    g = 3.0
    st.v[:, 0] = g * st.x[:, 2]
    dr, dv = _shift(st, be, 0.1)
    inner = _inner(st)
    np.testing.assert_allclose(dv[inner, 0], g * dr[inner, 2], rtol=0.1,
                               atol=0.05 * g * np.max(np.abs(dr[inner, 2])))
    assert np.max(np.abs(dv[inner, 1:])) < 1e-12


def test_no_shift_in_zones_at_free_surfaces_and_inactive_rows():
    st, be = _block(seed=5, amplitude=0.1)
    st.zone[:50] = 1
    st.active[60] = 0
    dr, dv = _shift(st, be, 0.1)
    assert np.all(dr[st.zone == 1] == 0.0) and np.all(dr[st.active == 0] == 0.0)
    corner = np.all(st.x < 1.0 * DX, axis=1) | np.all(st.x > 8.0 * DX, axis=1)
    assert corner.any() and np.all(dr[corner] == 0.0)     # a corner's support is cut
    assert np.max(np.linalg.norm(dr, axis=1)) <= DRMAX * 1.3 * DX * (1 + 1e-12)


def test_shift_is_the_same_for_any_thread_count():
    out = []
    for threads in (1, numba.config.NUMBA_NUM_THREADS):
        numba.set_num_threads(threads)
        st, be = _block(seed=6, amplitude=0.1)
        st.v[:] = np.random.default_rng(1).normal(0, 1, st.v.shape)
        out.append(_shift(st, be, 0.05))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for a, b in zip(out[0], out[1], strict=True):
        assert np.array_equal(a, b)
