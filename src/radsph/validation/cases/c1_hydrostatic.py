"""C-1: hydrostatic water column in a tank (core check, no open boundary).

Set-up (shared/cases/README.md C-1): tank width 2 H, depth H = 1 m, rho0 = 1000, g = 9.81,
c0 = 10 sqrt(2 g H) = 44.29 m/s, ``/SPHBCS/SLIDE`` walls at x = 0, x = 2 H, z = 0, slab in y.
The README starts from the hydrostatic density; the starter gives every particle rho_ref, so
gravity is ramped instead (``/GRAV`` with a function rising linearly from 0 to 1 over
T_r = 20 H / c0, many acoustic periods 4 H / c0), which compresses the column
quasi-statically.  Run to t = 5 sqrt(H/g).

Reference: the exact barotropic column for the deck's polynomial EOS (same mass rho0 H per
area, so the surface sits lower by about g H^2 / (2 c0^2) = 2.5 mm); it differs from the
Tait column of ``data/analytic/hydrostatic_column.csv`` by less than 1e-5 rho0 g H.  Measures:
RMS(p - p_ref) / (rho0 g H) over the particles deeper than 2 h (< 1 %), max |v| / sqrt(g H)
(< 1e-3), drift of the top layer from its exact position (< dx / 10).

Smoothing length and artificial viscosity: h = 1.3 dx written in /PROP/SPH (``H_OVER_DX``;
a blank field gives the Radioss default 1.12 dx) and the Radioss default viscosity qa = 2,
qb = 1 (``AV_SHOCK``), not the ``AV_WATER`` (0.5, 0.1) of the flowing cases, because the
cubic lattice at rest is unstable under pressure: h = 1.3 dx is where its fastest mode
grows slowest (10 times slower than at 1.12 dx), and the linear viscosity damps what is
left (below).  Session 7 ran this deck with (0.5, 0.1): at H/dx = 20 the column stayed at
rest (max |v| 1e-4 m/s) until t = 1.2 s, then a horizontal sliding of the second row
above the floor grew by about e^1.5 every 0.04 s (some 37 per second) and spread through
the column (max |v| = 0.12 / 0.076 / 0.051 sqrt(g H), rms(p - p_ref) = 7.6 / 6.7 / 4.4 %
at H/dx = 20 / 40 / 80); the same with a time step 0.3 times Radioss's, a constant h,
four particles across the slab, a staggered x-z packing, and without gravity at a uniform
9.81 kPa; alpha_cs = 0.01 only delayed it.

Session 8, why (``radsph.validation.lattice_stability``, tests/validation): linearised
about a lattice at rest, the pressure term of the force ``-V_i V_j (p_i + p_j) grad W``
adds ``(2 V p / rho) sum_r Hess W(r) (1 - cos k.r)`` to the stiffness of a displacement
wave k, and on the simple cubic lattice at the default h that sum has negative
eigenvalues: at the floor's p / (rho c0^2) = 0.005 the fastest mode grows at
sqrt(2.75e-3) c0 / dx = 46.5 per second for dx = 0.05 m (37 measured, with the small
viscosity).  Every packing that mirror ghosts continue without a fault is unstable like
this (simple cubic for every h/dx from 0.85 to 1.6, tetragonal, hexagonal in x-z stacked
in y); the face-centred cubic packing is stable but its layers do not mirror into each
other at a wall.  The linear viscosity damps the compressive part of such a mode (the
switch |div v| / (|div v| + |rot v|) and mu = min(0, .) leave its shear alone), so it slows
the growth without removing it, and the growth starts from round-off: with qb = 1 the
column at H/dx = 20 stays at rest to the end, t = 1.6 s (max |v| 1.1e-4 sqrt(g H),
rms(p - p_ref) 0.07 %; qb = 0.5 gives 4.8e-5 and 0.07 %), but at H/dx = 40 it goes at
t = 1.3 s (max |v| 1.2e-4, 1.0e-3, 0.094 sqrt(g H) at t = 1.2, 1.3, 1.4 s), later than with
qb = 0.1.  A face-centred cubic packing with its wall faults (the layer next to a plane
sees its own pattern mirrored at 0.71 h) does not go unstable but moves from the start:
max |v| 0.005 sqrt(g H) with four layers across the slab, 0.015 with two (rms(p - p_ref)
2.5 %), at H/dx = 20 with qb = 1.  On the cubic lattice the growth is slowest near
h = 1.3 dx (lambda = -2.5e-5 against -2.75e-3 at 1.12 dx and -9.6e-4 / -4.2e-4 at 1.2 /
1.4 dx, 80 neighbours instead of 56): with h = 1.3 dx and qb = 1 the column at H/dx = 40
stays at rest to t = 1.6 s (max |v| 8.3e-5 sqrt(g H), rms(p - p_ref) 0.11 %), and with
qb = 0.1 at H/dx = 20 too (5.2e-5, 0.36 %).  The long runs of this deck pass every row
at H/dx = 20 / 40 / 80 (rms 0.04 / 0.10 / 0.22 %, max |v| 2.9e-5 / 2.1e-5 / 1.3e-5).
A damped settling (v reduced by e^(-60 t) up to t = 1 s, then free) does not help with
qb = 0.1: the lattice rearranges while damped into a disordered packing that keeps moving
(max |v| 0.06 sqrt(g H), rms 3.5-4.5 %).
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._common import (
    AV_SHOCK,
    NY,
    CaseBuilder,
    centres,
    estimate_dt,
    grid,
    h_of,
)
from radsph.validation.references import hydrostatic_column, water_eos

NAME = "C-1"
TITLE = "Hydrostatic tank"
RESOLUTIONS = {"default": (10,), "long": (20, 40, 80)}  # H / dx
VARIANTS = {"default": (None,), "long": (None,)}
EXACT = True
CONVERGENCE = "rms(p - p_ref) / (rho g H)"
RHO0, H, G = 1000.0, 1.0, 9.81
C0 = 10.0 * np.sqrt(2 * G * H)
# smoothing length over dx written in /PROP/SPH (None: blank, the Radioss default 1.12 dx);
# 1.3: the least unstable h of the cubic lattice (module docstring)
H_OVER_DX = 1.3
TOLERANCE = {"rms(p - p_ref) / (rho g H)": 0.01, "max |v| / sqrt(g H)": 1e-3,
             "surface drift / dx": 0.1}


def eos():
    return water_eos(RHO0, C0)


def build(resolution: int, variant=None) -> CaseBuilder:
    dx = H / resolution
    h = H_OVER_DX * dx if H_OVER_DX else h_of(dx)
    b = CaseBuilder(NAME, f"{TITLE}, H/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", RHO0 * dx**3, eos(), 0.0, AV_SHOCK, h=h if H_OVER_DX else 0.0)
    xyz = grid(centres(0.0, 2 * resolution, dx), centres(0.0, NY, dx), centres(0.0, resolution,
                                                                                dx))
    ids = b.add_particles(1, xyz)
    b.add_slab_planes(NY * dx)
    b.add_plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), "SLIDE", "wall x=0")
    b.add_plane((2 * H, 0.0, 0.0), (-1.0, 0.0, 0.0), "SLIDE", "wall x=2H")
    b.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), "SLIDE", "floor z=0")
    tstop = 5.0 * np.sqrt(H / G)
    t_ramp = 20.0 * H / C0
    fct = b.add_function([0.0, t_ramp, 10 * tstop], [0.0, 1.0, 1.0], "gravity ramp")
    b.add_gravity(-G, "Z", b.add_gene_group(ids, "water"), fct)
    dt = estimate_dt(h, C0, AV_SHOCK)
    b.finish(float(tstop), dt_th=max(dt, tstop / 1000), dt_est=dt, dx=dx, h=h, c0=float(C0),
             H=H, g=G, t_ramp=t_ramp, z_top0=float(H - 0.5 * dx))
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant=None):
    return build(resolution, variant).write(folder)


def reference(setup: dict | None = None) -> dict:
    s = setup or build(RESOLUTIONS["default"][0]).meta
    col = hydrostatic_column(H, G, eos())
    z_top = col.height_of_mass(RHO0 * s["z_top0"])
    return dict(column=col, z_top=z_top, dx=s["dx"], Hc=col.Hc,
                curves={"p(z)": dict(x=col.z, y=col.p)})


def measure(result, setup: dict) -> dict:
    f = mt.active_fields(result.state)
    z = f["x"][:, 2]
    top = z > z.max() - 0.5 * setup["dx"]
    order = np.argsort(z)
    return dict(z=z, p=f["p"], h=setup["h"], vmax=float(np.max(np.linalg.norm(f["v"], axis=1))),
                z_top=float(np.mean(z[top])),
                curves={"p(z)": dict(x=z[order], y=f["p"][order], xlabel="z [m]",
                                     ylabel="p [Pa]", style=".")})


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    col, z, p = ref["column"], measured["z"], measured["p"]
    interior = z < ref["Hc"] - 2 * measured["h"]
    err = mt.rms(p[interior] - col.pressure(z[interior])) / (RHO0 * G * H)
    return [mt.norm_row("rms(p - p_ref) / (rho g H)", err,
                        TOLERANCE["rms(p - p_ref) / (rho g H)"]),
            mt.bound_row("max |v| / sqrt(g H)", measured["vmax"] / np.sqrt(G * H),
                         TOLERANCE["max |v| / sqrt(g H)"]),
            mt.abs_row("surface drift / dx", ref["z_top"] / ref["dx"],
                       measured["z_top"] / ref["dx"], TOLERANCE["surface drift / dx"])]
