"""A small density bump before the outlet of the OB-1 plug flow (H/dx = 10, U = 1 m/s,
c0 = 10 m/s, a velocity inlet at x = 0).  The inlet sets the velocity and the density of
what it injects, so the outlet must hold the pressure level: the pressure outlet and the
frontier with lc = H do, and the bump dies out.  The continuity outlet holds nothing, nor
does the frontier with lc = 10 H, whose relaxation time 2 lc / c0 = 0.2 s is longer than
the 0.1 s in which the level grows: the level rises (validation/FINDINGS.md, "OB-1 b").

The bump is +0.02 % of rho0 on the particles 0.05-0.1 m before the outlet, p' = 20 Pa
against q = rho U^2 / 2 = 500 Pa.  The unperturbed flow keeps p = 0 bit for bit with
either outlet, so the validation rows of OB-1 b cannot see this.
"""

from __future__ import annotations

import numpy as np
import pytest

from radsph.cycle import Simulation, set_threads
from radsph.deck import read_deck
from radsph.validation.cases import _common, ob1_plug_flow

from ._sim import deck_of


def _rms_pressure_after_a_bump(folder, variant: str, t_end: float = 0.6, lc_factor=1.0):
    """(rms p over the active particles just after the bump, the same at ``t_end``) [Pa];
    ``lc_factor`` scales the frontier's lc (variant c, lc = 10 H)."""
    add_nrf = _common.CaseBuilder.add_nrf
    try:
        _common.CaseBuilder.add_nrf = (lambda self, *a, lc, **k:
                                       add_nrf(self, *a, lc=lc * lc_factor, **k))
        ob1_plug_flow.write_deck(folder, 10, variant)
    finally:
        _common.CaseBuilder.add_nrf = add_nrf
    model = read_deck(deck_of(folder))
    set_threads(None, model)
    sim = Simulation(model, folder, write_outputs=False)
    s = sim.state

    def rms_p():
        on = s.active == 1
        p = -(s.sig[on, 0] + s.sig[on, 1] + s.sig[on, 2]) / 3.0
        return float(np.sqrt(np.mean(p * p)))

    on = s.active == 1
    x_end = s.x[on, 0].max()
    bump = on & (s.x[:, 0] > x_end - 0.1) & (s.x[:, 0] < x_end - 0.05)
    s.rho[bump] *= 1.0002
    sim.step()
    first = rms_p()
    while sim.time < t_end:
        sim.step()
    return first, rms_p()


@pytest.mark.parametrize("variant,lc_factor", [("a", 1.0), ("c", 0.1)],
                         ids=["pressure outlet", "frontier lc=H"])
def test_a_density_bump_dies_out_where_the_outlet_holds_the_pressure(tmp_path, variant,
                                                                     lc_factor):
    first, last = _rms_pressure_after_a_bump(tmp_path, variant, lc_factor=lc_factor)
    assert first > 1.0                       # the bump is there (5.5 Pa rms)
    assert last < 0.5 * first, (first, last)   # 0.49 Pa (outlet), 0.04 Pa (frontier)


@pytest.mark.xfail(strict=True, reason=(
    "the boundary conditions do not hold the pressure level behind a velocity inlet: the "
    "bump grows from 5.5 to 29 Pa rms by t = 0.6 s (600 by 1 s) at the continuity outlet, "
    "with Radioss' copy of the pressure as with radsph's mean, and to 220 Pa at the "
    "frontier with lc = 10 H; validation/FINDINGS.md, OB-1 b"))
@pytest.mark.parametrize("variant", ["b", "c"], ids=["continuity outlet", "frontier lc=10H"])
def test_a_density_bump_dies_out_at_the_other_outlets(tmp_path, variant):
    first, last = _rms_pressure_after_a_bump(tmp_path, variant)
    assert first > 1.0
    assert last < 0.5 * first, (first, last)
