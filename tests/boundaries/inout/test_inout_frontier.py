"""Non-reflective frontier (Ityp 3): relaxation towards P_inf with time constant 2 lc / c,
acoustic response rho c dVn, cutoff frequency in the listing."""

import numpy as np
import pytest
from inout_builders import brute_neighbours, make_model, make_state, points_spec

from radsph.boundaries.inout import InOutSet
from radsph.boundaries.inout.frontier import cutoff_frequency, nrf_pressure

C, LC, RHO, P_INF = 1500.0, 0.5, 1000.0, 1.0e5


def _nrf_state():
    # plane z = 0, normal -z: the fluid lies below, the frontier zone is 0 < z < Dist
    spec = points_spec(5, 3, [-1, -1, 0], [-1, 2, 0], [2, -1, 0], Dist=0.1,
                       fct_IDP=0, FscaleP=P_INF, lc=LC)
    model = make_model([spec])
    state = make_state([[0.0, 0.0, -0.05], [0.0, 0.0, 0.05]], 0, h=0.06, c1=C * C * RHO)
    inout = InOutSet(model, state, None)
    brute_neighbours(state)
    state.c[:] = C
    state.rho[:] = RHO
    state.rho_old[:] = RHO
    state.sig[:, :3] = -3.0e5
    inout.begin_cycle(state, None, 0.0, 0.0)
    inout.after_neighbours(state, None, 0.0, 0.0)
    assert state.zone.tolist() == [0, 1]
    return inout, state


def test_pressure_relaxes_to_p_inf_with_time_constant_2lc_over_c():
    inout, state = _nrf_state()
    dt = 1e-6
    ts, ps = [], []
    for k in range(1, 3001):
        inout.after_material(state, k * dt, dt)
        ts.append(k * dt)
        ps.append(-state.sig[1, :3].mean())
    excess = np.array(ps) - P_INF
    slope = np.polyfit(np.array(ts), np.log(excess), 1)[0]
    tau = -1.0 / slope
    assert tau == pytest.approx(2.0 * LC / C, rel=0.01)
    assert excess[0] == pytest.approx(2.0e5 * (1 - C * dt / (2 * LC)))
    assert -state.sig[0, :3].mean() == pytest.approx(3.0e5)   # interior untouched


def test_pressure_responds_to_normal_velocity_jump_with_rho_c():
    inout, state = _nrf_state()
    state.veln_old[1] = [0.0, P_INF]
    dv = 0.01
    state.v[1] = [0.0, 0.0, dv]
    inout.after_material(state, 1e-6, 1e-6)
    dp = -state.sig[1, :3].mean() - P_INF
    assert dp == pytest.approx(RHO * C * dv, rel=2e-3)
    assert state.veln_old[1, 0] == pytest.approx(dv)


def test_nrf_law_and_cutoff_frequency():
    p = nrf_pressure(np.array([1.0]), np.array([0.0]), np.array([0.0]), np.array([1.0]),
                     np.array([2.0]), 3.0, 0.1, 1.0, -np.inf)
    assert p[0] == pytest.approx(1.0 + 0.1 * 2.0)
    assert cutoff_frequency(C, LC) == pytest.approx(C / (4 * np.pi * LC))
    inout, _ = _nrf_state()
    text = "\n".join(inout.listing_lines())
    assert "NON-REFLECTIVE FRONTIER" in text and f"{C / (4 * np.pi * LC):.6g}" in text
