"""Reference data of the validation cases and the exact solutions for the EOS radsph runs.

Data files live in ``shared/cases/data`` (``analytic/``, ``experimental/``), found as
``../shared/cases/data`` from the repository root, or at ``$RADSPH_CASES`` (the ``data``
folder itself, or the ``cases`` folder above it).

Barotropic water EOS
--------------------
The cases of shared/cases use Tait, ``p = B[(rho/rho0)^gamma - 1]`` with ``B = rho0 c0^2/gamma``.
``/EOS/POLYNOMIAL`` cannot write it exactly.  With ``mu = rho/rho0 - 1`` Tait expands to
``rho0 c0^2 [mu + (gamma-1)/2 mu^2 + (gamma-1)(gamma-2)/6 mu^3 + ...]``; radsph decks use the
truncation ``C1 = rho0 c0^2``, ``C2 = C1 (gamma-1)/2``, ``C3 = C1 (gamma-1)(gamma-2)/6``
(:class:`PolynomialEOS`).  C2 acts on ``mu+`` only (compression), C3 on ``mu`` of either sign.
In compression the truncation differs from Tait by the ``mu^4`` term, ``5 C1 mu^4`` for gamma 7
(0.4 % of p at Ma 0.1 in OB-3a); in tension it lacks ``3 C1 mu^2``.  The exact references are
therefore recomputed here for the polynomial that the deck really contains, with the same
textbook relations as ``shared/cases/data/generators/analytic_references.py`` (Rankine-Hugoniot
for the piston, the Riemann invariant for the release, barotropic hydrostatics); the tests
check that they reproduce the published Tait tables where the EOS agree.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

# ------------------------------------------------------------------ data folder


def data_dir() -> Path:
    """The ``shared/cases/data`` folder (``$RADSPH_CASES`` overrides)."""
    env = os.environ.get("RADSPH_CASES")
    if env:
        p = Path(env)
        if (p / "data" / "analytic").is_dir():
            return p / "data"
        return p
    repo_root = Path(__file__).resolve().parents[3]
    return (repo_root / ".." / "shared" / "cases" / "data").resolve()


@dataclass
class Table:
    """A CSV table: the ``#`` header lines and the numeric columns."""

    path: Path
    header: list[str]
    data: np.ndarray
    names: list[str] | None = None

    def col(self, k: int) -> np.ndarray:
        return self.data[:, k]


@lru_cache(maxsize=None)
def load_table(relpath: str) -> Table:
    """Read ``data/<relpath>``: ``#`` comment lines, optional text header, comma separated."""
    path = data_dir() / relpath
    header, rows, names = [], [], None
    for raw in path.read_text().splitlines():
        s = raw.strip()
        if not s:
            continue
        if s.startswith("#"):
            header.append(s.lstrip("#").strip())
            continue
        parts = [p.strip() for p in s.split(",")]
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            names = parts
    return Table(path, header, np.array(rows, dtype=float), names)


# ------------------------------------------------------------------ equations of state


@dataclass(frozen=True)
class PolynomialEOS:
    """``P = C0 + C1 mu + C2 mu+^2 + C3 mu^3 + (C4 + C5 mu + C6 mu+^2) E``, mu = rho/rho0 - 1.

    E is the energy per unit *initial* volume.  Barotropic use: E = 0.
    """

    rho0: float
    C0: float = 0.0
    C1: float = 0.0
    C2: float = 0.0
    C3: float = 0.0
    C4: float = 0.0
    C5: float = 0.0
    C6: float = 0.0
    E0: float = 0.0

    def pressure(self, rho, E=0.0):
        mu = np.asarray(rho, dtype=float) / self.rho0 - 1.0
        mup = np.maximum(mu, 0.0)
        return (self.C0 + self.C1 * mu + self.C2 * mup**2 + self.C3 * mu**3
                + (self.C4 + self.C5 * mu + self.C6 * mup**2) * E)

    def dp_drho(self, rho):
        mu = np.asarray(rho, dtype=float) / self.rho0 - 1.0
        mup = np.maximum(mu, 0.0)
        return (self.C1 + 2.0 * self.C2 * mup + 3.0 * self.C3 * mu**2) / self.rho0

    def sound_speed(self, rho):
        return np.sqrt(np.abs(self.dp_drho(rho)))

    def density(self, p: float) -> float:
        """Inverse of the barotropic p(rho) (E = 0)."""
        if p == 0.0 and self.C0 == 0.0:
            return self.rho0
        return brentq(lambda r: float(self.pressure(r)) - p, 0.3 * self.rho0, 3.0 * self.rho0,
                      xtol=1e-14 * self.rho0)


def water_eos(rho0: float, c0: float, gamma: float = 7.0, order: int = 3,
              ambient: float = 0.0) -> PolynomialEOS:
    """Truncated Tait as ``/EOS/POLYNOMIAL`` (order 1 = linear, 2 = + C2, 3 = + C3), with
    the ambient pressure of the fluid at rest as C0 [Pa]."""
    C1 = rho0 * c0**2
    C2 = C1 * (gamma - 1.0) / 2.0 if order >= 2 else 0.0
    C3 = C1 * (gamma - 1.0) * (gamma - 2.0) / 6.0 if order >= 3 else 0.0
    return PolynomialEOS(rho0=rho0, C0=ambient, C1=C1, C2=C2, C3=C3)


def ideal_gas_eos(rho0: float, gamma: float, E0: float) -> PolynomialEOS:
    """Ideal gas p = (gamma-1) rho e as a polynomial: C4 = C5 = gamma - 1 (E per initial volume)."""
    return PolynomialEOS(rho0=rho0, C4=gamma - 1.0, C5=gamma - 1.0, E0=E0)


def tait_pressure(rho, rho0: float, c0: float, gamma: float = 7.0):
    B = rho0 * c0**2 / gamma
    return B * ((np.asarray(rho, dtype=float) / rho0) ** gamma - 1.0)


# ------------------------------------------------------------------ barotropic 1-D problems


def piston_shock(V: float, eos: PolynomialEOS) -> tuple[float, float, float]:
    """Inlet (piston) at speed V into fluid at rest at rho0, p = p(rho0).

    Rankine-Hugoniot (mass, momentum): rho1 (s - V) = rho0 s and p1 - p0 = rho0 s V.
    Returns (rho1, p1 gauge, s).
    """
    rho0 = eos.rho0
    p0 = float(eos.pressure(rho0))

    def residual(r1):
        s = r1 * V / (r1 - rho0)
        return float(eos.pressure(r1)) - p0 - rho0 * s * V

    r1 = brentq(residual, rho0 * (1 + 1e-12), rho0 * 3.0, xtol=1e-13 * rho0)
    s = r1 * V / (r1 - rho0)
    return r1, float(eos.pressure(r1)) - p0, s


def release_velocity(p_out: float, eos: PolynomialEOS) -> tuple[float, float]:
    """Outlet pressure drop to p_out (< 0 gauge) on fluid at rest: simple rarefaction.

    u = integral from rho_out to rho0 of c(rho)/rho d rho (Riemann invariant).
    Returns (rho_out, u_exit).
    """
    rho_out = eos.density(p_out)
    u, _ = quad(lambda r: float(eos.sound_speed(r)) / r, rho_out, eos.rho0, epsabs=1e-13)
    return rho_out, u


@dataclass
class HydrostaticColumn:
    """Exact barotropic column of mass rho0 H per area: height Hc, p(z), rho(z)."""

    Hc: float
    z: np.ndarray
    p: np.ndarray
    rho: np.ndarray

    def pressure(self, z):
        return np.interp(z, self.z, self.p)

    def height_of_mass(self, m_per_area: float) -> float:
        """z below which the column holds ``m_per_area`` (per unit base area)."""
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (self.rho[1:] + self.rho[:-1])
                                                * np.diff(self.z))])
        return float(np.interp(m_per_area, cum, self.z))


def hydrostatic_column(H: float, g: float, eos: PolynomialEOS, n: int = 2001) -> HydrostaticColumn:
    """dp/dz = -rho(p) g with p = 0 at the surface; the height keeps the mass rho0 H."""

    def profile(Hc):
        def rhs(depth, y):
            rho = y[0]
            return [rho * g / float(eos.dp_drho(rho))]

        depth = np.linspace(0.0, Hc, n)
        sol = solve_ivp(rhs, [0.0, Hc], [eos.rho0], t_eval=depth, rtol=1e-12, atol=1e-9)
        return depth, sol.y[0]

    def mass_error(Hc):
        d, r = profile(Hc)
        return np.trapezoid(r, d) - eos.rho0 * H

    Hc = brentq(mass_error, 0.9 * H, H, xtol=1e-13 * H)
    depth, rho = profile(Hc)
    z = Hc - depth[::-1]
    rho = rho[::-1]
    p = np.array([float(eos.pressure(r)) for r in rho])
    return HydrostaticColumn(Hc, z, p, rho)


# ------------------------------------------------------------------ ideal gas Riemann problem


def riemann_star(WL, WR, gamma: float) -> tuple[float, float, float, float]:
    """Exact ideal-gas Riemann star state (Toro 2009 ch. 4): p*, u*, rho*L, rho*R."""
    rL, uL, pL = WL
    rR, uR, pR = WR
    cL, cR = np.sqrt(gamma * pL / rL), np.sqrt(gamma * pR / rR)

    def f(p, pK, rK, cK):
        if p > pK:
            A, B = 2 / ((gamma + 1) * rK), (gamma - 1) / (gamma + 1) * pK
            return (p - pK) * np.sqrt(A / (p + B))
        return 2 * cK / (gamma - 1) * ((p / pK) ** ((gamma - 1) / (2 * gamma)) - 1)

    ps = brentq(lambda p: f(p, pL, rL, cL) + f(p, pR, rR, cR) + uR - uL, 1e-12,
                100 * max(pL, pR), xtol=1e-14)
    us = 0.5 * (uL + uR) + 0.5 * (f(ps, pR, rR, cR) - f(ps, pL, rL, cL))
    gm = (gamma - 1) / (gamma + 1)

    def rho_star(rK, pK):
        if ps > pK:
            return rK * (ps / pK + gm) / (gm * ps / pK + 1)
        return rK * (ps / pK) ** (1 / gamma)

    return ps, us, rho_star(rL, pL), rho_star(rR, pR)


def riemann_profile(table_relpath: str) -> dict[str, np.ndarray]:
    """Columns x, rho, u, p, e of a tabulated exact Riemann solution."""
    t = load_table(table_relpath)
    return {k: t.col(i) for i, k in enumerate(("x", "rho", "u", "p", "e"))}


# ------------------------------------------------------------------ published tables


def tait_piston_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/tait_inlet_piston.csv")
    keys = ("V", "Mach", "joukowsky", "p1_RH", "rho1_RH", "s_RH", "p1_isentropic",
            "rho1_isentropic")
    return {k: t.col(i) for i, k in enumerate(keys)}


def tait_release_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/tait_outlet_release.csv")
    keys = ("p_out", "p_out_scaled", "rho_out", "u_exact", "u_linear")
    return {k: t.col(i) for i, k in enumerate(keys)}


def nrf_gaussian_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/nrbc_reflection_gaussian.csv")
    return {"lc_over_sigma": t.col(0), "ratio": t.col(1), "min": t.col(2)}


def nrf_harmonic_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/nrbc_reflection_harmonic.csv")
    return {"omega_lc_over_c": t.col(0), "R": t.col(1), "phase": t.col(2)}


def nrf_gaussian_reflection(lc_over_sigma: float) -> float:
    """max|p_r|/A from the exact frontier ODE dp_r/dt = -(c/(4 lc))(p_r + p_i), sigma = c = 1."""
    K = 1.0 / (2.0 * lc_over_sigma)
    t = np.linspace(-12.0, 12.0 + 40.0 * lc_over_sigma, 120001)
    dt = t[1] - t[0]
    pi = np.exp(-t**2 / 2)
    a = np.exp(-K / 2 * dt)
    pr = 0.0
    best = 0.0
    for j in range(1, t.size):
        pr = a * pr - (1 - a) * 0.5 * (pi[j] + pi[j - 1])
        best = max(best, abs(pr))
    return best


def jet_plate_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/jet_normal_plate_pressure.csv")
    return {"x_over_b": t.col(0), "Cp": t.col(1), "q_over_V": t.col(2)}


def hydrostatic_table() -> dict[str, np.ndarray]:
    t = load_table("analytic/hydrostatic_column.csv")
    return {"z": t.col(0), "p_incompressible": t.col(1), "p_tait": t.col(2), "rho": t.col(3)}


def poiseuille_startup_table() -> Table:
    return load_table("analytic/poiseuille_2d_startup.csv")


def martin_moyce_table() -> dict[str, np.ndarray]:
    """Martin & Moyce 1952, n^2 = 2, a = 2.25 in: Z = x_f/a against T = t sqrt(2 g / a)."""
    t = load_table("experimental/martin_moyce_1952_n2_a2.25in_surge.csv")
    return {"T": t.col(0), "Z": t.col(1)}


def martin_moyce_trixi_table() -> dict[str, np.ndarray]:
    """Second digitisation, time t sqrt(g/a): converted here to T = t sqrt(2 g/a)."""
    t = load_table("experimental/martin_moyce_1952_surge_trixiparticles_digitisation.csv")
    return {"T": t.col(0) * np.sqrt(2.0), "Z": t.col(1)}
