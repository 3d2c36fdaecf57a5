"""OB-2: an inlet filling an empty free-slip channel (IN + CS).

Set-up (shared/cases/README.md OB-2): the OB-1 channel, initially empty (the part holds only
its ``/SPH/RESERVE``), no gravity, open far end.  IN injects rho0 at Vn = U during
0 <= t <= T.  The run stops at T, so the front is still free: x_f = U t.  One control section
at x = 5 dx (``/TH/SPH_FLOW``).

Reference (exact): injected mass rho0 U A T; section mass rate rho0 U A once the front has
passed it; front position.  The first particle of a segment is injected when the segment has
accumulated mp, i.e. at t = dx / U, at the segment centroid; so the foremost particle centre is
at U t - dx, which is the front of the continuum slab minus one spacing (tolerance: one dx).
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._channel import channel_walls, cross_section
from radsph.validation.cases._common import (
    AV_WATER,
    DIST_FACTOR,
    NY,
    RESERVE_MARGIN,
    CaseBuilder,
    estimate_dt,
    h_of,
)
from radsph.validation.references import water_eos

NAME = "OB-2"
TITLE = "Inlet filling an empty channel"
RESOLUTIONS = {"default": (10,), "long": (20, 40)}  # H / dx
VARIANTS = {"default": (None,), "long": (None,)}
EXACT = False
RHO0, H, U, C0 = 1000.0, 0.1, 1.0, 10.0
TOLERANCE = {"injected mass": 0.005, "section mass rate": 0.01}


def build(resolution: int, variant=None) -> CaseBuilder:
    dx = H / resolution
    h = h_of(dx)
    nz = resolution
    mp = RHO0 * dx**3
    T = 0.3 if resolution <= RESOLUTIONS["default"][-1] else 0.5
    b = CaseBuilder(NAME, f"{TITLE}, H/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", mp, water_eos(RHO0, C0), 0.0, AV_WATER)
    channel_walls(b, H, dx, "SLIDE")
    fct_u = b.add_function([0.0, T, T + 1e-6, 10 * T], [U, U, 0.0, 0.0], "inlet velocity")
    b.add_inlet(1, cross_section(0.0, nz, dx), (1.0, 0.0, 0.0), dx, DIST_FACTOR * h, fct_u,
                RHO0, vn_max=U)
    # the node box is only the inlet and section quads: widen it so that the reserve point
    # (min corner minus a quarter of the box) lies well away from the inlet zone
    b.add_box_node((U * T, NY * dx, H))
    x_cs = 5 * dx
    cs = b.add_section(1, cross_section(x_cs, nz, dx), (1.0, 0.0, 0.0), dx, title="section")
    b.add_th_flow([cs])
    n_seg = NY * nz
    n_inj = n_seg * U * T / dx
    b.add_reserve(1, RESERVE_MARGIN * n_inj + n_seg)
    dt = estimate_dt(h, C0, AV_WATER)
    b.finish(T, dt_th=max(dt, T / 2000), dt_est=dt, n_max=int(n_inj) + n_seg, dx=dx, h=h,
             c0=C0, H=H, T=T, area=H * NY * dx, mp=mp, x_cs=x_cs, section=cs, n_layer=n_seg)
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant=None):
    return build(resolution, variant).write(folder)


def reference(setup: dict | None = None) -> dict:
    s = setup or build(RESOLUTIONS["default"][0]).meta
    T, A = s["T"], s["area"]
    t = np.linspace(0.0, T, 50)
    return dict(M=RHO0 * U * A * T, mdot=RHO0 * U * A, front=U * T - s["dx"], dx=s["dx"],
                layer_mass=RHO0 * A * s["dx"],
                curves={"section mass": dict(x=t, y=RHO0 * U * A * np.maximum(
                    t - s["x_cs"] / U, 0.0))})


def measure(result, setup: dict) -> dict:
    f = mt.active_fields(result.state)
    out = dict(M=float(f["mass"].sum()), front=float(f["x"][:, 0].max()) if f["x"].size
               else np.nan, curves={})
    th = result.th
    t = mt.th_time(th)
    flows = mt.th_columns(th, "SPH_FLOW", setup["th"]["SPH_FLOW"], "FLOW")
    cs = int(setup["section"])
    if cs in flows:
        t0 = setup["x_cs"] / U + 10 * setup["dx"] / U
        out["mdot"] = mt.slope(t, flows[cs], t0, setup["T"])
        out["curves"]["section mass"] = dict(x=t, y=flows[cs], xlabel="t [s]",
                                             ylabel="cumulated mass [kg]")
    return out


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    M = ref["M"]
    tol_M = TOLERANCE["injected mass"] + ref["layer_mass"] / M
    rows = [mt.rel_row("injected mass", M, measured["M"], tol_M,
                       "tolerance 0.5 % plus one injection layer")]
    if "mdot" in measured:
        rows.append(mt.rel_row("section mass rate", ref["mdot"], measured["mdot"],
                               TOLERANCE["section mass rate"]))
    else:
        rows.append(mt.missing_row("section mass rate", "no SPH_FLOW column"))
    rows.append(mt.abs_row("front position [m]", ref["front"], measured["front"], ref["dx"],
                           "tolerance one dx"))
    return rows
