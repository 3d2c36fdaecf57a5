"""Model -> simulation state: particle arrays, part and material tables, reserve, nodes.

Starter initialisation of radioss_sph_inout.md sec. 2.2 and radioss_walls_outputs.md 1.3:

* mass and initial volume by ``Flag``: 0 -> m = mp, V0 = mp / rho_ref; 1 -> m = MASS,
  V0 = m / rho_ref; 2 -> V0 = MASS, m = rho_ref V0;
* smoothing length h = property h, or (sqrt(2) V0)^(1/3) (fcc nearest-neighbour distance);
* density rho = rho_ref (``RHO_0``), internal energy per initial volume eint = E0,
  stress sigma = -(C0 - Psh) I;
* particles on or behind a ``/SPHBCS`` plane (d < 1e-3 h_p) have V0 and m divided by
  1 + the number of such planes (the particle coincides with its own ghost);
* reserve particles (``/SPH/RESERVE``) are inactive, parked at the reserve point, with
  the property mass; they get no symmetry-plane mass change (decisions.md 3).
"""

from __future__ import annotations

import numpy as np

from radsph.model import Model
from radsph.state import MaterialTable, NodeState, ParticleState, PartTable, Reserve

SQRT2 = np.sqrt(2.0)


def h_from_volume(vol: np.ndarray) -> np.ndarray:
    """h = (sqrt(2) V)^(1/3): nearest-neighbour distance of an fcc lattice of volume V [L]."""
    return np.cbrt(SQRT2 * vol)


def build_tables(model: Model) -> tuple[PartTable, MaterialTable, dict[int, int], dict[int, int]]:
    """Per-part and per-material constant arrays for the SPH parts of the model."""
    sph_part_ids = sorted({int(p) for p in model.sph.part_id}) if model.sph is not None else []
    mat_ids = sorted({model.parts[p].mat_id for p in sph_part_ids})
    mat_index = {m: k for k, m in enumerate(mat_ids)}
    part_index = {p: k for k, p in enumerate(sph_part_ids)}

    nm = len(mat_ids)
    mats = MaterialTable(
        mat_id=np.array(mat_ids, np.int64), law=np.zeros(nm, np.int32),
        rho_ref=np.zeros(nm), nu_visc=np.zeros(nm), pmin=np.full(nm, -np.inf),
        eos=np.zeros((nm, 9)), shear=np.zeros(nm), yield_a=np.zeros(nm))
    for k, mid in enumerate(mat_ids):
        m = model.materials[mid]
        mats.law[k] = m.law
        mats.rho_ref[k] = m.RHO_0 if m.RHO_0 > 0 else m.RHO_I
        mats.nu_visc[k] = m.Nu
        mats.pmin[k] = m.Pmin
        if m.eos is not None:
            e = m.eos
            mats.eos[k] = (e.C0, e.C1, e.C2, e.C3, e.C4, e.C5, e.C6, e.E0, e.Psh)
        elif m.E > 0:  # linear EOS from the elastic constants
            mats.eos[k, 1] = m.E / (3.0 * (1.0 - 2.0 * m.nu))
        if m.law in (1, 3) and m.E > 0:
            mats.shear[k] = m.E / (2.0 * (1.0 + m.nu))
        if m.law == 3:
            mats.yield_a[k] = m.a

    npart = len(sph_part_ids)
    parts = PartTable(
        part_id=np.array(sph_part_ids, np.int64), mat=np.zeros(npart, np.int32),
        mp=np.zeros(npart), h_new=np.zeros(npart), qa=np.zeros(npart), qb=np.zeros(npart),
        alpha_cs=np.zeros(npart), order=np.zeros(npart, np.int32), xi_stab=np.zeros(npart),
        h_dil=np.zeros(npart), h_1D=np.zeros(npart, np.int32), hmin=np.zeros(npart),
        hmax=np.zeros(npart))
    for k, pid in enumerate(sph_part_ids):
        part = model.parts[pid]
        prop = model.props_sph[part.prop_id]
        kmat = mat_index[part.mat_id]
        rho_ref = mats.rho_ref[kmat]
        parts.mat[k] = kmat
        parts.mp[k] = prop.mp
        parts.h_new[k] = prop.h if prop.h > 0 else float(h_from_volume(np.array(prop.mp / rho_ref)))
        parts.qa[k] = prop.qa
        parts.qb[k] = prop.qb
        parts.alpha_cs[k] = prop.alpha_cs
        parts.order[k] = prop.Order
        parts.xi_stab[k] = prop.Xi_Stab
        parts.h_dil[k] = prop.h_dilatation
        parts.h_1D[k] = prop.h_1D
        parts.hmin[k] = prop.hmin
        parts.hmax[k] = prop.hmax
    return parts, mats, part_index, mat_index


def symmetry_tag_count(x: np.ndarray, model: Model, h_prop: np.ndarray) -> np.ndarray:
    """Number of /SPHBCS planes each point lies on or behind (d < 1e-3 h_p)."""
    count = np.zeros(x.shape[0], np.int64)
    for plane in model.sphbcs:
        d = (x - plane.origin) @ plane.normal
        count += d < 1e-3 * h_prop
    return count


def build_state(model: Model) -> tuple[ParticleState, NodeState]:
    """Create the particle state and the node state of a model at t = 0."""
    sph = model.sph
    parts, mats, part_index, _ = build_tables(model)
    n = 0 if sph is None else int(sph.node.shape[0])
    state = ParticleState.allocate(n, parts=parts, materials=mats)
    state.reserve_point = np.array(model.reserve_point, float)

    if n:
        prow = np.array([part_index[int(p)] for p in sph.part_id], np.int32)
        kmat = parts.mat[prow]
        rho_ref = mats.rho_ref[kmat]
        mp = parts.mp[prow]
        flag = sph.Flag
        vol = np.where(flag == 2, sph.MASS, np.where(flag == 1, sph.MASS, mp) / rho_ref)
        active = ~sph.reserve
        h_prop = parts.h_new[prow]
        h = np.where(flag == 0, h_prop, h_from_volume(vol))

        x = model.node_xyz[sph.node].copy()
        x[~active] = state.reserve_point
        tags = symmetry_tag_count(x, model, h_prop)
        tags[~active] = 0
        vol = vol / (1.0 + tags)

        state.node_id[:] = model.node_ids[sph.node]
        state.part[:] = prow
        state.active[:] = active.astype(np.uint8)
        state.x[:] = x
        state.rho[:] = rho_ref
        state.rho_old[:] = rho_ref
        state.h[:] = h
        state.h0[:] = h
        state.h_sort[:] = h
        state.x_sort[:] = x
        state.vol0[:] = vol
        state.mass[:] = rho_ref * vol
        eos = mats.eos[kmat]
        state.eint[:] = np.where(active, eos[:, 7], 0.0)
        p0 = np.where(active, eos[:, 0] - eos[:, 8], 0.0)
        state.sig[:, 0] = -p0
        state.sig[:, 1] = -p0
        state.sig[:, 2] = -p0
        state.c[:] = np.sqrt(np.abs(eos[:, 1]) / rho_ref)

    state.reserve = build_reserve(state, len(parts.part_id))
    nodes = build_nodes(model, state)
    apply_initial_velocities(model, state, nodes)
    return state, nodes


def build_reserve(state: ParticleState, n_parts: int) -> Reserve:
    """LIFO stacks of the inactive rows of each part (the first reserve row on top)."""
    inactive = np.flatnonzero(state.active == 0)
    capacity = max(1, int(np.bincount(state.part, minlength=n_parts).max(initial=0)))
    stack = np.full((max(n_parts, 1), capacity), -1, np.int64)
    count = np.zeros(max(n_parts, 1), np.int64)
    for p in range(n_parts):
        rows = inactive[state.part[inactive] == p][::-1]
        stack[p, : rows.shape[0]] = rows
        count[p] = rows.shape[0]
    return Reserve(stack=stack, count=count)


def build_nodes(model: Model, state: ParticleState) -> NodeState:
    """Node kinematics for every model node, with the particle row of particle nodes."""
    nn = model.n_nodes
    row = np.full(nn, -1, np.int64)
    if state.n:
        row[node_rows_of_ids(model, state.node_id)] = np.arange(state.n)
    x0 = model.node_xyz.view()          # the starter positions: the model's, never written
    x0.flags.writeable = False
    nodes = NodeState(x=model.node_xyz.copy(), v=np.zeros((nn, 3)), a=np.zeros((nn, 3)),
                      mass=np.zeros(nn), x0=x0, particle_row=row)
    for rb in model.rbodies:
        k = model.node_index.get(rb.node_ID)
        if k is not None:
            nodes.mass[k] += rb.Mass
    return nodes


def refresh_particle_rows(model: Model, state: ParticleState, nodes: NodeState) -> None:
    """Update ``nodes.particle_row`` after the particle rows were permuted."""
    if not state.n:
        return
    nodes.particle_row[node_rows_of_ids(model, state.node_id)] = np.arange(state.n)


def node_rows_of_ids(model: Model, ids: np.ndarray) -> np.ndarray:
    """Rows of ``model.node_xyz`` of the node IDs ``ids`` (vectorised lookup)."""
    sorter = np.argsort(model.node_ids, kind="stable")
    return sorter[np.searchsorted(model.node_ids, ids, sorter=sorter)]


def apply_initial_velocities(model: Model, state: ParticleState, nodes: NodeState) -> None:
    """/INIVEL/TRA at t = 0: v = (Vx, Vy, Vz) in the skew, on active particles and nodes."""
    for iv in model.inivels:
        if iv.Tstart > 0:
            continue  # applied by the cycle at t >= Tstart
        vec = skew_vector(model, iv.skew_ID, np.array([iv.Vx, iv.Vy, iv.Vz]))
        set_group_velocity(model, state, nodes, iv.grnod_ID, vec)


def set_group_velocity(model, state, nodes, grnod_id, vec) -> None:
    group = model.groups[grnod_id].nodes
    rows = nodes.particle_row[group]
    prow = rows[rows >= 0]
    prow = prow[state.active[prow] == 1]
    state.v[prow] = vec
    nodes.v[group[rows < 0]] = vec


def skew_vector(model: Model, skew_id: int, local: np.ndarray) -> np.ndarray:
    """Global components of a vector given in skew (or frame) ``skew_id`` (0 = global)."""
    if not skew_id:
        return local
    frame = model.skews.get(skew_id) or model.frames.get(skew_id)
    return local @ frame.axes
