"""measure() + compare() pass an exact synthetic result and fail a perturbed one.

The synthetic results carry only the attributes the runner documents (``th``, ``state``,
``wall_time``, ``cycles``, ``n_particles``); the state holds the exact solution sampled on
the particles, the time histories the exact signals.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from radsph.validation.cases import (
    c1_hydrostatic,
    c2_dam_break,
    c3_sod,
    ob1_plug_flow,
    ob2_filling,
    ob3_waves,
    ob4_nrf,
    ob5_poiseuille,
    ob8_jet,
)


def fake_state(x, v=None, rho=None, p=None, e=None, h=None, zone=None, mass=None, rho0=1.0):
    n = len(x)
    x = np.asarray(x, float).reshape(n, 3)
    v = np.zeros((n, 3)) if v is None else np.asarray(v, float)
    rho = np.full(n, rho0) if rho is None else np.asarray(rho, float)
    p = np.zeros(n) if p is None else np.asarray(p, float)
    mass = np.ones(n) if mass is None else np.broadcast_to(np.asarray(mass, float), (n,)).copy()
    vol0 = mass / rho0
    e = np.zeros(n) if e is None else np.asarray(e, float)
    sig = np.zeros((n, 6))
    sig[:, :3] = -p[:, None]
    return SimpleNamespace(active=np.ones(n, np.uint8), x=x, v=v, rho=rho, sig=sig,
                           eint=e * mass / vol0, mass=mass, vol0=vol0,
                           h=np.full(n, 0.01) if h is None else np.broadcast_to(h, (n,)),
                           zone=np.zeros(n, np.int32) if zone is None else zone,
                           part=np.zeros(n, np.int32), node_id=np.arange(1, n + 1))


def result(state, th=None):
    return SimpleNamespace(state=state, th=th or {"time": np.array([0.0])}, wall_time=1.0,
                           cycles=10, n_particles=len(state.x))


def passes(rows):
    return all(r.passed for r in rows)


# ------------------------------------------------------------------------------------ C-3


def sod_result(meta, perturb=1.0):
    ref = c3_sod.reference(meta)["profile"]
    x = np.linspace(0.0005, 0.9995, 4000)
    f = {k: np.interp(x, ref["x"], ref[k]) for k in ("rho", "u", "p", "e")}
    star = (x > 0.49) & (x < 0.85)
    f["p"][star] *= perturb
    v = np.zeros((x.size, 3))
    v[:, 0] = f["u"]
    st = fake_state(np.column_stack([x, 0 * x, 0 * x]), v=v, rho=f["rho"], p=f["p"], e=f["e"],
                    h=0.004)
    return result(st)


def test_sod_exact_passes_and_perturbed_fails():
    meta = c3_sod.build(400).meta
    ref = c3_sod.reference(meta)
    rows = c3_sod.compare(c3_sod.measure(sod_result(meta), meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    assert next(r for r in rows if r.quantity == "L1(rho)").error < 2e-3
    bad = c3_sod.compare(c3_sod.measure(sod_result(meta, 1.05), meta), ref)
    assert not next(r for r in bad if r.quantity == "p* plateau").passed


# ------------------------------------------------------------------------------------ OB-3


def piston_result(meta, perturb=1.0):
    ref = ob3_waves.reference(meta)
    t_end = meta["tstop"]
    x = np.arange(0.0, 1.0, meta["dx"] / 4)
    behind = x < ref["x_shock"]
    p = np.where(behind, meta["p1"] * perturb, 0.0)
    rho = np.where(behind, meta["rho1"], 1000.0)
    st = fake_state(np.column_stack([x, 0 * x, 0 * x]), rho=rho, p=p, h=meta["h"], rho0=1000.0)
    t = np.linspace(0.0, t_end, 400)
    th = {"time": t}
    g = meta["th"]["SPHCEL"]
    for k, cells in meta["probes"].items():
        sig = np.where(t >= ref["arrivals"][k], -meta["p1"], 0.0)
        for c in cells:
            for var in ("SX", "SY", "SZ"):
                th[f"SPHCEL/{g}/{c}/{var}"] = sig
    return result(st, th)


def test_ob3a_piston_exact_passes_and_perturbed_fails():
    meta = ob3_waves.build(200, "3a").meta
    ref = ob3_waves.reference(meta)
    m = ob3_waves.measure(piston_result(meta), meta)
    assert set(m["arrivals"]) == {"0.25L", "0.5L", "0.75L"}
    rows = ob3_waves.compare(m, ref)
    assert passes(rows), [r for r in rows if not r.passed]
    assert len(rows) == 7
    assert not passes(ob3_waves.compare(ob3_waves.measure(piston_result(meta, 1.03), meta), ref))


def test_ob3a_spacing_density_reads_the_lattice():
    # 2 x 2 particles per layer of mass 1000 dx^3, layers dx apart: rho0; 0.1 % closer: +0.1 %
    dx = 0.005
    layers = np.repeat(np.arange(200) * dx, 4)
    mass = np.full(layers.size, 1000.0 * dx**3)
    area = (2 * dx) ** 2
    # (the straight line through a staircase of 4 equal x per layer: a bias of 2.3e-5 here)
    assert abs(ob3_waves.spacing_density(layers, mass, area) / 1000.0 - 1.0) < 5e-5
    assert abs(ob3_waves.spacing_density(layers * 0.999, mass, area) / 1000.0 - 1 / 0.999) < 5e-5


def test_ob3b_release():
    meta = ob3_waves.build(200, "3b").meta
    ref = ob3_waves.reference(meta)
    x = np.arange(0.0, 1.0, 0.001)
    v = np.zeros((x.size, 3))
    v[:, 0] = np.where(x > ref["head"], meta["u_exit"], 0.0)
    st = fake_state(np.column_stack([x, 0 * x, 0 * x]), v=v, h=meta["h"])
    assert passes(ob3_waves.compare(ob3_waves.measure(result(st), meta), ref))
    v[:, 0] *= 1.03
    assert not passes(ob3_waves.compare(ob3_waves.measure(result(st), meta), ref))


def test_ob3b_exit_velocity_is_the_mean_over_one_period_of_the_layer_exit(monkeypatch):
    """Frames of a window velocity that oscillates by +-5 % with the period 2 dx / u (what
    the outlet's layer exit does at L/dx = 200): the mean over the frames of the window is
    exact, where a single frame at a crest fails the 2 % tolerance."""
    meta = ob3_waves.build(200, "3b").meta
    ref = ob3_waves.reference(meta)
    t0, t1 = ob3_waves.release_window(meta["dx"], meta["u_exit"])
    assert t0 == pytest.approx(0.5 * ob3_waves.L / ob3_waves.C0)
    assert meta["tstop"] == pytest.approx(t1) and meta["t_window"] == pytest.approx(t0)
    assert t1 - t0 == pytest.approx(2 * meta["dx"] / meta["u_exit"])
    x = np.arange(0.0005, 1.0, 0.001)
    pts = np.column_stack([x, 0 * x, 0 * x])

    def frames(times):
        out = []
        for t in times:
            u = meta["u_exit"] * (1 + 0.05 * np.sin(2 * np.pi * (t - t0) / (t1 - t0) + 0.7))
            vel = np.zeros((x.size, 3))
            vel[:, 0] = np.where(x > ref["head"], u, 0.0)
            out.append(dict(t=t, x=pts, VEL=vel, ZONE=np.zeros(x.size, np.int32)))
        return out

    st = fake_state(pts, h=meta["h"])
    every = t0 + (t1 - t0) * np.arange(ob3_waves.FRAMES_3B) / ob3_waves.FRAMES_3B
    monkeypatch.setattr(ob3_waves.mt, "animation_frames", lambda res, t, names: frames(every))
    m = ob3_waves.measure(result(st), meta)
    assert m["u_frames"] == ob3_waves.FRAMES_3B
    assert m["u"] == pytest.approx(meta["u_exit"], rel=1e-12)
    assert passes(ob3_waves.compare(m, ref))
    crest = t0 + (t1 - t0) * (0.25 - 0.7 / (2 * np.pi))
    monkeypatch.setattr(ob3_waves.mt, "animation_frames", lambda res, t, names: frames([crest]))
    assert not passes(ob3_waves.compare(ob3_waves.measure(result(st), meta), ref))


def test_ob3c_uses_the_shifted_riemann_fan():
    meta = ob3_waves.build(200, "3c").meta
    ref = ob3_waves.reference(meta)
    prof = ref["profile"]
    x = np.linspace(0.0, 1.0, 3000)
    xs = x - meta["x0"]
    f = {k: np.interp(xs, prof["x"], prof[k]) for k in ("rho", "u", "p", "e")}
    v = np.zeros((x.size, 3))
    v[:, 0] = f["u"]
    st = fake_state(np.column_stack([x, 0 * x, 0 * x]), v=v, rho=f["rho"], p=f["p"], e=f["e"],
                    h=0.004)
    rows = ob3_waves.compare(ob3_waves.measure(result(st), meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]


# -------------------------------------------------------------------------- OB-1, OB-2, OB-5


def channel_th(meta, rate, ids):
    t = np.linspace(0.0, meta["tstop"], 300)
    th = {"time": t}
    for i in ids:
        th[f"SPH_FLOW/{meta['th']['SPH_FLOW']}/{i}/FLOW"] = rate * t
    return th


def plug_result(meta, rate_factor=1.0, p=0.0):
    b = ob1_plug_flow.build(meta["resolution"], meta["variant"])
    x = b.all_nodes()[:meta["n_particles"]]
    st = fake_state(x, rho0=1000.0, mass=meta["mp"], p=np.full(len(x), p), h=meta["h"])
    ids = list(meta["sections"].values()) + [meta["outlet"]]
    return result(st, channel_th(meta, rate_factor * 1000.0 * meta["area"], ids))


@pytest.mark.parametrize("variant", ["a", "c"])
def test_ob1_plug_flow(variant):
    meta = ob1_plug_flow.build(10, variant).meta
    ref = ob1_plug_flow.reference(meta)
    rows = ob1_plug_flow.compare(ob1_plug_flow.measure(plug_result(meta), meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    assert sum(r.quantity.startswith("mass rate") for r in rows) == 4
    assert not passes(ob1_plug_flow.compare(ob1_plug_flow.measure(plug_result(meta, 1.01), meta),
                                            ref))
    assert not passes(ob1_plug_flow.compare(ob1_plug_flow.measure(plug_result(meta, p=200.0),
                                                                  meta), ref))


def test_ob2_filling():
    meta = ob2_filling.build(10).meta
    ref = ob2_filling.reference(meta)
    n_seg = meta["n_layer"]
    layers = int(np.floor(meta["T"] / meta["dx"]))
    x = np.repeat(np.arange(layers) * meta["dx"], n_seg)
    st = fake_state(np.column_stack([x, 0 * x, 0 * x]), mass=meta["mp"], rho0=1000.0)
    th = channel_th(meta, ref["mdot"], [meta["section"]])
    rows = ob2_filling.compare(ob2_filling.measure(result(st, th), meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    st.mass *= 1.05  # beyond 0.5 % plus one injection layer (3.8 % here)
    assert not passes(ob2_filling.compare(ob2_filling.measure(result(st, th), meta), ref))


def test_ob5_poiseuille():
    meta = ob5_poiseuille.build(10).meta
    ref = ob5_poiseuille.reference(meta)
    b = ob5_poiseuille.build(10)
    x = b.all_nodes()[:meta["n_particles"]]
    v = np.zeros_like(x)
    v[:, 0] = ob5_poiseuille.profile(x[:, 2])
    p = ref["dpdx"] * (x[:, 0] - meta["L"])
    ids = list(meta["sections"].values()) + [meta["outlet"]]
    th = channel_th(meta, ref["mdot"], ids)
    rows = ob5_poiseuille.compare(ob5_poiseuille.measure(result(fake_state(x, v=v, p=p), th),
                                                         meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    v[:, 0] = ob5_poiseuille.U * 1.5 * np.sin(np.pi * x[:, 2] / ob5_poiseuille.H)
    rows = ob5_poiseuille.compare(ob5_poiseuille.measure(result(fake_state(x, v=v, p=p), th),
                                                         meta), ref)
    assert not next(r for r in rows if r.quantity == "profile L2 error").passed


# ------------------------------------------------------------------------------------ OB-4


def nrf_result(meta, ratio):
    t = np.linspace(0.0, meta["tstop"], 2000)
    c, s, L = ob4_nrf.C0, meta["sigma"], meta["L"]
    t0 = 4 * s / c
    A = meta["amplitude"]
    th = {"time": t}
    g = meta["th"]["SPHCEL"]
    for name, xp in (("L-10sigma", L - 10 * s), ("L-5sigma", L - 5 * s)):
        tc = t0 + (xp - meta["x_inlet"]) / c
        tr = t0 + (2 * L - xp - meta["x_inlet"]) / c
        p = A * np.exp(-((t - tc) * c) ** 2 / (2 * s**2)) - ratio * A * np.exp(
            -((t - tr) * c) ** 2 / (2 * s**2))
        for cell in meta["probes"][name]:
            for var in ("SX", "SY", "SZ"):
                th[f"SPHCEL/{g}/{cell}/{var}"] = -p
    return result(fake_state(np.zeros((1, 3))), th)


def test_ob4_reflection_ratio():
    meta = ob4_nrf.build(10, "lc1").meta
    ref = ob4_nrf.reference(meta)
    assert ref["ratio"] == pytest.approx(0.399, abs=1e-3)
    m = ob4_nrf.measure(nrf_result(meta, ref["ratio"]), meta)
    assert m["decay_per_5sigma"] == pytest.approx(1.0, abs=1e-3)
    assert passes(ob4_nrf.compare(m, ref))
    assert not passes(ob4_nrf.compare(ob4_nrf.measure(nrf_result(meta, 0.45), meta), ref))


# ------------------------------------------------------------------------------------ OB-8


def test_ob8_jet_compare():
    meta = ob8_jet.build(30).meta
    ref = ob8_jet.reference(meta)
    q = 0.5 * 1000.0 * ob8_jet.V**2
    xb = np.linspace(-6.5, 6.5, 801)
    cp = np.interp(xb, ref["xb"], ref["cp"])
    measured = dict(xb=xb, cp=cp, force=float(np.trapezoid(cp * q, xb * ob8_jet.B)),
                    cp_stag=1.0, rates={"right": ref["half_rate"], "left": ref["half_rate"]})
    rows = ob8_jet.compare(measured, ref)
    assert passes(rows), [r for r in rows if not r.passed]
    measured["rates"]["left"] *= 0.95
    assert not passes(ob8_jet.compare(measured, ref))
    measured["rates"]["left"] /= 0.95
    measured["force"] *= 1.03   # the plate reaction 3 % off
    assert not passes(ob8_jet.compare(measured, ref))
    measured["force"] = float("nan")   # no SPHBCS time history: a failed row
    assert not passes(ob8_jet.compare(measured, ref))


def test_ob8_plate_pressure_probes_read_the_force_per_area():
    """A plate loaded by p(x) = q Cp_exact(x/b), carried by particles of spacing dx/40
    (jittered) with CONT z = p dA: the 2 h probes read p back (to the probe's averaging
    and one particle more or less), the stagnation probe reads q; a load 10 % too high
    fails the Cp row at b/dx = 30."""
    meta = ob8_jet.build(30).meta
    ref = ob8_jet.reference(meta)
    q = 0.5 * 1000.0 * ob8_jet.V**2
    dx, h, width = meta["dx"], meta["h"], meta["width"]
    rng = np.random.default_rng(5)
    frames = []
    for _ in range(3):
        spacing = dx / 40
        x = np.arange(-meta["X"] + spacing / 2, meta["X"], spacing)
        x += rng.uniform(-0.3 * spacing, 0.3 * spacing, x.size)
        x3 = np.zeros((x.size, 3))
        x3[:, 0] = x
        cont = np.zeros_like(x3)
        cont[:, 2] = q * np.interp(x / ob8_jet.B, ref["xb"], ref["cp"]) * spacing * width
        frames.append((x3, np.zeros(x.size), cont))
    xc = dx * np.arange(-50, 51)
    p = ob8_jet.plate_pressure(frames, xc, 2 * h, width)
    exact = q * np.interp(xc / ob8_jet.B, ref["xb"], ref["cp"])
    assert np.max(np.abs(p - exact)) / q < 0.01
    assert p[50] / q == pytest.approx(1.0, abs=0.005)
    measured = dict(xb=xc / ob8_jet.B, cp=p / q, force=ref["force"], cp_stag=p[50] / q,
                    rates={"right": ref["half_rate"], "left": ref["half_rate"]})
    assert passes(ob8_jet.compare(measured, ref))
    measured["cp"] = measured["cp"] * 1.1
    assert not passes(ob8_jet.compare(measured, ref))


def test_ob8_frames_sample_every_phase_of_the_injection_once():
    """The n frames of the window see the injection (period dx/V) at n distinct phases
    k/n, span about 10 b/V, and the last is at the end of the run."""
    for res in (10, 20, 30):
        meta = ob8_jet.build(res).meta
        period = meta["dx"] / ob8_jet.V
        n, dt = meta["n_frames"], meta["anim_dt"]
        times = meta["anim_start"] + dt * np.arange(n)
        assert times[-1] == pytest.approx(meta["tstop"], rel=1e-12)
        assert 95 <= n <= 105
        assert n * dt == pytest.approx(10 * ob8_jet.B / ob8_jet.V, rel=0.02)
        phase = np.sort(np.round(((times - times[0]) / period) % 1.0 * n)) % n
        assert np.array_equal(np.sort(phase), np.arange(n))


def test_ob8_interval_mean_weights_records_by_their_intervals():
    """The SPHBCS force columns hold the mean over the interval ending at each record."""
    t = np.array([0.0, 1.0, 3.0, 4.0])
    f = np.array([99.0, 1.0, 2.0, 5.0])   # the t = 0 record covers no interval
    assert ob8_jet.interval_mean(t, f, 0.0, 4.0) == pytest.approx((1 + 2 * 2 + 5) / 4)
    assert ob8_jet.interval_mean(t, f, 1.0, 4.0) == pytest.approx((2 * 2 + 5) / 3)


# ------------------------------------------------------------------------------------ C-1, C-2


def test_c1_hydrostatic():
    meta = c1_hydrostatic.build(10).meta
    ref = c1_hydrostatic.reference(meta)
    b = c1_hydrostatic.build(10)
    x = b.all_nodes()[:meta["n_particles"]].copy()
    col = ref["column"]
    # exact compressed positions: each particle at the height holding its initial mass
    x[:, 2] = [col.height_of_mass(1000.0 * z) for z in x[:, 2]]
    p = col.pressure(x[:, 2])
    rows = c1_hydrostatic.compare(c1_hydrostatic.measure(result(fake_state(x, p=p)), meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    rows = c1_hydrostatic.compare(
        c1_hydrostatic.measure(result(fake_state(x, p=p + 0.02 * 9810)), meta), ref)
    assert not rows[0].passed


def test_c2_dam_break():
    meta = c2_dam_break.build(20).meta
    ref = c2_dam_break.reference(meta)
    t = np.linspace(0.0, meta["tstop"], 200)
    T = t * c2_dam_break.t_scale()
    Z = np.interp(T, np.concatenate([[0.0], ref["T"]]), np.concatenate([[1.0], ref["Z"]]))
    g = meta["th"]["NODE"]
    th = {"time": t}
    for k, n in enumerate(meta["front_nodes"]):
        th[f"NODE/{g}/{n}/X"] = Z * c2_dam_break.A - (k % 3) * 1e-4
    rows = c2_dam_break.compare(c2_dam_break.measure(result(fake_state(np.zeros((1, 3))), th),
                                                     meta), ref)
    assert passes(rows), [r for r in rows if not r.passed]
    for n in meta["front_nodes"]:
        th[f"NODE/{g}/{n}/X"] = th[f"NODE/{g}/{n}/X"] * 1.08
    rows = c2_dam_break.compare(c2_dam_break.measure(result(fake_state(np.zeros((1, 3))), th),
                                                     meta), ref)
    assert not passes(rows)
