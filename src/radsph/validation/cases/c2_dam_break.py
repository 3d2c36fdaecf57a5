"""C-2a: dam break, Martin & Moyce 1952 (n^2 = 2, a = 2.25 in), surge front x_f(t).

Set-up: water column of width a = 0.05715 m and height 2 a at rest against the wall x = 0 on a
dry floor, rho0 = 1000, g = 9.81, c0 = 10 sqrt(2 g 2a) = 14.97 m/s, inviscid, ``/SPHBCS/SLIDE``
wall x = 0, floor z = 0 and far wall x = 5 a (not reached for T <= 3), slab in y.  No initial
hydrostatic state (the gate opens at t = 0 on a column at rho0), as in most SPH runs of this
case.  Run to T = t sqrt(2 g / a) = 3.2.

The front is the largest x of the particles that start in the two bottom rows, read from
``/TH/NODE`` ``X`` of those nodes (``NODE/<th>/<id>/X`` columns); Z = x_f / a against
T.  Reference: ``data/experimental/martin_moyce_1952_n2_a2.25in_surge.csv`` (PySPH
digitisation of Fig. 3); tolerance 5 % in Z for T <= 3 (README).

Two quantities that do not depend on the experiment's time origin are reported beside Z(T)
(info rows; the data are never shifted):

* the time lag ``dT = T_exp - T_sim(Z_exp)`` at which the simulated front reaches each
  experimental Z, averaged over the experimental points with 1 < T <= 3.5;
* the mean front speed dZ/dT between the first and the last experimental Z of that window,
  against the experiment's over the same Z range; and the slope over 2 < T <= 3 against the
  interpolated data.

Measured (issue 3, a/dx = 20, 30, 40): Z at T = 1, 2, 3 is +16/+17/+12 % at every resolution
(no convergence towards the data), the front speed matches the experiment to 1-2 %, and the
simulated front leads by a lag dT = 0.29-0.32 that builds up for T < 1.2 (during the gate
release of the experiment) and stays constant afterwards.  A hydrostatic initial density
moves Z by +0.2 %, NY = 4 instead of 2 changes nothing (the slab is exactly 2-D), the
Radioss default artificial viscosity (2, 1) -3 %.

Session 7, the --long runs (a/dx = 40 and 80; 20 from the default set): Z at T = 1, 2, 3 =
1.536 / 2.677 / 4.098 (20), 1.557 / 2.679 / 4.095 (40), 1.555 / 2.660 / 4.109 (80), so
the front is converged in resolution to 1 %; the lag is dT = 0.306 / 0.312 / 0.308 and
the front speed over Z = 1.47-4.13 is within 1.6 / 0.4 / 0.8 % of the experiment's.  The
same run (80) leads the other experiments of the same column by as much: the lag is 0.27
against Martin & Moyce's a = 1.125 in column and 0.32 against Koshizuka & Oka 1996 (both
in data/experimental), Z being 8-22 % ahead for 1 < T <= 3.5 against all three.  The
simulated release is instantaneous; a lag of 0.31 in T is 17 ms at a = 2.25 in.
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
        z2, z3 = np.interp([2.0, 3.0], ref["T"], ref["Z"])
        slope_ref = float(z3 - z2)
        rows.append(mt.Row("late slope dZ/dT (2 < T <= 3)", slope_ref, slope,
                           abs(slope - slope_ref) / slope_ref, np.nan, True, "rel",
                           "reported only; reference: the data interpolated at T = 2, 3; "
                           "ideal Ritter value 2, experiment 1.67 at T>7"))
    rows.extend(_origin_free_rows(T, Z, ref))
    return rows


LAG_WINDOW = (1.0, 3.5)  # experimental points (T) used for the lag and the front speed


def time_of(z_target: np.ndarray, T: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """First time at which the front Z(T) reaches each ``z_target`` (linear between samples;
    NaN where it never does).  The front is made monotone (running maximum) first."""
    Zm = np.maximum.accumulate(np.asarray(Z, float))
    T = np.asarray(T, float)
    out = np.full(np.shape(z_target), np.nan)
    for k, z in enumerate(np.atleast_1d(z_target)):
        i = int(np.searchsorted(Zm, z, side="left"))
        if i >= Zm.size:
            continue
        if i == 0:
            out[k] = T[0]
            continue
        z0, z1 = Zm[i - 1], Zm[i]
        w = (z - z0) / (z1 - z0) if z1 > z0 else 1.0
        out[k] = T[i - 1] + w * (T[i] - T[i - 1])
    return out


def _origin_free_rows(T, Z, ref) -> list[mt.Row]:
    """Time lag to the experiment and front speed (info rows, see the module docstring)."""
    lo, hi = LAG_WINDOW
    Te, Ze = ref["T"], ref["Z"]
    use = (Te > lo) & (Te <= hi)
    ts = time_of(Ze[use], T, Z)
    ok = np.isfinite(ts)
    if ok.sum() < 2:
        return [mt.missing_row("time lag dT to the experiment",
                               "the front does not reach two experimental points")]
    lag = Te[use][ok] - ts[ok]
    per_point = ", ".join(f"{v:.3f}" for v in lag)
    rows = [mt.Row(f"time lag dT to the experiment ({lo:g} < T <= {hi:g})", 0.0,
                   float(lag.mean()), float(abs(lag.mean())), np.nan, True, "abs",
                   f"reported only; dT = T_exp - T_sim at the same Z, per point: {per_point}"
                   " (> 0: simulation ahead)")]
    za, zb = Ze[use][ok][0], Ze[use][ok][-1]
    ta, tb = Te[use][ok][0], Te[use][ok][-1]
    v_sim = (zb - za) / (ts[ok][-1] - ts[ok][0])
    v_exp = (zb - za) / (tb - ta)
    rows.append(mt.Row(f"front speed dZ/dT (Z {za:.3g} to {zb:.3g})", float(v_exp), float(v_sim),
                       float(abs(v_sim - v_exp) / v_exp), np.nan, True, "rel",
                       "reported only; independent of the time origin"))
    return rows
