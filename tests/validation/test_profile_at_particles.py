"""OB-5's profile errors (ob5_poiseuille.profile_errors, also behind the diagnostic
``python -m radsph.validation.profile_at_particles``) separate a sampling offset from a
velocity error."""

import numpy as np

from radsph.validation.cases import ob5_poiseuille as ob5
from radsph.validation.cases.ob5_poiseuille import profile_errors

N = 20
DX = ob5.H / N


def _rows(offset):
    """Particle rows at the slab centres moved by ``offset`` dx away from the nearer wall."""
    zc = (np.arange(N) + 0.5) * DX
    away = np.where(zc < 0.5 * ob5.H, 1.0, -1.0)
    return np.repeat(zc + away * offset * DX, 30)


def test_rows_off_centre_moving_exactly_have_no_own_position_error():
    z = _rows(0.1)
    e = profile_errors([(z, ob5.profile(z))] * 3, ob5.H, N, ob5.profile)
    assert e["own_position"] < 1e-12
    # the slab-centre measure reads the offset as an error of the size of a solver's
    assert 0.01 < e["slab_centre"] < 0.03
    assert np.allclose(e["offset"][: N // 2], 0.1) and np.allclose(e["offset"][N // 2:], -0.1)


def test_a_velocity_error_is_seen_at_the_particles_positions():
    z = _rows(0.0)
    e = profile_errors([(z, 1.02 * ob5.profile(z))], ob5.H, N, ob5.profile)
    assert abs(e["own_position"] - 0.02) < 1e-12
    assert abs(e["slab_centre"] - 0.02) < 1e-12
