"""Crossing counts of control sections (Ityp 4) and outlets (Ityp 2), fixed and moving."""

import numpy as np
import pytest
from inout_builders import make_model, make_nodes, make_state, points_spec

from radsph.boundaries.inout import InOutSet
from radsph.model import SPHInOut

PLANE = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])   # z = 0, normal +z


def _run(spec, x0, v, steps, dt, nodes=None, node_v=None, masses=None):
    state = make_state(x0, 0, h=0.05)
    if masses is not None:
        state.mass[:] = masses
    state.v[:] = v
    model = make_model([spec])
    inout = InOutSet(model, state, nodes)
    history = []
    for k in range(steps):
        t = k * dt
        dt1 = 0.0 if k == 0 else dt
        if k > 0:
            state.x += dt * v
            if nodes is not None:
                nodes.x += dt * node_v
        inout.begin_cycle(state, nodes, t, dt1)
        inout.after_neighbours(state, nodes, t, dt1)
        inout.measure(state, dt)
        history.append(inout.conditions[0].flow_raw)
    return inout, state, np.array(history)


def test_section_counts_plus_m_along_the_normal_and_minus_m_back():
    masses = np.array([1.0, 2.0, 3.0])
    x0 = np.array([[0.2, 0.2, -0.045], [0.5, 0.5, -0.115], [0.8, 0.3, 0.065]])
    v = np.array([[0, 0, 1.0], [0, 0, 1.0], [0, 0, -1.0]])
    spec = points_spec(4, 4, *PLANE)
    _, _, flow = _run(spec, x0, v, 21, 0.01, masses=masses)
    # particle 0 crosses up at step 5 (+1), particle 1 up at step 12 (+2), 2 down at 7 (-3)
    assert flow[4] == 0.0 and flow[5] == 1.0 and flow[6] == 1.0
    assert flow[7] == 1.0 - 3.0 and flow[11] == 1.0 - 3.0
    assert flow[-1] == pytest.approx(1.0 + 2.0 - 3.0)
    # a particle that goes through and comes back gives zero net flow
    x0 = np.array([[0.4, 0.4, -0.025]])
    state = make_state(x0, 0, h=0.05)
    inout = InOutSet(make_model([spec]), state, None)
    for k, vz in enumerate([0.0, 1.0, 1.0, 1.0, -1.0, -1.0, -1.0, -1.0]):
        state.v[0] = [0, 0, vz]
        state.x[0] += 0.01 * state.v[0]
        inout.after_neighbours(state, None, k * 0.01, 0.01)
        if k == 3:
            assert inout.conditions[0].flow_raw == 1.0
    assert inout.conditions[0].flow_raw == 0.0


def test_outlet_counts_outflow_along_minus_n():
    x0 = np.array([[0.2, 0.2, 0.045], [0.5, 0.5, -0.045]])
    v = np.array([[0, 0, -1.0], [0, 0, 1.0]])
    spec = points_spec(2, 2, *PLANE, Dist=1e-6)
    _, state, flow = _run(spec, x0, v, 8, 0.01, masses=np.array([1.0, 4.0]))
    assert flow[-1] == pytest.approx(1.0 - 4.0)
    assert np.all(state.active == 1)


def test_particles_outside_a_finite_section_are_not_counted():
    x0 = np.array([[1.5, 0.5, -0.045], [0.5, 0.5, -0.045]])
    v = np.array([[0, 0, 1.0], [0, 0, 1.0]])
    _, _, flow = _run(points_spec(4, 4, *PLANE), x0, v, 12, 0.01)
    assert flow[-1] == 1.0


def test_moving_three_node_outlet_measures_the_flow_of_the_moving_frame():
    rng = np.random.default_rng(3)
    n = 400
    x0 = rng.uniform([-0.2, -0.2, -0.3], [1.2, 1.2, 0.3], size=(n, 3))
    u = np.array([0.2, -0.1, -1.5]) + rng.normal(scale=0.3, size=(n, 3))
    w = np.array([0.3, 0.2, -0.6])
    masses = rng.uniform(0.5, 1.5, n)
    dt, steps = 2e-3, 150
    fixed = points_spec(2, 2, *PLANE, Dist=1e-9)
    _, _, flow_fixed = _run(fixed, x0, u - w, steps, dt, masses=masses)
    nodes = make_nodes(np.array(PLANE))
    moving = SPHInOut(inout_id=2, title="moving", Ityp=2, part_id=1, Dist=1e-9,
                      node_ID1=1, node_ID2=2, node_ID3=3, surface_mode=2,
                      nodes3=np.array([0, 1, 2]))
    nodes.v[:] = w
    _, _, flow_moving = _run(moving, x0, u, steps, dt, nodes=nodes, node_v=w, masses=masses)
    assert abs(flow_fixed[-1]) > 50.0
    assert flow_moving[-1] == pytest.approx(flow_fixed[-1], rel=1e-12)
    assert np.allclose(flow_moving, flow_fixed)
