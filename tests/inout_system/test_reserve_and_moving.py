"""Empty reserve in a full run, and a moving outlet (issue 4 acceptance)."""

from __future__ import annotations

import numpy as np

from radsph import cli
from radsph.validation import deckwriter as dw
from radsph.validation.cases import ob2_filling

from ._sim import deck_of


def test_empty_reserve_stops_with_status_3_message_and_readable_outputs(tmp_path, capsys):
    b = ob2_filling.build(10)
    # 20 inlet segments: a reserve of 100 lasts 5 injection layers, then the inlet starves
    b.blocks = [dw.sph_reserve(1, 100) if blk and str(blk[0]).startswith("/SPH/RESERVE")
                else blk for blk in b.blocks]
    b.write(tmp_path / "deck")
    deck = deck_of(tmp_path / "deck")
    out = tmp_path / "out"
    status = cli.main(["run", str(deck), "--out", str(out)])
    assert status == 3
    err = capsys.readouterr()
    text = err.out + err.err
    assert "/SPH/INOUT/" in text and "reserve" in text.lower()
    assert "more particles until Tstop" in text
    listing = (out / "ROOT_0001.out").read_text()
    assert "not enough reserve particles" in listing
    csv = next(out.glob("*T01.csv"))
    data = np.genfromtxt(csv, delimiter=",", names=True)
    assert data.size >= 2 and np.all(np.isfinite(data["TIME"] if "TIME" in data.dtype.names
                                                  else data[data.dtype.names[0]]))
    assert any(out.glob("*.vtu"))


def _moving_outlet_deck(folder, u_fluid: float, w: float):
    """Quasi-1-D column at u_fluid, IN at x = 0, OUT-p (P = 0) given by three nodes at
    x = 0.5 moving along x at w with /IMPVEL (w = 0: fixed)."""
    from radsph.validation.cases._channel import column_section, column_walls, fluid_block
    from radsph.validation.cases._common import (
        AV_WATER,
        DIST_FACTOR,
        CaseBuilder,
        estimate_dt,
        h_of,
    )
    from radsph.validation.references import water_eos

    dx, nc, x0, tstop = 0.01, 2, 0.5, 0.3
    h = h_of(dx)
    dist = DIST_FACTOR * h
    width = nc * dx
    b = CaseBuilder("MOVING", f"moving outlet w = {w}", 1, None)
    b.add_part(1, "water", 1000.0 * dx**3, water_eos(1000.0, 10.0), 0.0, AV_WATER)
    ids = b.add_particles(1, fluid_block(0.0, x0 + 2 * h, nc, dx, ny=nc))
    column_walls(b, width)
    b.add_inivel((u_fluid, 0.0, 0.0), b.add_gene_group(ids, "fluid"))
    fct_u = b.constant_function(u_fluid, 10 * tstop, "inlet velocity")
    b.add_inlet(1, column_section(0.0, nc, dx), (1.0, 0.0, 0.0), dx, dist, fct_u, 1000.0,
                vn_max=u_fluid)
    m, m1, m2 = b.add_nodes(np.array([[x0, 0.0, 0.0], [x0, 0.0, width], [x0, width, 0.0]]))
    fct_p = b.constant_function(0.0, 10 * tstop, "outlet pressure")
    oid = b.next_id("inout")
    b.blocks.append([f"/SPH/INOUT/{oid}", dw.title_line("moving outlet"),
                     dw.line(dw.fmt_int(2), dw.fmt_int(1), dw.fmt_int(0), dw.fmt_real(dist),
                             dw.fmt_int(m), dw.fmt_int(m1), dw.fmt_int(m2), dw.fmt_real(0.0)),
                     dw.line(dw.blank(30), dw.fmt_int(fct_p), dw.fmt_real(1.0)), ""])
    if w:
        fct_w = b.constant_function(w, 10 * tstop, "outlet velocity")
        grp = b.add_node_group([m, m1, m2], "outlet nodes")
        b.blocks.append(dw.impvel(1, "outlet motion", fct_w, "X", grp))
    b.add_reserve(1, 4 * nc * nc * u_fluid * tstop / dx + 40)
    dt = estimate_dt(h, 10.0, AV_WATER)
    b.finish(tstop, dt_th=tstop / 100, dt_est=dt, dx=dx, h=h)
    return b.write(folder)


def _outlet_rate(folder, u_fluid, w):
    from radsph.cycle import Simulation
    from radsph.deck import read_deck

    from ._sim import slope

    deck = _moving_outlet_deck(folder, u_fluid, w)
    model = read_deck(deck)
    sim = Simulation(model, folder, write_outputs=False)
    out = next(c for c in sim.inout.conditions if c.Ityp == 2)
    t, flow, xs = [], [], []
    while sim.time < model.engine.Tstop * (1 - 1e-12):
        sim.step()
        t.append(sim.time)
        flow.append(out.flow_raw)
        xs.append(float(np.mean(out.surface.vertices(sim.state, sim.nodes)[..., 0])))
    assert sim.accounting.n_active > 0
    return slope(t, flow, 0.1, t[-1]), xs


def test_outlet_on_three_moving_nodes_measures_the_flux_of_a_fixed_one_in_its_frame(tmp_path):
    u, w = 1.0, 0.25
    rate_moving, xs = _outlet_rate(tmp_path / "moving", u, w)
    assert xs[-1] - xs[0] > 0.9 * w * 0.29        # the surface followed its nodes
    rate_fixed, xf = _outlet_rate(tmp_path / "fixed", u - w, 0.0)
    assert xf[-1] == xf[0]
    area = (2 * 0.01) ** 2
    assert rate_fixed == __import__("pytest").approx(1000.0 * (u - w) * area, rel=0.01)
    assert rate_moving == __import__("pytest").approx(rate_fixed, rel=0.01)
