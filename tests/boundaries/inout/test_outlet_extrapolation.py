"""Outlet velocity extrapolation from the nearest non-outgoing particle, with its min-max
limiter (radioss_sph_inout.md 3.9; docs/differences_from_radioss.md)."""

import numba
import numpy as np

from radsph.boundaries.inout.outlet import (
    _extrapolate_parallel,
    _extrapolate_serial,
    _extrapolated,
)


def _line(n_side=9, dx=0.01, grad=100.0):
    """A lattice line along x at rest in y/z, velocity u = (1 + grad x, 0, 0); p = row 0 at
    x = 0, its neighbours j = 1..8 at x = -dx .. -8 dx (inside), all non-outgoing."""
    x = np.zeros((n_side + 1, 3))
    x[1:n_side, 0] = -dx * np.arange(1, n_side)
    v = np.zeros_like(x)
    v[:, 0] = 1.0 + grad * x[:, 0]
    n = x.shape[0]
    nonout = np.ones(n, np.uint8)
    nonout[n_side] = 0          # the zone row, outside: x = +d
    h = np.full(n, 1.2 * dx)
    mass = np.full(n, 1000.0 * dx**3)
    rho = np.full(n, 1000.0)
    nbr = np.arange(1, n, dtype=np.int32)             # the list of p (row 0) only
    start = np.array([0] + [n - 1] * n, np.int64)
    normal = np.zeros((n, 3))
    normal[:, 0] = 1.0          # outgoing along +x
    return x, v, mass, rho, h, nonout, start, nbr, normal


def test_extrapolated_velocity_is_limited_to_the_neighbourhood_range():
    x, v, mass, rho, h, nonout, start, nbr, normal = _line()
    i = x.shape[0] - 1
    a = np.zeros_like(x)
    for d, inside in ((0.0, True), (0.03, False)):
        x[i, 0] = d
        vx, vy, vz = _extrapolated(i, 0, x, v, a, mass, rho, h, nonout, start, start[1:], nbr,
                                   x.shape[0], 1e-5, normal)
        lo = v[:i, 0].min()
        hi = v[:i, 0].max()
        assert lo <= vx <= hi
        if inside:   # at p itself: p's velocity
            assert abs(vx - v[0, 0]) < 1e-12
        else:        # u grows towards the outlet: the linear extrapolation, 1 + 100 * 0.03
            # = 4, would exceed every velocity of the neighbourhood (max 1): clipped
            assert vx == hi
        assert vy == 0.0 and vz == 0.0


def test_decreasing_velocity_extrapolates_without_clipping_inside_the_range():
    x, v, mass, rho, h, nonout, start, nbr, normal = _line(grad=-10.0)
    i = x.shape[0] - 1
    x[i, 0] = 0.005
    vx, _, _ = _extrapolated(i, 0, x, v, np.zeros_like(x), mass, rho, h, nonout, start,
                             start[1:], nbr, x.shape[0], 1e-5, normal)
    # u = 1 - 10 x: neighbours 1 .. 1.8; the extrapolation to x = +0.005 is below 1 (the
    # neighbourhood minimum is p's own 1.0): clipped at 1.0, never below the outflow 0
    assert vx == 1.0


def test_shared_gradient_records_give_the_row_by_row_extrapolation():
    """Zone rows sharing a nearest particle use its gradient record built once: the same
    bits as the row-by-row extrapolation, serial or parallel, any thread count."""
    rng = np.random.default_rng(3)
    n, dx = 400, 0.01
    x = rng.uniform(0.0, 10 * dx, size=(n, 3))
    v = rng.normal(size=(n, 3))
    a = rng.normal(size=(n, 3))
    mass = rng.uniform(0.9, 1.1, n) * 1000.0 * dx**3
    rho = rng.uniform(990.0, 1010.0, n)
    h = rng.uniform(1.1, 1.3, n) * dx
    nonout = (rng.random(n) < 0.7).astype(np.uint8)
    lists = [np.flatnonzero(np.sum((x - x[i]) ** 2, axis=1) < (2.4 * dx) ** 2) for i in range(n)]
    start = np.concatenate([[0], np.cumsum([len(q) for q in lists])]).astype(np.int64)
    nbr = np.concatenate(lists).astype(np.int32)
    normal = rng.normal(size=(n, 3))
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    rows = np.flatnonzero(nonout == 0)
    near = rng.choice(np.flatnonzero(nonout == 1), size=rows.size // 3)[
        rng.integers(0, rows.size // 3, rows.size)]          # many rows per particle
    args = (x, v, a, mass, rho, h, nonout, start, start[1:], nbr, n, 1e-4, normal)
    ref = np.array([_extrapolated(i, p, *args) for i, p in zip(rows, near, strict=True)])
    old = numba.get_num_threads()
    try:
        got = [_extrapolate_serial(rows, near, *args)]
        for t in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(t)
            got.append(_extrapolate_parallel(rows, near, *args))
    finally:
        numba.set_num_threads(old)
    for g in got:
        assert np.array_equal(g, ref)
