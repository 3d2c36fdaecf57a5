"""A small duck-typed simulation for the output tests (no solver needed)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from radsph.model import (
    Engine,
    Material,
    Model,
    Part,
    PropShell,
    PropSPH,
    ShellElements,
    SPHInOut,
    THGroup,
)
from radsph.state import NodeState, ParticleState, PartTable

N_SHELL_NODES = 4
N_PART = 10
PID0 = 1001


def make_model(path="case_0000.rad", shells=True, **engine) -> Model:
    node_ids = np.array([1, 2, 3, 4] + list(range(PID0, PID0 + N_PART)), dtype=np.int64)
    xyz = np.zeros((node_ids.size, 3))
    xyz[:4] = [[0, 0, -1], [1, 0, -1], [1, 1, -1], [0, 1, -1]]
    xyz[4:, 0] = np.linspace(0.0, 0.9, N_PART)
    m = Model(path=path, title="output test", runname="CASE")
    m.node_ids = node_ids
    m.node_xyz = xyz
    m.node_index = {int(n): k for k, n in enumerate(node_ids)}
    m.parts = {1: Part(1, "water", 1, 1), 2: Part(2, "wall", 2, 2)}
    m.props_sph = {1: PropSPH(1, "sph", 1e-3, 2.0, 1.0, 0.0, 0, 0, 0, 0.1, 0.0, 0.0, 0.0,
                              0.0)}
    m.props_shell = {2: PropShell(2, "shell", Thick=1e-3)}
    m.materials = {1: Material(1, "water", "HYDRO", 6, 1000.0, 1000.0, Nu=1e-6),
                   2: Material(2, "steel", "ELAST", 1, 7800.0, 7800.0, E=2e11, nu=0.3)}
    m.inouts = {1: SPHInOut(1, "inlet", 1, 1, surf_ID=7, Dist=0.1, fct_IDVn=3),
                2: SPHInOut(2, "outlet", 2, 1, Dist=0.1, surface_mode=1)}
    m.th_groups = [
        THGroup("SPH_FLOW", 1, "flows", ["FLOW"], [2, 1, 2]),
        THGroup("SPHCEL", 3, "cells", ["DEF", "VOL", "WFVIS"], [1007, 1002]),
        THGroup("NODE", 5, "nodes", ["DEF", "XYZ", "A"], [1003, 2], names=["p1003", "corner"]),
    ]
    if shells:
        m.shells = [ShellElements(2, "SHELL", np.array([77]), np.array([[0, 1, 2, 3]]),
                                  np.zeros(1), np.zeros(1))]
    kw = dict(runname="CASE", Tstop=1.0, dt_TH=0.1, anim_Tfreq=0.25,
              anim_elem=["DENS", "P", "ENER", "VONM"], anim_vect=["VEL", "ACC"], print_n=-5)
    kw.update(engine)
    m.engine = Engine(**kw)
    return m


def make_sim(model: Model, seed: int = 0) -> SimpleNamespace:
    rng = np.random.default_rng(seed)
    parts = PartTable(*[np.array([v]) for v in (1, 0, 1e-3, 0.1, 2.0, 1.0, 0.0, 0, 0.0,
                                                1 / 3, 0, 0.0, 0.0)])
    st = ParticleState.allocate(N_PART, parts=parts)
    st.node_id[:] = np.arange(PID0, PID0 + N_PART)
    st.active[:6] = 1
    st.x[:] = model.node_xyz[4:]
    st.rho[:] = 1000.0
    st.h[:] = 0.1
    st.mass[:] = 1e-3
    st.vol0[:] = 1e-6
    st.zone[:2] = 1
    st.zone[5] = 2
    # permute rows so that particle rows differ from the node order
    perm = rng.permutation(N_PART)
    st.permute(perm)
    n_nodes = model.n_nodes
    particle_row = -np.ones(n_nodes, dtype=np.int64)
    for r in range(N_PART):
        particle_row[model.node_index[int(st.node_id[r])]] = r
    nodes = NodeState(x=model.node_xyz.copy(), v=np.zeros((n_nodes, 3)),
                      a=np.zeros((n_nodes, 3)), mass=np.zeros(n_nodes),
                      x0=model.node_xyz.copy(), particle_row=particle_row)
    nodes.mass[:4] = 0.5
    conds = [SimpleNamespace(inout_id=1, Ityp=1, title="inlet", flow=0.0, flow_raw=0.0,
                             mass_in=0.0, mass_out=0.0, n_in=0, n_out=0),
             SimpleNamespace(inout_id=2, Ityp=2, title="outlet", flow=0.0, flow_raw=0.0,
                             mass_in=0.0, mass_out=0.0, n_in=0, n_out=0)]
    sim = SimpleNamespace(
        model=model, state=st, nodes=nodes, time=0.0, cycle=0, dt=0.04, dt_kind="SPCEL",
        dt_id=1003,
        energy=SimpleNamespace(internal=0.0, kinetic=0.0, external_work=0.0, total=0.0,
                               error=0.0, total_mass=0.0, mass_error=0.0),
        accounting=SimpleNamespace(n_active=0, n_reserve=0, n_total=N_PART, m_active=0.0,
                                   m_initial=0.0, m_injected=0.0, m_exited=0.0),
        inout=SimpleNamespace(conditions=conds),
    )
    sim._rng = rng
    refresh(sim)
    sim.accounting.m_initial = sim.accounting.m_active
    return sim


def refresh(sim) -> None:
    st = sim.state
    act = st.active.astype(bool)
    sim.energy.kinetic = float(0.5 * (st.mass[act] * (st.v[act] ** 2).sum(1)).sum())
    sim.energy.internal = float((st.eint[act] * st.vol0[act]).sum())
    sim.energy.total = sim.energy.kinetic + sim.energy.internal
    sim.energy.total_mass = float(st.mass.sum() + sim.nodes.mass.sum())
    a = sim.accounting
    a.n_active = int(act.sum())
    a.n_reserve = int((~act).sum())
    a.m_active = float(st.mass[act].sum())


def step(sim) -> None:
    """One fake cycle: move, change stress, inject one reserve particle every 7 cycles."""
    rng = sim._rng
    st = sim.state
    sim.cycle += 1
    sim.time += sim.dt
    act = st.active.astype(bool)
    st.v[act] += rng.normal(size=(act.sum(), 3))
    st.a[act] = rng.normal(size=(act.sum(), 3))
    st.x[act] += sim.dt * st.v[act]
    st.sig[act] = rng.normal(size=(act.sum(), 6)) * 1e3
    st.rho[act] = 1000.0 + rng.normal(size=act.sum())
    st.eint[act] += 10.0
    st.wfvis[act] += 0.01
    sim.nodes.v[:4] = rng.normal(size=(4, 3))
    if sim.cycle % 7 == 0 and (~act).any():
        r = int(np.nonzero(~act)[0][0])
        st.active[r] = 1
        sim.accounting.m_injected += float(st.mass[r])
        c = sim.inout.conditions[0]
        c.n_in += 1
        c.mass_in += float(st.mass[r])
    for k, c in enumerate(sim.inout.conditions):
        c.flow_raw = c.mass_in + 0.001 * sim.time * (k + 1)
        c.flow = 0.9 * c.flow + 0.1 * c.flow_raw
    sim.energy.external_work += 0.5
    sim.energy.error = 1e-3 * sim.cycle
    sim.energy.mass_error = 1e-12 * sim.cycle
    sim.dt_id = 1001 + sim.cycle % N_PART
    refresh(sim)


def run(model, out_dir, n_cycles=30, status=0, reason="", **kw):
    from radsph.output import Outputs

    sim = make_sim(model)
    out = Outputs(model, out_dir, model.runname, **kw)
    out.start(sim)
    for _ in range(n_cycles):
        step(sim)
        out.after_cycle(sim)
    out.finish(sim, status, reason)
    return sim, out
