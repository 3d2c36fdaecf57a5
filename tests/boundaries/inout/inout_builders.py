"""Synthetic states, models and brute-force neighbour lists for the /SPH/INOUT tests."""

from __future__ import annotations

import numpy as np

from radsph.model import Engine, Function, Model, SPHInOut
from radsph.state import MaterialTable, NeighbourLists, NodeState, ParticleState, PartTable, Reserve


def tables(mp=1.0, rho_ref=1000.0, h=0.12, c1=2.0e6, nparts=1, pmin=-np.inf):
    parts = PartTable(
        part_id=np.arange(1, nparts + 1, dtype=np.int64), mat=np.zeros(nparts, np.int32),
        mp=np.full(nparts, mp), h_new=np.full(nparts, h), qa=np.full(nparts, 2.0),
        qb=np.ones(nparts), alpha_cs=np.zeros(nparts), order=np.full(nparts, -1, np.int32),
        xi_stab=np.zeros(nparts), h_dil=np.full(nparts, 1 / 3), h_1D=np.zeros(nparts, np.int32),
        hmin=np.zeros(nparts), hmax=np.zeros(nparts))
    eos = np.zeros((1, 9))
    eos[0, 1] = c1
    mats = MaterialTable(
        mat_id=np.array([1], np.int64), law=np.array([6], np.int32), rho_ref=np.array([rho_ref]),
        nu_visc=np.zeros(1), pmin=np.array([pmin]), eos=eos, shear=np.zeros(1),
        yield_a=np.zeros(1))
    return parts, mats


def make_state(x_active, n_reserve, mp=1.0, rho_ref=1000.0, h=0.12, part=None, nparts=1,
               c1=2.0e6, reserve_parts=None, capacity=None):
    """Active particles at ``x_active`` then ``n_reserve`` reserve rows (part 0 unless
    ``reserve_parts``)."""
    x_active = np.asarray(x_active, float).reshape(-1, 3)
    na = x_active.shape[0]
    n = na + n_reserve
    parts, mats = tables(mp, rho_ref, h, c1, nparts)
    rparts = np.zeros(n_reserve, np.int32) if reserve_parts is None else np.asarray(reserve_parts)
    cap = capacity if capacity is not None else n
    stack = np.zeros((nparts, cap), np.int64)
    count = np.zeros(nparts, np.int64)
    for p in range(nparts):
        rows = na + np.flatnonzero(rparts == p)
        stack[p, :rows.size] = rows
        count[p] = rows.size
    st = ParticleState.allocate(n, parts=parts, materials=mats,
                                reserve=Reserve(stack=stack, count=count))
    st.x[:na] = x_active
    st.active[:na] = 1
    st.part[:na] = 0 if part is None else part
    st.part[na:] = rparts
    st.mass[:] = mp
    st.vol0[:] = mp / rho_ref
    st.rho[:na] = rho_ref
    st.rho_old[:na] = rho_ref
    st.h[:] = h
    st.node_id[:] = np.arange(1, n + 1)
    st.reserve_point = np.array([-100.0, -100.0, -100.0])
    st.x[na:] = st.reserve_point
    return st


def brute_neighbours(state) -> None:
    """True-neighbour CSR: active pairs with r < h_i + h_j, ascending, no self."""
    n = state.n
    act = state.active == 1
    x = state.x
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    near = (d < state.h[:, None] + state.h[None, :]) & act[:, None] & act[None, :]
    np.fill_diagonal(near, False)
    counts = near.sum(axis=1)
    start = np.zeros(n + 1, np.int64)
    np.cumsum(counts, out=start[1:])
    nbr = np.concatenate([np.flatnonzero(near[i]) for i in range(n)] or [np.zeros(0)])
    state.neighbours = NeighbourLists(nbr_start=start, nbr=nbr.astype(np.int32))


def make_nodes(xyz) -> NodeState:
    xyz = np.asarray(xyz, float).reshape(-1, 3)
    k = xyz.shape[0]
    return NodeState(x=xyz.copy(), v=np.zeros((k, 3)), a=np.zeros((k, 3)), mass=np.zeros(k),
                     x0=xyz.copy(), particle_row=np.full(k, -1, np.int64))


def make_model(inouts, node_xyz=None, functions=None, tstop=1.0) -> Model:
    m = Model(path="synthetic.rad")
    if node_xyz is not None:
        m.node_xyz = np.asarray(node_xyz, float).reshape(-1, 3)
        m.node_ids = np.arange(1, m.node_xyz.shape[0] + 1, dtype=np.int64)
    m.inouts = {s.inout_id: s for s in inouts}
    m.functions = {f.fct_id: f for f in (functions or [])}
    m.engine = Engine(Tstop=tstop)
    return m


def function(fct_id, xs, ys) -> Function:
    return Function(fct_id=fct_id, title=f"f{fct_id}", x=np.asarray(xs, float),
                    y=np.asarray(ys, float))


def grid_surface(nx, ny, dx, z=0.0, tri=False, flip=False):
    """Square nx*ny grid in the plane z, normal +z (or -z with ``flip``): node coords and
    segments (quads, or each quad split in two triangles)."""
    xs = np.arange(nx + 1) * dx
    ys = np.arange(ny + 1) * dx
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    xyz = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z)], axis=1)

    def nid(i, j):
        return i * (ny + 1) + j

    segs = []
    for i in range(nx):
        for j in range(ny):
            a, b, c, d = nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)
            quad = [a, b, c, d] if not flip else [a, d, c, b]
            if tri:
                segs.append([quad[0], quad[1], quad[2], quad[2]])
                segs.append([quad[0], quad[2], quad[3], quad[3]])
            else:
                segs.append(quad)
    return xyz, np.array(segs, np.int64)


def inlet_spec(inout_id, segs, Dist, rho=1000.0, vn_fct=1, energy=0.0, rho_fct=0):
    return SPHInOut(inout_id=inout_id, title=f"inlet {inout_id}", Ityp=1, part_id=1, surf_ID=1,
                    Dist=Dist, fct_IDr=rho_fct, Fscaler=rho, FscaleE=energy, fct_IDVn=vn_fct,
                    surface_mode=0, segments=np.asarray(segs, np.int64))


def points_spec(inout_id, Ityp, M, M1, M2, Dist=0.1, fct_IDP=0, FscaleP=0.0, lc=0.0, Fcut=0.0):
    return SPHInOut(inout_id=inout_id, title=f"cond {inout_id}", Ityp=Ityp, part_id=1,
                    Dist=Dist, M=np.asarray(M, float), M1=np.asarray(M1, float),
                    M2=np.asarray(M2, float), fct_IDP=fct_IDP, FscaleP=FscaleP, lc=lc,
                    Fcut=Fcut, surface_mode=1)
