"""Outlet (Ityp 2): zones, switch-off and LIFO reuse, accounting, pressure, density,
velocity extrapolation."""

import numpy as np
import pytest
from inout_builders import (
    brute_neighbours,
    function,
    grid_surface,
    inlet_spec,
    make_model,
    make_nodes,
    make_state,
    points_spec,
)

from radsph.boundaries.inout import InOutSet

DX = 0.1


def _lattice(nz, z0=0.05):
    """3 x 3 x nz lattice above z = z0 - DX (spacing DX)."""
    g = np.arange(3) * DX
    return np.array([[x, y, z0 + k * DX] for k in range(nz) for x in g for y in g])


def _outlet(Dist=0.15, fct_IDP=0, FscaleP=0.0, Ityp=2, lc=0.0):
    # plane z = 0.3, normal -z (pointing into the fluid, which lies below): zone 0.3 < z < 0.45
    return points_spec(2, Ityp, [-1, -1, 0.3], [-1, 2, 0.3], [2, -1, 0.3], Dist=Dist,
                       fct_IDP=fct_IDP, FscaleP=FscaleP, lc=lc)


def _inlet_model(extra, n_reserve, x, h=0.06):
    xyz, segs = grid_surface(1, 1, DX, z=-0.2)
    specs = [inlet_spec(1, segs, Dist=0.05, rho=1000.0, vn_fct=1)] + extra
    model = make_model(specs, xyz, [function(1, [0.0, 1.0], [1.0, 1.0])], tstop=1.0)
    state = make_state(x, n_reserve, mp=1.0, rho_ref=1000.0, h=h)
    nodes = make_nodes(xyz)
    return model, state, nodes


def test_outlet_zone_and_switch_off_then_lifo_reuse_by_the_inlet(centroid_placement):
    x = _lattice(4)     # z = 0.05, 0.15, 0.25, 0.35: the top layer is in the outlet zone
    x = np.vstack([x, [[0.1, 0.1, 0.44]]])   # an isolated zone particle (row 36)
    model, state, nodes = _inlet_model([_outlet()], n_reserve=3, x=x)
    inout = InOutSet(model, state, nodes)
    brute_neighbours(state)
    state.v[36] = [0, 0, 1.0]
    state.eint[36] = 5.0
    inout.begin_cycle(state, nodes, 0.0, 0.0)
    inout.after_neighbours(state, nodes, 0.1, 0.0)
    zone = np.flatnonzero(state.zone == 2)
    assert set(zone.tolist()) == set(range(27, 36))   # top layer, still connected
    assert state.active[36] == 0
    assert np.allclose(state.x[36], state.reserve_point)
    assert state.reserve.stack[0, state.reserve.count[0] - 1] == 36
    assert inout.external_work == pytest.approx(-(0.5 * 1.0 + 5.0 * 1e-3))
    assert inout.n_exited == 1 and inout.conditions[1].n_out == 1
    # row 36 left its zone; the neighbour lists are left as they are (every later reader
    # skips an inactive row: tests/physics/test_forces.py; the next classification drops it)
    assert 36 not in inout.conditions[1].zone_rows(state).tolist()
    assert np.array_equal(inout.conditions[1].zone_rows(state), zone)
    # the next particle the inlet injects is row 36
    inout.begin_cycle(state, nodes, 1.0, 1.0)   # 1000 * 0.01 * 1 * 1 = 10 mp: one due
    assert state.active[36] == 1
    assert np.allclose(state.x[36], [0.05, 0.05, -0.2])
    acc = inout.accounting(state)
    assert (acc.n_active, acc.n_reserve, acc.n_total) == (37, 3, 40)


def test_accounting_identity_through_injections_and_switch_offs():
    x = _lattice(3)
    model, state, nodes = _inlet_model([_outlet()], n_reserve=20, x=x)
    state.mass[:27] = np.linspace(1.0, 2.0, 27)   # the identity holds for any masses
    inout = InOutSet(model, state, nodes)
    for k in range(1, 9):
        inout.begin_cycle(state, nodes, k * 0.1, 0.1)
        # push two active particles into the outlet zone, isolated from the rest
        act = np.flatnonzero((state.active == 1) & (state.x[:, 2] < 0.3))
        state.x[act[-2:]] = [[1.5, 1.5, 0.31], [-0.5, -0.5, 0.31]]
        brute_neighbours(state)
        inout.after_neighbours(state, nodes, k * 0.1, 0.1)
        acc = inout.accounting(state)
        assert acc.n_active + acc.n_reserve == acc.n_total
        assert acc.m_active == pytest.approx(acc.m_initial + acc.m_injected - acc.m_exited,
                                             rel=1e-12)
    assert acc.n_injected == 8 and acc.n_exited > 8
    assert acc.m_exited > 8.0


def _zone_pressure(fct_IDP, FscaleP, p_of_row, rule=None, rho=1001.0, h=0.13):
    """Zone rows, their nearest non-outgoing rows and their pressures after
    ``after_material`` on the 3 x 3 x 4 lattice (h = 1.3 DX) with pressures ``p_of_row``."""
    x = _lattice(4)
    model, state, nodes = _inlet_model([_outlet(fct_IDP=fct_IDP, FscaleP=FscaleP)], 0, x, h=h)
    model.functions[3] = function(3, [0.0, 1.0], [1.0e4, 1.0e4])
    inout = InOutSet(model, state, nodes)
    if rule is not None:
        inout.conditions[1].continuity_pressure = rule
    brute_neighbours(state)
    state.sig[:, :3] = -np.asarray(p_of_row, float)[:, None]
    state.sig[:, 3] = 7.0
    state.rho[:] = rho
    inout.begin_cycle(state, nodes, 0.0, 0.0)
    inout.after_neighbours(state, nodes, 0.1, 0.0)
    inout.after_material(state, 0.5, 1e-4)
    zone = np.flatnonzero(state.zone == 2)
    assert np.all(state.sig[zone, 3] == 7.0)           # deviatoric part untouched
    assert np.allclose(state.sig[zone, 0], state.sig[zone, 1])
    return state, zone, inout.nearest[zone], -state.sig[zone, :3].mean(axis=1)


def _shepard_mean(state, p, values):
    """sum_j V_j W_pj values_j / sum_j V_j W_pj over p and the rows below the outlet
    plane within h_p + h_j, W the cubic spline of H = (h_p + h_j)/2 (written out here)."""
    below = np.flatnonzero((state.x[:, 2] < 0.3) & (state.active == 1))
    r = np.linalg.norm(state.x[below] - state.x[p], axis=1)
    H = 0.5 * (state.h[p] + state.h[below])
    q = r / H
    w = np.where(q <= 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q <= 2, 0.25 * (2 - q)**3, 0))
    w = w / (np.pi * H**3) * state.mass[below] / state.rho[below]
    return float(np.sum(w * values[below]) / np.sum(w))


P_LINEAR = np.linspace(1e3, 2e3, 36)    # pressure rising with the row index (and z)


def test_outlet_pressure_from_its_function():
    _, zone, _, p = _zone_pressure(3, 2.0, P_LINEAR)
    assert zone.size == 9 and np.allclose(p, 2.0e4)


def test_continuity_outlet_pressure_of_the_nearest_interior_particle_radioss_rule():
    state, zone, near, p = _zone_pressure(0, 2.0, P_LINEAR, rule="nearest")
    assert np.all(near >= 0) and np.all(state.zone[near] == 0)
    assert np.all(state.x[near, 2] == pytest.approx(0.25))     # the layer under the plane
    assert np.allclose(p, P_LINEAR[near])


def test_continuity_outlet_pressure_is_the_shepard_mean_around_the_nearest_particle():
    state, zone, near, p = _zone_pressure(0, 2.0, P_LINEAR)
    assert np.all(near >= 0) and np.all(state.zone[near] == 0)
    expect = [_shepard_mean(state, k, P_LINEAR) for k in near]
    assert np.allclose(p, expect, rtol=1e-12)
    # it differs from the copy of the nearest particle's pressure (by 3-7 %: the
    # mean leans to the lower layers of this one-sided neighbourhood)
    assert np.max(np.abs(p - P_LINEAR[near])) > 1.0
    # a uniform pressure is kept exactly, whatever the volumes
    _, _, _, p_uniform = _zone_pressure(0, 2.0, np.full(36, 1.5e3), rho=1234.5)
    assert np.allclose(p_uniform, 1.5e3, rtol=1e-13)


def test_continuity_outlet_passes_on_a_fraction_of_one_particles_pressure_excess():
    """The feedback of the continuity outlet: a pressure excess dp of the nearest interior
    particle reaches the zone with the gain V_p W(0) / sum V W (0.32 on this small
    lattice) instead of 1 (Radioss' copy), so it cannot hold itself up against the
    interior."""
    base = np.full(36, 1.0e3)
    state, zone, near, p0 = _zone_pressure(0, 2.0, base)
    k = int(near[0])
    bumped = base.copy()
    bumped[k] += 1.0e3
    gain = {}
    for rule in ("neighbourhood", "nearest"):
        _, _, near1, p1 = _zone_pressure(0, 2.0, bumped, rule=rule)
        assert np.array_equal(near1, near)
        gain[rule] = (p1[near == k] - 1.0e3) / 1.0e3
    assert np.allclose(gain["nearest"], 1.0)
    assert np.all(gain["neighbourhood"] > 0.05) and np.all(gain["neighbourhood"] < 0.4)
    one = np.zeros(36)
    one[k] = 1.0
    assert gain["neighbourhood"] == pytest.approx(_shepard_mean(state, k, one), rel=1e-12)


def test_continuity_outlet_pressure_rule_is_checked():
    with pytest.raises(ValueError, match="neighbourhood' or 'nearest"):
        _zone_pressure(0, 2.0, P_LINEAR, rule="mean")


def test_outlet_density_and_strain_rate_copied_from_the_nearest_interior_particle():
    x = _lattice(4)
    model, state, nodes = _inlet_model([_outlet()], 0, x)
    inout = InOutSet(model, state, nodes)
    brute_neighbours(state)
    state.divv[:] = np.arange(36) * 0.1
    state.grad_v[:] = np.arange(36)[:, None] * np.ones(9)
    inout.begin_cycle(state, nodes, 0.0, 0.0)
    inout.after_neighbours(state, nodes, 0.1, 0.0)
    inout.after_density(state, 1e-3)
    zone = np.flatnonzero(state.zone == 2)
    near = inout.nearest[zone]
    assert np.allclose(state.divv[zone], 0.1 * near)
    assert np.allclose(state.grad_v[zone, 4], near)
    assert np.allclose(state.rho[zone], 1000.0 * (1.0 - 0.1 * near * 1e-3))


def test_outlet_velocity_extrapolation_keeps_uniform_flow_and_blocks_inflow():
    x = _lattice(4)
    model, state, nodes = _inlet_model([_outlet()], 0, x)
    inout = InOutSet(model, state, nodes)
    brute_neighbours(state)
    state.v[:] = [0.3, -0.2, 1.0]
    state.a[:] = [0.0, 0.0, 10.0]
    inout.begin_cycle(state, nodes, 0.0, 0.0)
    inout.after_neighbours(state, nodes, 0.1, 0.0)
    zone = np.flatnonzero(state.zone == 2)
    state.a[zone] = [5.0, 5.0, -300.0]            # what the forces would give near the edge
    inout.impose_velocity(state, 0.1, 1e-3, 1e-3)
    u = state.v[zone] + state.a[zone] * 1e-3
    assert np.allclose(u, [0.3, -0.2, 1.01])
    # an interior flow going back into the domain: only the tangential part is kept
    state.v[:] = [0.3, -0.2, -1.0]
    state.a[:] = 0.0
    inout.impose_velocity(state, 0.1, 1e-3, 1e-3)
    u = state.v[zone] + state.a[zone] * 1e-3
    assert np.allclose(u, [0.3, -0.2, 0.0])


def test_ghost_of_an_interior_particle_keeps_a_zone_particle_alive():
    """A zone particle whose only neighbour is the /SPHBCS ghost of an interior particle
    still interacts with the interior; the lists are left as they are (readers skip the
    switched-off row and its ghosts, whose owner is inactive)."""
    from radsph.state import GhostSet, NeighbourLists

    x = np.array([[0.1, 0.1, 0.2], [0.1, 0.1, 0.35], [0.1, 0.1, 0.40]])
    model, state, nodes = _inlet_model([_outlet()], 0, x)
    inout = InOutSet(model, state, nodes)
    n = state.n   # 3 rows; ghosts 3 (owner 0) and 4 (owner 2)
    state.ghosts = GhostSet(owner=np.array([0, 2]), plane=np.zeros(2, np.int32))
    state.neighbours = NeighbourLists(nbr_start=np.array([0, 1, 2, 3]),
                                      nbr=np.array([n + 1, n + 0, n + 1], np.int32))
    inout.begin_cycle(state, nodes, 0.0, 0.0)
    inout.after_neighbours(state, nodes, 0.1, 0.0)
    assert state.active.tolist() == [1, 1, 0]     # row 2 only saw a ghost of an outgoing row
    assert inout.nearest[1] == -1                 # a ghost cannot be the nearest particle
    assert state.neighbours.nbr.tolist() == [n + 1, n + 0, n + 1]
    assert state.neighbours.nbr_start.tolist() == [0, 1, 2, 3]


def test_starter_listing_says_how_the_outlet_sets_its_pressure():
    for fct, rule, expect in ((0, None, "Shepard mean around the closest interior particle"),
                              (0, "nearest", "the closest interior particle's (Radioss rule)"),
                              (3, None, "FscaleP f_P(t), function 3")):
        model, state, nodes = _inlet_model([_outlet(fct_IDP=fct, FscaleP=2.0)], 0,
                                           _lattice(4))
        model.functions[3] = function(3, [0.0, 1.0], [1.0e4, 1.0e4])
        inout = InOutSet(model, state, nodes)
        if rule:
            inout.conditions[1].continuity_pressure = rule
        lines = [s for s in inout.listing_lines() if "zone pressure" in s]
        assert len(lines) == 1 and expect in lines[0], lines
