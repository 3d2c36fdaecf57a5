"""The grid-bucketed segment search gives exactly the brute-force distances, normals and
zones (points near and far, quads and triangles, a 29 x 29 inlet)."""

from __future__ import annotations

import numpy as np

from radsph.boundaries.inout.surfaces import boxes, signed_distances, signed_distances_bucketed
from radsph.boundaries.inout.zones import inlet_zone, outlet_zone


def _plane(n=29, dx=0.01):
    ys, zs = np.meshgrid(np.arange(n) * dx, np.arange(n) * dx, indexing="ij")
    c = np.stack([np.zeros(n * n), ys.ravel() + dx / 2, zs.ravel() + dx / 2], 1)
    off = np.array([[0, -1, -1], [0, 1, -1], [0, 1, 1], [0, -1, 1]]) * dx / 2
    verts = np.ascontiguousarray(c[:, None, :] + off[None])
    tri = np.zeros(len(verts), bool)
    tri[::7] = True
    verts[tri, 3] = verts[tri, 2]
    return c, verts, tri


def test_bucketed_search_equals_brute_force():
    rng = np.random.default_rng(1)
    c, verts, tri = _plane()
    lo, hi = boxes(verts)
    dist = 0.0377
    clouds = [rng.uniform([-0.05, -0.05, -0.05], [0.05, 0.34, 0.34], (6000, 3)),
              c + np.array([0.004, 0.0, 0.0]),              # on segment centres: ties
              rng.uniform(-1.0, 1.0, (2000, 3))]            # far points: the fallback
    for pts in clouds:
        pts = np.ascontiguousarray(pts)
        d1, n1 = signed_distances(pts, verts, tri, lo, hi)
        d2, n2 = signed_distances_bucketed(pts, verts, tri, lo, hi, dist)
        assert np.array_equal(d1, d2)
        assert np.array_equal(n1, n2)
        assert np.array_equal(inlet_zone(d1, dist), inlet_zone(d2, dist))
        assert np.array_equal(outlet_zone(d1, dist), outlet_zone(d2, dist))
