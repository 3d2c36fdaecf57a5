"""Linear stability of a particle lattice at rest under a uniform pressure.

Why: the quasi-2-D validation decks place particles on a simple cubic lattice (the only
packing that the mirror ghosts of /SPHBCS planes continue without a fault), and under
pressure that lattice is not a stable equilibrium of the SPH equations.  This module
computes, for a Bravais lattice, the growth rate of the fastest small displacement.

Model (Radioss force form with sigma = -p I, Order -1, continuity density, no artificial
viscosity; radioss_sph_inout.md 2.7 and 2.9), all particles of mass m, volume V = m/rho,
pressure p, sound speed c, one smoothing length h::

    m a_i = -sum_j V_i V_j (p_i + p_j) grad_i W(x_i - x_j)
    d rho_i / dt = sum_j m (v_i - v_j) . grad_i W(x_i - x_j)

Linearised about the lattice for displacements ``u_j = a exp(i k.x_j)``::

    d2 a / dt2 = -K(k) a,
    K(k) = V^2 (c^2 - 2 p / rho) g g^T + (2 V p / rho) D(k),
    g(k) = sum_r grad W(r) sin(k.r),     D(k) = sum_r Hess W(r) (1 - cos(k.r)),

over the lattice vectors r within the support 2h.  The first term is the sound (it only
stiffens displacements along g); the second is the pressure's, and where D(k) has a
negative eigenvalue a mode grows at ``sigma = sqrt(-lambda_min(K))`` [1/s].  In units of
the mean spacing ``s = V^(1/3)`` and of ``c``, ``K = (c/s)^2 K_hat`` with ``K_hat`` a
function of ``h/s``, ``p/(rho c^2)`` and the lattice only, so ``sigma`` scales as ``c/s``.

Run ``python -m radsph.validation.lattice_stability`` for the table quoted in
validation/FINDINGS.md (C-1).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from radsph.physics.kernel import dw_over_r_numpy

# primitive vectors of the lattices compared (rows; any scale, normalised to V = 1)
LATTICES = {
    "simple cubic": np.eye(3),
    "face-centred cubic": 0.5 * np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]]),
    "hexagonal in x-z, stacked in y": np.array([[1.0, 0.0, 0.0],
                                                [0.5, 0.0, math.sqrt(3.0) / 2.0],
                                                [0.0, 1.0, 0.0]]),
}
RADIOSS_DEFAULT_H = 2.0 ** (1.0 / 6.0)   # h / V^(1/3) of h = (sqrt(2) m / rho)^(1/3)


def kernel_derivatives(r: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """``(W'(r), W''(r))`` of the solver's cubic B-spline (radioss_sph_inout.md 2.5,
    support 2h) [L^-4, L^-5]: W' from ``radsph.physics.kernel``, and
    ``W'' = (-3 + 4.5 q) / (pi h^5)`` for q < 1, ``1.5 (2 - q) / (pi h^5)`` for q < 2."""
    r = np.asarray(r, float)
    q = r / h
    d2 = np.where(q < 1.0, -3.0 + 4.5 * q, np.where(q < 2.0, 1.5 * (2.0 - q), 0.0))
    return r * dw_over_r_numpy(r, h), d2 / (math.pi * h**5)


def lattice_sums(primitive: np.ndarray, h: float, k: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, int]:
    """``g(k)`` (n_k, 3) and ``D(k)`` (n_k, 3, 3) for wave vectors ``k`` (n_k, 3), lattice
    ``primitive`` in units where the volume per particle is 1; with the neighbour count."""
    a = np.asarray(primitive, float)
    n = int(math.ceil(2.0 * h / min(np.linalg.norm(a, axis=1)))) + 2
    shifts = np.array(list(itertools.product(range(-n, n + 1), repeat=3)), float)
    r = shifts @ a
    d = np.linalg.norm(r, axis=1)
    keep = (d > 1e-12) & (d < 2.0 * h * (1.0 - 1e-9))   # W = 0 on the support's edge
    r, d = r[keep], d[keep]
    w1, w2 = kernel_derivatives(d, h)
    e = r / d[:, None]
    grad = w1[:, None] * e
    ee = e[:, :, None] * e[:, None, :]
    hess = w2[:, None, None] * ee + (w1 / d)[:, None, None] * (np.eye(3) - ee)
    phase = np.asarray(k, float) @ r.T
    g = np.sin(phase) @ grad
    dmat = np.einsum("kn,nij->kij", 1.0 - np.cos(phase), hess)
    return g, dmat, len(d)


def worst_mode(primitive: np.ndarray, h_over_s: float, p_over_rho_c2: float,
               nk: int = 16) -> dict:
    """Smallest eigenvalue of ``K_hat`` over an ``nk^3`` sample of the Brillouin zone.

    Returns ``lambda`` (negative: unstable; the growth rate is ``sqrt(-lambda) c / s``),
    ``k`` in reciprocal-lattice coordinates and the true-neighbour count."""
    a = np.asarray(primitive, float)
    a = a / abs(np.linalg.det(a)) ** (1.0 / 3.0)
    b = 2.0 * math.pi * np.linalg.inv(a).T
    f = np.arange(nk) / nk
    frac = np.array(list(itertools.product(f, f, f)))
    g, dmat, count = lattice_sums(a, h_over_s, frac @ b)
    ph = p_over_rho_c2
    kmat = (1.0 - 2.0 * ph) * g[:, :, None] * g[:, None, :] + 2.0 * ph * dmat
    lam = np.linalg.eigvalsh(kmat)[:, 0]
    i = int(np.argmin(lam))
    return dict(lam=float(lam[i]), k=frac[i], neighbours=count)


def growth_rate(lam: float, c: float, s: float) -> float:
    """Growth rate [1/s] of a mode with ``K_hat`` eigenvalue ``lam`` (0 if stable)."""
    return math.sqrt(-lam) * c / s if lam < 0.0 else 0.0


def main() -> None:
    """Print the worst mode of each lattice at the Radioss default h, for the C-1 tank's
    floor (p = rho g H = 9,810 Pa, c0 = 44.29 m/s, H/dx = 20)."""
    c0, p = 10.0 * math.sqrt(2 * 9.81), 9810.0
    ph = p / (1000.0 * c0**2)
    print(f"p / (rho c^2) = {ph:.4f} (C-1 floor); h = 2^(1/6) V^(1/3)")
    for name, a in LATTICES.items():
        m = worst_mode(a, RADIOSS_DEFAULT_H, ph)
        rate = growth_rate(m["lam"], c0, 0.05)
        print(f"{name:32s} neighbours {m['neighbours']:3d}  lambda_min {m['lam']:+.3e}  "
              f"k {np.round(m['k'], 3)}  growth at dx = 0.05 m: {rate:.1f} 1/s")


if __name__ == "__main__":
    main()
