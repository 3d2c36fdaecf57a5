"""Issue 4 acceptance on full solver runs: OB-1, OB-3a, OB-4 (shared/cases/README.md).

The decks are the validation builders' default (reduced) resolution; each run takes a few
seconds to about 15 s on 2 cores.  The rows that the reduced validation set already
asserts on the same decks (OB-2's injected mass, OB-3a's p1 plateau, OB-4's reflection
ratios at sigma/dx = 20) are left to tests/validation/test_reduced_set.py, which fails
when any of them fails.
"""

from __future__ import annotations

import numpy as np
import pytest

from radsph.validation.cases import ob1_plug_flow, ob3_waves, ob4_nrf

from ._sim import run_validation, simulate, slope


def test_ob1_plug_flow_inlet_section_outlet_fluxes_agree_and_mass_is_constant(tmp_path):
    """Time-averaged flux at the inlet, a control section (x = L/2) and the outlet equal
    within 0.5 % (and equal to rho U A); active mass constant within one injection layer."""
    mod = ob1_plug_flow
    res = mod.RESOLUTIONS["default"][0]
    samples = []

    def sample(sim):
        io = sim.inout
        samples.append([sim.time, io.mass_injected]
                       + [c.flow_raw for c in io.conditions if c.Ityp in (2, 4)]
                       + [sim.accounting.m_active])

    sim, setup = simulate(mod, tmp_path, res, "a", sample)
    a = np.array(samples)
    t0, t1 = setup["tstop"] - setup["t_avg"], setup["tstop"]
    kinds = [c.Ityp for c in sim.inout.conditions if c.Ityp in (2, 4)]
    ids = [c.inout_id for c in sim.inout.conditions if c.Ityp in (2, 4)]
    mid = ids.index(int(setup["sections"]["x=0.5L"])) + 2
    out = kinds.index(2) + 2
    rate_in, rate_cs, rate_out = (slope(a[:, 0], a[:, k], t0, t1) for k in (1, mid, out))
    mdot = mod.RHO0 * mod.U * setup["area"]
    for r in (rate_in, rate_cs, rate_out):
        assert r == pytest.approx(mdot, rel=5e-3)
    assert rate_cs == pytest.approx(rate_in, rel=5e-3)
    assert rate_out == pytest.approx(rate_in, rel=5e-3)
    layer = setup["n_layer"] * setup["mp"]
    m = a[:, -1]
    assert np.max(np.abs(m - m[0])) <= layer * (1 + 1e-9)


@pytest.mark.parametrize("order, lo, hi", [(1, 0.0, 2e-4), (-1, 3e-4, np.inf)])
def test_ob3a_particle_spacing_follows_the_density_with_order_1(tmp_path, monkeypatch,
                                                                order, lo, hi):
    """Behind the shock, the density the particles' spacing gives equals rho1 within
    2e-4 with Order 1 (6.9e-5 at L/dx = 200).  With Order -1 the uncorrected gradient
    misses about 1 % of the compression, the particles stand more than 3e-4 closer than
    rho1 says, and the front lags (validation/FINDINGS.md, OB-3a)."""
    monkeypatch.setattr(ob3_waves, "ORDER_3A", order)
    _, measured, rows = run_validation(ob3_waves, tmp_path, 200, "3a")
    err = rows["rho1 from the particle spacing"].error
    assert lo <= err < hi, err


def test_ob4_closed_end_reflects_the_pulse_with_ratio_above_0_9(tmp_path):
    import radsph
    from radsph.validation.cases._common import load_setup

    deck = ob4_nrf.write_deck(tmp_path, 10, "closed")
    setup = load_setup(tmp_path)
    result = radsph.run(str(deck), out=str(tmp_path), quiet=True)
    assert result.status == 0
    measured = ob4_nrf.measure(result, setup)
    assert measured["ratio"] > 0.9, measured
