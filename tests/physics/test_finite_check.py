"""The per-cycle NaN / infinity check of the state (cycle._check_finite)."""

import numpy as np
import pytest

from radsph.physics.integration import first_non_finite, state_is_finite


def _arrays(n=3000, seed=4):
    rng = np.random.default_rng(seed)
    return dict(active=np.ones(n, np.uint8), x=rng.normal(size=(n, 3)) * 1e300,
                v=rng.normal(size=(n, 3)), a=rng.normal(size=(n, 3)) * 1e300,
                rho=rng.uniform(1.0, 2.0, n), h=rng.uniform(0.1, 0.2, n),
                eint=rng.normal(size=n), sig=rng.normal(size=(n, 6)) * 1e300)


ORDER = ("active", "x", "v", "a", "rho", "h", "eint", "sig")


def test_finite_state_passes_even_with_huge_values():
    arr = _arrays()
    assert state_is_finite(*(arr[k] for k in ORDER))


@pytest.mark.parametrize("name", ["x", "v", "a", "rho", "h", "eint", "sig"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_one_bad_value_of_an_active_row_is_found(name, bad):
    arr = _arrays()
    flat = arr[name].reshape(arr[name].shape[0], -1)
    flat[2047, flat.shape[1] - 1] = bad
    assert not state_is_finite(*(arr[k] for k in ORDER))
    assert first_non_finite(flat, arr["active"]) == 2047   # the array the message names
    arr["active"][2047] = 0                                # a reserve row is not checked
    assert state_is_finite(*(arr[k] for k in ORDER))
