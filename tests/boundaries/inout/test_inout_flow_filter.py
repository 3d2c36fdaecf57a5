"""4-pole Butterworth filter of the cumulated flow."""

import numpy as np
import pytest

from radsph.boundaries.inout.flow_filter import ButterworthFilter


def test_dc_gain_is_one():
    f = ButterworthFilter(100.0)
    y = [f.step(3.5, 1e-4) for _ in range(5000)]
    assert y[0] < 0.01 and y[-1] == pytest.approx(3.5, rel=1e-9)


@pytest.mark.parametrize("fcut", [20.0, 200.0])
def test_minus_3db_at_fcut(fcut):
    dt = 1e-4
    f = ButterworthFilter(fcut)
    t = np.arange(int(40 / fcut / dt)) * dt
    y = np.array([f.step(np.sin(2 * np.pi * fcut * s), dt) for s in t])
    amp = np.max(np.abs(y[len(y) // 2:]))
    assert amp == pytest.approx(1 / np.sqrt(2), rel=0.01)
    # well above Fcut the 4 poles attenuate by about 24 dB per octave
    g = ButterworthFilter(fcut)
    y2 = np.array([g.step(np.sin(2 * np.pi * 4 * fcut * s), dt) for s in t])
    assert np.max(np.abs(y2[len(y2) // 2:])) < 0.01


def test_raw_when_fcut_is_zero_and_frequency_capped():
    f = ButterworthFilter(0.0)
    assert [f.step(v, 1e-3) for v in (1.0, 5.0, -2.0)] == [1.0, 5.0, -2.0]
    b = ButterworthFilter(1e9).coefficients(1e9, 1e-3, 0)
    assert b == ButterworthFilter(400.0).coefficients(400.0, 1e-3, 0)
