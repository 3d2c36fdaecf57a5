"""Signed distance to quads and triangles, normals, areas, triangle/quad zone equivalence."""

import numpy as np
from inout_builders import grid_surface

from radsph.boundaries.inout.surfaces import (
    segment_areas,
    segment_normals,
    segment_signed_distance,
    surface_distances,
)
from radsph.boundaries.inout.zones import inlet_zone, outlet_zone


def _rotation(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q


def _dist_to_segment_2d(p, a, b):
    ab = b - a
    s = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0)
    return np.linalg.norm(p - (a + s * ab))


def _inside_convex(p, poly):
    k = len(poly)
    for i in range(k):
        e = poly[(i + 1) % k] - poly[i]
        w = p - poly[i]
        if e[0] * w[1] - e[1] * w[0] < 0:
            return False
    return True


def _reference(p, poly2d, rot, origin):
    """Exact signed distance of p to the planar polygon poly2d (counter-clockwise) placed by
    rot (columns: e1, e2, normal) and origin."""
    local = rot.T @ (p - origin)
    h = local[2]
    q = local[:2]
    if _inside_convex(q, poly2d):
        inplane = 0.0
    else:
        inplane = min(_dist_to_segment_2d(q, poly2d[k], poly2d[(k + 1) % len(poly2d)])
                      for k in range(len(poly2d)))
    return np.hypot(h, inplane), h


def _points_near(rng, poly3d, normal, n):
    """Random points near vertices, edges and the interior, plus far ones."""
    pts = []
    k = len(poly3d)
    for _ in range(n):
        kind = rng.integers(4)
        if kind == 0:
            base = poly3d[rng.integers(k)]
        elif kind == 1:
            e = rng.integers(k)
            base = poly3d[e] + rng.random() * (poly3d[(e + 1) % k] - poly3d[e])
        elif kind == 2:
            w = rng.random(k)
            base = (w / w.sum()) @ poly3d
        else:
            base = poly3d.mean(axis=0) + rng.normal(size=3) * 2.0
        scale = 10.0 ** rng.uniform(-4, 0)
        off = rng.normal(size=3) * scale
        off += normal * (1e-6 * np.sign(rng.normal()))   # keep off the plane
        pts.append(base + off)
    return np.array(pts)


def test_signed_distance_quad_and_triangle_match_exact_polygon_distance():
    rng = np.random.default_rng(4)
    for trial in range(20):
        ntri = trial % 2 == 1
        nv = 3 if ntri else 4
        ang = np.sort(rng.uniform(0, 2 * np.pi, nv))
        stretch = np.diag(rng.uniform(0.5, 1.5, 2))   # keeps it convex and counter-clockwise
        poly2d = np.stack([np.cos(ang), np.sin(ang)], axis=1) @ stretch
        rot = _rotation(rng)
        origin = rng.normal(size=3)
        poly3d = origin + np.column_stack([poly2d, np.zeros(nv)]) @ rot.T
        v = np.empty((4, 3))
        v[:nv] = poly3d
        if ntri:
            v[3] = v[2]
        normal = rot[:, 2]
        assert np.allclose(segment_normals(v[None])[0], normal)
        for p in _points_near(rng, poly3d, normal, 300):
            dist, h = _reference(p, poly2d, rot, origin)
            d = segment_signed_distance(p, v, ntri)
            assert abs(abs(d) - dist) <= 1e-12 * (1 + dist), (trial, p, d, dist)
            assert np.sign(d) == np.sign(h), (trial, p, d, h)


def test_triangle_signs_near_every_edge():
    """Points beside edges 2-3 and 3-1 of a triangle, above and below (decisions defect 2)."""
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]])
    for base in ([0.5, -0.1, 0], [0.6, 0.6, 0], [-0.1, 0.5, 0], [1.1, -0.1, 0], [-0.1, 1.2, 0]):
        for z in (0.05, -0.05):
            d = segment_signed_distance(np.array(base) + [0, 0, z], v, True)
            assert np.sign(d) == np.sign(z)


def test_area_and_normal_of_quad_and_triangle():
    quad = np.array([[[0.0, 0, 0], [2, 0, 0], [2, 3, 0], [0, 3, 0]]])
    tri = np.array([[[0.0, 0, 0], [0, 0, 2], [0, 3, 0], [0, 3, 0]]])
    assert np.allclose(segment_areas(quad, np.array([False])), 6.0)
    assert np.allclose(segment_areas(tri, np.array([True])), 3.0)
    assert np.allclose(segment_normals(quad), [[0, 0, 1]])
    assert np.allclose(segment_normals(tri), [[-1, 0, 0]])


def test_triangles_give_the_same_zones_as_quads():
    rng = np.random.default_rng(7)
    xyz, quads = grid_surface(4, 3, 0.1)
    _, tris = grid_surface(4, 3, 0.1, tri=True)
    vq = xyz[quads]
    vt = xyz[tris]
    pts = rng.uniform([-0.1, -0.1, -0.15], [0.5, 0.4, 0.15], size=(4000, 3))
    dq, nq = surface_distances(pts, vq, quads[:, 3] == quads[:, 2])
    dt, nt = surface_distances(pts, vt, tris[:, 3] == tris[:, 2])
    assert np.allclose(dq, dt, atol=1e-13)
    assert np.array_equal(inlet_zone(dq, 0.1), inlet_zone(dt, 0.1))
    assert np.array_equal(outlet_zone(dq, 0.1), outlet_zone(dt, 0.1))
    assert np.allclose(nq, nt)
    assert inlet_zone(dq, 0.1).sum() > 500 and outlet_zone(dq, 0.1).sum() > 500
