"""Work of an imposed velocity (zones.py ``_end_row``): the impulse times the step's mean
velocity, so that the energy balance closes where an inlet zone holds its rows at Vn."""

import tempfile
from pathlib import Path

import numpy as np

from radsph.boundaries.inout.zones import set_end_velocity


def test_work_is_the_impulse_times_the_mean_velocity():
    # a row at 1 m/s that its pair forces would slow by 5 m/s^2, held at 1 m/s over 0.1 s:
    # the imposition supplies m a v dt = 2 * 5 * 1 * 0.1 = 1 J; the kinetic-energy change
    # against the predicted velocity, m (1 - 0.5^2) / 2 = 0.75 J, would miss a quarter
    class S:
        v = np.array([[1.0, 0.0, 0.0]])
        a = np.array([[-5.0, 0.0, 0.0]])
        mass = np.array([2.0])

    work = set_end_velocity(S, np.array([0]), np.array([[1.0, 0.0, 0.0]]), 0.1)
    assert abs(work - 1.0) < 1e-12
    assert np.allclose(S.a, 0.0)   # v + a DT12 = v_end


def test_inlet_energy_balance_closes_on_ob3a():
    """OB-3a (an inlet pushing water into water at rest), 200 cycles: the listing's energy
    error stays below 1 %.  Booked as the kinetic-energy change against the predicted
    velocity, the zone's work came out 57 % of the piston work p1 A V t and the error
    was 59 % at this point."""
    from radsph.cycle import Simulation
    from radsph.deck import read_deck
    from radsph.validation.cases import ob3_waves

    with tempfile.TemporaryDirectory() as folder:
        sim = Simulation(read_deck(ob3_waves.write_deck(Path(folder), 200, "3a")),
                         write_outputs=False)
        for _ in range(200):
            sim.step()
        assert abs(sim.energy.error) < 0.01, sim.energy.error
        # and the work is that of the piston: p1 A V t, plus the injected kinetic energy
        meta = ob3_waves.build(200, "3a").meta
        piston = meta["p1"] * (2 * meta["dx"]) ** 2 * meta["V"] * sim.time
        assert 0.95 < sim.energy.external_work / piston < 1.1
