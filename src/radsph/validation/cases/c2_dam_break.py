"""C-2a: dam break, Martin & Moyce 1952 (n^2 = 2, a = 2.25 in), surge front x_f(t).

Set-up: water column of width a = 0.05715 m and height 2 a at rest against the wall x = 0 on a
dry floor, rho0 = 1000, g = 9.81, c0 = 10 sqrt(2 g 2a) = 14.97 m/s, inviscid, ``/SPHBCS/SLIDE``
wall x = 0, floor z = 0 and far wall x = 5 a (not reached for T <= 3), slab in y.  No initial
hydrostatic state (the gate opens at t = 0 on a column at rho0), as in most SPH runs of this
case.  Run to T = t sqrt(2 g / a) = 3.2.

The front is the largest x of the particles that start in the two bottom rows, read from
``/TH/NODE`` ``X`` of those nodes (``NODE/<th>/<id>/X`` columns); Z = x_f / a against
T.  Reference: ``data/experimental/martin_moyce_1952_n2_a2.25in_surge.csv`` (PySPH
digitisation of Fig. 3); tolerance 5 % in Z for T <= 3 (README).  The late slope dZ/dT over
the last two experimental points of the window is reported.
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
from radsph.validation.references import martin_moyce_table, water_eos

NAME = "C-2"
TITLE = "Dam break, Martin & Moyce 1952"
RESOLUTIONS = {"default": (20,), "long": (40, 80)}  # a / dx
VARIANTS = {"default": (None,), "long": (None,)}
EXACT = False
RHO0, A, G = 1000.0, 0.05715, 9.81
C0 = 10.0 * np.sqrt(2 * G * 2 * A)
T_MAX = 3.2
TOLERANCE = {"Z": 0.05}


def t_scale() -> float:
    return float(np.sqrt(2 * G / A))


def build(resolution: int, variant=None) -> CaseBuilder:
    dx = A / resolution
    h = h_of(dx)
    b = CaseBuilder(NAME, f"{TITLE}, a/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", RHO0 * dx**3, water_eos(RHO0, C0), 0.0, AV_WATER)
    xyz = grid(centres(0.0, resolution, dx), centres(0.0, NY, dx),
               centres(0.0, 2 * resolution, dx))
    ids = b.add_particles(1, xyz)
    b.add_slab_planes(NY * dx)
    b.add_plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), "SLIDE", "wall x=0")
    b.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), "SLIDE", "floor z=0")
    b.add_plane((5 * A, 0.0, 0.0), (-1.0, 0.0, 0.0), "SLIDE", "wall x=5a")
    b.add_gravity(-G, "Z", b.add_gene_group(ids, "water"))
    bottom = ids[xyz[:, 2] < 2 * dx]
    b.add_th_node(bottom, ("X",))
    tstop = T_MAX / t_scale()
    dt = estimate_dt(h, C0, AV_WATER)
    b.finish(float(tstop), dt_th=tstop / 200, dt_est=dt, dx=dx, h=h, c0=float(C0), a=A,
             front_nodes=[int(i) for i in bottom])
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant=None):
    return build(resolution, variant).write(folder)


def reference(setup: dict | None = None) -> dict:
    mm = martin_moyce_table()
    return dict(T=mm["T"], Z=mm["Z"], curves={"Z(T)": dict(x=mm["T"], y=mm["Z"], style="o")})


def measure(result, setup: dict) -> dict:
    th = result.th
    out: dict = dict(curves={})
    xs = mt.th_columns(th, "NODE", setup["th"]["NODE"], "X")
    if xs:
        t = mt.th_time(th)
        front = np.max(np.vstack(list(xs.values())), axis=0)
        T, Z = t * t_scale(), front / A
    else:  # only the final state: one point
        f = mt.active_fields(result.state)
        T = np.array([setup["tstop"] * t_scale()])
        Z = np.array([f["x"][:, 0].max() / A])
    out.update(T=T, Z=Z)
    out["curves"]["Z(T)"] = dict(x=T, y=Z, xlabel="T = t sqrt(2g/a)", ylabel="Z = x_f / a")
    return out


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    T, Z = measured["T"], measured["Z"]
    rows = []
    use = (ref["T"] <= 3.0) & (ref["T"] >= T.min()) & (ref["T"] <= T.max())
    if not use.any():
        return [mt.missing_row("Z(T)", "no front history overlapping the experiment")]
    zi = np.interp(ref["T"][use], T, Z)
    rel = np.abs(zi - ref["Z"][use]) / ref["Z"][use]
    k = int(np.argmax(rel))
    rows.append(mt.Row("max rel. error of Z for T <= 3", float(ref["Z"][use][k]), float(zi[k]),
                       float(rel[k]), TOLERANCE["Z"], bool(rel[k] <= TOLERANCE["Z"]), "rel",
                       f"worst at T = {ref['T'][use][k]:.3f}"))
    for Tq in (1.0, 2.0, 3.0):
        if T.min() <= Tq <= T.max():
            zr = float(np.interp(Tq, ref["T"], ref["Z"]))
            rows.append(mt.rel_row(f"Z at T = {Tq:g}", zr, float(np.interp(Tq, T, Z)),
                                   TOLERANCE["Z"]))
    late = (T > 2.0) & (T <= 3.0)
    if late.sum() > 2:
        slope = float(np.polyfit(T[late], Z[late], 1)[0])
        rows.append(mt.Row("late slope dZ/dT (2 < T <= 3)", np.nan, slope, np.nan, np.nan, True,
                           "abs", "reported only; ideal Ritter value 2, experiment 1.67 at T>7"))
    return rows
