"""Helpers for the physics tests: small states with one part and one material."""

from __future__ import annotations

import numpy as np

from radsph.state import MaterialTable, ParticleState, PartTable


def tables(order=-1, qa=0.0, qb=0.0, alpha_cs=0.0, xi_stab=0.0, law=6, rho_ref=1000.0,
           nu=0.0, pmin=-np.inf, eos=(0.0, 2.2e9, 0, 0, 0, 0, 0, 0, 0), shear=0.0,
           yield_a=0.0, h_dil=1.0 / 3.0, h_1D=0, hmin=0.0, hmax=0.0):
    parts = PartTable(part_id=np.array([1]), mat=np.array([0], np.int32),
                      mp=np.array([1.0]), h_new=np.array([1.0]), qa=np.array([qa]),
                      qb=np.array([qb]), alpha_cs=np.array([alpha_cs]),
                      order=np.array([order], np.int32), xi_stab=np.array([xi_stab]),
                      h_dil=np.array([h_dil]), h_1D=np.array([h_1D], np.int32),
                      hmin=np.array([hmin]), hmax=np.array([hmax]))
    mats = MaterialTable(mat_id=np.array([1]), law=np.array([law], np.int32),
                         rho_ref=np.array([rho_ref]), nu_visc=np.array([nu]),
                         pmin=np.array([pmin]), eos=np.array([eos], float),
                         shear=np.array([shear]), yield_a=np.array([yield_a]))
    return parts, mats


def make_state(x, h, rho=1000.0, dx=None, n_reserve=0, **kw):
    """State of the given positions (+ reserve rows parked far away)."""
    x = np.asarray(x, float)
    n = x.shape[0] + n_reserve
    parts, mats = tables(rho_ref=kw.pop("rho_ref", rho), **kw)
    st = ParticleState.allocate(n, parts=parts, materials=mats)
    st.x[: x.shape[0]] = x
    st.x[x.shape[0]:] = -1e3
    st.active[: x.shape[0]] = 1
    st.node_id[:] = np.arange(1, n + 1)
    st.h[:] = h
    st.h0[:] = st.h
    st.rho[: x.shape[0]] = rho
    vol = (dx**3) if dx is not None else (np.asarray(h) / 1.1225) ** 3
    st.vol0[:] = vol
    st.mass[:] = st.vol0 * rho
    return st


def lattice(nx, ny, nz, dx, origin=(0.0, 0.0, 0.0)):
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"),
                 axis=-1).reshape(-1, 3)
    return (g + 0.5) * dx + np.asarray(origin, float)


def backend_pass(st, be, dt, after_material=None):
    """One backend evaluation in the cycle's order, from the re-sort to the forces;
    ``after_material(st)`` may change the stress before it is mirrored and used."""
    be.resort(st)
    be.classify(st)
    be.update_ghosts(st)
    be.correction(st)
    be.density(st, dt)
    be.material(st, dt)
    if after_material is not None:
        after_material(st)
    be.mirror_ghost_stress(st)
    be.forces(st)
