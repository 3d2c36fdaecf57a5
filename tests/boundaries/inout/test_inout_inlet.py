"""Inlet (Ityp 1): injection count, time functions, zone velocity, empty reserve."""

from fractions import Fraction

import numpy as np
import pytest
from inout_builders import function, inlet_spec, make_model, make_nodes, make_state

from radsph.boundaries.inout import InOutSet
from radsph.errors import SolverStop

DXS = ["0.1", "0.15", "0.07"]
DYS = ["0.1", "0.13"]


def _uneven_surface():
    """3 x 2 quads of different areas in the plane z = 0, normal +z."""
    xs = np.concatenate([[0.0], np.cumsum([float(d) for d in DXS])])
    ys = np.concatenate([[0.0], np.cumsum([float(d) for d in DYS])])
    xyz = np.array([[x, y, 0.0] for x in xs for y in ys])

    def nid(i, j):
        return i * len(ys) + j

    segs = [[nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)]
            for i in range(len(DXS)) for j in range(len(DYS))]
    areas = [Fraction(a) * Fraction(b) for a in DXS for b in DYS]
    return xyz, np.array(segs, np.int64), areas


def _setup(n_reserve, vn_points=None, rho_points=None, mp=0.01, rho=1000.0, tstop=1.0,
           energy=0.0):
    xyz, segs, areas = _uneven_surface()
    fcts = [function(1, *(vn_points or ([0.0, 1.0], [2.0, 2.0])))]
    rho_fct = 0
    if rho_points is not None:
        fcts.append(function(2, *rho_points))
        rho_fct = 2
    spec = inlet_spec(7, segs, Dist=0.05, rho=rho, vn_fct=1, energy=energy, rho_fct=rho_fct)
    model = make_model([spec], xyz, fcts, tstop=tstop)
    state = make_state(np.zeros((0, 3)), n_reserve, mp=mp, rho_ref=1000.0, h=0.05)
    nodes = make_nodes(xyz)
    return InOutSet(model, state, nodes), state, nodes, areas


def test_injection_count_is_floor_of_the_mass_flux_exactly():
    inout, state, nodes, areas = _setup(n_reserve=2000)
    dt = Fraction("1e-4")
    rho, vn, mp = Fraction(1000), Fraction(2), Fraction("0.01")
    inlet = inout.conditions[0]
    for k in range(1, 601):
        inout.begin_cycle(state, nodes, float(k * dt), float(dt))
        state.x[state.active == 1, 2] += 1.0   # carried downstream, out of the zone
        if k % 50 == 0:
            expected = [int(rho * a * vn * k * dt / mp) for a in areas]
            assert inlet.injected_per_segment.tolist() == expected, k
    assert inout.n_injected == sum(expected)
    assert inout.accounting(state).n_active == sum(expected)


def test_injected_particle_state(centroid_placement):
    inout, state, nodes, areas = _setup(n_reserve=50, energy=2.0e5)
    top = state.reserve.stack[0, state.reserve.count[0] - 1]
    second = state.reserve.stack[0, state.reserve.count[0] - 2]
    # with dt = 1e-3 every segment is due at the first cycle: segment J gets the J-th
    # particle from the top of the reserve stack
    assert inout.begin_cycle(state, nodes, 1e-3, 1e-3)
    assert state.active[top] == 1 and np.sum(state.active) == 6
    segs = inout.conditions[0].surface.segments
    assert np.allclose(state.x[top], nodes.x[segs[0]].mean(axis=0))
    assert np.allclose(state.x[second], nodes.x[segs[1]].mean(axis=0))
    assert np.allclose(state.v[top], [0, 0, 2.0])
    assert state.rho[top] == 1000.0 and state.rho_old[top] == 1000.0
    assert state.eint[top] == pytest.approx(2.0e5)
    assert state.h[top] == 0.05
    assert state.zone[top] == 1
    assert np.all(state.sig[top] == 0.0) and np.all(state.a[top] == 0.0)
    n = int(np.sum(state.active))
    assert inout.external_work == pytest.approx(n * (0.5 * 0.01 * 4.0 + 2.0e5 * 1e-5))


def test_cumulated_mass_follows_the_integral_of_a_time_function():
    vn_pts = ([0.0, 0.01, 0.02, 0.03], [0.0, 3.0, 1.0, 1.0])
    rho_pts = ([0.0, 0.03], [1.0, 1.3])
    inout, state, nodes, areas = _setup(n_reserve=4000, vn_points=vn_pts, rho_points=rho_pts)
    inlet = inout.conditions[0]
    dt = 3e-5
    ts = np.linspace(0, 0.03, 30001)
    vn = np.interp(ts, *vn_pts)
    rho = 1000.0 * np.interp(ts, *rho_pts)
    integrand = rho * np.abs(vn)
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1])
                                                  * np.diff(ts))])
    a = np.array([float(x) for x in areas])
    for k in range(1, 1001):
        t = k * dt
        inout.begin_cycle(state, nodes, t, dt)
        if k % 100 == 0:
            exact = np.interp(t, ts, cumulative) * a
            got = inlet.injected_per_segment * 0.01
            assert np.all(got <= exact + 1e-9) and np.all(exact - got < 0.01), (k, got, exact)


def test_zone_velocity_and_imposed_normal_velocity():
    xyz, segs, _ = _uneven_surface()
    spec = inlet_spec(3, segs, Dist=0.05, rho=1000.0, vn_fct=1)
    model = make_model([spec], xyz, [function(1, [0.0, 1.0], [2.0, 2.0])])
    state = make_state([[0.05, 0.05, 0.02], [0.05, 0.05, 0.2]], 5, mp=0.01, h=0.05)
    state.v[:2] = [[1.0, 0.5, -1.0], [1.0, 0.5, -1.0]]
    nodes = make_nodes(xyz)
    inout = InOutSet(model, state, nodes)
    inout.begin_cycle(state, nodes, 1e-6, 1e-6)
    assert np.allclose(state.v[0], [0, 0, 2.0]) and state.zone[0] == 1
    assert np.allclose(state.v[1], [1.0, 0.5, -1.0]) and state.zone[1] == 0
    assert inout.external_work == pytest.approx(0.5 * 0.01 * (4.0 - 2.25))
    state.a[0] = [10.0, 0.0, -50.0]
    inout.impose_velocity(state, 1e-6, 1e-3, 1e-3)
    u = state.v[0] + state.a[0] * 1e-3
    assert np.allclose(u, [0.01, 0.0, 2.0])


def test_empty_reserve_stops_with_condition_time_and_needed_particles():
    inout, state, nodes, areas = _setup(n_reserve=3, tstop=0.5)
    dt = 1e-3   # 2000 * A * 1e-3 / 0.01 = 200 A >= 1: every segment due at every cycle
    with pytest.raises(SolverStop) as err:
        inout.begin_cycle(state, nodes, 0.1, dt)
    stop = err.value
    text = str(stop)
    assert "/SPH/INOUT/7" in text and stop.time == 0.1
    rate = sum(1000.0 * float(a) * 2.0 / 0.01 for a in areas)
    needed = 6 + int(np.ceil(rate * 0.4))
    assert f"needs {needed} more particles until Tstop" in text
    assert stop.exit_status == 3
    assert inout.n_injected == 0 and state.reserve.count[0] == 3


@pytest.mark.parametrize("placement", ["flux", "centroid"])
def test_placement_puts_the_particle_where_it_has_run_since_the_flux_reached_mp(
        monkeypatch, placement):
    """placement = "flux" (the default, keyword comment 11): the particle entered the
    centroid when the flux integral reached mp, so it stands (M_J - mp) / (rho A_J) along n
    at the end of the cycle, at most |Vn| DT1; "centroid" (the OpenRadioss source) puts it
    on the surface."""
    from radsph.boundaries.inout.inlet import InletCondition

    assert InletCondition.placement == "flux"
    monkeypatch.setattr(InletCondition, "placement", placement)
    inout, state, nodes, areas = _setup(n_reserve=50)
    stack = [state.reserve.stack[0, state.reserve.count[0] - 1 - k] for k in range(6)]
    dt, rho, vn, mp = 1e-3, 1000.0, 2.0, 0.01
    inout.begin_cycle(state, nodes, dt, dt)
    segs = inout.conditions[0].surface.segments
    for k, row in enumerate(stack):
        a = float(areas[k])
        run = min((rho * a * vn * dt - mp) / (rho * a), vn * dt) if placement == "flux" else 0.0
        centre = nodes.x[segs[k]].mean(axis=0)
        assert state.x[row, :2] == pytest.approx(centre[:2])
        assert state.x[row, 2] == pytest.approx(run, rel=1e-12), k
