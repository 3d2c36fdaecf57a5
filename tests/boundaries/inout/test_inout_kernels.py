"""Compiled /SPH/INOUT kernels against their one-by-one references: the block-pruned
segment search, the zone pre-filter and the rows of each zone (bit for bit, any
thread count)."""

import math

import numba
import numpy as np
import pytest
from inout_builders import grid_surface
from numba import njit

from radsph.boundaries.inout.surfaces import (
    FAR,
    _box_gap2,
    _merge_segment,
    _normal_tuple,
    _segment_distance,
    _signed_distances_parallel,
    _signed_distances_serial,
    boxes,
)


@njit(cache=False)
def _reference_distances(pts, verts, is_tri, seg_lo, seg_hi):
    """The search segment by segment (no blocks): nearest box first, then skip a segment
    whose box is farther than the best distance so far."""
    k = pts.shape[0]
    d_out = np.full(k, FAR)
    n_out = np.zeros((k, 3))
    nseg = verts.shape[0]
    for i in range(k):
        px, py, pz = pts[i, 0], pts[i, 1], pts[i, 2]
        first = 0
        gmin = np.inf
        for j in range(nseg):
            g = _box_gap2(px, py, pz, seg_lo, seg_hi, j)
            if g < gmin:
                gmin = g
                first = j
        best = _segment_distance(px, py, pz, verts[first], is_tri[first])
        nx, ny, nz = _normal_tuple(verts[first])
        for j in range(nseg):
            if j != first:
                best, nx, ny, nz = _merge_segment(px, py, pz, verts, is_tri, seg_lo, seg_hi,
                                                  j, best, nx, ny, nz)
        nn = math.sqrt(nx * nx + ny * ny + nz * nz)
        if nn > 0.0:
            nx, ny, nz = nx / nn, ny / nn, nz / nn
        d_out[i] = best
        n_out[i, 0] = nx
        n_out[i, 1] = ny
        n_out[i, 2] = nz
    return d_out, n_out


def _surfaces():
    rng = np.random.default_rng(7)
    xyz, quads = grid_surface(29, 29, 0.01)                      # 841 quads, mesh order
    yield "grid quads", xyz[quads], quads[:, 3] == quads[:, 2], 0.01
    xyz, tris = grid_surface(6, 7, 0.1, tri=True)                # 84 triangles
    yield "grid triangles", xyz[tris], tris[:, 3] == tris[:, 2], 0.1
    xyz, quads = grid_surface(9, 5, 0.1)                         # 45: last block partial
    order = rng.permutation(len(quads))                          # incoherent blocks
    xyz = xyz + rng.normal(scale=0.02, size=xyz.shape)           # warped
    yield "shuffled warped", xyz[quads[order]], np.zeros(len(quads), bool), 0.1
    yield "one quad", xyz[quads[:1]], np.zeros(1, bool), 0.1
    # the grid search (>= GRID_MIN_SEGMENTS segments) on surfaces that are not flat lattices
    xyz, quads = grid_surface(12, 10, 0.1)
    ang = xyz[:, 0] * 2.0                                        # cylinder patch, r = 0.5
    cyl = np.column_stack([0.5 * np.cos(ang), xyz[:, 1], 0.5 * np.sin(ang)])
    yield "cylinder patch", cyl[quads], np.zeros(len(quads), bool), 0.1
    xyz, tris = grid_surface(8, 9, 0.05, tri=True)              # tilted, rotated, mixed
    c, s_ = math.cos(0.4), math.sin(0.4)
    rot = np.array([[c, -s_, 0.0], [s_ * c, c * c, -s_], [s_ * s_, s_ * c, c]])
    verts = (xyz @ rot.T)[tris]
    is_tri = tris[:, 3] == tris[:, 2]
    verts[::3, 3] = verts[::3, 2] + 0.3 * (verts[::3, 0] - verts[::3, 1])   # some quads
    is_tri[::3] = False
    yield "rotated mixed", verts, is_tri, 0.05


@pytest.mark.parametrize("case", list(range(6)))
def test_block_search_equals_the_segment_by_segment_search(case):
    name, verts, is_tri, dx = list(_surfaces())[case]
    verts = np.ascontiguousarray(verts, np.float64)
    is_tri = np.ascontiguousarray(is_tri)
    lo, hi = boxes(verts)
    rng = np.random.default_rng(case)
    vmin, vmax = verts.reshape(-1, 3).min(axis=0), verts.reshape(-1, 3).max(axis=0)
    cloud = rng.uniform(vmin - 3 * dx, vmax + 3 * dx, size=(4000, 3))
    # ties: lattice points on segment edges and corners, at a few heights
    g = np.arange(0.0, 0.3, 0.5 * dx)
    X, Y, Z = np.meshgrid(g, g, np.array([0.0, 0.5, 1.0]) * dx, indexing="ij")
    ties = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
    pts = np.ascontiguousarray(np.vstack([cloud, ties, verts.reshape(-1, 3)]))
    d0, n0 = _reference_distances(pts, verts, is_tri, lo, hi)
    d1, n1 = _signed_distances_serial(pts, verts, is_tri, lo, hi)
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        d2, n2 = _signed_distances_parallel(pts, verts, is_tri, lo, hi)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        d3, n3 = _signed_distances_parallel(pts, verts, is_tri, lo, hi)
    finally:
        numba.set_num_threads(old)
    d4, n4 = _signed_distances_serial(pts, verts, is_tri, lo, hi, False)   # blocks only
    for d, n in ((d1, n1), (d2, n2), (d3, n3), (d4, n4)):
        assert np.array_equal(d, d0), name
        assert np.array_equal(n, n0), name


def test_grid_lists_every_segment_in_every_cell_its_box_touches():
    from radsph.boundaries.inout.surfaces import build_grid

    for name, verts, _, _ in _surfaces():
        lo, hi = boxes(np.ascontiguousarray(verts, np.float64))
        bx, by, bz, nc, start, segs = build_grid(lo, hi)
        assert nc.prod() + 1 == start.size, name
        for j in range(len(lo)):
            for ix in range(nc[0]):
                for iy in range(nc[1]):
                    for iz in range(nc[2]):
                        c = (ix * nc[1] + iy) * nc[2] + iz
                        touches = (bx[ix] <= hi[j, 0] and lo[j, 0] <= bx[ix + 1]
                                   and by[iy] <= hi[j, 1] and lo[j, 1] <= by[iy + 1]
                                   and bz[iz] <= hi[j, 2] and lo[j, 2] <= bz[iz + 1])
                        assert touches == (j in segs[start[c]:start[c + 1]]), name


def test_box_prefilter_gives_the_zones_of_the_full_test():
    """Zone membership from the rows in the grown box equals the test over every row."""
    from types import SimpleNamespace

    from radsph.boundaries.inout.surfaces import signed_distances
    from radsph.boundaries.inout.zones import candidate_rows, inlet_zone, outlet_zone

    rng = np.random.default_rng(11)
    xyz, quads = grid_surface(12, 10, 0.05)
    verts = np.ascontiguousarray(xyz[quads], np.float64)
    is_tri = quads[:, 3] == quads[:, 2]
    n = 50_000
    state = SimpleNamespace(
        x=rng.uniform(-0.3, 0.9, size=(n, 3)), part=rng.integers(0, 2, n).astype(np.int32),
        active=(rng.random(n) < 0.9).astype(np.uint8))
    Dist = 0.12
    rows = candidate_rows(state, 1, verts, Dist)
    inside = np.flatnonzero((state.part == 1) & (state.active == 1)
                            & np.all(state.x > verts.reshape(-1, 3).min(0) - Dist, axis=1)
                            & np.all(state.x < verts.reshape(-1, 3).max(0) + Dist, axis=1))
    assert np.array_equal(rows, inside)
    lo, hi = boxes(verts)
    d_all, _ = signed_distances(np.ascontiguousarray(state.x), verts, is_tri, lo, hi)
    d_box, _ = signed_distances(np.ascontiguousarray(state.x[rows]), verts, is_tri, lo, hi)
    mine = (state.part == 1) & (state.active == 1)
    for zone in (inlet_zone, outlet_zone):
        assert np.array_equal(rows[zone(d_box, Dist)], np.flatnonzero(mine & zone(d_all, Dist)))


def test_row_passes_do_not_depend_on_the_thread_count():
    from radsph.boundaries.inout.section import part_speed_max
    from radsph.boundaries.inout.zones import _non_outgoing, _rows_in_box, reset_zones

    rng = np.random.default_rng(5)
    n = 70_001
    x = rng.uniform(0, 1, size=(n, 3))
    v = rng.normal(size=(n, 3))
    part = rng.integers(0, 3, n).astype(np.int32)
    active = (rng.random(n) < 0.7).astype(np.uint8)
    zone = rng.integers(0, 4, n).astype(np.int32)
    flag = np.array([True, True, False, False])
    lo, hi = np.array([0.2, 0.1, 0.3]), np.array([0.7, 0.9, 0.6])
    mask = (part == 2) & (active == 1) & np.all((x > lo) & (x < hi), axis=1)
    on = (part == 2) & (active == 1)
    expected_speed = float(np.sqrt(np.max(np.sum(v[on] ** 2, axis=1))))
    old = numba.get_num_threads()
    try:
        for threads in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(threads)
            assert np.array_equal(_rows_in_box(part, active, x, 2, lo, hi), np.flatnonzero(mask))
            assert part_speed_max(part, active, v, 2) == expected_speed
            assert part_speed_max(part, active, v, 7) == -1.0
            out = np.empty(n, np.uint8)
            _non_outgoing(active, zone, flag, out)
            assert np.array_equal(out, ((active == 1) & flag[zone]).astype(np.uint8))
            z = zone.copy()
            reset_zones(z, part, np.array([True, False, True]))
            assert np.array_equal(z, np.where(np.isin(part, [0, 2]), 0, zone))
    finally:
        numba.set_num_threads(old)


def test_rows_by_zone_equals_flatnonzero_per_flag():
    from radsph.boundaries.inout.zones import rows_by_zone

    rng = np.random.default_rng(11)
    zone = rng.integers(0, 5, size=20000).astype(np.int32)
    zone[rng.random(zone.size) < 0.7] = 0
    rows = rows_by_zone(zone, 3)                       # flag 4 belongs to no condition here
    assert len(rows) == 3
    for k, r in enumerate(rows):
        assert r.dtype == np.int64
        assert np.array_equal(r, np.flatnonzero(zone == k + 1))
    assert [r.size for r in rows_by_zone(np.zeros(7, np.int32), 2)] == [0, 0]


def _reference_crossing(part, active, x, v, mass, p, verts_new, verts_old, is_tri, vnode,
                        extra_margin, dt_old, w, spread):
    """The array expressions the fused crossing pass replaced (box pre-filter, two
    distance calls, reach test, masked sums)."""
    from radsph.boundaries.inout.section import part_speed_max
    from radsph.boundaries.inout.surfaces import signed_distances
    from radsph.boundaries.inout.zones import _rows_in_box

    vmax = part_speed_max(part, active, v, p)
    scale = float(np.max(np.abs(verts_new))) + 1.0
    margin = max(extra_margin, (vmax + vnode) * dt_old * 1.01) + 1e-12 * scale
    both = np.concatenate([verts_new, verts_old])
    rows = _rows_in_box(part, active, x, p, both.reshape(-1, 3).min(axis=0) - margin,
                        both.reshape(-1, 3).max(axis=0) + margin)
    d_new, n_new = signed_distances(np.ascontiguousarray(x[rows]), verts_new, is_tri,
                                    *boxes(verts_new))
    d_old = signed_distances(np.ascontiguousarray(x[rows] - dt_old * v[rows]), verts_old,
                             is_tri, *boxes(verts_old))[0]
    reach = dt_old * (np.sqrt(np.sum((v[rows] - w) ** 2, axis=1)) + spread)
    crossed = (d_old * d_new < 0.0) & (np.abs(d_old) + np.abs(d_new) <= reach * (1 + 1e-9))
    m = mass[rows]
    return m[crossed & (d_old < 0.0)], m[crossed & (d_old > 0.0)], rows, d_new, n_new


@pytest.mark.parametrize("moving", [False, True])
def test_fused_crossing_pass_equals_the_array_expressions(moving):
    from radsph.boundaries.inout.section import _crossing_masses, part_speed_max

    xyz, quads = grid_surface(9, 9, 0.01)
    verts_new = np.ascontiguousarray(xyz[quads], np.float64)
    is_tri = np.ascontiguousarray(quads[:, 3] == quads[:, 2])
    rng = np.random.default_rng(5)
    dt = 2e-3
    verts_old = verts_new - dt * np.array([0.3, -0.2, 0.5]) if moving else verts_new
    verts_old = np.ascontiguousarray(verts_old)
    w = np.array([0.3, -0.2, 0.5]) if moving else np.zeros(3)
    n = 6000
    lo, hi = verts_new.reshape(-1, 3).min(axis=0), verts_new.reshape(-1, 3).max(axis=0)
    x = rng.uniform(lo - 0.01, hi + 0.01, size=(n, 3))
    v = rng.normal(scale=3.0, size=(n, 3))
    mass = rng.uniform(1.0, 2.0, n)
    part = rng.integers(0, 2, n).astype(np.int32)
    active = (rng.random(n) < 0.9).astype(np.uint8)
    both = np.concatenate([verts_new, verts_old]).reshape(-1, 3)
    scale = float(np.max(np.abs(verts_new))) + 1.0
    for extra in (0.0, 0.02):
        ref = _reference_crossing(part, active, x, v, mass, 1, verts_new, verts_old, is_tri,
                                  0.1, extra, dt, w, 0.01)
        got = _crossing_masses(part, active, x, v, np.zeros((1, 3)), 0.0, mass, 1,
                               both.min(axis=0),
                               both.max(axis=0), 0.1, extra, scale, dt, verts_new,
                               *boxes(verts_new), verts_old, *boxes(verts_old), is_tri, w,
                               0.01, part_speed_max(part, active, v, 1))
        assert ref[0].size + ref[1].size > 20
        assert len(got) == 5
        for r, g in zip(ref, got, strict=True):
            assert np.array_equal(r, g)
