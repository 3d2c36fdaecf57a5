"""Surfaces of /SPH/INOUT conditions: vertices, normals, areas, signed distance
(radioss_sph_inout.md 3.2, 3.11; decisions.md defect 2).

Segment ``(x1, x2, x3, x4)`` (a triangle has ``x4 = x3``) has the right-hand normal
``n ∝ ((x2 + x3 - x1 - x4)/2) × ((x3 + x4 - x1 - x2)/2)``; the user orients it into the
fluid (downstream of an inlet, upstream of an outlet).  Three points ``M, M1, M2`` define
one finite parallelogram ``(M, M1, M1 + M2 - M, M2)`` with normal ``∝ (M1 - M) × (M2 - M)``.

Signed distance of a point ``p`` to one segment: a quad is split into the 4 sub-triangles
``(x_k, x_{k+1}, C)`` around its centroid ``C``, a triangle is its own single sub-triangle.
The distance is the exact Euclidean distance to the nearest sub-triangle (interior, edge or
corner); its sign is the side of that sub-triangle's plane (right-hand normal, which is the
segment normal for a flat segment), so edges and corners of triangles get the right sign.
``d > 0`` on the side the normal points to.  Over several segments the one with the
smallest ``|d|`` wins; segments within 0.1 % of the minimum sum their normals.
Points outside the search box keep ``d = 1e20`` (``FAR``).

Surfaces given by segments (mode 0) or three nodes (mode 2) follow the current node
positions (``NodeState.x``, or the particle position for nodes that are SPH particles);
three coordinates (mode 1) stay fixed.  Inlet areas are computed once, at construction.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FAR = 1.0e20

MODE_SEGMENTS, MODE_POINTS, MODE_NODES = 0, 1, 2
MODE_NAMES = {MODE_SEGMENTS: "segments", MODE_POINTS: "three points (fixed)",
              MODE_NODES: "three nodes (moving)"}


# ----------------------------------------------------------------------------- geometry

def segment_normals(verts: np.ndarray) -> np.ndarray:
    """Unit right-hand normals (nseg, 3) of segments ``verts`` (nseg, 4, 3)."""
    d1 = 0.5 * (verts[:, 1] + verts[:, 2] - verts[:, 0] - verts[:, 3])
    d2 = 0.5 * (verts[:, 2] + verts[:, 3] - verts[:, 0] - verts[:, 1])
    n = np.cross(d1, d2)
    norm = np.linalg.norm(n, axis=1)
    norm[norm == 0.0] = 1.0
    return n / norm[:, None]


def segment_areas(verts: np.ndarray, is_tri: np.ndarray) -> np.ndarray:
    """Areas ``(|(x1-x2)×(x3-x2)| + |(x1-x4)×(x3-x4)|)/2``, second term for quads only."""
    a1 = np.linalg.norm(np.cross(verts[:, 0] - verts[:, 1], verts[:, 2] - verts[:, 1]), axis=1)
    a2 = np.linalg.norm(np.cross(verts[:, 0] - verts[:, 3], verts[:, 2] - verts[:, 3]), axis=1)
    return 0.5 * (a1 + np.where(is_tri, 0.0, a2))


def segment_centroids(verts: np.ndarray, is_tri: np.ndarray) -> np.ndarray:
    """Average of the 4 nodes, or of the 3 distinct nodes of a triangle."""
    quad = verts.mean(axis=1)
    tri = verts[:, :3].mean(axis=1)
    return np.where(is_tri[:, None], tri, quad)


def parallelogram(m: np.ndarray, m1: np.ndarray, m2: np.ndarray) -> np.ndarray:
    """Vertices (1, 4, 3) of the finite parallelogram (M, M1, M1 + M2 - M, M2)."""
    return np.array([[m, m1, m1 + m2 - m, m2]], dtype=np.float64)


class SurfaceGeometry:
    """Geometry of one condition's surface (see module doc for the modes).

    ``segments``: (nseg, 4) internal node indices (mode 0); ``nodes3``: 3 internal node
    indices (mode 2); ``points``: (3, 3) rows M, M1, M2 (mode 1).
    """

    def __init__(self, mode: int, segments=None, nodes3=None, points=None):
        self.mode = int(mode)
        if self.mode == MODE_SEGMENTS:
            self.segments = np.asarray(segments, np.int64).reshape(-1, 4)
            self.is_tri = self.segments[:, 3] == self.segments[:, 2]
        else:
            self.segments = np.zeros((0, 4), np.int64)
            self.is_tri = np.zeros(1, bool)
        self.nodes3 = None if nodes3 is None else np.asarray(nodes3, np.int64)
        self.points = None if points is None else np.asarray(points, np.float64).reshape(3, 3)
        self.area0: np.ndarray | None = None

    @property
    def n_segments(self) -> int:
        return len(self.is_tri)

    @property
    def moves(self) -> bool:
        return self.mode != MODE_POINTS

    def vertices(self, state, nodes, dt_back: float = 0.0) -> np.ndarray:
        """Vertices (nseg, 4, 3) at the current positions, or at ``x - dt_back v``."""
        if self.mode == MODE_POINTS:
            p = self.points
            return parallelogram(p[0], p[1], p[2])
        idx = self.segments.reshape(-1) if self.mode == MODE_SEGMENTS else self.nodes3
        x = node_positions(state, nodes, idx, dt_back)
        if self.mode == MODE_SEGMENTS:
            return x.reshape(-1, 4, 3)
        return parallelogram(x[0], x[1], x[2])

    def node_speed_max(self, state, nodes) -> float:
        """Largest speed of the surface nodes (0 for fixed points)."""
        if self.mode == MODE_POINTS:
            return 0.0
        idx = self.segments.reshape(-1) if self.mode == MODE_SEGMENTS else self.nodes3
        v = node_velocities(state, nodes, idx)
        return float(np.sqrt(np.max(np.sum(v * v, axis=1)))) if len(v) else 0.0


    def node_motion(self, state, nodes) -> tuple[np.ndarray, float]:
        """Mean velocity of the surface nodes and the largest deviation from it
        (zero and 0 for fixed points): the surface moves at most ``|w - mean| <= spread``."""
        if self.mode == MODE_POINTS:
            return np.zeros(3), 0.0
        idx = self.segments.reshape(-1) if self.mode == MODE_SEGMENTS else self.nodes3
        v = node_velocities(state, nodes, idx)
        mean = v.mean(axis=0)
        return mean, float(np.sqrt(np.max(np.sum((v - mean) ** 2, axis=1))))


def node_positions(state, nodes, idx: np.ndarray, dt_back: float = 0.0) -> np.ndarray:
    """Positions of model nodes ``idx``: the particle's for SPH nodes, else ``nodes.x``."""
    x = np.array(nodes.x[idx], dtype=np.float64)
    if dt_back != 0.0:
        x -= dt_back * nodes.v[idx]
    rows = np.asarray(nodes.particle_row)[idx]
    own = rows >= 0
    if np.any(own):
        r = rows[own]
        x[own] = state.x[r] - dt_back * state.v[r]
    return x


def node_velocities(state, nodes, idx: np.ndarray) -> np.ndarray:
    v = np.array(nodes.v[idx], dtype=np.float64)
    rows = np.asarray(nodes.particle_row)[idx]
    own = rows >= 0
    if np.any(own):
        v[own] = state.v[rows[own]]
    return v


# ----------------------------------------------------------------------------- distance kernels

@njit(cache=True)
def _triangle_distance2(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Squared distance of p to triangle abc, and the side of p w.r.t. its plane
    (``(p - a).(ab x ac)``, 0 for a degenerate triangle).

    Closest point by the Voronoi regions of the vertices, edges and face; scalar
    arithmetic only (no temporary arrays).
    """
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    apx, apy, apz = px - ax, py - ay, pz - az
    nx = aby * acz - abz * acy
    ny = abz * acx - abx * acz
    nz = abx * acy - aby * acx
    side = apx * nx + apy * ny + apz * nz
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        qx, qy, qz = ax, ay, az
    else:
        bpx, bpy, bpz = px - bx, py - by, pz - bz
        d3 = abx * bpx + aby * bpy + abz * bpz
        d4 = acx * bpx + acy * bpy + acz * bpz
        cpx, cpy, cpz = px - cx, py - cy, pz - cz
        d5 = abx * cpx + aby * cpy + abz * cpz
        d6 = acx * cpx + acy * cpy + acz * cpz
        vc = d1 * d4 - d3 * d2
        vb = d5 * d2 - d1 * d6
        va = d3 * d6 - d5 * d4
        if d3 >= 0.0 and d4 <= d3:
            qx, qy, qz = bx, by, bz
        elif vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
            s = d1 / (d1 - d3)
            qx, qy, qz = ax + s * abx, ay + s * aby, az + s * abz
        elif d6 >= 0.0 and d5 <= d6:
            qx, qy, qz = cx, cy, cz
        elif vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
            s = d2 / (d2 - d6)
            qx, qy, qz = ax + s * acx, ay + s * acy, az + s * acz
        elif va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
            s = (d4 - d3) / ((d4 - d3) + (d5 - d6))
            qx, qy, qz = bx + s * (cx - bx), by + s * (cy - by), bz + s * (cz - bz)
        else:
            den = va + vb + vc
            if den == 0.0:   # degenerate triangle: its first vertex
                qx, qy, qz = ax, ay, az
            else:
                v = vb / den
                w = vc / den
                qx = ax + abx * v + acx * w
                qy = ay + aby * v + acy * w
                qz = az + abz * v + acz * w
    ex, ey, ez = px - qx, py - qy, pz - qz
    return ex * ex + ey * ey + ez * ez, side


@njit(cache=True)
def _normal_tuple(v):
    d1x = 0.5 * (v[1, 0] + v[2, 0] - v[0, 0] - v[3, 0])
    d1y = 0.5 * (v[1, 1] + v[2, 1] - v[0, 1] - v[3, 1])
    d1z = 0.5 * (v[1, 2] + v[2, 2] - v[0, 2] - v[3, 2])
    d2x = 0.5 * (v[2, 0] + v[3, 0] - v[0, 0] - v[1, 0])
    d2y = 0.5 * (v[2, 1] + v[3, 1] - v[0, 1] - v[1, 1])
    d2z = 0.5 * (v[2, 2] + v[3, 2] - v[0, 2] - v[1, 2])
    nx = d1y * d2z - d1z * d2y
    ny = d1z * d2x - d1x * d2z
    nz = d1x * d2y - d1y * d2x
    nn = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nn > 0.0:
        return nx / nn, ny / nn, nz / nn
    return 0.0, 0.0, 0.0


@njit(cache=True)
def _segment_distance(px, py, pz, v, is_tri):
    """Signed distance of p to segment v (4, 3) (see module doc)."""
    best = np.inf
    side = 0.0
    best_k = 0
    if is_tri:
        best, side = _triangle_distance2(px, py, pz, v[0, 0], v[0, 1], v[0, 2],
                                         v[1, 0], v[1, 1], v[1, 2], v[2, 0], v[2, 1], v[2, 2])
    else:
        cx = 0.25 * (v[0, 0] + v[1, 0] + v[2, 0] + v[3, 0])
        cy = 0.25 * (v[0, 1] + v[1, 1] + v[2, 1] + v[3, 1])
        cz = 0.25 * (v[0, 2] + v[1, 2] + v[2, 2] + v[3, 2])
        for k in range(4):
            k1 = (k + 1) % 4
            d2, sd = _triangle_distance2(px, py, pz, v[k, 0], v[k, 1], v[k, 2],
                                         v[k1, 0], v[k1, 1], v[k1, 2], cx, cy, cz)
            if d2 < best:
                best = d2
                side = sd
                best_k = k
    if side == 0.0:   # degenerate sub-triangle (or p in its plane): the segment normal
        nx, ny, nz = _normal_tuple(v)
        k = 0 if is_tri else best_k
        side = (px - v[k, 0]) * nx + (py - v[k, 1]) * ny + (pz - v[k, 2]) * nz
    dist = math.sqrt(best)
    return dist if side >= 0.0 else -dist


@njit(cache=True)
def segment_signed_distance(p, v, is_tri):
    """Signed distance of point p (3,) to segment v (4, 3) (see module doc)."""
    return _segment_distance(p[0], p[1], p[2], v, is_tri)


@njit(cache=True)
def _box_gap2(px, py, pz, lo, hi, j):
    gx = max(lo[j, 0] - px, px - hi[j, 0], 0.0)
    gy = max(lo[j, 1] - py, py - hi[j, 1], 0.0)
    gz = max(lo[j, 2] - pz, pz - hi[j, 2], 0.0)
    return gx * gx + gy * gy + gz * gz


# Segments per block of the two-level search: consecutive segments (mesh order, usually
# spatially close) share one bounding box, so most segments are rejected block by block.
BLOCK = 16


@njit(cache=True)
def _block_boxes(seg_lo, seg_hi):
    """Bounding boxes (nblock, 3) of the blocks of ``BLOCK`` consecutive segment boxes."""
    nseg = seg_lo.shape[0]
    nb = (nseg + BLOCK - 1) // BLOCK
    blo = np.empty((nb, 3))
    bhi = np.empty((nb, 3))
    for b in range(nb):
        for c in range(3):
            lo = seg_lo[b * BLOCK, c]
            hi = seg_hi[b * BLOCK, c]
            for j in range(b * BLOCK + 1, min(nseg, (b + 1) * BLOCK)):
                lo = min(lo, seg_lo[j, c])
                hi = max(hi, seg_hi[j, c])
            blo[b, c] = lo
            bhi[b, c] = hi
    return blo, bhi


@njit(cache=True, inline="always")
def _merge_segment(px, py, pz, verts, is_tri, seg_lo, seg_hi, j, best, nx, ny, nz):
    """Best signed distance and summed normal after segment j: skipped when its box is
    farther than ``|best|``; nearer by 0.1 % replaces, within 0.1 % adds its normal."""
    ab = abs(best)
    if _box_gap2(px, py, pz, seg_lo, seg_hi, j) > ab * ab * (1.0 + 2.1e-3):
        return best, nx, ny, nz
    d = _segment_distance(px, py, pz, verts[j], is_tri[j])
    ad = abs(d)
    if ad < ab * (1.0 - 1e-3):
        mx, my, mz = _normal_tuple(verts[j])
        return d, mx, my, mz
    if ad <= ab * (1.0 + 1e-3):
        mx, my, mz = _normal_tuple(verts[j])
        return (d if ad < ab else best), nx + mx, ny + my, nz + mz
    return best, nx, ny, nz


@njit(cache=True)
def _normal_of(verts, j):
    """``_normal_tuple(verts[j])`` reading ``verts`` in place (same arithmetic, no view)."""
    d1x = 0.5 * (verts[j, 1, 0] + verts[j, 2, 0] - verts[j, 0, 0] - verts[j, 3, 0])
    d1y = 0.5 * (verts[j, 1, 1] + verts[j, 2, 1] - verts[j, 0, 1] - verts[j, 3, 1])
    d1z = 0.5 * (verts[j, 1, 2] + verts[j, 2, 2] - verts[j, 0, 2] - verts[j, 3, 2])
    d2x = 0.5 * (verts[j, 2, 0] + verts[j, 3, 0] - verts[j, 0, 0] - verts[j, 1, 0])
    d2y = 0.5 * (verts[j, 2, 1] + verts[j, 3, 1] - verts[j, 0, 1] - verts[j, 1, 1])
    d2z = 0.5 * (verts[j, 2, 2] + verts[j, 3, 2] - verts[j, 0, 2] - verts[j, 1, 2])
    nx = d1y * d2z - d1z * d2y
    ny = d1z * d2x - d1x * d2z
    nz = d1x * d2y - d1y * d2x
    nn = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nn > 0.0:
        return nx / nn, ny / nn, nz / nn
    return 0.0, 0.0, 0.0


@njit(cache=True)
def _distance_of(px, py, pz, verts, j, is_tri):
    """``_segment_distance(p, verts[j], is_tri)`` reading ``verts`` in place (same
    arithmetic in the same order, so the same bits; no array view per segment)."""
    best = np.inf
    side = 0.0
    best_k = 0
    if is_tri:
        best, side = _triangle_distance2(px, py, pz, verts[j, 0, 0], verts[j, 0, 1],
                                         verts[j, 0, 2], verts[j, 1, 0], verts[j, 1, 1],
                                         verts[j, 1, 2], verts[j, 2, 0], verts[j, 2, 1],
                                         verts[j, 2, 2])
    else:
        cx = 0.25 * (verts[j, 0, 0] + verts[j, 1, 0] + verts[j, 2, 0] + verts[j, 3, 0])
        cy = 0.25 * (verts[j, 0, 1] + verts[j, 1, 1] + verts[j, 2, 1] + verts[j, 3, 1])
        cz = 0.25 * (verts[j, 0, 2] + verts[j, 1, 2] + verts[j, 2, 2] + verts[j, 3, 2])
        for k in range(4):
            k1 = (k + 1) % 4
            d2, sd = _triangle_distance2(px, py, pz, verts[j, k, 0], verts[j, k, 1],
                                         verts[j, k, 2], verts[j, k1, 0], verts[j, k1, 1],
                                         verts[j, k1, 2], cx, cy, cz)
            if d2 < best:
                best = d2
                side = sd
                best_k = k
    if side == 0.0:   # degenerate sub-triangle (or p in its plane): the segment normal
        nx, ny, nz = _normal_of(verts, j)
        k = 0 if is_tri else best_k
        side = ((px - verts[j, k, 0]) * nx + (py - verts[j, k, 1]) * ny
                + (pz - verts[j, k, 2]) * nz)
    dist = math.sqrt(best)
    return dist if side >= 0.0 else -dist


@njit(cache=True)
def _distance_to_surface(px, py, pz, verts, is_tri, seg_lo, seg_hi, blk_lo, blk_hi, bgap):
    """Signed distance of p to the surface and the (summed) unit normal of its nearest
    segments.  The segment with the nearest box (lowest index on ties) is measured first;
    then, in ascending order, a segment whose box is farther than the best distance so far
    is skipped (it cannot be nearer); a nearer one (by 0.1 %) replaces, one within 0.1 %
    adds its normal (``_merge_segment``, written out here: the shared helper, even
    inlined, made this serial loop 3x slower).  A block's box is never farther than its
    segments' boxes (rounding is monotone), so skipping a whole block skips only segments
    that the one-by-one loop skips: the result is the one of that loop, bit for bit.
    ``bgap`` (nblock,) is scratch for the squared gaps to the block boxes.
    """
    nseg = verts.shape[0]
    nb = blk_lo.shape[0]
    # nearest box, lowest index on ties: the nearest block's segments first, then the
    # blocks not farther than the best so far
    b0 = 0
    bmin = np.inf
    for b in range(nb):
        g = _box_gap2(px, py, pz, blk_lo, blk_hi, b)
        bgap[b] = g
        if g < bmin:
            bmin = g
            b0 = b
    first = 0
    gmin = np.inf
    for j in range(b0 * BLOCK, min(nseg, (b0 + 1) * BLOCK)):
        g = _box_gap2(px, py, pz, seg_lo, seg_hi, j)
        if g < gmin:
            gmin = g
            first = j
    for b in range(nb):
        if b == b0 or bgap[b] > gmin:
            continue
        for j in range(b * BLOCK, min(nseg, (b + 1) * BLOCK)):
            g = _box_gap2(px, py, pz, seg_lo, seg_hi, j)
            if g < gmin or (g == gmin and j < first):
                gmin = g
                first = j
    best = _distance_of(px, py, pz, verts, first, is_tri[first])
    nx, ny, nz = _normal_of(verts, first)
    for b in range(nb):
        ab = abs(best)
        if bgap[b] > ab * ab * (1.0 + 2.1e-3):
            continue
        for j in range(b * BLOCK, min(nseg, (b + 1) * BLOCK)):
            if j == first:
                continue
            ab = abs(best)
            if _box_gap2(px, py, pz, seg_lo, seg_hi, j) > ab * ab * (1.0 + 2.1e-3):
                continue
            d = _distance_of(px, py, pz, verts, j, is_tri[j])
            ad = abs(d)
            if ad < ab * (1.0 - 1e-3):
                best = d
                nx, ny, nz = _normal_of(verts, j)
            elif ad <= ab * (1.0 + 1e-3):
                mx, my, mz = _normal_of(verts, j)
                nx, ny, nz = nx + mx, ny + my, nz + mz
                if ad < ab:
                    best = d
    nn = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nn > 0.0:
        nx, ny, nz = nx / nn, ny / nn, nz / nn
    return best, nx, ny, nz


# ----------------------------------------------------------------------------- uniform grid
# For surfaces of many segments, the segment boxes are binned in a uniform grid of closed
# cells (a flat direction of the surface gets one cell of zero thickness).  A segment is
# listed in every cell its box touches, so for any point q of its box the cell holding q
# lists it, and the gap of a point p to that cell (``_box_gap2`` arithmetic, rounding
# monotone) is never larger than its gap to the segment box.  Hence the segments whose
# box gap is <= R2 are all listed in the cells whose gap is <= R2, and the search below
# measures exactly the segments the block search measures, in the same order: same bits.

GRID_MIN_SEGMENTS = 2 * BLOCK   # below this the block search is as fast


@njit(cache=True)
def _grid_axis(lo, hi, ncell):
    """Cell bounds (ncell + 1,) from lo to hi (the last one exactly hi)."""
    b = np.empty(ncell + 1)
    w = (hi - lo) / ncell
    for i in range(ncell):
        b[i] = lo + i * w
    b[ncell] = hi
    return b


@njit(cache=True)
def _cell_span(b, s_lo, s_hi):
    """First and last cells of axis ``b`` that the closed interval [s_lo, s_hi] touches."""
    nc = b.shape[0] - 1
    w = (b[nc] - b[0]) / nc
    i = int((s_lo - b[0]) / w) if w > 0.0 else 0
    i = min(max(i, 0), nc - 1)
    while i > 0 and b[i] >= s_lo:
        i -= 1
    while i < nc - 1 and b[i + 1] < s_lo:
        i += 1
    k = int((s_hi - b[0]) / w) if w > 0.0 else 0
    k = min(max(k, 0), nc - 1)
    while k < nc - 1 and b[k + 1] <= s_hi:
        k += 1
    while k > 0 and b[k] > s_hi:
        k -= 1
    return i, k


@njit(cache=True)
def build_grid(seg_lo, seg_hi):
    """Uniform grid of the segment boxes: the three axes' cell bounds, the number of
    cells per axis and the segments of each cell (CSR, ascending)."""
    nseg = seg_lo.shape[0]
    lo = np.empty(3)
    hi = np.empty(3)
    for c in range(3):
        lo[c] = seg_lo[0, c]
        hi[c] = seg_hi[0, c]
        for j in range(1, nseg):
            lo[c] = min(lo[c], seg_lo[j, c])
            hi[c] = max(hi[c], seg_hi[j, c])
    size = 0.0
    for j in range(nseg):
        size += max(seg_hi[j, 0] - seg_lo[j, 0], seg_hi[j, 1] - seg_lo[j, 1],
                    seg_hi[j, 2] - seg_lo[j, 2])
    size = 1.5 * size / nseg
    nc = np.ones(3, np.int64)
    for c in range(3):
        if hi[c] > lo[c] and size > 0.0:
            nc[c] = min(max(int((hi[c] - lo[c]) / size), 1), 256)
    while nc[0] * nc[1] * nc[2] > 8 * nseg + 64:
        for c in range(3):
            nc[c] = max(1, (nc[c] + 1) // 2)
    bx = _grid_axis(lo[0], hi[0], nc[0])
    by = _grid_axis(lo[1], hi[1], nc[1])
    bz = _grid_axis(lo[2], hi[2], nc[2])
    ncell = nc[0] * nc[1] * nc[2]
    start = np.zeros(ncell + 1, np.int64)
    span = np.empty((nseg, 6), np.int64)
    for j in range(nseg):
        span[j, 0], span[j, 1] = _cell_span(bx, seg_lo[j, 0], seg_hi[j, 0])
        span[j, 2], span[j, 3] = _cell_span(by, seg_lo[j, 1], seg_hi[j, 1])
        span[j, 4], span[j, 5] = _cell_span(bz, seg_lo[j, 2], seg_hi[j, 2])
        for ix in range(span[j, 0], span[j, 1] + 1):
            for iy in range(span[j, 2], span[j, 3] + 1):
                for iz in range(span[j, 4], span[j, 5] + 1):
                    start[(ix * nc[1] + iy) * nc[2] + iz + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:ncell].copy()
    segs = np.empty(start[ncell], np.int64)
    for j in range(nseg):
        for ix in range(span[j, 0], span[j, 1] + 1):
            for iy in range(span[j, 2], span[j, 3] + 1):
                for iz in range(span[j, 4], span[j, 5] + 1):
                    c = (ix * nc[1] + iy) * nc[2] + iz
                    segs[fill[c]] = j
                    fill[c] += 1
    return bx, by, bz, nc, start, segs


@njit(cache=True, inline="always")
def _axis_gap(b, i, p):
    return max(b[i] - p, p - b[i + 1], 0.0)


@njit(cache=True, inline="always")
def _own_cell(b, p):
    """The cell of axis ``b`` holding p clamped into the axis."""
    nc = b.shape[0] - 1
    w = (b[nc] - b[0]) / nc
    i = int((p - b[0]) / w) if w > 0.0 else 0
    i = min(max(i, 0), nc - 1)
    while i > 0 and b[i] > p:
        i -= 1
    while i < nc - 1 and b[i + 1] < p:
        i += 1
    return i


@njit(cache=True, inline="always")
def _axis_range(b, p, i, axis, r2, m0, m1, m2):
    """Cells of axis ``b`` (``axis`` of 0, 1, 2; ``i`` the cell holding the clamped p)
    that can be within ``r2`` of p: ``g0^2 + g1^2 + g2^2 <= r2`` with this axis' gap in
    its place and the other axes' smallest gaps ``m`` (their own cells') in the others.
    Rounding is monotone, so a cell outside fails the full test too.  Contiguous: the gap
    decreases to 0 then grows; (0, -1) when there is none."""
    nc = b.shape[0] - 1
    if not _gap_sum(_axis_gap(b, i, p), axis, m0, m1, m2) <= r2:
        return 0, -1
    a = i
    while a > 0 and _gap_sum(_axis_gap(b, a - 1, p), axis, m0, m1, m2) <= r2:
        a -= 1
    k = i
    while k < nc - 1 and _gap_sum(_axis_gap(b, k + 1, p), axis, m0, m1, m2) <= r2:
        k += 1
    return a, k


@njit(cache=True, inline="always")
def _gap_sum(g, axis, m0, m1, m2):
    """``_box_gap2``'s sum with g in place of gap ``axis`` and the gaps m elsewhere."""
    if axis == 0:
        return g * g + m1 * m1 + m2 * m2
    if axis == 1:
        return m0 * m0 + g * g + m2 * m2
    return m0 * m0 + m1 * m1 + g * g


@njit(cache=True)
def _grid_collect(px, py, pz, r2, bx, by, bz, nc, start, segs, seg_lo, seg_hi, mark, stamp,
                  out):
    """Distinct segments listed in the cells within ``r2`` of p whose own box gap is
    <= r2, into ``out`` (ascending); returns their number.  ``mark`` (nseg,) holds the
    stamp of the last collection that took each segment."""
    k = 0
    ox, oy, oz = _own_cell(bx, px), _own_cell(by, py), _own_cell(bz, pz)
    mx, my, mz = _axis_gap(bx, ox, px), _axis_gap(by, oy, py), _axis_gap(bz, oz, pz)
    ax, kx = _axis_range(bx, px, ox, 0, r2, mx, my, mz)
    ay, ky = _axis_range(by, py, oy, 1, r2, mx, my, mz)
    az, kz = _axis_range(bz, pz, oz, 2, r2, mx, my, mz)
    for ix in range(ax, kx + 1):
        gx = _axis_gap(bx, ix, px)
        for iy in range(ay, ky + 1):
            gy = _axis_gap(by, iy, py)
            for iz in range(az, kz + 1):
                gz = _axis_gap(bz, iz, pz)
                if not gx * gx + gy * gy + gz * gz <= r2:
                    continue
                c = (ix * nc[1] + iy) * nc[2] + iz
                for q in range(start[c], start[c + 1]):
                    j = segs[q]
                    if mark[j] == stamp:
                        continue
                    mark[j] = stamp
                    if _box_gap2(px, py, pz, seg_lo, seg_hi, j) <= r2:
                        out[k] = j
                        k += 1
    for a in range(1, k):   # insertion sort: a few segments
        j = out[a]
        b = a - 1
        while b >= 0 and out[b] > j:
            out[b + 1] = out[b]
            b -= 1
        out[b + 1] = j
    return k


@njit(cache=True)
def _distance_by_grid(px, py, pz, verts, is_tri, seg_lo, seg_hi, bx, by, bz, nc, start,
                      segs, mark, stamp, cand):
    """``_distance_to_surface`` through the grid, same result bit for bit (section doc):
    the nearest box (lowest index on ties) among the segments within the gap of the
    nearest box of p's own cell, then, ascending, the segments within the first distance
    (grown like the block search's test) under the block search's test.  Returns
    (d, nx, ny, nz, ok); ``ok`` False (nothing found in p's cell) leaves it to the block
    search.  Uses stamps ``stamp`` and ``stamp + 1`` of ``mark``."""
    # an upper bound of the smallest box gap: the boxes listed in p's own cell
    g0 = np.inf
    c = (_own_cell(bx, px) * nc[1] + _own_cell(by, py)) * nc[2] + _own_cell(bz, pz)
    for q in range(start[c], start[c + 1]):
        g = _box_gap2(px, py, pz, seg_lo, seg_hi, segs[q])
        if g < g0:
            g0 = g
    if not g0 < np.inf:
        return 0.0, 0.0, 0.0, 0.0, False
    # collected within the first gap grown like the final test, so that the final search
    # can mostly reuse the list: a superset of the boxes within g0 has the same nearest box
    r1 = g0 * (1.0 + 2.1e-3)
    k = _grid_collect(px, py, pz, r1, bx, by, bz, nc, start, segs, seg_lo, seg_hi, mark,
                      stamp, cand)
    first = -1
    gmin = np.inf
    for q in range(k):   # ascending: the strict test keeps the lowest index on ties
        j = cand[q]
        g = _box_gap2(px, py, pz, seg_lo, seg_hi, j)
        if g < gmin:
            gmin = g
            first = j
    if first < 0:
        return 0.0, 0.0, 0.0, 0.0, False
    best = _distance_of(px, py, pz, verts, first, is_tri[first])
    nx, ny, nz = _normal_of(verts, first)
    ab = abs(best)
    r2 = ab * ab * (1.0 + 2.1e-3)
    if not r2 < np.inf:
        return 0.0, 0.0, 0.0, 0.0, False
    if r2 > r1:   # else every box within r2 is in the list already (ascending too)
        k = _grid_collect(px, py, pz, r2, bx, by, bz, nc, start, segs, seg_lo, seg_hi, mark,
                          stamp + 1, cand)
    for q in range(k):
        j = cand[q]
        if j == first:
            continue
        ab = abs(best)
        if _box_gap2(px, py, pz, seg_lo, seg_hi, j) > ab * ab * (1.0 + 2.1e-3):
            continue
        d = _distance_of(px, py, pz, verts, j, is_tri[j])
        ad = abs(d)
        if ad < ab * (1.0 - 1e-3):
            best = d
            nx, ny, nz = _normal_of(verts, j)
        elif ad <= ab * (1.0 + 1e-3):
            mx, my, mz = _normal_of(verts, j)
            nx, ny, nz = nx + mx, ny + my, nz + mz
            if ad < ab:
                best = d
    nn = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nn > 0.0:
        nx, ny, nz = nx / nn, ny / nn, nz / nn
    return best, nx, ny, nz, True


@njit(cache=True)
def _distances_of(pts, i0, i1, verts, is_tri, seg_lo, seg_hi, blk_lo, blk_hi, grid, d_out,
                  n_out):
    """Points i0 <= i < i1 of ``_signed_distances_*`` (one scratch buffer for all), through
    the grid when one is given (``grid[5]``, the cell lists, not empty)."""
    bgap = np.empty(blk_lo.shape[0])
    bx, by, bz, nc, start, segs = grid
    use_grid = segs.shape[0] > 0
    mark = np.full(verts.shape[0] if use_grid else 0, -1, np.int64)
    cand = np.empty(verts.shape[0] if use_grid else 0, np.int64)
    for i in range(i0, i1):
        px, py, pz = pts[i, 0], pts[i, 1], pts[i, 2]
        ok = False
        if use_grid and math.isfinite(px) and math.isfinite(py) and math.isfinite(pz):
            d, nx, ny, nz, ok = _distance_by_grid(px, py, pz, verts, is_tri, seg_lo, seg_hi,
                                                  bx, by, bz, nc, start, segs, mark,
                                                  2 * (i - i0), cand)
        if not ok:
            d, nx, ny, nz = _distance_to_surface(px, py, pz, verts, is_tri, seg_lo, seg_hi,
                                                 blk_lo, blk_hi, bgap)
        d_out[i] = d
        n_out[i, 0] = nx
        n_out[i, 1] = ny
        n_out[i, 2] = nz


CHUNK = 256   # points per parallel task


@njit(cache=True)
def _search_index(seg_lo, seg_hi, use_grid):
    """Block boxes, and the grid (empty cell lists without ``use_grid``)."""
    blk_lo, blk_hi = _block_boxes(seg_lo, seg_hi)
    if use_grid:
        grid = build_grid(seg_lo, seg_hi)
    else:
        e = np.zeros(1)
        grid = (e, e, e, np.ones(3, np.int64), np.zeros(2, np.int64), np.empty(0, np.int64))
    return blk_lo, blk_hi, grid


@njit(parallel=True, cache=True)
def _signed_distances_parallel(pts, verts, is_tri, seg_lo, seg_hi, use_grid=True):
    k = pts.shape[0]
    d_out = np.full(k, FAR)
    n_out = np.zeros((k, 3))
    blk_lo, blk_hi, grid = _search_index(seg_lo, seg_hi,
                                         use_grid and verts.shape[0] >= GRID_MIN_SEGMENTS)
    for c in prange((k + CHUNK - 1) // CHUNK):
        _distances_of(pts, c * CHUNK, min(k, (c + 1) * CHUNK), verts, is_tri, seg_lo, seg_hi,
                      blk_lo, blk_hi, grid, d_out, n_out)
    return d_out, n_out


@njit(cache=True)
def _signed_distances_serial(pts, verts, is_tri, seg_lo, seg_hi, use_grid=True):
    """``use_grid=False``: the block search only (the reference of the grid's tests)."""
    k = pts.shape[0]
    d_out = np.full(k, FAR)
    n_out = np.zeros((k, 3))
    blk_lo, blk_hi, grid = _search_index(seg_lo, seg_hi,
                                         use_grid and verts.shape[0] >= GRID_MIN_SEGMENTS)
    _distances_of(pts, 0, k, verts, is_tri, seg_lo, seg_hi, blk_lo, blk_hi, grid, d_out, n_out)
    return d_out, n_out


# Work (point x (blocks + one block of segments)) below which the serial loop is used:
# starting the threads costs more than the work.  Measured on the 2-core machine: 2,523
# points on 841 segments (work 1.7e5) take 2.0-3.1 ms serial and 0.8-1.2 ms in parallel.
PARALLEL_MIN_WORK = 100_000


def signed_distances(pts, verts, is_tri, seg_lo, seg_hi):
    """Signed distance of each point to the surface and the normal of its nearest segment.

    pts (k, 3); verts (nseg, 4, 3); seg_lo/seg_hi (nseg, 3) segment bounding boxes.
    Returns d (k,) and unit normals (k, 3).  One writer per point and the same per-point
    code in both loops: the result does not depend on the thread count or the loop used.
    """
    nblock = (verts.shape[0] + BLOCK - 1) // BLOCK
    if pts.shape[0] * (nblock + BLOCK) >= PARALLEL_MIN_WORK:
        return _signed_distances_parallel(pts, verts, is_tri, seg_lo, seg_hi)
    return _signed_distances_serial(pts, verts, is_tri, seg_lo, seg_hi)


def boxes(verts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-segment bounding boxes (nseg, 3) of ``verts``."""
    return verts.min(axis=1), verts.max(axis=1)


def surface_distances(pts: np.ndarray, verts: np.ndarray, is_tri: np.ndarray):
    """``signed_distances`` with the boxes computed here (convenience for callers/tests)."""
    lo, hi = boxes(verts)
    pts = np.ascontiguousarray(pts, np.float64).reshape(-1, 3)
    return signed_distances(pts, np.ascontiguousarray(verts), np.asarray(is_tri, np.bool_), lo, hi)
