"""Up-front checks before the first cycle (issue 4 item 8; decisions.md 5).

* Reserve: for each part fed by inlets, the particles needed until Tstop are estimated
  from the inlet functions, ``sum_J floor(integral_0^Tstop rho(t) A_J |Vn(t)| dt / mp)``,
  and compared with the part's reserve (an upper bound when outlets of the same part
  return particles for reuse; the warning then says so).
* Inlet segment areas: the particle spacing along the flow is ``mp/(rho_in A_J)``; it
  matches the spacing ``dx = (mp/rho_ref)^(1/3)`` of the part's lattice when
  ``A_J = mp/(rho_in dx)``.  Segments farther than 20 % from that area are reported.
* Orientation: particles within ``Dist`` on the negative side of a surface only (none on
  the side the normal points to) suggest a normal pointing out of the fluid.
* Overlapping zones of conditions of the same part (keyword comment 8): the particles
  in both zones at the start are counted; the later condition wins.
* ``Dist`` below twice the smoothing length of the part (keyword comment 7) and NRF with
  ``lc <= 0`` are reported.
* Pressure level: a part fed by an inlet (which sets the velocity and the density of what
  it injects) needs an outflow that holds the pressure, an outlet with ``fct_IDP`` or a
  frontier whose relaxation time ``2 lc / c`` is under the crossing time ``L / c``
  (``lc < L / 2``, L the distance from the inlet's surface to the frontier's).  Without
  one the level can grow unless a free surface holds it (validation/FINDINGS.md, OB-1 b).
"""

from __future__ import annotations

import numpy as np

from radsph.boundaries.inout.functions import integral_of_product


def needed_particles(inlet, tstop: float) -> int:
    """Reserve particles an inlet needs from t = 0 to ``tstop`` (estimate)."""
    per_area = integral_of_product(inlet.rho, inlet.vn, 0.0, tstop)
    return int(np.sum(np.floor(per_area * inlet.areas / inlet.mp + 1e-9)))


def _zone_masks(inout, state, nodes):
    """For conditions of Ityp 1-3: (rows, zone mask, fluid-side count, other-side count)
    on the starting positions."""
    out = {}
    for c in inout.conditions:
        if c.Ityp not in (1, 2, 3) or (nodes is None and c.surface.mode != 1):
            continue
        rows, d, _ = c.distances(state, c.surface.vertices(state, nodes), c.Dist)
        plus = (d > 0.0) & (d < c.Dist)
        minus = (d < 0.0) & (d > -c.Dist)
        zone = (plus | (d == 0.0)) if c.Ityp == 1 else minus
        out[c.index] = (rows, zone, int(np.count_nonzero(plus)), int(np.count_nonzero(minus)))
    return out


def _centre(c, state, nodes):
    """Mean of a condition's surface vertices, or None when they cannot be read yet."""
    if nodes is None and c.surface.mode != 1:
        return None
    verts = np.asarray(c.surface.vertices(state, nodes), float).reshape(-1, 3)
    return verts.mean(axis=0) if verts.size else None


def _distance_from(c, inlets, state, nodes):
    """Largest distance [L] from the centre of condition ``c``'s surface to an inlet's, or
    None when a surface cannot be read yet."""
    here = _centre(c, state, nodes)
    ends = [_centre(i, state, nodes) for i in inlets]
    if here is None or any(e is None for e in ends):
        return None
    return max(float(np.linalg.norm(here - e)) for e in ends)


def pressure_level_warnings(inout, state, nodes) -> list[str]:
    """Parts fed by an inlet whose outflows do not hold the pressure level (module doc)."""
    warnings: list[str] = []
    for p in sorted({c.part_index for c in inout.conditions if c.Ityp == 1}):
        inlets = [c for c in inout.conditions if c.Ityp == 1 and c.part_index == p]
        outs = [c for c in inout.conditions if c.Ityp in (2, 3) and c.part_index == p]
        span = {c.index: _distance_from(c, inlets, state, nodes) for c in outs if c.Ityp == 3}
        # an outlet with a pressure function, a frontier with lc < L/2, or one whose
        # distance cannot be told yet (no warning then)
        if not outs or any(c.spec.fct_IDP if c.Ityp == 2 else
                           span[c.index] is None or c.lc < 0.5 * span[c.index]
                           for c in outs):
            continue
        loose = [f"/SPH/INOUT/{c.inout_id} is a continuity outlet (fct_IDP = 0)" if c.Ityp == 2
                 else f"/SPH/INOUT/{c.inout_id} is a frontier with lc = {c.lc:.6g}, not "
                      f"below half its distance {span[c.index]:.6g} from the inlet"
                 for c in outs]
        ids = ", ".join(f"/SPH/INOUT/{c.inout_id}" for c in inlets)
        warnings.append(
            f"part {outs[0].part_id} is fed by {ids} and no outflow holds its pressure: "
            + "; ".join(loose) + ".  Behind an inlet the pressure level can then grow "
            "(unless a free surface holds it, as around a jet in air); give an outlet a "
            "pressure function (fct_IDP) or the frontier a shorter lc "
            "(docs/modelling_notes.md, 'Which outlet')")
    return warnings


def check(inout, state, nodes, tstop: float) -> list[str]:
    """Warnings (text lines) about the /SPH/INOUT set-up; empty when all is well."""
    warnings: list[str] = []
    zones = _zone_masks(inout, state, nodes)
    for c in inout.conditions:
        if c.index not in zones:
            continue
        _, _, fluid_side, other_side = zones[c.index]
        if fluid_side == 0 and other_side > 0:
            warnings.append(
                f"/SPH/INOUT/{c.inout_id}: {other_side} particles of part {c.part_id} "
                f"lie within Dist behind the surface and none in front of it: its normal "
                f"seems to point out of the fluid (it must point into the fluid; reverse the "
                f"segment node order or swap M1 and M2)")
    for a in inout.conditions:
        for b in inout.conditions:
            if a.index >= b.index or a.part_index != b.part_index:
                continue
            if a.index not in zones or b.index not in zones:
                continue
            ra, za, _, _ = zones[a.index]
            rb, zb, _, _ = zones[b.index]
            both = np.intersect1d(ra[za], rb[zb]).size
            if both:
                warnings.append(
                    f"the zones of /SPH/INOUT/{a.inout_id} and /SPH/INOUT/{b.inout_id} "
                    f"overlap ({both} particles in both at the start): /SPH/INOUT/{b.inout_id} "
                    f"wins there; zones must not overlap")
    inlets = [c for c in inout.conditions if c.Ityp == 1]
    by_part: dict[int, list] = {}
    for c in inlets:
        by_part.setdefault(c.part_index, []).append(c)
    for p, conds in by_part.items():
        need = sum(needed_particles(c, tstop) for c in conds)
        have = int(state.reserve.count[p]) if state.reserve is not None else 0
        if need > have:
            ids = ", ".join(f"/SPH/INOUT/{c.inout_id}" for c in conds)
            text = (f"{ids} (inlet of part {conds[0].part_id}) needs about {need} "
                    f"reserve particles until Tstop = {tstop:.6g}, but the part's reserve "
                    f"holds {have}: add at least {need - have} to "
                    f"/SPH/RESERVE/{conds[0].part_id} or the run will stop when the reserve "
                    f"is empty")
            outs = [c for c in inout.conditions if c.Ityp in (2, 3) and c.part_index == p]
            if outs:
                text += (" (unless the outlets " + ", ".join(
                    f"/SPH/INOUT/{c.inout_id}" for c in outs) + " of the same part return "
                    "enough particles in time: they are reused)")
            warnings.append(text)
    for c in inlets:
        rho0 = c.rho(0.0)
        rho = rho0 if rho0 > 0.0 else c.rho_ref
        dx = (c.mp / c.rho_ref) ** (1.0 / 3.0)
        expected = c.mp / (rho * dx)
        bad = np.abs(c.areas - expected) > 0.2 * expected
        if np.any(bad):
            warnings.append(
                f"/SPH/INOUT/{c.inout_id}: {int(np.count_nonzero(bad))} of "
                f"{c.areas.size} inlet segments have an area outside 20 % of "
                f"mp/(rho dx) = {expected:.6g} (areas {c.areas.min():.6g} to "
                f"{c.areas.max():.6g}, dx = {dx:.6g}): injected particles will be spaced "
                f"unevenly along the flow; mesh the inlet surface with segments of about "
                f"that area")
    for c in inout.conditions:
        if c.Ityp in (1, 2, 3):
            h = float(state.parts.h_new[c.part_index])
            if h > 0.0 and c.Dist < 2.0 * h:
                warnings.append(
                    f"/SPH/INOUT/{c.inout_id}: Dist = {c.Dist:.6g} is below twice the "
                    f"smoothing length of part {c.part_id} (2h = {2.0 * h:.6g}); the zone "
                    f"should control particles over at least 2h")
        if c.Ityp == 3 and c.lc <= 0.0:
            warnings.append(
                f"/SPH/INOUT/{c.inout_id}: non-reflective frontier with lc = {c.lc:g}: "
                f"the pressure is set to P_inf at once (give lc > 0)")
    warnings += pressure_level_warnings(inout, state, nodes)
    return warnings
