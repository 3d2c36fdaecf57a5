"""Issue 5 acceptance: full-solver runs of SPH particles against shell walls
(/INTER/TYPE7 with /SHELL, /RBODY, /BCS, /IMPVEL), decks written by the validation deck
writer (``decks.py``) and read back by ``radsph.deck.read_deck``.

Each test has a counter-test with the contact switched off (``sim.contacts.clear()``),
which must fail the same check (particles cross the wall).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from decks import column_on_floor, jet_on_plate, square_duct

from radsph.cycle import Simulation, set_threads
from radsph.deck import read_deck
from radsph.validation.metrics import slope


def _sim(path, contact=True):
    model = read_deck(path)
    set_threads(None, model)
    sim = Simulation(model, write_outputs=False)
    if not contact:
        sim.contacts.clear()  # the same list as sim.walls.contacts
    setup = json.loads((path.parent / "case.json").read_text())
    return sim, setup


def _active(sim):
    return np.flatnonzero(sim.state.active == 1)


# ------------------------------------------------------------------ column on a floor


def _run_column(path, steps, contact=True):
    sim, setup = _sim(path, contact)
    s = sim.state
    weight = setup["mass"] * setup["g"]
    t, rz, zmin = np.zeros(steps), np.zeros(steps), np.zeros(steps)
    for k in range(steps):
        sim.step()
        t[k] = sim.time
        rz[k] = sim.walls.contacts[0].reaction[2] if sim.walls.contacts else 0.0
        zmin[k] = s.x[_active(sim), 2].min()
    return sim, setup, weight, t, rz, zmin


def _time_average(t, y, t0):
    dt = np.diff(np.concatenate([[0.0], t]))
    k = t >= t0
    return float(np.sum(y[k] * dt[k]) / np.sum(dt[k]))


@pytest.mark.parametrize("steps", [2500, pytest.param(20000, marks=pytest.mark.long)])
def test_column_rests_on_shell_floor_and_reaction_is_weight(tmp_path, steps):
    path = column_on_floor(tmp_path)
    sim, setup, weight, t, rz, zmin = _run_column(path, steps)
    assert zmin.min() > 0.0, "a particle crossed the floor"
    assert sim.dt_kind == "SPCEL" and sim.shell_dt.dt > sim.dt  # floor shells: /BCS only
    t_settled = 0.4 * t[-1]
    mean = _time_average(t, -rz, t_settled)  # reaction: force of the fluid on the wall
    assert abs(mean / weight - 1.0) < 0.01, (mean, weight)


def test_wall_contact_force_of_the_column_carries_its_weight(tmp_path):
    """``/ANIM/VECT/CONT`` on the column: in every cycle the particles' contact forces sum
    to minus the reactions of the shell floor (TYPE7) and of the four SLIDE planes (their
    normal parts); over the settled run the vertical sum carries the weight to 1 %, and
    the frame's ``CONT`` array is the backend's array on the active particles."""
    from radsph.output.anim import AnimWriter

    path = column_on_floor(tmp_path)
    sim, setup = _sim(path)
    sim.backend.wall_contact = True
    weight = setup["mass"] * setup["g"]
    steps = 2500
    t, cz = np.zeros(steps), np.zeros(steps)
    for k in range(steps):
        sim.step()
        cont = sim.backend.contact_force
        total = cont.sum(axis=0)
        floor = sim.walls.contacts[0].reaction
        planes = sim.backend.wall_force
        normal = np.einsum("kd,kd->k", planes, sim.planes.normal)[:, None] * sim.planes.normal
        scale = np.abs(cont).sum() + 1e-30
        assert np.max(np.abs(total + floor + normal.sum(axis=0))) <= 1e-9 * scale, k
        t[k], cz[k] = sim.time, total[2]
    assert abs(_time_average(t, cz, 0.4 * t[-1]) / weight - 1.0) < 0.01
    writer = AnimWriter(sim.model, tmp_path, "ROOT")
    writer.vect = ["CONT"]
    mesh = writer.particle_mesh(sim)
    assert np.array_equal(mesh.point_data["CONT"], sim.backend.contact_force[_active(sim)])


def test_column_falls_through_the_floor_without_contact(tmp_path):
    path = column_on_floor(tmp_path)
    *_, zmin = _run_column(path, 400, contact=False)
    assert zmin.min() < 0.0


# ------------------------------------------------------------------ duct


def _run_duct(path, steps, contact=True):
    sim, setup = _sim(path, contact)
    s, io, W = sim.state, sim.inout, setup["W"]
    ids = setup["inouts_ids"]
    cond = {c.inout_id: c for c in io.conditions}
    t = np.zeros(steps)
    m = np.zeros((steps, 3))
    wall_dist = np.inf
    for k in range(steps):
        sim.step()
        t[k] = sim.time
        m[k] = (io.mass_injected, cond[ids["section"]].flow_raw, cond[ids["outlet"]].flow_raw)
        y = s.x[_active(sim)]
        wall_dist = min(wall_dist, y[:, 1].min(), y[:, 2].min(), W - y[:, 1].max(),
                        W - y[:, 2].max())
    return sim, setup, t, m, wall_dist


def test_square_shell_duct_plug_flow(tmp_path):
    path = square_duct(tmp_path)
    sim, setup, t, m, wall_dist = _run_duct(path, 1200)
    assert wall_dist > 0.0, "a particle left the duct through a wall"
    ref = 1000.0 * setup["U"] * setup["area"]
    rates = [slope(t, m[:, j], 0.5 * t[-1], t[-1]) for j in range(3)]  # inlet, L/2, outlet
    for r in rates:
        assert abs(r / ref - 1.0) < 0.01, (rates, ref)
    assert max(rates) / min(rates) - 1.0 < 0.01


def test_duct_leaks_without_contact(tmp_path):
    path = square_duct(tmp_path)
    *_, wall_dist = _run_duct(path, 300, contact=False)
    assert wall_dist < 0.0


# ------------------------------------------------------------------ jet on a rigid plate


def _run_jet(path, contact=True, tstop=None):
    sim, setup = _sim(path, contact)
    s = sim.state
    tstop = tstop or setup["tstop"]
    t, rz, crossed = [], [], False
    xp = setup["X"] - 2.0 * setup["h"]  # plate half-length
    while sim.time < tstop:
        sim.step()
        t.append(sim.time)
        rz.append(sim.walls.contacts[0].reaction[2] if sim.walls.contacts else 0.0)
        x = s.x[_active(sim)]
        on_plate = np.abs(x[:, 0]) < xp
        crossed |= bool(np.any(x[on_plate, 2] < 0.0))
    return sim, setup, np.array(t), np.array(rz), crossed


def test_jet_on_rigid_plate_reaction_is_rho_q_v(tmp_path):
    """The plate takes rho V^2 b, averaged over 30 b/V after the sheets reach the outlets
    (8 b/V).  At b/dx = 6 the mean sits some 4 % high (over 10-40 b/V: +4.0 % with the
    source's injection rule, +4.6 % with the documented one) and 5 b/V windows scatter
    from +1.5 % to +7 %, so a 10 b/V mean (this test until session 22) is a draw from
    that spread; the 30 b/V mean has a standard error of about 0.6 %."""
    b_over_v = 0.03 / 20.0   # jet_on_plate's b / V
    path = jet_on_plate(tmp_path, tstop=40.0 * b_over_v)
    sim, setup, t, rz, crossed = _run_jet(path)
    assert not crossed
    body = sim.rbodies[0]
    assert np.all(sim.nodes.v[body.main] == 0.0) and np.all(sim.nodes.v[body.secondary] == 0.0)
    assert sim.shell_dt.dt == np.inf  # rigid-body shells are switched off
    assert setup["b"] / setup["V"] == pytest.approx(b_over_v)
    force = _time_average(t, -rz, setup["tstop"] - 30.0 * b_over_v)
    assert abs(force / setup["force"] - 1.0) < 0.05, (force, setup["force"])


def test_jet_goes_through_the_plate_without_contact(tmp_path):
    path = jet_on_plate(tmp_path)
    *_, crossed = _run_jet(path, contact=False, tstop=0.008)
    assert crossed


# ------------------------------------------------------------------ moving plate


def _run_lift(path, steps, contact=True):
    sim, setup = _sim(path, contact)
    s = sim.state
    main = sim.rbodies[0].main
    floor = sim.rbodies[0].secondary
    t, rz, vz = np.zeros(steps), np.zeros(steps), np.zeros(steps)
    gap_min = np.inf
    for k in range(steps):
        sim.step()
        t[k] = sim.time
        rz[k] = sim.walls.contacts[0].reaction[2] if sim.walls.contacts else 0.0
        vz[k] = sim.nodes.v[main, 2]
        gap_min = min(gap_min, s.x[_active(sim), 2].min() - sim.nodes.x[floor, 2].max())
    return sim, setup, t, rz, vz, gap_min


LIFT = (0.15, 0.25, 0.2)  # floor speed ramp: 0 at 0.15 s, 0.2 m/s at 0.25 s


def test_plate_moved_by_impvel_pushes_the_fluid_smoothly(tmp_path):
    path = column_on_floor(tmp_path, impvel=LIFT)
    sim, setup, t, rz, vz, gap_min = _run_lift(path, 1000)
    t0, t1, V = LIFT
    assert gap_min > 0.0
    assert abs(vz[-1] - V) < 1e-12 and np.all(vz[t < t0 - 1e-3] == 0.0)
    z_floor = sim.nodes.x[sim.rbodies[0].secondary, 2]
    assert np.allclose(z_floor, z_floor[0]) and z_floor[0] > 0.5 * V * (t[-1] - t1)
    f = -rz[t > 0.1]  # contact established from the start, gravity fully on at 0.06 s
    assert f.min() > 0.0
    assert f.max() < 5.0 * f.mean(), (f.max(), f.mean())
    # the pushed column follows the plate: impulse of (reaction - weight) = M V
    weight = setup["mass"] * setup["g"]
    dt = np.diff(np.concatenate([[0.0], t]))
    lift = t > t0
    impulse = float(np.sum((-rz[lift] - weight) * dt[lift]))
    assert abs(impulse / (setup["mass"] * V) - 1.0) < 0.1, (impulse, setup["mass"] * V)


def test_moving_plate_leaves_the_fluid_behind_without_contact(tmp_path):
    path = column_on_floor(tmp_path, impvel=LIFT)
    *_, gap_min = _run_lift(path, 400, contact=False)
    assert gap_min < 0.0
