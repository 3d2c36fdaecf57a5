"""The lattice stability analysis behind the C-1 deck (radsph.validation.lattice_stability)."""

import numpy as np
import pytest

from radsph.physics.kernel import dw_over_r_numpy, w_numpy
from radsph.validation import lattice_stability as ls


def test_kernel_derivatives_are_the_solver_kernels():
    h = 0.7
    r = np.linspace(0.01, 1.99 * h, 57)
    d1, d2 = ls.kernel_derivatives(r, h)
    np.testing.assert_allclose(d1, dw_over_r_numpy(r, h) * r, rtol=1e-12, atol=1e-14)
    eps = 1e-6
    fd = (w_numpy(r + eps, h) - 2 * w_numpy(r, h) + w_numpy(r - eps, h)) / eps**2
    np.testing.assert_allclose(d2, fd, rtol=1e-4, atol=1e-4 * np.abs(d2).max())


def test_lattice_sums_are_the_finite_difference_hessian():
    """D(k) = sum_r Hess W(r) (1 - cos k.r), the Hessian checked by central differences."""
    a = ls.LATTICES["face-centred cubic"] * 2.0 ** (2.0 / 3.0)   # volume 1
    h = ls.RADIOSS_DEFAULT_H
    k = np.array([[0.7, -1.3, 2.1]])
    _, dmat, _ = ls.lattice_sums(a, h, k)
    shifts = np.array([(i, j, m) for i in range(-4, 5) for j in range(-4, 5)
                       for m in range(-4, 5)], float) @ a
    shifts = shifts[np.linalg.norm(shifts, axis=1) > 1e-12]
    weight = 1.0 - np.cos(shifts @ k[0])

    def f(y):
        return np.sum(weight * w_numpy(np.linalg.norm(shifts + y, axis=1), h))

    eps, fd = 1e-4, np.zeros((3, 3))
    for p in range(3):
        for q in range(3):
            ep, eq = np.eye(3)[p] * eps, np.eye(3)[q] * eps
            fd[p, q] = (f(ep + eq) - f(ep - eq) - f(eq - ep) + f(-ep - eq)) / (4 * eps**2)
    np.testing.assert_allclose(dmat[0], fd, atol=5e-4 * np.abs(fd).max())   # W''' jumps at q = 1


@pytest.mark.parametrize("name", list(ls.LATTICES))
def test_without_pressure_every_lattice_is_stable(name):
    """At p = 0 only the sound term V^2 c^2 g g^T is left: no negative eigenvalue."""
    m = ls.worst_mode(ls.LATTICES[name], ls.RADIOSS_DEFAULT_H, 0.0, nk=8)
    assert m["lam"] > -1e-12


def test_pressure_destabilises_the_cubic_lattice_and_not_the_fcc_one():
    """At the C-1 floor (p / rho c^2 = 0.005), Radioss default h: the simple cubic lattice
    and the hexagonal x-z lattice stacked in y have growing modes, at some 40-50 1/s for
    dx = 0.05 m (the C-1 run at H/dx = 20 grew at about 37 1/s with its artificial
    viscosity); the face-centred cubic packing has none, up to ten times that pressure."""
    c0, s = 10.0 * np.sqrt(2 * 9.81), 0.05
    for name in ("simple cubic", "hexagonal in x-z, stacked in y"):
        m = ls.worst_mode(ls.LATTICES[name], ls.RADIOSS_DEFAULT_H, 0.005, nk=16)
        assert 35.0 < ls.growth_rate(m["lam"], c0, s) < 55.0, (name, m)
    for ph in (0.005, 0.05):
        m = ls.worst_mode(ls.LATTICES["face-centred cubic"], ls.RADIOSS_DEFAULT_H, ph, nk=16)
        assert m["lam"] > -1e-12
    # the pressure term is linear in p: the growth rate goes as sqrt(p) while 2p << 1
    lo = ls.worst_mode(ls.LATTICES["simple cubic"], ls.RADIOSS_DEFAULT_H, 0.001, nk=8)["lam"]
    hi = ls.worst_mode(ls.LATTICES["simple cubic"], ls.RADIOSS_DEFAULT_H, 0.004, nk=8)["lam"]
    assert hi / lo == pytest.approx(4.0, rel=0.02)


def test_the_cubic_lattice_is_least_unstable_near_h_1_3_dx():
    """The smoothing length the C-1 and OB-5 decks write for their cubic lattices: the
    fastest growth at h = 1.3 dx is under a fifth of that at the default 1.12 dx, and the
    neighbouring values 1.2 and 1.4 are worse."""
    def rate(hdx):
        return np.sqrt(-ls.worst_mode(ls.LATTICES["simple cubic"], hdx, 0.005, nk=12)["lam"])

    r13 = rate(1.3)
    assert r13 < 0.2 * rate(ls.RADIOSS_DEFAULT_H)
    assert r13 < 0.5 * min(rate(1.2), rate(1.4))
