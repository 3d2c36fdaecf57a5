"""All hooks together on a kinematic plug flow: inlet -> control section -> outlet.

No SPH physics: particles move at their velocity; the inlet, the section and the outlet
must then see the same mass flux, and the accounting identity holds at every cycle.
"""

import numba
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
from radsph.boundaries.inout.surfaces import (
    _signed_distances_parallel,
    _signed_distances_serial,
    boxes,
)

DX = 0.1


def test_plug_flow_fluxes_agree_and_mass_is_accounted():
    xyz, segs = grid_surface(2, 2, DX, z=0.0)           # inlet z = 0, normal +z
    inlet = inlet_spec(1, segs, Dist=0.3, rho=1000.0, vn_fct=1)
    section = points_spec(2, 4, [0, 0, 0.5], [0.2, 0, 0.5], [0, 0.2, 0.5])
    outlet = points_spec(3, 2, [0, 0, 1.0], [0, 0.2, 1.0], [0.2, 0, 1.0], Dist=0.3)
    model = make_model([inlet, section, outlet], xyz, [function(1, [0, 1], [1.0, 1.0])],
                       tstop=3.0)
    g = (np.arange(2) + 0.5) * DX
    x0 = np.array([[x, y, (k + 0.5) * DX] for k in range(10) for x in g for y in g])
    state = make_state(x0, 60, mp=1000.0 * DX ** 3, h=0.13)
    state.v[:40] = [0, 0, 1.0]
    nodes = make_nodes(xyz)
    inout = InOutSet(model, state, nodes)
    reserve = [w for w in inout.warnings if "reserve" in w]
    assert len(reserve) == 1 and "/SPH/INOUT/3 of the same part" in reserve[0]
    # a continuity outlet behind an inlet (no SPH pressure here, so no harm done)
    assert any("no outflow holds its pressure" in w for w in inout.warnings)
    assert len(inout.warnings) == 2
    dt = 0.01
    m_steady = None
    for k in range(300):
        t = k * dt
        dt1 = 0.0 if k == 0 else dt
        inout.begin_cycle(state, nodes, t, dt1)
        brute_neighbours(state)
        inout.after_neighbours(state, nodes, t, dt1)
        inout.after_density(state, dt1)
        inout.after_material(state, t, dt1)
        state.a[:] = 0.0
        inout.impose_velocity(state, t, dt, dt)
        state.v += state.a * dt
        inout.measure(state, dt)
        acc = inout.accounting(state)
        if k == 60:     # the outlet zone has filled up to where particles switch off
            m_steady = acc.m_active
        if m_steady is not None:
            assert abs(acc.m_active - m_steady) <= 4.0 + 1e-9   # one injection layer
        state.x += dt * state.v
    into, through, out = (inout.conditions[0].mass_in, inout.conditions[1].flow_raw,
                          inout.conditions[2].flow_raw)
    assert into == pytest.approx(4 * 29)   # floor(1000 * 0.01 * 1 * 2.99 s / 1) per segment
    assert abs(through - into) <= 4.0 and abs(out - through) <= 4.0
    assert out > 100
    assert abs(inout.mass_exited - out) <= 4.0 * 3
    assert np.allclose(state.v[state.active == 1], [0, 0, 1.0])


def test_signed_distances_do_not_depend_on_the_thread_count_or_the_loop():
    rng = np.random.default_rng(1)
    xyz, segs = grid_surface(5, 5, 0.1, tri=True)
    verts = np.ascontiguousarray(xyz[segs])
    is_tri = segs[:, 3] == segs[:, 2]
    lo, hi = boxes(verts)
    pts = rng.uniform(-0.1, 0.6, size=(3000, 3))
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        d1, n1 = _signed_distances_parallel(pts, verts, is_tri, lo, hi)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        d2, n2 = _signed_distances_parallel(pts, verts, is_tri, lo, hi)
    finally:
        numba.set_num_threads(old)
    assert np.array_equal(d1, d2) and np.array_equal(n1, n2)
    d3, n3 = _signed_distances_serial(pts, verts, is_tri, lo, hi)
    assert np.array_equal(d1, d3) and np.array_equal(n1, n3)
