"""Control section, Ityp 4, and the crossing count of outlets and NRFs
(radioss_sph_inout.md 3.10, 3.11; decisions.md defect 1).

Each cycle, for the particles near the surface, the old position is ``x - DT_old v - s``
(``s``: the /SPH/SHIFT displacement of the last step, ``state.shift``, zero without it) and
the old surface is made of the nodes at ``x_node - DT_old v_node`` (fixed points do not
move).  ``DT_old`` is the step that produced the current positions (the hook's ``dt1``; 0
at the first cycle, so nothing is counted then).  A particle crossed when
``d_old d_new < 0``:

* Ityp 4: ``+m`` when it crosses along ``+n`` (``d_old < 0 < d_new``), ``-m`` back;
* Ityp 2 and 3: ``+m`` from ``d > 0`` to ``d < 0`` (outflow along ``-n``), ``-m`` back.

A sign change is a crossing only when the path can have gone through the surface:
``|d_old| + |d_new| <= DT_old (|v - w| + s_n) + |s|`` with ``w`` the mean velocity of the
surface nodes and ``s_n`` their largest deviation from it (the signed distance changes at
most that much).  So a particle passing beside the edge of a finite section is not
counted, and a rigidly moving surface counts exactly what a fixed one counts in its frame.
``m`` is the mass of the crossing particle itself.  The running sum is ``flow_raw``; the
filtered value ``flow`` (``/TH/SPH_FLOW`` FLOW) comes from ``flow_filter``.  For Ityp 4 the
search margin is ``(v_max + v_nodes) DT_old`` plus the largest shift (Radioss recomputes
its ``Dist`` from the fastest particle), nothing else in the state is changed.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from radsph.boundaries.inout.flow_filter import ButterworthFilter
from radsph.boundaries.inout.surfaces import _block_boxes, _distance_to_surface, boxes
from radsph.boundaries.inout.zones import ROW_CHUNK, Condition, _rows_in_box


@njit(parallel=True, cache=True)
def part_speed_max(part, active, v, p):
    """Largest speed of the active particles of part p; -1 when there is none (maximum
    per chunk of rows, then over the chunks: exact, any thread count)."""
    n = part.shape[0]
    nc = (n + ROW_CHUNK - 1) // ROW_CHUNK
    chunk_best = np.full(nc, -1.0)
    for c in prange(nc):
        best = -1.0
        for i in range(c * ROW_CHUNK, min(n, (c + 1) * ROW_CHUNK)):
            if part[i] == p and active[i] == 1:
                s2 = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2]
                if s2 > best:
                    best = s2
        chunk_best[c] = best
    best = -1.0
    for c in range(nc):
        if chunk_best[c] > best:
            best = chunk_best[c]
    return math.sqrt(best) if best >= 0.0 else -1.0


@njit(cache=True)
def largest_row_norm(a):
    """Largest Euclidean norm of the rows of ``a`` (N, 3); 0 for no row (no temporary)."""
    best = 0.0
    for i in range(a.shape[0]):
        s2 = (a[i, 0] * a[i, 0] + a[i, 1] * a[i, 1]) + a[i, 2] * a[i, 2]
        if s2 > best:
            best = s2
    return math.sqrt(best)


class CrossingCounter:
    """Signed mass crossing a condition's surface between two cycles."""

    def __init__(self, positive_along_normal: bool):
        self.positive_along_normal = bool(positive_along_normal)

    def count(self, cond: Condition, state, nodes, dt_old: float, extra_margin: float = 0.0,
              keep: bool = False, vmax: float | None = None):
        """Signed crossing mass and number of crossings (signed) during the last step.

        ``keep``: also store on ``cond.near_surface`` the candidates (ascending rows of the
        part inside the search box), their signed distance to the new surface and its
        normal, with the new vertices, for ``classify`` (None when nothing was measured).
        ``vmax``: the part's largest speed when the caller knows it (``part_speed_max``).
        """
        cond.near_surface = None
        if dt_old <= 0.0:
            return 0.0, 0
        surf = cond.surface
        verts_new = surf.vertices(state, nodes)
        verts_old = surf.vertices(state, nodes, dt_back=dt_old) if surf.moves else verts_new
        vnode = surf.node_speed_max(state, nodes)
        scale = float(np.max(np.abs(verts_new))) + 1.0
        both = np.concatenate([verts_new, verts_old]).reshape(-1, 3)
        lo_n, hi_n = boxes(verts_new)
        lo_o, hi_o = boxes(verts_old)
        w, spread = surf.node_motion(state, nodes)
        is_tri = np.ascontiguousarray(surf.is_tri)
        if vmax is None:
            vmax = part_speed_max(state.part, state.active, state.v, cond.part_index)
        shift = state.shift
        shift_max = largest_row_norm(shift)
        m_plus, m_minus, rows, d_new, n_new = _crossing_masses(
            state.part, state.active, state.x, state.v, shift, shift_max, state.mass,
            cond.part_index,
            both.min(axis=0), both.max(axis=0), vnode, float(extra_margin), scale,
            float(dt_old), np.ascontiguousarray(verts_new), lo_n, hi_n,
            np.ascontiguousarray(verts_old), lo_o, hi_o, is_tri,
            np.asarray(w, np.float64), float(spread), float(vmax))
        if keep and vmax >= 0.0:
            cond.near_surface = (verts_new, rows, d_new, n_new)
        mass_plus = float(np.sum(m_plus))
        mass_minus = float(np.sum(m_minus))
        n_plus, n_minus = int(m_plus.size), int(m_minus.size)
        if self.positive_along_normal:
            return mass_plus - mass_minus, n_plus - n_minus
        return mass_minus - mass_plus, n_minus - n_plus


@njit(parallel=True, cache=True)
def _crossing_masses(part, active, x, v, shift, shift_max, mass, p, box_lo, box_hi, vnode,
                     extra_margin, scale, dt_old, verts_new, lo_n, hi_n, verts_old, lo_o, hi_o,
                     is_tri, w, spread, vmax):
    """Masses (ascending rows) of the particles of part p that crossed along +n and along
    -n during the last step, in one compiled pass (``CrossingCounter.count``): the
    fastest particle of the part (speed ``vmax``, -1 when there is none) sets the search
    margin, candidates are the active rows of the part strictly inside the box of both
    surfaces grown by it, and each candidate is measured at ``x`` against the new surface
    and, only when ``|d_new|`` is within its reach (``|d_old| + |d_new| >= |d_new|`` in
    floating point too, so no crossing is lost), at ``x - DT_old v - shift`` against the old
    one (``shift``: one zero row, or one row per particle; ``shift_max`` its largest size).
    Same arithmetic as the array expressions it replaces, so the same bits; candidates are
    measured in parallel chunks and the masses gathered in row order, so the sums do not
    depend on the thread count.  Also returns the candidate rows, their ``d_new`` and the
    normal of their nearest new segment."""
    empty = np.empty(0)
    if vmax < 0.0:   # no active particle of the part
        return empty, empty, np.empty(0, np.int64), empty, np.empty((0, 3))
    margin = max(extra_margin, (vmax + vnode) * dt_old * 1.01 + shift_max) + 1e-12 * scale
    last = shift.shape[0] - 1
    lo0, lo1, lo2 = box_lo[0] - margin, box_lo[1] - margin, box_lo[2] - margin
    hi0, hi1, hi2 = box_hi[0] + margin, box_hi[1] + margin, box_hi[2] + margin
    blo_n, bhi_n = _block_boxes(lo_n, hi_n)
    blo_o, bhi_o = _block_boxes(lo_o, hi_o)
    rows = _rows_in_box(part, active, x, p, np.array([lo0, lo1, lo2]),
                        np.array([hi0, hi1, hi2]))
    count = rows.shape[0]
    d_rows = np.empty(count)
    n_rows = np.empty((count, 3))
    side = np.zeros(count, np.int8)   # +1 crossed along +n, -1 along -n, 0 not crossed
    nchunks = max((count + 255) // 256, 1)
    for c in prange(nchunks):   # one writer per candidate; masses gathered in row order
        bgap = np.empty(max(blo_n.shape[0], blo_o.shape[0]))
        for q in range(c * 256, min(count, c * 256 + 256)):
            i = rows[q]
            d_new, nx, ny, nz = _distance_to_surface(x[i, 0], x[i, 1], x[i, 2], verts_new,
                                                     is_tri, lo_n, hi_n, blo_n, bhi_n, bgap)
            d_rows[q] = d_new
            n_rows[q, 0] = nx
            n_rows[q, 1] = ny
            n_rows[q, 2] = nz
            ux, uy, uz = v[i, 0] - w[0], v[i, 1] - w[1], v[i, 2] - w[2]
            k = min(i, last)
            s0, s1, s2 = shift[k, 0], shift[k, 1], shift[k, 2]
            reach = (dt_old * (math.sqrt((ux * ux + uy * uy) + uz * uz) + spread)
                     + math.sqrt((s0 * s0 + s1 * s1) + s2 * s2))
            if not abs(d_new) <= reach * (1 + 1e-9):   # then |d_old| + |d_new| > reach too
                continue
            ox = x[i, 0] - dt_old * v[i, 0] - s0
            oy = x[i, 1] - dt_old * v[i, 1] - s1
            oz = x[i, 2] - dt_old * v[i, 2] - s2
            d_old = _distance_to_surface(ox, oy, oz, verts_old, is_tri, lo_o, hi_o, blo_o,
                                         bhi_o, bgap)[0]
            if not d_old * d_new < 0.0:
                continue
            if not abs(d_old) + abs(d_new) <= reach * (1 + 1e-9):
                continue
            if d_old < 0.0:      # moved along +n
                side[q] = 1
            elif d_old > 0.0:    # moved along -n
                side[q] = -1
    kp = 0
    km = 0
    for q in range(count):
        kp += side[q] == 1
        km += side[q] == -1
    m_plus = np.empty(kp)
    m_minus = np.empty(km)
    kp = 0
    km = 0
    for q in range(count):
        if side[q] == 1:
            m_plus[kp] = mass[rows[q]]
            kp += 1
        elif side[q] == -1:
            m_minus[km] = mass[rows[q]]
            km += 1
    return m_plus, m_minus, rows, d_rows, n_rows


class SectionCondition(Condition):
    """/SPH/INOUT Ityp 4: counts the crossing mass, changes nothing (see module doc)."""

    def __init__(self, index, spec, part_index, part_id, surface):
        super().__init__(index, spec, part_index, part_id, surface)
        self.crossing = CrossingCounter(positive_along_normal=True)
        self.filter = ButterworthFilter(spec.Fcut)
        self.n_crossed = 0

    def count_crossings(self, state, nodes, dt_old: float, vmax: float | None = None) -> None:
        dm, dn = self.crossing.count(self, state, nodes, dt_old, vmax=vmax)
        self.flow_raw += dm
        self.n_crossed += dn

    def measure(self, dt2: float) -> None:
        self.flow = self.filter.step(self.flow_raw, dt2)
