"""OB-5a: Poiseuille flow between no-slip walls, uniform velocity inlet, pressure outlet.

Set-up (shared/cases/README.md OB-5a): H = 0.1 m, rho0 = 1000, mean velocity U = 1 m/s,
c0 = 10 u_max = 15 m/s, ``/SPHBCS/TIED`` walls at z = 0 and z = H, IN at x = 0 (uniform Vn = U,
rho0), OUT-p with p = 0 at x = L, fluid initially at U everywhere.  Re = U H / nu = 50
(nu = 2e-3; the README allows 50 to 100): the Durst et al. entrance length is then
L_e = H (0.631 / (1 + 0.044 Re) + 0.0442 Re) = 2.41 H, so the developed window
[1.2 L_e + 0.5 H, L - 1.5 H] fits a channel of L = 6 H (default, H/dx = 10) and 8 H (--long,
H/dx = 12 and 20).  Run for two (default) or three (--long) flow-through times, then
``WINDOWS`` - 1 more over which the steady quantities are averaged.

Reference (exact, developed flow): u(z) = 6 U (z/H)(1 - z/H), dp/dx = -12 mu U / H^2
(-2400 Pa/m here), mass rate rho0 U A at every section.  The measured profile is the
cross-section average of u in z-bins of width dx over the developed window, compared with
the same average of the exact u(z_i) at the particles' own positions (``profile_errors``;
session 16: the bins' centres are not where the particles are); dp/dx the slope of the
section-averaged pressure over the same window.  Both are steady quantities: they are
averaged over the animation frames of the last flow-through time L/U (the window of the mass
rates), ``FRAMES_PER_FLOW_THROUGH`` frames.  A single state is dominated by the acoustic
standing wave of the weakly compressible fluid (period 2 L/c0 = 0.08 s at L = 6 H): at
H/dx = 10 the window slope of one state swung between +26,000 and -29,000 Pa/m about a mean
of -2,900 Pa/m.  Without frames (a result with no output folder) the final state is used.

Why the profile is too flat (session 4, H/dx = 10, L2 0.078, u_c 1.38, wall row 0.42
against 0.29): the profile is steady for x > 1.5 H (u_c 1.38-1.41 in every 0.5 H slice), so
it is not the entrance length.  The fluid that went through the inlet's entrance region is
disordered (rows 0.2-0.3 dx wide, rms w 0.05-0.09 m/s born at x < 0.1 m and carried
downstream at U); the initial lattice fluid passes through the developed profile while it
is still there.  Tried, each at H/dx = 10 (L2): artificial viscosity off 0.088, c0 = 30
0.089, Order 0 0.075 (interior rows right, wall rows fast, dp/dx doubled), Order 1 stops,
an ambient pressure of 5 / 20 kPa 0.106 / 0.198 (flatter), -0.8 kPa 0.094, a Shepard
density re-initialisation every 20 cycles 0.078, Morris force corrected for the first
moment sum K x_ij 0.076, the ghost velocity replaced by the exact parabola 0.094, particle
shifting 0.075: none converges the profile.  On the disordered positions of a run, with
the exact parabola imposed, the Morris force of the rows within 2 h of a wall is 0.45-0.73
of mu u'' (0.96-0.98 in the middle rows), but correcting that static error does not move
the dynamic profile.

Session 5: the wall layer that is too fast keeps the same physical thickness, about
0.2 H, at every resolution (rows within 0.02 m of a wall: u/u_exact 1.47 and 1.09 at
H/dx = 10; 1.54, 1.17, 1.04 at 12; 1.57, 1.36, 1.17, 1.05 at 20), so it is not a layer of
a few h.  The pressure in that layer is higher than in the core by 170 Pa (H/dx = 10),
300 Pa (12) and 270 Pa (20), although a developed flow has no pressure across the
channel.  Order 0 (the Radioss default for a blank field) makes the core right (0.98-1.0
of the exact profile) but the wall rows faster (1.58 at H/dx = 12) and the near-wall
pressure excess larger (+400 Pa): L2 0.075 at H/dx = 10, 0.090 at 12 (Order -1: 0.078 and
0.078).  The excess is made at the inlet: at H/dx = 20 the wall row is 412 Pa above the
centre at x = 0.02-0.06 m, just after the zone (where the wall row has slowed from the
imposed U to 0.49 m/s), and 230-360 Pa above it all the way to x = 0.65 m: the compression
of the wall rows that the uniform inlet velocity forces, kept by the parallel flow
(div v = 0).  Started from the exact parabola (one /INIVEL group per lattice row, H/dx =
10), the window keeps u_c = 1.43-1.51 and the wall row at 0.28-0.31 m/s until the
transverse noise of the inlet's entrance flow arrives with the core fluid (t = 0.225 s,
rms w 0.01 -> 0.06 m/s); the wall row then goes to 0.39-0.46 and the final L2 is 0.081.
An inlet density matched to the inlet pressure (+1,900 Pa) changes nothing (L2 0.080).

Session 7: why the injected fluid must mix.  A uniform inlet with equal segments injects
the same flux through every lattice row.  Steady 2-D flow keeps the flux between the wall
and a streamline, so the fluid that enters below height zeta ends below z, with
U zeta = int_0^z u dz, zeta = H (3 s^2 - 2 s^3), s = z / H.  The fluid of the first inlet
row (0 to dx) therefore spreads over the first 3.4 dx of the developed flow, that of the
middle rows over 0.67 dx each: the particles of a row cannot stay a row, they have to
cross into the next ones, and that crossing is the transverse noise above.  Tried at
H/dx = 10: inlet segments whose z edges are the inlet heights zeta(k dx) of the developed
rows' edges (each segment injects the flux of one developed row, 0.28 dx wide at the walls
and 1.48 dx in the middle, so the injected rows are 0.28 dx x 3.6 dx apart at the walls):
the arrangement is then so anisotropic at the inlet that the pressure swings by 10-20 kPa
(against 3 kPa across the channel) and the run stops at t = 0.70 s (ERROR 174, a null
diameter after the Lneigh reduction).  Not kept.

Session 8: h = 1.3 dx written in /PROP/SPH (``H_OVER_DX``; blank gave the Radioss default
1.12 dx).  Under the channel's pressure (p / (rho c0^2) up to 0.009) the cubic lattice that
the inlet injects is linearly unstable, some 200 growths per second at H/dx = 20 with the
default h and ten times fewer at 1.3 dx, where that lattice is least unstable
(radsph.validation.lattice_stability; C-1's docstring).  Profile L2: 0.0709 / 0.0576 /
0.0364 at H/dx = 10 / 12 / 20 (0.077 / 0.078 / 0.071 at the default h): order 0.90 between
12 and 20; u_c 1.417 / 1.433 / 1.461.  dp/dx gets worse: -2028 / -2959 / -3080 Pa/m
(-15 / +23 / +28 %; -2443, +1.8 %, at 20 with the default h).

Session 12: the SPH pressure force is not spread evenly across the channel.  Over the
frames of the last L/U at H/dx = 10 it is 10,300 and 9,500 N/m^3 on the two wall rows and
240-280 on the centre rows, for a mean of 3,000 (the measured slope): the sheared
arrangement's zeroth moment sum_j V_j dW/dx_i is -0.95 1/m on the wall rows and +0.33 in
the centre, so the absolute pressure pushes the wall rows forward and the core back, and
the pressure differences add to it on the wall rows.  The wall rows run at 1.5 times the
exact velocity and their shear sets the gradient (validation/FINDINGS.md, OB-5).  Order 1
runs through at 10 but overcorrects (wall rows 0.86 of exact, dp/dx +77 %).  --long now
adds H/dx = 40 (the README's resolution for the profile tolerance): L2 0.0600 / 0.0356 /
0.0306 and dp/dx +30 / +26 / +16 % at 12 / 20 / 40, order 0.22 between 20 and 40.  Beyond
0.05 H from the walls the profiles at 20 and 40 agree to 1 %: a wall layer 0.2 H thick too
fast, the core 2.5 % slow; it has converged to the wrong profile.

Session 14: the variant ``shift`` adds ``/SPH/SHIFT`` (A = SHIFT_A; a radsph extension,
physics/shifting.py) to the same deck.  Profile L2 0.0377 / 0.0341 / 0.0089 at H/dx = 10 /
12 / 20 (order 2.6 between 12 and 20), u_c 1.462 / 1.487 / 1.493: the wall layer is gone,
which confirms the particle arrangement as the cause.  dp/dx +1.2 / +3.8 / +12.8 %: the
shift's velocity transfer is not momentum-conserving (validation/FINDINGS.md, OB-5).

Session 15: the profile is compared with the exact one at the slab centres, but next to the
walls the particles keep rows that stand up to 0.18 dx off those centres, and the slope of
the profile turns the offset into an apparent error (up to 0.03 m/s at H/dx = 20).  Taken
at the particles' own positions (``python -m radsph.validation.profile_at_particles``) the
shift variant's error at 20 is 0.0117 with A = 0.01 and 0.0034 with A = 0.05, against 0.0089
and 0.0167 here: the measure is to change to the particles' positions in a session that can
make OB-5 again at every resolution (FINDINGS.md).

Session 16: the report's profile row is the error at the particles' own positions (the
slab-centre value stays in its note), and SHIFT_A = 0.05 (A = 0.01 before): every OB-5 run
made again.  Shift: profile L2 0.0096 / 0.0069 / 0.0034 / 0.0012 at H/dx = 10 / 12 / 20 /
40 (order 1.41 from 12 to 20, 1.53 from 20 to 40), dp/dx -44 / +2.3 / +13.4 / +3.4 %, the
pressure along the channel carrying a ripple of 15 dx that stands still
(validation/FINDINGS.md, OB-5, session 16).

Session 17: that ripple is the sound the inlet makes, one small pressure wave per injected
layer (period T = dx / U, wavelength (c0 + U) T = 16 dx), seen by frames taken every
L / (40 U) = 4 T at H/dx = 20 and 8 T at 40: at one phase of the wave, so that their mean
kept it (at 12 the interval is 2.4 T, five phases, and the mean cancelled it).  With the
same run at 20 (shifting), 40 frames every 3.025 T, one per phase k/40, give dp/dx -2442
Pa/m (+1.8 %; ripple rms 4 Pa) where 41 frames every 4 T give -2749 (+14.5 %, 110 Pa).
The frames are now taken every T (m + 1/n) (``frame_schedule``) and the runs end on the
last of the n frames averaged.

Session 23: one window of L/U is too short for the shifted scheme's dp/dx.  The same deck
run for six windows (``python -m radsph.validation.window_scatter``) gives window values
that scatter by 4.9 % (H/dx = 10) and 4.2 % (20) of the exact gradient, swinging with a
period of about 2 L/U, so a single window's +9.9 % (10) or +5.5 % (20) is noise: the
six-window means are +2.3 % and +2.1 % (validation/FINDINGS.md, OB-5).  The Radioss
scheme's excess is a bias (+16.5 % at 20, window scatter 0.6 %).

Session 24: the runs at H/dx = 10, 12 and 20 go on for ``WINDOWS`` = 6 windows of L/U
after the warm-up; dp/dx is the mean of the six windows' slopes, its note gives each
window's value and their scatter, and the profile and mass rates are means over the six
windows.  At 40 the run keeps one window (its scatter was 0.4 % in the Radioss scheme, and
six windows would take some 4 h per run on the 2-core machine).
"""

from __future__ import annotations

import numpy as np

from radsph.validation import deckwriter as dw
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
    injection_frame_schedule,
)
from radsph.validation.references import water_eos

NAME = "OB-5"
TITLE = "Poiseuille flow with inlet and outlet"
# H / dx.  The README asks for 20, 40, 80 and states the profile tolerance at 40; --long
# runs 12, 20 and 40 on the 8 H channel (40: about 1.5 h on the 2-core machine; 80 would
# be 8 times that).
RESOLUTIONS = {"default": (10,), "long": (12, 20, 40)}
# smoothing length over dx written in /PROP/SPH (None: blank, the Radioss default 1.12 dx);
# 1.3: the least unstable h of the cubic lattice under pressure (session 8, docstring)
H_OVER_DX = 1.3
# None: the Radioss scheme; "shift": the same deck with /SPH/SHIFT (a radsph extension,
# physics/shifting.py) of coefficient SHIFT_A
VARIANTS = {"default": (None, "shift"), "long": (None, "shift")}
SHIFT_A = 0.05
EXACT = True
CONVERGENCE = "profile L2 error"
RHO0, H, U, RE = 1000.0, 0.1, 1.0, 50.0
NU = U * H / RE
C0 = 15.0
START = {"inivel": True, "ramp": 0.0}   # start-up: fluid at U at t = 0; ramp time in H/U
TOLERANCE = {"profile L2 error": 0.02, "dp/dx": 0.03, "mass rate": 0.005}
# animation frames per flow-through time L/U, about: 40 sample the acoustic period 2 L/c0
# about 5 times (L/U / 40 against 2 L/c0 = 0.13 L/U) and the mean spans 7.5 periods; their
# phases against the injection period are spread evenly (``frame_schedule``)
FRAMES_PER_FLOW_THROUGH = 40
# averaging windows of L/U after the warm-up, per H/dx: one window's dp/dx scatters by 4-5 %
# at 10 and 20 in the shifted scheme, with a period of about 2 L/U (session 23), so three
# periods are averaged; 40: one window (scatter 0.4 % in the Radioss scheme; -0.3 % and
# +2.4 % in the first two windows of the shifted scheme, session 24)
WINDOWS = {10: 6, 12: 6, 20: 6, 40: 1}


def frame_schedule(dx: float, t_flow: float) -> tuple[float, int]:
    """``(anim_dt, n)``: the interval [s] and the number of the animation frames that are
    averaged, over about ``t_flow``.  The inlet injects one layer every ``T = dx / U`` and
    the pressure carries the sound that this radiates, of wavelength (c0 + U) dx / U,
    16 dx here.  Frames at a whole multiple of ``T`` see it at one phase, standing still
    (session 17, module docstring); ``injection_frame_schedule`` spreads them over every
    phase, about 40 per ``t_flow``."""
    return injection_frame_schedule(dx / U, t_flow, FRAMES_PER_FLOW_THROUGH)


def entrance_length() -> float:
    return H * (0.631 / (1 + 0.044 * RE) + 0.0442 * RE)


def build(resolution: int, variant=None, windows: int | None = None) -> CaseBuilder:
    """The deck at H/dx = ``resolution``; ``windows`` (default ``WINDOWS``) averaging
    windows of L/U follow the warm-up of two (default) or three (--long) L/U."""
    windows = WINDOWS.get(resolution, 1) if windows is None else int(windows)
    dx = H / resolution
    h = H_OVER_DX * dx if H_OVER_DX else h_of(dx)
    nz = resolution
    long = resolution > RESOLUTIONS["default"][-1]
    L = (8.0 if long else 6.0) * H
    anim_dt, n_frames = frame_schedule(dx, L / U)
    # the last of the n frames at the end of the run (the end a whole number of intervals),
    # then windows - 1 more windows of n intervals
    tstop = (np.ceil((3.0 if long else 2.0) * L / U / anim_dt)
             + (windows - 1) * n_frames) * anim_dt
    mp = RHO0 * dx**3
    shifted = variant == "shift"
    title = f"{TITLE}, H/dx = {resolution}" + (f", /SPH/SHIFT A = {SHIFT_A:g}" if shifted else "")
    b = CaseBuilder(NAME, title, resolution, variant)
    b.add_part(1, "water", mp, water_eos(RHO0, C0), NU, AV_WATER, h=h if H_OVER_DX else 0.0)
    if shifted:
        b.blocks.append(dw.sph_shift(SHIFT_A))
    fluid = b.add_particles(1, fluid_block(0.0, L + 2 * h, nz, dx))
    channel_walls(b, H, dx, "TIED")
    if START["inivel"]:
        b.add_inivel((U, 0.0, 0.0), b.add_gene_group(fluid, "fluid"))
    dist = DIST_FACTOR * h
    t_ramp = START["ramp"] * H / U
    if t_ramp > 0.0:
        tr = np.linspace(0.0, t_ramp, 9)
        fct_u = b.add_function(list(tr) + [10.0 * tstop],
                               list(U * np.sin(0.5 * np.pi * tr / t_ramp) ** 2) + [U],
                               "inlet velocity (ramp)")
    else:
        fct_u = b.constant_function(U, tstop, "inlet velocity")
    b.add_inlet(1, cross_section(0.0, nz, dx), (1.0, 0.0, 0.0), dx, dist, fct_u, RHO0,
                vn_max=U)
    fct_p = b.constant_function(0.0, tstop, "outlet pressure")
    out = b.add_outlet(1, cross_section(L, nz, dx), (-1.0, 0.0, 0.0), dx, dist, fct_p=fct_p,
                       scale_p=1.0)
    sections = {f"x={f:g}L": b.add_section(1, cross_section(f * L, nz, dx), (1.0, 0.0, 0.0),
                                           dx, title=f"section x={f:g}L")
                for f in (0.25, 0.5, 0.75)}
    b.add_th_flow(list(sections.values()) + [out])
    n_seg = NY * nz
    b.add_reserve(1, RESERVE_MARGIN * n_seg * U * tstop / dx + n_seg)
    dt = estimate_dt(h, C0, AV_WATER, NU)
    window = (1.2 * entrance_length() + 0.5 * H, L - 1.5 * H)
    t_avg = n_frames * anim_dt
    b.finish(tstop, dt_th=max(dt, tstop / 2000), dt_est=dt,
             anim_dt=anim_dt, dx=dx, h=h, c0=C0, L=L, H=H, nu=NU, window=window,
             t_avg=t_avg, n_frames=n_frames, n_windows=windows, area=H * NY * dx, sections=sections,
             outlet=out)
    return b


def write_deck(folder, resolution: int = RESOLUTIONS["default"][0], variant=None):
    return build(resolution, variant).write(folder)


def profile(z):
    z = np.asarray(z, float)
    return 6.0 * U * (z / H) * (1.0 - z / H)


def reference(setup: dict | None = None) -> dict:
    s = setup or build(RESOLUTIONS["default"][0]).meta
    z = np.linspace(0.0, H, 101)
    return dict(dpdx=-12.0 * RHO0 * NU * U / H**2, mdot=RHO0 * U * s["area"], u_c=1.5 * U,
                curves={"u(z)": dict(x=z, y=profile(z))})


def window_frames(result, setup: dict) -> list[tuple[dict, np.ndarray]]:
    """``(frame, rows)`` per averaged frame of every window (``_frames``): ``rows`` marks
    its particles in the developed window, outside the inlet and outlet zones, where the
    profile and dp/dx are measured."""
    lo, hi = setup["window"]
    return [(fr, (fr["x"][:, 0] > lo) & (fr["x"][:, 0] < hi) & (fr["zone"] == 0))
            for fr in _frames(result, setup)]


def _frames(result, setup: dict) -> list[dict]:
    """Particle fields (x, u, p, zone) of the animation frames of the last ``n_windows``
    windows (those after ``tstop - n_windows t_avg``: ``frame_schedule``), or of the final
    state when the run left no frames."""
    start = setup["tstop"] - averaged_time(setup) + 0.5 * setup["anim_dt"]
    frames = [dict(t=fr["t"], x=fr["x"], u=fr["VEL"][:, 0], p=fr["P"], zone=fr["ZONE"])
              for fr in mt.animation_frames(result, start, ("VEL", "P", "ZONE"))]
    if not frames and getattr(result, "state", None) is not None:
        f = mt.active_fields(result.state)
        frames.append(dict(t=np.nan, x=f["x"], u=f["v"][:, 0], p=f["p"], zone=f["zone"]))
    return frames


def averaged_time(setup: dict) -> float:
    """[s] the time the measure averages over, ``n_windows`` windows of ``t_avg``."""
    return setup.get("n_windows", 1) * setup["t_avg"]


def window_of(t: float, setup: dict) -> int:
    """The averaging window (0 the first) of a frame at time ``t`` [s]: window k holds the
    frames k n + 1 to (k + 1) n after ``tstop - n_windows t_avg``; the final state (t NaN)
    is window 0."""
    n_win = setup.get("n_windows", 1)
    if n_win == 1 or not np.isfinite(t):
        return 0
    first = setup["tstop"] - averaged_time(setup)
    j = int(round((t - first) / setup["anim_dt"]))
    return min(max((j - 1) // setup["n_frames"], 0), n_win - 1)


def window_groups(window, setup: dict) -> list[list]:
    """The ``(frame, rows)`` pairs of ``window_frames`` split by averaging window
    (``window_of``), one list per window, the first window first (a list may be empty)."""
    groups: list[list] = [[] for _ in range(setup.get("n_windows", 1))]
    for pair in window:
        groups[window_of(pair[0]["t"], setup)].append(pair)
    return groups


def pressure_slope(window, dx: float, lo: float, hi: float) -> float:
    """dp/dx [Pa/m] of ``(frame, rows)`` pairs: the slope of the least-squares line through
    the frame mean of the pressure in bins of width ``dx`` over [lo, hi]."""
    xe = np.arange(lo, hi + dx / 2, dx)
    xc, pm = mt.binned_frame_mean(((fr["x"][k, 0], fr["p"][k]) for fr, k in window), xe)
    okp = np.isfinite(pm)
    return float(np.polyfit(xc[okp], pm[okp], 1)[0]) if okp.sum() > 2 else np.nan


def profile_errors(frames, height: float, n_slabs: int, exact) -> dict:
    """Profile errors of a channel flow sampled by particles.

    ``frames``: per frame the wall-normal coordinates ``z`` [m] (0 <= z <= height) and the
    velocities ``u`` [m/s] of the particles measured; ``exact(z)`` the reference profile.
    The particles are binned in ``n_slabs`` slabs across the channel and each slab's mean
    is averaged over the frames (``<.>_b``).  Returns

    * ``own_position``: ``||<u>_b - <exact(z_i)>_b|| / ||<exact(z_i)>_b||``, the error of
      the velocity where the particles are (the report's row);
    * ``slab_centre``: ``||<u>_b - exact(z_b)|| / ||exact(z_b)||`` at the slab centres
      ``z_b``, which also counts a row standing off its slab's centre as an error;
    * ``z`` (the slabs' mean particle positions <z_i>_b), ``u`` (<u>_b), ``ok`` (slabs
      with particles) and ``offset`` ((<z_i>_b - z_b) / slab width)."""
    edges = np.linspace(0.0, height, n_slabs + 1)
    frames = [(np.asarray(z, float), np.asarray(u, float)) for z, u in frames]
    zc, um = mt.binned_frame_mean(frames, edges)
    _, am = mt.binned_frame_mean(((z, exact(z)) for z, _ in frames), edges)
    _, zm = mt.binned_frame_mean(((z, z) for z, _ in frames), edges)
    ok = np.isfinite(um)
    if not ok.any():
        return dict(own_position=np.nan, slab_centre=np.nan, z=zc, u=um, ok=ok,
                    offset=np.full(n_slabs, np.nan))
    return dict(own_position=mt.l2_relative(um[ok], am[ok]),
                slab_centre=mt.l2_relative(um[ok], exact(zc[ok])),
                z=np.where(ok, zm, zc), u=um, ok=ok, offset=(zm - zc) / (height / n_slabs))


def measure(result, setup: dict) -> dict:
    """Profile errors and u_c over the frames of every window; dp/dx the mean of the
    slopes of the windows that have frames (``dpdx_windows``; one window or the final
    state: its slope); mass rates over all windows."""
    lo, hi = setup["window"]
    dx = setup["dx"]
    window = window_frames(result, setup)
    e = profile_errors([(fr["x"][k, 2], fr["u"][k]) for fr, k in window], H,
                       int(round(H / dx)), profile)
    ok = e["ok"]
    out: dict = dict(curves={"u(z)": dict(x=e["z"], y=e["u"], xlabel="z [m]",
                                          ylabel="u [m/s]")},
                     n_frames=len(window))
    out["profile_l2"] = e["own_position"]
    out["profile_l2_slab_centre"] = e["slab_centre"]
    out["u_c"] = float(np.interp(0.5 * H, e["z"][ok], e["u"][ok])) if ok.any() else np.nan
    groups = [g for g in window_groups(window, setup) if g]
    if len(groups) > 1:
        out["dpdx_windows"] = [pressure_slope(g, dx, lo, hi) for g in groups]
        out["dpdx"] = float(np.mean(out["dpdx_windows"]))
    else:  # one window, or the final state
        out["dpdx"] = pressure_slope(window, dx, lo, hi)
    th = result.th
    t = mt.th_time(th)
    flows = mt.th_columns(th, "SPH_FLOW", setup["th"]["SPH_FLOW"], "FLOW")
    t0 = setup["tstop"] - averaged_time(setup)
    out["rates"] = {k: mt.slope(t, flows[int(i)], t0, setup["tstop"])
                    for k, i in list(setup["sections"].items()) + [("outlet", setup["outlet"])]
                    if int(i) in flows}
    return out


def window_note(values, exact: float) -> str:
    """The windows' dp/dx as errors against ``exact``, with one window's standard deviation
    and the standard error of their mean (fractions of ``|exact|``)."""
    v = np.asarray(values, float)
    std = float(v.std(ddof=1)) / abs(exact)
    each = " / ".join(f"{x / exact - 1:+.1%}" for x in v)
    return (f"mean of {v.size} windows of L/U ({each}); one window's std {std:.1%}, "
            f"std error of the mean {std / np.sqrt(v.size):.1%}")


def compare(measured: dict, ref: dict) -> list[mt.Row]:
    n = measured.get("n_frames", 1)
    slopes = measured.get("dpdx_windows")
    if slopes:
        avg = f"mean of {n} frames over the last {len(slopes)} L/U, every phase of the injection"
        avg_dpdx = window_note(slopes, ref["dpdx"])
    else:
        avg = avg_dpdx = (f"mean of {n} frames over the last L/U, every phase of the injection"
                          if n > 1 else "final state")
    rows = [mt.norm_row("profile L2 error", measured["profile_l2"],
                        TOLERANCE["profile L2 error"],
                        f"tolerance stated at H/dx = 40; exact u at each particle's z; "
                        f"{avg} (at the slab centres: {measured['profile_l2_slab_centre']:.4f})"),
            mt.rel_row("centreline u_c", ref["u_c"], measured["u_c"], np.nan),
            mt.rel_row("dp/dx", ref["dpdx"], measured["dpdx"], TOLERANCE["dp/dx"], avg_dpdx)]
    rows[1].passed, rows[1].note = True, "reported only"
    for k, rate in measured["rates"].items():
        rows.append(mt.rel_row(f"mass rate {k}", ref["mdot"], rate, TOLERANCE["mass rate"]))
    return rows
