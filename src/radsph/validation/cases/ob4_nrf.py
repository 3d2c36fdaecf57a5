"""OB-4a: a Gaussian pressure pulse leaving through the non-reflecting frontier (NRF).

Reference (exact, shared/cases/README.md OB-4): for the frontier law
dP/dt = rho c dVn/dt + c (P_inf - P) / (2 lc) the reflected peak of a Gaussian pulse of
spatial standard deviation sigma is max|p_r| / A = 0.938, 0.399, 0.0585, 0.0062 at
lc/sigma = 0.1, 1, 10, 100 (``data/analytic/nrbc_reflection_gaussian.csv``).

Set-up: water (rho0 = 1000, c0 = 10, truncated-Tait polynomial; A / (rho0 c0^2) = 1e-4, the
linear regime of the reference: session 12 below), quasi-1-D
column of length L = 20 sigma, sigma = 0.05 m, 2 x 2 section between four SLIDE planes.
The README starts the pulse in the middle of the column with p', u', rho' given; the starter
cannot give each particle its own initial density, so the pulse is made by the inlet instead:
IN at x = 0 with Vn(t) = (A / (rho0 c0)) exp(-(t - t0)^2 / (2 tau^2)), tau = sigma / c0,
t0 = 4 tau, and rho_in(t) = rho0 (1 + Vn / c0), which is the exact right-going simple wave
(p' = rho0 c0 Vn).  The pulse moves the inlet fluid by 0.0025 dx only, so nothing is injected.
NRF at x = L with P_inf = 0.  Probes (``/TH/SPHCEL`` on the section's particles) at L - 10 sigma
and L - 5 sigma; the ratio is corrected for the pulse's own decay along the column, measured
between the two probes (``R = |p_r| / (P_i f^2)``, f = decay over 5 sigma).

Variant ``closed`` (not in the report sets; used by tests/inout_system): no NRF, the column
ends at a SLIDE plane at x = L, which reflects the pulse as a compression of the same
amplitude (ratio ~1, measured with the sign of the incident pulse).

Resolution = sigma / dx (20 by default; 10, 20, 40 for --long).  Artificial viscosity nearly
off (qa = 0.01, qb = 0.02).

Sessions 4-8, with A / (rho0 c0^2) = 1e-3 (the README's upper bound): beyond sigma/dx = 20
the strongly reflecting cases drift away from the frontier law, lc/sigma = 0.1 gives 0.937 /
0.935 / 0.856 / 0.773 and lc/sigma = 1 gives 0.409 / 0.390 / 0.351 / 0.325 at sigma/dx = 10
/ 20 / 30 / 40 (lc/sigma = 10 and 100 stay within 0.012). Cause: the reflected rarefaction
(down to -0.94 A) puts the water into tension, and SPH's tensile instability grows an
odd-even pattern of the layers next to the frontier (+-15-30 % of A, alternating from one
layer to the next, from t = 0.136 s at 40); it grows faster at finer resolution. An ambient
pressure p_a = 2 A (``P_AMBIENT``: EOS C0 = p_a, P_inf = p_a, probes read p - p_a) removes
it (0.944 and 0.407 at 40) but adds to every ratio: lc/sigma = 100 gives 0.033 / 0.030 /
0.033 at 10 / 20 / 40 (reference 0.0062, tolerance 0.02; 0.057 at p_a = 1,000 Pa and
sigma/dx = 10) and lc/sigma = 0.1 gives 0.964 at 10, so the report sets keep p_a = 0. That
added reflection is linear in the pulse, not a wave made by p_a itself: with A = 0.01 Pa and
p_a = 200 Pa the ratio is 0.028 too. Half of it comes from the min-max limiter of the zone's
velocity extrapolation (docs/differences_from_radioss.md): without it lc/sigma = 100 at
sigma/dx = 10 gives 0.0103 at p_a = 0 and 0.0169 at 200 Pa, against 0.0137 and 0.0328 with
it (the limiter keeps OB-8's sheet front from blowing up, so it stays). The same sensitivity
to the ambient pressure shows in OB-3b and OB-5.

Session 8, Radioss' tensile-instability stress (/PROP/SPH Xi_Stab, radioss_sph_inout.md 2.9)
on the water part: it removes the odd-even pattern but stiffens the water in tension and
adds to the reflection.  lc/sigma = 0.1: 0.872 / 0.958 / 0.997 at sigma/dx = 40 with
Xi_Stab = 0.1 / 0.2 / 0.3, and 0.987 / 0.983 at 10 / 20 with 0.2 (0.937 / 0.935 without);
lc/sigma = 1 at 40: 0.365 / 0.405 / 0.425; lc/sigma = 10 and 100 at 40 change by less than
0.002.  No value passes every resolution, so the report sets keep Xi_Stab = 0.

Session 12: the reference is linear acoustics, so the pulse only has to be small; the
tension that drives the instability scales with A. lc/sigma = 0.1 at sigma/dx = 40: 0.773
with A = 1e-3 rho0 c0^2, 0.931 with 3e-4, 0.940 with 1e-4. At 1e-4 every variant passes at
sigma/dx = 20 and 40 (errors 0.0076 / 0.0026 / 0.0001 / 0.0000 at 20 and 0.0020 / 0.0006 /
0.0003 / 0.0003 at 40, for lc/sigma = 0.1 / 1 / 10 / 100). 1e-4 is the linear limit: at
sigma/dx = 10 with 1e-5 the ratios are 0.970 (lc/sigma = 0.1), 0.423 (1) and 0.062 (10),
against 0.965, 0.418, 0.062 with 1e-4. At sigma/dx = 10 the 1e-3 pulse passed by luck: its
nonlinearity pulled lc/sigma = 0.1 from 0.970 down to 0.937. The linear error at 10
is discretisation: the frontier's explicit relaxation has alpha = c DT1 / (2 lc) = 0.50 at
lc/sigma = 0.1 (radioss_sph_inout.md 3.8), and at 1e-5 DTFAC 0.9 / 0.45 / 0.225 / 0.1125 gives 0.970
/ 0.958 / 0.952 / 0.950 (the time step's share), the rest is the kernel's (lc/sigma = 1
moves the other way with the time step, 0.423 -> 0.431); the error falls at second order in
sigma/dx (lc/sigma = 0.1: 0.027 / 0.0076 / 0.0020 at 10 / 20 / 40).
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._channel import column_section, column_walls, fluid_block
from radsph.validation.cases._common import AV_ACOUSTIC, DIST_FACTOR, CaseBuilder, estimate_dt, h_of
from radsph.validation.references import nrf_gaussian_table, water_eos

NAME = "OB-4"
TITLE = "Non-reflecting frontier: Gaussian pulse"
RESOLUTIONS = {"default": (20,), "long": (10, 20, 40)}  # sigma / dx
VARIANTS = {"default": ("lc1", "lc10"), "long": ("lc0.1", "lc1", "lc10", "lc100")}
EXACT = True
CONVERGENCE = "reflection ratio"
RHO0, C0, SIGMA = 1000.0, 10.0, 0.05
L = 20 * SIGMA
# pulse amplitude: the linear regime of the reference; 1e-3 rho0 c0^2 puts the water into
# tension enough for the tensile instability at sigma/dx = 40 (docstring, session 12)
AMPLITUDE = 1e-4 * RHO0 * C0**2
NC = 2
TOLERANCE = {"reflection ratio": 0.02}
# ambient pressure of the column (EOS C0, and the frontier's P_inf); 0 in the report sets
# (module docstring: 2 A cures the tension at sigma/dx = 40 but biases every ratio)
P_AMBIENT = 0.0


def lc_over_sigma(variant: str) -> float:
    return float("inf") if variant == "closed" else float(variant.removeprefix("lc"))


def build(resolution: int, variant: str = "lc1") -> CaseBuilder:
    dx = SIGMA / resolution
    h = h_of(dx)
    dist = DIST_FACTOR * h
    eos = water_eos(RHO0, C0, ambient=P_AMBIENT)
    b = CaseBuilder(NAME, f"{TITLE}, {variant}, sigma/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", RHO0 * dx**3, eos, 0.0, AV_ACOUSTIC)
    closed = variant == "closed"
    xyz = fluid_block(0.0, L if closed else L + 2 * h, NC, dx, ny=NC, first_at_lo=not closed)
    ids = b.add_particles(1, xyz)
    column_walls(b, NC * dx)
    tau = SIGMA / C0
    t0 = 4 * tau
    t_split = t0 + (L - dist) / C0
    tstop = t_split + 5 * SIGMA / C0 + 4 * tau
    t = np.linspace(0.0, 2 * t0, 161)
    u_a = AMPLITUDE / (RHO0 * C0)
    vn = u_a * np.exp(-((t - t0) ** 2) / (2 * tau**2))
    t = np.append(t, 10 * tstop)
    vn = np.append(vn, 0.0)
    fct_v = b.add_function(t, vn, "pulse velocity")
    fct_r = b.add_function(t, RHO0 * (1 + vn / C0), "pulse density")
    b.add_inlet(1, column_section(0.0, NC, dx), (1.0, 0.0, 0.0), dx, dist, fct_v, 1.0,
                fct_rho=fct_r, vn_max=AMPLITUDE / (RHO0 * C0))
    lc = lc_over_sigma(variant) * SIGMA
    if closed:
        b.add_plane((L, 0.0, 0.0), (-1.0, 0.0, 0.0), "SLIDE", "closed end x=L")
    else:
        b.add_nrf(1, column_section(L, NC, dx), (-1.0, 0.0, 0.0), dx, dist, lc, P_AMBIENT)
    b.add_reserve(1, 2 * NC * NC)
    probes = {}
    for name, xp in (("L-10sigma", L - 10 * SIGMA), ("L-5sigma", L - 5 * SIGMA)):
        row = np.abs(xyz[:, 0] - xp) < 0.5 * dx + 1e-12
        probes[name] = [int(i) for i in ids[row]]
    b.add_th_sphcel([c for cells in probes.values() for c in cells])
    dt = estimate_dt(h, C0, AV_ACOUSTIC)
    b.finish(tstop, dt_th=min(tau / 20, max(dt, tstop / 4000)), dt_est=dt, dx=dx, h=h, c0=C0,
             L=L, sigma=SIGMA, lc=lc, lc_over_sigma=lc_over_sigma(variant), probes=probes,
             t_split=t_split, amplitude=AMPLITUDE, x_inlet=dist, p_ambient=P_AMBIENT)
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant: str = "lc1"):
    return build(resolution, variant).write(folder)


def reference(setup: dict | None = None) -> dict:
    s = setup or build(RESOLUTIONS["default"][0]).meta
    tab = nrf_gaussian_table()
    r = float(np.interp(np.log(s["lc_over_sigma"]), np.log(tab["lc_over_sigma"]), tab["ratio"]))
    return dict(ratio=r, lc_over_sigma=s["lc_over_sigma"],
                curves={"reflection": dict(x=tab["lc_over_sigma"], y=tab["ratio"])})


def measure(result, setup: dict) -> dict:
    th = result.th
    t = mt.th_time(th)
    group = setup["th"]["SPHCEL"]
    p1 = mt.sphcel_pressure(th, group, setup["probes"]["L-10sigma"])
    p2 = mt.sphcel_pressure(th, group, setup["probes"]["L-5sigma"])
    if p1 is not None and p2 is not None:   # the pulse is the pressure over the ambient
        p1 = p1 - setup.get("p_ambient", 0.0)
        p2 = p2 - setup.get("p_ambient", 0.0)
    out: dict = dict(lc_over_sigma=setup["lc_over_sigma"], curves={})
    if p1 is None or p2 is None:
        out["ratio"] = np.nan
        return out
    split = setup["t_split"]
    inc1 = float(np.max(p1[t < split - 5 * setup["sigma"] / C0]))
    inc2 = float(np.max(p2[t < split]))
    # an NRF reflects a rarefaction (P_inf = 0 pulls the pulse down); a wall a compression
    refl = float(np.max(p2[t > split]) if setup["variant"] == "closed"
                 else -np.min(p2[t > split]))
    f = inc2 / inc1 if inc1 > 0 else 1.0
    out.update(incident=inc2, reflected=refl, decay_per_5sigma=f,
               ratio_raw=refl / inc2, ratio=refl / (inc2 * f * f))
    out["curves"]["p(t) at L-5sigma"] = dict(x=t, y=p2 / setup["amplitude"], xlabel="t [s]",
                                             ylabel="p / A")
    out["curves"]["reflection"] = dict(x=[setup["lc_over_sigma"]], y=[out["ratio"]],
                                       xlabel="lc / sigma", ylabel="max|p_r| / A", xlog=True,
                                       style="o")
    return out


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    note = ""
    if "decay_per_5sigma" in measured:
        note = (f"raw {measured['ratio_raw']:.4f}, decay {measured['decay_per_5sigma']:.4f} "
                "per 5 sigma")
    return [mt.abs_row(f"reflection ratio lc/sigma={ref['lc_over_sigma']:g}", ref["ratio"],
                       measured["ratio"], TOLERANCE["reflection ratio"], note)]
