"""OB-8a: planar jet impinging normally on a flat plate (IN, OUT-c, free-streamline reference).

Set-up after shared/cases/README.md OB-8 (DualSPHysics ``08_ImpingingJet`` geometry): jet
thickness b = 0.03 m, V = 20 m/s, inlet 4 b above the plate (quads of side dx, normal -z),
plate = ``/SPHBCS/SLIDE`` plane z = 0, OUT-c outlets (``fct_IDP = 0``) at x = +-6.7 b across
the sheets (z in [0, 2 b]), rho0 = 1000, c0 = 230 m/s, inviscid, **g = 0** (the README's choice
for the exact Cp comparison).  The domain starts empty.  Quasi-2-D slab of NY layers.

Two variants of the outlets: **OUT-c** (``fct_IDP = 0``, the README's choice: each zone
particle takes the pressure of its nearest upstream particle) and **OUT-p** (the ambient
pressure 0 of the free sheet imposed).  Measured at b/dx = 10 (session 4): with OUT-c the
sheet slows from 19.3 to 12.7-15.5 m/s over the last b before the outlets, thickens and
splashes upwards (w up to +30 m/s, particles at Pmin; whole-plate force +37 %, right flux
-3.4 %, stagnation Cp 0.940): the acoustic noise of the sheet (p +-50-300 kPa against
q = 200 kPa) is copied from one particle into the whole zone, whose density then drifts by
+-2 %.  With OUT-p the sheet runs at 19.3 m/s up to the outlets, 0.5 b thick: stagnation Cp
0.993, fluxes within 1.2 %, force +11.5 % (from the stagnation region; without the Pmin
cut-off +17.7 %), and the run takes 3,675 cycles instead of 4,889.  Those OUT-c figures
are Radioss' rule, the zone copying one particle's pressure.  Since session 19 the zone
takes the Shepard mean of the pressure around that particle
(docs/differences_from_radioss.md), which removes the feedback: at b/dx = 10 the
pressures before the outlets stay within +-0.3 q, and the plate's reaction is +0.15 %.

Reference (exact, ``data/analytic/jet_normal_plate_pressure.csv``): Cp(x/b) = 1 - s^2 along the
plate, stagnation Cp = 1, force per unit width F = rho V^2 b, flux split Q/2 per side.

Measured over the last 10 b/V, as the README asks for the force.  The force is the plate's
reaction, the time history ``SPHBCS/<plate>/FZ`` (the pair forces between the particles and
the plate's ghosts, pressure and artificial viscosity, as impulse over time) averaged over
the window: with OUT-p at b/dx = 10 it is 11,998 N/m against rho V^2 b = 12,000 (0.02 %).
The plate pressure and the stagnation Cp are means over the animation frames of the window
(``FRAMES_PER_WINDOW``; a single state carries the acoustic noise of the impact).  Session
18: the plate pressure is the force the plate takes per unit area, as a pressure tap reads
it: the plate's share of ``/ANIM/VECT/CONT`` (the normal part of the ghost forces on each
particle) summed over the particles of a probe |x' - x| < 2 h (the README's probe of
radius 2 h for the stagnation pressure), over the probe's area 4 h times the slab's width,
at x = k dx; the stagnation Cp is the probe at x = 0.  Summed over the particles, that
force is the plate's reaction of the frame's cycle.  The
particles' own pressure near the wall, the measure of sessions 4-17, is kept in info
rows: the first layer (z < dx) in x-bins and the particles within 2 h of the stagnation
point.  Its integral is 13-14 % above rho V^2 b at b/dx = 10, 20 and 30 while the
reaction is exact: the first layer's pressure is noisy from particle to particle (-0.5 q
to 3 q in one state, q = rho V^2 / 2; a few particles stretched to rho = 940 are cut at
Pmin = -0.5 q), and the cut-off and the convex EOS raise the mean of the layer above the
pressure that carries the jet (along the axis, p + rho |v|^2 / 2 stays within 3 % of q
down to z = 0.3 b and reaches 1.13 q in the first layer; session 9).  The flux split comes from
the outlet ``/TH/SPH_FLOW`` rates over the same window.  The Cp tolerance (0.05) is stated
for b/dx >= 30 and only applied there.  Without frames (a result with no output folder) the
final state's particle pressure is used and the plate-pressure rows fail, as the force row
does without the SPHBCS time history.
"""

from __future__ import annotations

import numpy as np

from radsph.validation import metrics as mt
from radsph.validation.cases._common import (
    AV_WATER,
    DIST_FACTOR,
    NY,
    RESERVE_MARGIN,
    CaseBuilder,
    centres,
    estimate_dt,
    grid,
    h_of,
    injection_frame_schedule,
)
from radsph.validation.references import jet_plate_table, water_eos

NAME = "OB-8"
TITLE = "Planar jet on a normal flat plate"
RESOLUTIONS = {"default": (10,), "long": (20, 30)}  # b / dx
# outlet type: "OUT-c" (fct_IDP = 0, the README's) or "OUT-p" (imposed ambient pressure 0)
VARIANTS = {"default": ("OUT-c", "OUT-p"), "long": ("OUT-c", "OUT-p")}
EXACT = False
RHO0, B, V, C0 = 1000.0, 0.03, 20.0, 230.0
Z_IN = 4 * B
# Pmin = -1 atm (gauge): a free jet in air cannot be stretched below vacuum.  Without the
# cut-off the sheet running into an OUT-c outlet goes into tension (-7 MPa), the tension
# pulls the fluid into the outlet faster and faster and the run stops (ERROR 174).
P_MIN = -1.0e5
# animation frames over the averaging window 10 b/V (the acoustic period of the sheet
# thickness, 2 b/c0, is 0.03 b/V: the frames sample the noise, they do not resolve it);
# about 100, the frame_schedule
FRAMES_PER_WINDOW = 100
LAYER_PANEL = "Cp(x/b), first particle layer (info)"
TOLERANCE = {"force": 0.02, "stagnation Cp": 0.05, "Cp": 0.05, "flux split": 0.02}


def frame_schedule(dx: float, t_window: float) -> tuple[float, int]:
    """``(anim_dt, n)``: n frames every ``anim_dt`` [s] over about ``t_window``, the last at
    the end of the run, each phase of the injection (period ``dx / V``) once
    (``injection_frame_schedule``, as OB-5's), about ``FRAMES_PER_WINDOW`` of them."""
    return injection_frame_schedule(dx / V, t_window, FRAMES_PER_WINDOW)


def build(resolution: int, variant="OUT-c") -> CaseBuilder:
    variant = variant or "OUT-c"
    if variant not in ("OUT-c", "OUT-p"):
        raise ValueError(f"OB-8 variant is OUT-c or OUT-p, not {variant!r}")
    dx = B / resolution
    h = h_of(dx)
    nb = resolution
    X = round(6.7 * B / dx) * dx
    tstop = (Z_IN + 2 * X) / V + 10 * B / V
    b = CaseBuilder(NAME, f"{TITLE}, {variant}, b/dx = {resolution}", resolution, variant)
    b.add_part(1, "water", RHO0 * dx**3, water_eos(RHO0, C0), 0.0, AV_WATER, pmin=P_MIN)
    b.add_slab_planes(NY * dx)
    plate = b.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), "SLIDE", "plate z=0")
    dist = DIST_FACTOR * h
    fct_v = b.constant_function(V, tstop, "jet velocity")
    inlet = grid(centres(-0.5 * B, nb, dx), centres(0.0, NY, dx), [Z_IN])
    b.add_inlet(1, inlet, (0.0, 0.0, -1.0), dx, dist, fct_v, RHO0, title="jet inlet",
                vn_max=V)
    # the outlets span z in [0, 2b], four times the ideal sheet (b/2): spray thrown
    # above a sheet of height b escaped past x = +-X and, stretched to the Pmin
    # cut-off, a cavitated droplet (rho 270) reached 380 m/s and set the time step
    sheet = lambda x: grid([x], centres(0.0, NY, dx), centres(0.0, 2 * nb, dx))  # noqa: E731
    kw = {}
    if variant == "OUT-p":   # the sheets leave at the ambient pressure of the free jet
        kw = dict(fct_p=b.constant_function(0.0, tstop, "outlet pressure"), scale_p=1.0)
    right = b.add_outlet(1, sheet(X), (-1.0, 0.0, 0.0), dx, dist, title="outlet x=+X", **kw)
    left = b.add_outlet(1, sheet(-X), (1.0, 0.0, 0.0), dx, dist, title="outlet x=-X", **kw)
    b.add_th_flow([right, left])
    n_seg = nb * NY
    n_inj = n_seg * V * tstop / dx
    b.add_reserve(1, RESERVE_MARGIN * n_inj + n_seg)
    dt = estimate_dt(h, C0, AV_WATER)
    n_steady = int((Z_IN * B + 2 * X * 0.5 * B) / dx**2 * NY)
    anim_dt, n_frames = frame_schedule(dx, 10 * B / V)
    b.finish(tstop, dt_th=max(dt, tstop / 2000), dt_est=dt, anim_dt=anim_dt,
             anim_start=tstop - (n_frames - 1) * anim_dt, n_frames=n_frames,
             n_max=n_steady, dx=dx, h=h, c0=C0,
             b=B, V=V, X=X, t_avg=10 * B / V, width=NY * dx, outlets=dict(right=right, left=left),
             plate=plate, anim_vectors=("VEL", "CONT"))
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant="OUT-c"):
    return build(resolution, variant).write(folder)


def reference(setup: dict | None = None) -> dict:
    s = setup or build(RESOLUTIONS["default"][0]).meta
    tab = jet_plate_table()
    xb = np.concatenate([-tab["x_over_b"][::-1], tab["x_over_b"][1:]])
    cp = np.concatenate([tab["Cp"][::-1], tab["Cp"][1:]])
    return dict(force=RHO0 * V**2 * B, cp_stag=1.0, xb=xb, cp=cp,
                half_rate=0.5 * RHO0 * V * B * s["width"], b_over_dx=s["resolution"],
                curves={"Cp(x/b)": dict(x=xb, y=cp), LAYER_PANEL: dict(x=xb, y=cp)})


def measure(result, setup: dict) -> dict:
    dx, h, X = setup["dx"], setup["h"], setup["X"]
    q = 0.5 * RHO0 * V**2
    t0 = setup["tstop"] - setup["t_avg"]   # the time-history window, 10 b/V
    t_frames = setup["anim_start"] - 0.5 * setup["anim_dt"]   # the n frames of the schedule
    frames = [(fr["x"], fr["P"], fr["CONT"])
              for fr in mt.animation_frames(result, t_frames, ("P", "CONT"))]
    if not frames:   # no frame: the final state's pressure, no wall force (the rows fail)
        f = mt.active_fields(result.state)
        frames = [(f["x"], f["p"], np.full_like(f["x"], np.nan))]
    edges = np.arange(-X, X + dx / 2, dx)
    k_max = int(np.floor((X - 2 * h) / dx))
    xc = dx * np.arange(-k_max, k_max + 1)   # probe centres, x = 0 among them
    pw = plate_pressure(frames, xc, 2 * h, setup["width"])
    _, pm = mt.binned_frame_mean(((x3[x3[:, 2] < dx, 0], p[x3[:, 2] < dx])   # first layer
                                  for x3, p, _ in frames), edges)
    stag_layer = []
    for x3, p, _ in frames:   # each frame weighs the same
        near = (np.abs(x3[:, 0]) < 2 * h) & (x3[:, 2] < 2 * h)
        if near.any():
            stag_layer.append(float(np.mean(p[near])))
    ok = np.isfinite(pw)
    ok1 = np.isfinite(pm)
    xl = 0.5 * (edges[1:] + edges[:-1])
    out: dict = dict(curves={"Cp(x/b)": dict(x=xc[ok] / B, y=pw[ok] / q, xlabel="x / b",
                                             ylabel="Cp"),
                             LAYER_PANEL: dict(x=xl[ok1] / B, y=pm[ok1] / q, xlabel="x / b",
                                               ylabel="Cp of the first particle layer")},
                     n_frames=len(frames))
    out["xb"], out["cp"] = xc[ok] / B, pw[ok] / q
    out["xb_layer"], out["cp_layer"] = xl[ok1] / B, pm[ok1] / q
    out["force_p"] = float(np.sum(pm[ok1]) * dx)
    inner = ok1 & (np.abs(xl) <= 5.0 * B)   # the exact Cp is below 1e-4 beyond 5 b
    out["force_p_inner"] = float(np.sum(pm[inner]) * dx)
    out["cp_stag"] = float(pw[k_max] / q)   # the probe at x = 0
    out["cp_stag_layer"] = float(np.mean(stag_layer) / q) if stag_layer else np.nan
    th = result.th
    t = mt.th_time(th)
    fz = th.get(f"SPHBCS/{setup['plate']}/FZ") if th and "plate" in setup else None
    # the plate's reaction: minus its z force, per unit width (NaN, a failed row, without
    # the time history)
    out["force"] = (-interval_mean(t, np.asarray(fz, float), t0, setup["tstop"])
                    / setup["width"]) if fz is not None else float("nan")
    flows = mt.th_columns(th, "SPH_FLOW", setup["th"]["SPH_FLOW"], "FLOW")
    out["rates"] = {k: mt.slope(t, flows[int(i)], t0, setup["tstop"])
                    for k, i in setup["outlets"].items() if int(i) in flows}
    return out


def plate_pressure(frames, centres: np.ndarray, radius: float, width: float) -> np.ndarray:
    """Pressure on the plate [Pa] read by probes of half-width ``radius`` at x = ``centres``,
    mean over the frames: the plate's normal force on the particles with
    |x - centre| < radius (``CONT`` z, ``/ANIM/VECT/CONT``) over the probe's area
    ``2 radius width``.  NaN when a frame has no ``CONT``."""
    total = np.zeros(centres.size)
    for x3, _, cont in frames:
        order = np.argsort(x3[:, 0], kind="stable")
        xs = x3[order, 0]
        csum = np.concatenate([[0.0], np.cumsum(cont[order, 2])])
        lo = np.searchsorted(xs, centres - radius, side="right")
        hi = np.searchsorted(xs, centres + radius, side="left")
        total += csum[hi] - csum[lo]
    return total / (len(frames) * 2.0 * radius * width)


def interval_mean(t: np.ndarray, values: np.ndarray, t0: float, t1: float) -> float:
    """Mean over (t0, t1] of a time history whose record k holds the mean over
    (t_{k-1}, t_k] (the ``SPHBCS`` force columns): the records weighted by their
    intervals."""
    if t.size < 2:
        return float("nan")
    dt = np.diff(t)
    keep = (t[1:] > t0) & (t[1:] <= t1 * (1 + 1e-12)) & (dt > 0)
    if not keep.any():
        return float("nan")
    return float(np.sum(values[1:][keep] * dt[keep]) / np.sum(dt[keep]))


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    n = measured.get("n_frames", 1)
    avg = f"mean of {n} frames over the last 10 b/V" if n > 1 else "final state"
    wall = "plate pressure (CONT), "
    rows = [mt.rel_row("force per unit width [N/m]", ref["force"], measured["force"],
                       TOLERANCE["force"], "plate reaction (SPHBCS FZ), mean over the last "
                       "10 b/V"),
            mt.rel_row("stagnation Cp", 1.0, measured["cp_stag"], TOLERANCE["stagnation Cp"],
                       wall + "|x| < 2 h, " + avg)]
    for key, label, note in (
            ("cp_stag_layer", "stagnation Cp of the particles within 2 h",
             "reported only: the noisy near-wall particle pressure, " + avg),
            ("force_p", "force per unit width from the first-layer pressure [N/m]",
             "reported only: the noisy first-layer pressure, " + avg),
            ("force_p_inner", "the same, |x/b| <= 5 [N/m]",
             "reported only: the plate ends near the outlets left out")):
        if key in measured:
            r = ref["force"] if key.startswith("force") else 1.0
            row = mt.rel_row(label, r, measured[key], np.nan)
            row.passed, row.note = True, note
            rows.append(row)
    err = cp_error(measured["xb"], measured["cp"], ref)
    label = "max |Cp error|, |x/b| <= 3"
    if ref["b_over_dx"] >= 30:
        rows.append(mt.norm_row(label, err, TOLERANCE["Cp"]))
        rows[-1].note = wall + avg
    else:
        rows.append(mt.Row(label, 0.0, err, err, np.nan, True, "norm",
                           "reported only (tolerance stated for b/dx >= 30); " + wall + avg))
    if "cp_layer" in measured:
        err1 = cp_error(measured["xb_layer"], measured["cp_layer"], ref)
        rows.append(mt.Row("the same, first-layer particle pressure", 0.0, err1, err1, np.nan,
                           True, "norm", "reported only: the noisy first-layer pressure"))
    for k, rate in measured["rates"].items():
        rows.append(mt.rel_row(f"flux {k} outlet", ref["half_rate"], rate,
                               TOLERANCE["flux split"]))
    return rows


def cp_error(xb: np.ndarray, cp: np.ndarray, ref: dict) -> float:
    """max |Cp - Cp_exact| over the bins with |x/b| <= 3 (NaN without any)."""
    keep = np.abs(xb) <= 3.0
    if not keep.any():
        return float("nan")
    return float(np.max(np.abs(cp[keep] - np.interp(xb[keep], ref["xb"], ref["cp"]))))
