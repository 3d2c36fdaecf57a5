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

Session 7, the --long runs: at H/dx = 20 the column is at rest (max |v| 1e-4 m/s, energy
error 0.0 %) until t = 1.2 s, then a horizontal sliding of the second row above the floor (x
= 0.3 m, z = 0.075 m) grows by about e^1.5 every 0.04 s (max |v| 0.0008, 0.0035, 0.016,
0.069, 0.23 m/s at t = 1.26, 1.30, 1.35, 1.39, 1.43 s) and spreads through the column: max
|v| = 0.12 sqrt(g H) and rms(p - p_ref) = 7.6 % at the end, against 6.7e-5 and 0.2 % at H/dx
= 10 (the growth rate, some 37 per second, is of the order of sqrt(p / rho) / dx = 63 per
second at the floor: a coarser lattice would grow more slowly, which may be why H/dx = 10
stays at rest to the end). The same onset with a time step 0.3 times the Radioss one
(/DT/SPHCEL 0.3; the energy error at the end then falls from 12.9 % to 2.9 %, so the energy
gained is the time step's, not the instability's cause), with a constant h (h_1D = 2), with
four particles across the slab instead of two, and with a staggered (hexagonal) packing in
x-z, which starts noisier at the walls and then goes unstable in the slab direction y.
Without gravity, at a uniform pressure of 9.81 kPa (EOS C0), the horizontal motion of the
same lattice grows too (rms v_x 2.4e-4, 6.8e-4, 1.9e-3, 2.4e-2 m/s at t = 0.99, 1.12, 1.24,
1.36 s). Conservative smoothing (alpha_cs = 0.001 / 0.01) only delays it (max |v| = 0.33 /
0.098 m/s at t = 1.53 s, 0.36 without). It is the compressed particle arrangement's own
instability in this SPH (no density diffusion, no particle shifting), started where the
pressure is highest. Not fixed.
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._common import (
    AV_WATER,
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
TOLERANCE = {"rms(p - p_ref) / (rho g H)": 0.01, "max |v| / sqrt(g H)": 1e-3,
             "surface drift / dx": 0.1}


def eos():
    return water_eos(RHO0, C0)


def build(resolution: int, variant=None) -> CaseBuilder:
    dx = H / resolution
    h = h_of(dx)
    b = CaseBuilder(NAME, f"{TITLE}, H/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", RHO0 * dx**3, eos(), 0.0, AV_WATER)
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
    dt = estimate_dt(h, C0, AV_WATER)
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
