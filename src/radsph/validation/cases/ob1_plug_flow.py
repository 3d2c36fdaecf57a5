"""OB-1: uniform plug flow through a free-slip channel (IN at x = 0, outlet at x = L).

Set-up (shared/cases/README.md OB-1): H = 0.1 m, rho0 = 1000, c0 = 10 U, U = 1 m/s, free-slip
walls (``/SPHBCS/SLIDE``), fluid initially moving at U (``/INIVEL/TRA``).  Outlet variants:
(a) OUT-p with P = 0 (``fct_IDP`` = a zero function), (b) OUT-c (``fct_IDP = 0``),
(c) NRF with P_inf = 0 and lc = 10 H.  Control sections at L/4, L/2, 3L/4 and the outlet are
recorded by ``/TH/SPH_FLOW``.

Departures from the README, for the budget: the channel is L = 5 H long at the default
resolution (H/dx = 10, three flow-through times, flux averaged over the last two) and
L = 10 H for ``--long`` (H/dx = 20, 40, four flow-through times, averaged over the last two).
Truncated-Tait polynomial EOS (radsph.validation.references); the exact state is p = 0,
rho = rho0 for any EOS, so the EOS choice does not move the reference.

Reference (exact): mass rate rho0 U A through every section, A = H x (slab depth); p = 0,
rho = rho0, constant particle count.
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._channel import channel_walls, cross_section, fluid_block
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

NAME = "OB-1"
TITLE = "Uniform plug flow through a free-slip channel"
RESOLUTIONS = {"default": (10,), "long": (20, 40)}  # H / dx
VARIANTS = {"default": ("a", "b", "c"), "long": ("a", "b", "c")}
EXACT = False
RHO0, H, U, C0 = 1000.0, 0.1, 1.0, 10.0
TOLERANCE = {"mass rate": 0.005, "mass drift": 0.01, "mean |p| / (rho U^2/2)": 0.1,
             "rms density deviation": 5e-4, "outlet static p / (rho U^2)": 0.1}


def geometry(resolution: int, long: bool | None = None):
    dx = H / resolution
    long = resolution > RESOLUTIONS["default"][-1] if long is None else long
    L = (10.0 if long else 5.0) * H
    flow_throughs = 4.0 if long else 3.0
    return dx, L, flow_throughs * L / U, (flow_throughs - 2.0) * L / U


def build(resolution: int, variant: str = "a") -> CaseBuilder:
    dx, L, tstop, t_avg = geometry(resolution)
    h = h_of(dx)
    nz = resolution
    mp = RHO0 * dx**3
    eos = water_eos(RHO0, C0)
    b = CaseBuilder(NAME, f"{TITLE}, variant {variant}, H/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", mp, eos, 0.0, AV_WATER)
    dist = DIST_FACTOR * h
    fluid = b.add_particles(1, fluid_block(0.0, L + 2.0 * h, nz, dx))
    channel_walls(b, H, dx, "SLIDE")
    b.add_inivel((U, 0.0, 0.0), b.add_gene_group(fluid, "fluid"))

    fct_u = b.constant_function(U, tstop, "inlet velocity")
    b.add_inlet(1, cross_section(0.0, nz, dx), (1.0, 0.0, 0.0), dx, dist, fct_u, RHO0,
                vn_max=U)
    outlet_sec = cross_section(L, nz, dx)
    if variant == "a":
        fct_p = b.constant_function(0.0, tstop, "outlet pressure")
        out = b.add_outlet(1, outlet_sec, (-1.0, 0.0, 0.0), dx, dist, fct_p=fct_p, scale_p=1.0,
                           title="outlet OUT-p")
    elif variant == "b":
        out = b.add_outlet(1, outlet_sec, (-1.0, 0.0, 0.0), dx, dist, title="outlet OUT-c")
    elif variant == "c":
        out = b.add_nrf(1, outlet_sec, (-1.0, 0.0, 0.0), dx, dist, lc=10.0 * H, p_inf=0.0,
                        title="outlet NRF")
    else:
        raise ValueError(f"OB-1 variant is a, b or c, not {variant!r}")
    sections = {f"x={f:g}L": b.add_section(1, cross_section(f * L, nz, dx), (1.0, 0.0, 0.0), dx,
                                           title=f"section x={f:g}L")
                for f in (0.25, 0.5, 0.75)}
    b.add_th_flow(list(sections.values()) + [out])
    n_seg = NY * nz
    b.add_reserve(1, RESERVE_MARGIN * n_seg * U * tstop / dx + n_seg)
    dt = estimate_dt(h, C0, AV_WATER)
    b.finish(tstop, dt_th=max(dt, tstop / 2000), dt_est=dt, dx=dx, h=h, c0=C0, L=L, H=H,
             t_avg=t_avg, area=H * NY * dx, mp=mp, sections=sections, outlet=out,
             n_layer=n_seg)
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant: str = "a"):
    b = build(resolution, variant)
    return b.write(folder)


def reference(setup: dict | None = None) -> dict:
    setup = setup or build(RESOLUTIONS["default"][0]).meta
    return dict(mdot=RHO0 * U * setup["area"], p=0.0, rho=RHO0,
                M0=setup["n_particles"] * setup["mp"], n_layer=setup["n_layer"],
                variant=setup["variant"],
                curves={"p(x)": dict(x=[0.0, setup["L"]], y=[0.0, 0.0]),
                        "rho(x)": dict(x=[0.0, setup["L"]], y=[RHO0, RHO0])})


def measure(result, setup: dict) -> dict:
    th, L, h, dx = result.th, setup["L"], setup["h"], setup["dx"]
    out: dict = {"curves": {}}
    t = mt.th_time(th)
    flows = mt.th_columns(th, "SPH_FLOW", setup["th"]["SPH_FLOW"], "FLOW")
    t0 = setup["tstop"] - setup["t_avg"]
    rates = {}
    for label, iid in list(setup["sections"].items()) + [("outlet", setup["outlet"])]:
        if int(iid) in flows:
            rates[label] = mt.slope(t, flows[int(iid)], t0, setup["tstop"])
    out["rates"] = rates
    f = mt.active_fields(result.state)
    x = f["x"][:, 0]
    interior = (f["zone"] == 0) & (x > 2 * h) & (x < L - 2 * h)
    out["mass_end"] = float(f["mass"].sum())
    out["n_end"] = int(f["mass"].size)
    out["n_start"] = int(setup["n_particles"])
    out["mean_abs_p"] = float(np.mean(np.abs(f["p"][interior])))
    out["rms_drho"] = mt.rms(f["rho"][interior] / RHO0 - 1.0)
    near_out = (x > L - 3 * h) & (x <= L)
    out["p_outlet"] = float(np.mean(f["p"][near_out])) if near_out.any() else np.nan
    edges = np.arange(0.0, L + dx / 2, dx)
    xc, pm = mt.binned_mean(x, f["p"], edges)
    _, rm = mt.binned_mean(x, f["rho"], edges)
    out["curves"]["p(x)"] = dict(x=xc, y=pm, xlabel="x [m]", ylabel="p [Pa]")
    out["curves"]["rho(x)"] = dict(x=xc, y=rm, xlabel="x [m]", ylabel="rho [kg/m3]")
    return out


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    rows = []
    for label, rate in measured["rates"].items():
        rows.append(mt.rel_row(f"mass rate {label}", ref["mdot"], rate, TOLERANCE["mass rate"]))
    if not measured["rates"]:
        rows.append(mt.missing_row("mass rate", "no SPH_FLOW columns in the time history"))
    # README: |M(t) - M0| < 1 %, "at least one layer of particles"
    layer = ref["n_layer"] * ref["M0"] / measured["n_start"]
    rows.append(mt.rel_row("active mass at end", ref["M0"], measured["mass_end"],
                           max(TOLERANCE["mass drift"], layer / ref["M0"]),
                           "tolerance max(1 %, one layer)"))
    dn = measured["n_end"] - measured["n_start"]
    rows.append(mt.Row("particle count change", 0.0, dn, abs(dn), ref["n_layer"],
                       abs(dn) <= ref["n_layer"], "abs", "tolerance: one injection layer"))
    q = 0.5 * RHO0 * U**2
    rows.append(mt.bound_row("mean |p| / (rho U^2/2)", measured["mean_abs_p"] / q,
                             TOLERANCE["mean |p| / (rho U^2/2)"]))
    rows.append(mt.bound_row("rms density deviation", measured["rms_drho"],
                             TOLERANCE["rms density deviation"]))
    if ref["variant"] == "c":
        rows.append(mt.bound_row("outlet static p / (rho U^2)",
                                 measured["p_outlet"] / (RHO0 * U**2),
                                 TOLERANCE["outlet static p / (rho U^2)"]))
    return rows
