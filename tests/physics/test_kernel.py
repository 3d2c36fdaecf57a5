"""Kernel normalisation, gradient, and the consistency of the corrections (sec. 2.5, 2.6)."""

import numpy as np
import pytest
from numba import njit
from sph_cases import lattice, make_state

from radsph.physics.backend import CpuBackend
from radsph.physics.kernel import dw_over_r_numpy, kernel_w_dw, kernel_w_dw_flat, w_numpy


@njit(cache=True)
def _eval(r, hij, flat=False):
    w = np.empty(r.shape[0])
    d = np.empty(r.shape[0])
    for k in range(r.shape[0]):
        w[k], d[k] = kernel_w_dw_flat(r[k], hij) if flat else kernel_w_dw(r[k], hij)
    return w, d


def test_branch_free_kernel_equals_the_piecewise_one():
    """The SIMD form of the pair loops (kernel_w_dw_flat) is the same function: W and W'/r
    agree to rounding on the whole support, across both breakpoints, and vanish beyond 2H."""
    hij = 0.7
    r = np.concatenate([np.linspace(1e-9, 2.2 * hij, 4001), [hij, 2 * hij]])
    w, d = _eval(r, hij)
    wf, df = _eval(r, hij, flat=True)
    assert np.max(np.abs(wf - w)) <= 1e-14 * np.abs(w).max()
    assert np.max(np.abs(df - d)) <= 1e-14 * np.abs(d).max()
    assert np.all(wf[r > 2 * hij] == 0.0) and np.all(df[r > 2 * hij] == 0.0)


@pytest.mark.parametrize("hij", [0.37, 1.0, 2.5])
def test_normalisation_integral(hij):
    # the kernel is piecewise polynomial in r on [0, H] and [H, 2H]: Gauss-Legendre per piece
    xg, wg = np.polynomial.legendre.leggauss(20)
    total = 0.0
    for a, b in ((0.0, hij), (hij, 2 * hij)):
        r = 0.5 * (b - a) * xg + 0.5 * (a + b)
        w, _ = _eval(r, hij)
        total += 0.5 * (b - a) * np.sum(wg * 4 * np.pi * r**2 * w)
    assert abs(total - 1.0) < 1e-6
    # and a plain 3-D midpoint-rule quadrature on a Cartesian grid
    n = 120
    s = (np.arange(n) + 0.5) / n * 4 * hij - 2 * hij
    X, Y, Z = np.meshgrid(s, s, s, indexing="ij")
    cube = np.sum(w_numpy(np.sqrt(X**2 + Y**2 + Z**2), hij)) * (4 * hij / n) ** 3
    assert abs(cube - 1.0) < 1e-4


def test_gradient_against_finite_differences():
    rng = np.random.default_rng(1)
    hij = 0.8
    for _ in range(50):
        d = rng.uniform(-1.7, 1.7, 3)
        r = np.linalg.norm(d)
        _, dw = _eval(np.array([r]), hij)
        grad = dw[0] * d
        eps = 1e-6
        fd = np.array([(w_numpy(np.linalg.norm(d + eps * e), hij)
                        - w_numpy(np.linalg.norm(d - eps * e), hij)) / (2 * eps)
                       for e in np.eye(3)])
        assert np.allclose(grad, fd, rtol=1e-6, atol=1e-9)
    # numba and numpy versions agree, self value
    r = np.linspace(0, 2.2, 101) * hij
    w, d = _eval(r, hij)
    assert np.allclose(w, w_numpy(r, hij), rtol=1e-13, atol=1e-14 * w.max())
    assert np.allclose(d, dw_over_r_numpy(r, hij), rtol=1e-13, atol=1e-14 * np.abs(d).max())
    assert w[0] == pytest.approx(1 / (np.pi * hij**3), rel=1e-15)


def _cloud(order, seed=3):
    dx = 0.1
    x = lattice(7, 7, 7, dx)
    rng = np.random.default_rng(seed)
    x += rng.uniform(-0.2 * dx, 0.2 * dx, x.shape)
    h = 1.3 * dx * rng.uniform(0.9, 1.1, x.shape[0])
    st = make_state(x, h, dx=dx, order=order)
    st.rho[:] *= rng.uniform(0.95, 1.05, st.n)
    be = CpuBackend(st, None, None)
    be.resort(st)
    be.classify(st)
    be.correction(st)
    return st, be


def test_order1_linear_field_exact():
    st, be = _cloud(order=1)
    A = np.array([[0.3, -1.2, 0.7], [2.0, 0.1, -0.4], [0.5, 0.9, -1.1]])
    st.v[:] = st.x @ A.T + np.array([1.0, -2.0, 0.5])
    be.density(st, 0.0)   # dt1 = 0: grad_v is the corrected SPH gradient
    order9 = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2), (1, 0), (2, 1), (2, 0)]
    expect = np.array([A[a, b] for a, b in order9])
    assert np.max(np.abs(st.grad_v - expect)) < 1e-10
    assert np.all(st.alpha == 0.0)


def test_order0_constant_zero_gradient():
    st, be = _cloud(order=0)
    # gradient of the Shepard sum alpha_i (V_i W_ii + sum_j V_j W_ij) == 1 must vanish:
    # sum_j V_j (alpha_i g_ij + W_ij grad alpha_i) + V_i W_ii grad alpha_i = 0
    nb = st.neighbours
    vol = st.mass / st.rho
    worst = 0.0
    for i in range(st.n):
        js = nb.nbr[nb.nbr_start[i]:nb.nbr_start[i + 1]]
        d = st.x[i] - st.x[js]
        r = np.linalg.norm(d, axis=1)
        hij = 0.5 * (st.h[i] + st.h[js])
        w = w_numpy(r, hij)
        g = dw_over_r_numpy(r, hij)[:, None] * d
        s = vol[i] / (np.pi * st.h[i] ** 3) + np.sum(vol[js] * w)
        assert st.alpha[i] * s == pytest.approx(1.0, rel=1e-13)
        tot = (np.sum(vol[js, None] * (st.alpha[i] * g + w[:, None] * st.dalpha[i]), axis=0)
               + vol[i] / (np.pi * st.h[i] ** 3) * st.dalpha[i])
        worst = max(worst, np.max(np.abs(tot)) * st.h[i])
    assert worst < 1e-12
    st.v[:] = np.array([3.0, -1.0, 2.0])
    be.density(st, 1e-3)
    assert np.all(st.grad_v == 0.0)
