"""``/SPH/INOUT`` open boundaries: inlets (Ityp 1), outlets (2), non-reflective frontiers
(3) and control sections (4), with the reserve of inactive particles and the flow output.

``InOutSet(model, state, nodes)`` is built once; the cycle calls its hooks in the order of
radioss_sph_inout.md 3.12 (docs/ARCHITECTURE.md, "/SPH/INOUT hooks"):

    injected = inout.begin_cycle(state, nodes, t, dt1)   # reset zones, inlet zones, injection
    inout.after_neighbours(state, nodes, t, dt1)        # outlet/NRF zones, crossings, switch-off
    inout.after_density(state, dt1)                     # outlet/NRF density copy
    inout.after_material(state, t, dt1)                 # outlet/NRF pressure
    inout.impose_velocity(state, t, dt2, dt12)          # inlet Vn, outlet extrapolation
    inout.measure(state, dt2)                           # filtered cumulated flow

Conditions are processed in ascending ``inout_id``; ``state.zone = 1 + k`` refers to
``conditions[k]``.  Energies booked by the conditions are in ``external_work`` (work
units); particle and mass totals in ``n_injected``, ``mass_injected``, ``n_exited``,
``mass_exited``; ``accounting(state)`` checks the identity of decisions.md 4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from radsph.boundaries.inout import preflight
from radsph.boundaries.inout.frontier import FrontierCondition
from radsph.boundaries.inout.inlet import InletCondition
from radsph.boundaries.inout.outlet import OutletCondition
from radsph.boundaries.inout.reserve import deactivate
from radsph.boundaries.inout.section import SectionCondition, part_speed_max
from radsph.boundaries.inout.surfaces import (
    MODE_NAMES,
    MODE_NODES,
    MODE_POINTS,
    MODE_SEGMENTS,
    SurfaceGeometry,
)
from radsph.boundaries.inout.zones import (
    nearest_non_outgoing,
    non_outgoing,
    reset_zones,
    rows_by_zone,
)

__all__ = ["InOutSet", "Accounting"]


@dataclass
class Accounting:
    """Particle and mass totals (decisions.md 4)."""

    n_active: int
    n_reserve: int
    n_total: int
    m_active: float
    m_initial: float
    m_injected: float
    m_exited: float
    n_injected: int = 0
    n_exited: int = 0

    @property
    def mass_error(self) -> float:
        """M_active - (M_active(0) + M_injected - M_exited)."""
        return self.m_active - (self.m_initial + self.m_injected - self.m_exited)


def _surface_of(spec, model) -> SurfaceGeometry:
    mode = int(spec.surface_mode)
    if mode == MODE_SEGMENTS:
        segs = np.asarray(spec.segments, np.int64).reshape(-1, 4)
        if segs.shape[0] == 0 and spec.surf_ID and spec.surf_ID in model.surfaces:
            segs = np.asarray(model.surfaces[spec.surf_ID].segments, np.int64)
        if segs.shape[0] == 0:
            raise ValueError(f"/SPH/INOUT/{spec.inout_id}: surface {spec.surf_ID} has no segment")
        return SurfaceGeometry(MODE_SEGMENTS, segments=segs)
    if mode == MODE_POINTS:
        return SurfaceGeometry(MODE_POINTS, points=np.array([spec.M, spec.M1, spec.M2], float))
    if mode == MODE_NODES:
        return SurfaceGeometry(MODE_NODES, nodes3=np.asarray(spec.nodes3, np.int64))
    raise ValueError(f"/SPH/INOUT/{spec.inout_id}: unknown surface mode {mode}")


class InOutSet:
    """All /SPH/INOUT conditions of a model and their per-cycle hooks (module doc)."""

    def __init__(self, model, state, nodes=None):
        part_ids = np.asarray(state.parts.part_id, np.int64)
        index_of_part = {int(p): k for k, p in enumerate(part_ids)}
        tstop = float(getattr(getattr(model, "engine", None), "Tstop", 0.0) or 0.0)
        self.tstop = tstop
        self.conditions: list = []
        for k, spec in enumerate(sorted(model.inouts.values(), key=lambda s: s.inout_id)):
            if spec.part_id not in index_of_part:
                raise ValueError(f"/SPH/INOUT/{spec.inout_id}: part {spec.part_id} has no "
                                 f"SPH particles")
            p = index_of_part[spec.part_id]
            surface = _surface_of(spec, model)
            if spec.Ityp == 1:
                cond = InletCondition(k, spec, p, spec.part_id, surface, model, state, tstop)
                cond.set_areas(surface.vertices(state, nodes))
            elif spec.Ityp == 2:
                cond = OutletCondition(k, spec, p, spec.part_id, surface, model, state)
            elif spec.Ityp == 3:
                cond = FrontierCondition(k, spec, p, spec.part_id, surface, model, state)
            elif spec.Ityp == 4:
                cond = SectionCondition(k, spec, p, spec.part_id, surface)
            else:
                raise ValueError(f"/SPH/INOUT/{spec.inout_id}: Ityp {spec.Ityp} not in 1..4")
            if surface.area0 is None:
                from radsph.boundaries.inout.surfaces import segment_areas
                surface.area0 = segment_areas(surface.vertices(state, nodes), surface.is_tri)
            self.conditions.append(cond)
        self.is_inlet_flag = np.array([True] + [c.Ityp == 1 for c in self.conditions])
        self.cond_parts = np.unique([c.part_index for c in self.conditions]).astype(np.int32)
        self.of_condition = np.zeros(len(part_ids), np.bool_)   # part index -> has a condition
        self.of_condition[self.cond_parts] = True
        self.nonout = np.zeros(state.n, np.uint8)               # reused by non_outgoing
        self.external_work = 0.0
        self.mass_injected = 0.0
        self.mass_exited = 0.0
        self.n_injected = 0
        self.n_exited = 0
        active = state.active == 1
        self.m_initial = float(np.sum(state.mass[active]))
        self.n_total = state.n
        self.nearest = np.full(state.n, -1, np.int64)
        self.warnings = preflight.check(self, state, nodes, tstop) if self.conditions else []

    # ------------------------------------------------------------------ helpers
    @property
    def inlets(self):
        return [c for c in self.conditions if c.Ityp == 1]

    @property
    def outflows(self):
        """Outlets and non-reflective frontiers (Ityp 2 and 3)."""
        return [c for c in self.conditions if c.Ityp in (2, 3)]

    @property
    def measured(self):
        """Conditions with a crossing count (Ityp 2, 3, 4)."""
        return [c for c in self.conditions if c.Ityp in (2, 3, 4)]

    # ------------------------------------------------------------------ hooks
    def begin_cycle(self, state, nodes, t: float, dt1: float) -> bool:
        """Reset zone flags, set inlet zone velocities, accumulate flux, inject (3.3, 3.4).

        Returns True when particles were injected (the cycle must re-sort).  Raises
        ``SolverStop`` when an inlet's reserve is empty.
        """
        if not self.conditions:
            return False
        for c in self.conditions:   # zones, rows and activity change from here on
            c.cached_rows = None
        if self.nearest.shape[0] != state.n:
            self.nearest = np.full(state.n, -1, np.int64)
        reset_zones(state.zone, state.part, self.of_condition)
        injected = 0
        for c in self.inlets:
            k, mass, work = c.begin_cycle(state, nodes, t, dt1)
            injected += k
            self.n_injected += k
            self.mass_injected += mass
            self.external_work += work
        return injected > 0

    def after_neighbours(self, state, nodes, t: float, dt1: float) -> None:
        """Outlet/NRF zones and SPHVELN, crossing counts, switch-off (3.5, 3.6, 3.10).

        The zone rows of every condition are then kept (``Condition.cached_rows``) for the
        later hooks of the cycle: nothing changes zones, rows or activity until the next
        ``begin_cycle``.  A switched-off particle stays in the neighbour lists of this
        cycle: every later reader skips it (the physics kernels by its zero volume or its
        activity, the outlet extrapolation by ``non_outgoing``), and the lists are rebuilt
        from active rows at the next classification.
        """
        for c in self.conditions:
            c.cached_rows = None
        if not self.conditions:
            return
        self.nearest[:] = -1
        vmax = {}   # largest speed per part, shared by the conditions of a part
        for c in self.measured:
            if dt1 > 0.0 and c.part_index not in vmax:
                vmax[c.part_index] = part_speed_max(state.part, state.active, state.v,
                                                    c.part_index)
            c.count_crossings(state, nodes, dt1, vmax=vmax.get(c.part_index))
        for c in self.outflows:
            c.classify(state, nodes)
        zone_rows = rows_by_zone(state.zone, len(self.conditions))
        outflows = self.outflows
        if outflows:
            self._switch_off(state, t, outflows, zone_rows)
        for c, rows in zip(self.conditions, zone_rows, strict=True):
            c.cached_rows = rows

    def _switch_off(self, state, t, outflows, zone_rows) -> None:
        """Nearest non-outgoing neighbour of the outflow zone rows; rows without any are
        deactivated (their entries of ``zone_rows`` dropped)."""
        nonout = self.nonout = non_outgoing(state, self.is_inlet_flag, self.nonout)
        nl = state.neighbours
        start = np.asarray(nl.nbr_start, np.int64)
        end = np.asarray(nl.nbr_end, np.int64)
        nbr = np.asarray(nl.nbr)
        owner = np.asarray(state.ghosts.owner, np.int64)
        for c in outflows:
            rows = zone_rows[c.index]
            if rows.size == 0:
                continue
            if start.shape[0] < state.n + 1:   # no neighbour lists: switch nothing off
                continue
            near, has = nearest_non_outgoing(rows, state.x, start, end, nbr, state.n,
                                             owner, nonout)
            self.nearest[rows] = near
            off = rows[has == 0]
            if off.size:
                kinetic, internal, mass = deactivate(state, off, remove_kinetic=t > 0.0)
                self.nearest[off] = -1
                zone_rows[c.index] = rows[has != 0]
                work = -(kinetic + internal)
                c.external_work += work
                self.external_work += work
                c.n_out += int(off.size)
                c.mass_out += mass
                self.n_exited += int(off.size)
                self.mass_exited += mass

    def after_density(self, state, dt1: float) -> None:
        """Outlet/NRF zone density and strain rate from the nearest non-outgoing (3.7)."""
        for c in self.outflows:
            c.after_density(state, self.nearest, dt1)

    def after_material(self, state, t: float, dt1: float) -> None:
        """Outlet pressure (Ityp 2) and NRF law (Ityp 3) on the spherical stress (3.8)."""
        for c in self.outflows:
            self.external_work += c.after_material(state, self.nearest, t, dt1, self.nonout)

    def impose_velocity(self, state, t: float, dt2: float, dt12: float) -> None:
        """Inlet normal velocity and outlet/NRF extrapolation through ``state.a`` (3.9)."""
        for c in self.inlets:
            self.external_work += c.impose_velocity(state, t, dt2, dt12)
        outflows = self.outflows
        if outflows:
            nonout = self.nonout = non_outgoing(state, self.is_inlet_flag, self.nonout)
            for c in outflows:
                self.external_work += c.impose_velocity(state, self.nearest, nonout, dt12)

    def measure(self, state, dt2: float) -> None:
        """Filtered cumulated crossing mass ``flow`` of Ityp 2, 3, 4 (3.10)."""
        for c in self.measured:
            c.measure(dt2)

    # ------------------------------------------------------------------ outputs
    def accounting(self, state, rtol: float = 1e-9) -> Accounting:
        """Totals of decisions.md 4; asserts ``N_active + N_reserve = N_total`` and
        ``M_active = M_active(0) + M_injected - M_exited`` (relative ``rtol``)."""
        active = state.active == 1
        n_reserve = int(np.sum(state.reserve.count)) if state.reserve is not None else 0
        acc = Accounting(
            n_active=int(np.count_nonzero(active)), n_reserve=n_reserve, n_total=state.n,
            m_active=float(np.sum(state.mass[active])), m_initial=self.m_initial,
            m_injected=self.mass_injected, m_exited=self.mass_exited,
            n_injected=self.n_injected, n_exited=self.n_exited)
        if acc.n_active + acc.n_reserve != acc.n_total:  # explicit: also under python -O
            raise AssertionError(f"particle accounting: {acc.n_active} active + "
                                 f"{acc.n_reserve} reserve != {acc.n_total} total")
        scale = max(abs(acc.m_initial) + abs(acc.m_injected), 1e-300)
        if not abs(acc.mass_error) <= rtol * scale:
            raise AssertionError(
                f"mass accounting: active {acc.m_active!r} != initial {acc.m_initial!r} + "
                f"injected {acc.m_injected!r} - exited {acc.m_exited!r}")
        return acc

    def listing_lines(self) -> list[str]:
        """Text lines describing every condition, for the starter listing."""
        lines = [f"SPH INLET/OUTLET CONDITIONS: {len(self.conditions)}"]
        for c in self.conditions:
            s = c.surface
            lines.append(f"  /SPH/INOUT/{c.inout_id}  '{c.title}'  Ityp {c.Ityp} {c.type_name}")
            lines.append(f"    part {c.part_id}   surface: {MODE_NAMES[s.mode]}"
                         + (f" of surf_ID {c.spec.surf_ID}" if s.mode == MODE_SEGMENTS else ""))
            area = float(np.sum(s.area0)) if s.area0 is not None else math.nan
            lines.append(f"    segments {s.n_segments}   area {area:.6g}"
                         + (f"   Dist {c.Dist:.6g}" if c.Ityp != 4 else
                            "   Dist from the fastest particle every cycle"))
            if c.Ityp == 1:
                lines.append(f"    particle mass {c.mp:.6g}   h of new particles {c.h_new:.6g}")
            if c.Ityp == 2:
                lines.append("    zone pressure: " + c.pressure_rule())
            if c.Ityp in (2, 3, 4) and c.spec.Fcut > 0.0:
                lines.append(f"    flow filter: 4-pole Butterworth, Fcut {c.spec.Fcut:.6g}")
            if c.Ityp == 3:
                lines.append(f"    lc {c.lc:.6g}   sound speed {c.c0:.6g}   "
                             f"cutoff frequency fc = c/(4 pi lc) = {c.fc:.6g}")
        return lines

    def balance_lines(self, state) -> list[str]:
        """Mass in/out per condition and the accounting identity (for every output)."""
        lines = []
        for c in self.conditions:
            lines.append(f"  /SPH/INOUT/{c.inout_id} {c.type_name}: in {c.n_in} ({c.mass_in:.6g})"
                         f"  out {c.n_out} ({c.mass_out:.6g})  flow {c.flow:.6g}")
        a = self.accounting(state)
        lines.append(f"  particles: active {a.n_active} + reserve {a.n_reserve} = {a.n_total}"
                     f"   (injected {a.n_injected}, exited {a.n_exited})")
        lines.append(f"  mass: active {a.m_active:.9g} = initial {a.m_initial:.9g} + injected "
                     f"{a.m_injected:.9g} - exited {a.m_exited:.9g}")
        return lines
