"""Generated benchmark decks (Radioss block format), kg-m-s.

* ``channel(n)``: a 3-D channel of about ``n`` water particles, moving at
  U = 1 m/s, between four ``/SPHBCS/SLIDE`` planes, with a general inlet (segment surface
  at x = 0), a general outlet (three points at x = L) and a control section at x = L/2.
* ``dam_break(n)``: a 3-D water column of about ``n`` particles in a tank made of five
  ``/SPHBCS/SLIDE`` planes, under gravity.

Both use the Radioss default h, ``h = (sqrt(2) m / rho)^(1/3)``: the nearest-neighbour
distance of a face-centred cubic packing of volume ``m/rho = dx^3`` per particle.  The
particles are placed on that packing (``lattice="fcc"``, the default): h is then the
nearest spacing and a particle has 42 true neighbours (the shells at h, sqrt(2) h and
sqrt(3) h inside the support 2h).  ``lattice="cubic"`` places them on the simple cubic
lattice of spacing dx instead, where the same h (1.12 dx) gives some 56 neighbours.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from radsph.validation import deckwriter as dw

RHO = 1000.0
C0 = 20.0


def _lattice(nx, ny, nz, dx, origin=(0.0, 0.0, 0.0)):
    xs = origin[0] + (np.arange(nx) + 0.5) * dx
    ys = origin[1] + (np.arange(ny) + 0.5) * dx
    zs = origin[2] + (np.arange(nz) + 0.5) * dx
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])


def _fcc_lattice(lengths, dx, origin=(0.0, 0.0, 0.0)):
    """Face-centred cubic points filling the box ``origin + [0, lengths]`` with ``dx^3`` of
    volume per particle: the sites ``(i, j, k) + 1/2`` of a cubic grid of spacing
    ``s = dx / 2^(1/3)`` with ``i + j + k`` even (nearest spacing ``s sqrt(2)`` =
    ``2^(1/6) dx``), half a grid step inside every face."""
    s = dx / 2.0 ** (1.0 / 3.0)
    counts = [max(1, round(length / s)) for length in lengths]
    steps = [length / c for length, c in zip(lengths, counts, strict=True)]
    idx = np.stack(np.meshgrid(*[np.arange(c) for c in counts], indexing="ij"), -1).reshape(-1, 3)
    idx = idx[idx.sum(axis=1) % 2 == 0]
    return np.asarray(origin) + (idx + 0.5) * np.asarray(steps)


def _points(lattice, cells, dx):
    """Particle positions in the box ``[0, cells * dx]`` (``cells`` per axis)."""
    if lattice == "cubic":
        return _lattice(*cells, dx)
    if lattice == "fcc":
        return _fcc_lattice([c * dx for c in cells], dx)
    raise ValueError(f"lattice {lattice!r}: expected 'fcc' or 'cubic'")


def _fluid(deck, vol, nu=1e-6):
    """Water part of particle volume ``vol`` [m^3] (mass ``RHO vol``, default h)."""
    mp = RHO * vol
    deck.add(dw.part(1, "water", 1, 1))
    deck.add(dw.prop_sph(1, "water", mp, qa=0.5, qb=0.1, order=-1))
    deck.add(dw.mat_hydro(1, "water", RHO, nu=nu))
    deck.add(dw.eos_polynomial(1, "water", C1=RHO * C0**2))
    return mp


def _plane(deck, k, origin, normal, title):
    y, z = dw.frame_axes_for_normal(normal)
    deck.add(dw.frame_fix(k, title, origin, y, z))
    deck.add(dw.sphbcs("SLIDE", k, title, "X", k))


def channel(n: int, folder: str | Path, steps_hint: int = 200, lattice: str = "fcc") -> Path:
    """Write ``bench_channel_<n>_0000.rad`` (and its engine deck); return its path."""
    ny = max(4, round((n / 4.0) ** (1.0 / 3.0)))
    nx = 4 * ny
    dx = 0.01
    L, W = nx * dx, ny * dx
    xyz = _points(lattice, (nx, ny, ny), dx)
    deck = dw.Deck(f"bench_channel_{n}", f"benchmark channel, {xyz.shape[0]} particles")
    mp = _fluid(deck, L * W * W / xyz.shape[0])
    # inlet quads at x = 0, one per lattice row, normal +x (right-hand order y -> z)
    corners = _lattice(1, ny + 1, ny + 1, dx, origin=(-0.5 * dx, -0.5 * dx, -0.5 * dx))
    corners[:, 0] = 0.0
    n_part = xyz.shape[0]
    corner_ids = n_part + 1 + np.arange(corners.shape[0])
    node_ids = np.arange(1, n_part + 1)
    deck.add(dw.node_cards(np.concatenate([node_ids, corner_ids]), np.vstack([xyz, corners])))
    deck.add(dw.sphcel_cards(1, node_ids))
    cid = corner_ids.reshape(ny + 1, ny + 1)
    segs = [(cid[j, k], cid[j + 1, k], cid[j + 1, k + 1], cid[j, k + 1])
            for j in range(ny) for k in range(ny)]
    deck.add(dw.surf_seg(1, "inlet", segs))
    deck.add(dw.funct(1, "Vn", [0.0, 1.0], [1.0, 1.0]))
    h = (2.0 ** 0.5 * mp / RHO) ** (1.0 / 3.0)   # the default h of the part
    deck.add(dw.sph_inout_inlet(1, "inlet", 1, 1, 3 * h, fct_IDVn=1, Fscaler=RHO))
    deck.add(dw.sph_inout_section(3, "middle", 1, 0))
    deck.blocks[-1][2] = dw.line(dw.fmt_int(4), dw.fmt_int(1), dw.fmt_int(0), dw.fmt_real(0.0))
    deck.blocks[-1] += [dw.line(dw.fmt_real(L / 2), dw.fmt_real(0.0), dw.fmt_real(0.0)),
                        dw.line(dw.fmt_real(L / 2), dw.fmt_real(W), dw.fmt_real(0.0)),
                        dw.line(dw.fmt_real(L / 2), dw.fmt_real(0.0), dw.fmt_real(W))]
    # outlet by three points at x = L - 2h, normal -x (into the fluid): M, M1 = M + z, M2 = M + y
    xo = L - 2 * h
    out = dw.sph_inout_outlet(2, "outlet", 1, 0, 3 * h)
    out[2] = dw.line(dw.fmt_int(2), dw.fmt_int(1), dw.fmt_int(0), dw.fmt_real(3 * h))
    out[3:3] = [dw.line(dw.fmt_real(xo), dw.fmt_real(0.0), dw.fmt_real(0.0)),
                dw.line(dw.fmt_real(xo), dw.fmt_real(0.0), dw.fmt_real(W)),
                dw.line(dw.fmt_real(xo), dw.fmt_real(W), dw.fmt_real(0.0))]
    deck.add(out)
    deck.add(dw.sph_reserve(1, ny * ny * (steps_hint // 10 + 10)))
    for k, (o, nrm) in enumerate([((0, 0, 0), (0, 1, 0)), ((0, W, 0), (0, -1, 0)),
                                  ((0, 0, 0), (0, 0, 1)), ((0, 0, W), (0, 0, -1))], start=1):
        _plane(deck, k, o, nrm, f"wall {k}")
    deck.add(dw.grnod_gene(1, "fluid", [(1, n_part)]))
    deck.add(dw.inivel_tra(1, "U", (1.0, 0.0, 0.0), 1))
    folder = Path(folder)
    path = deck.write(folder / f"bench_channel_{n}_0000.rad")
    eng = dw.engine_deck(f"bench_channel_{n}", 1.0, 0.0)
    (folder / f"bench_channel_{n}_0001.rad").write_text("\n".join(eng) + "\n")
    assert mp > 0
    return path


def dam_break(n: int, folder: str | Path, lattice: str = "fcc") -> Path:
    """Write ``bench_dam_<n>_0000.rad``: a water column a long, a wide and 4a high at the
    end of a tank 4a long and a wide (SLIDE walls at x = 0, 4a, y = 0, a and a floor)."""
    a_cells = max(4, round((n / 4.0) ** (1.0 / 3.0)))
    dx = 0.01
    xyz = _points(lattice, (a_cells, a_cells, 4 * a_cells), dx)
    deck = dw.Deck(f"bench_dam_{n}", f"benchmark dam break, {xyz.shape[0]} particles")
    _fluid(deck, 4.0 * (a_cells * dx) ** 3 / xyz.shape[0])
    ids = np.arange(1, xyz.shape[0] + 1)
    deck.add(dw.node_cards(ids, xyz))
    deck.add(dw.sphcel_cards(1, ids))
    A = a_cells * dx
    for k, (o, nrm) in enumerate([((0, 0, 0), (1, 0, 0)), ((4 * A, 0, 0), (-1, 0, 0)),
                                  ((0, 0, 0), (0, 1, 0)), ((0, A, 0), (0, -1, 0)),
                                  ((0, 0, 0), (0, 0, 1))], start=1):
        _plane(deck, k, o, nrm, f"tank {k}")
    deck.add(dw.grav(1, "g", "Z", -9.81))
    folder = Path(folder)
    path = deck.write(folder / f"bench_dam_{n}_0000.rad")
    eng = dw.engine_deck(f"bench_dam_{n}", 1.0, 0.0)
    (folder / f"bench_dam_{n}_0001.rad").write_text("\n".join(eng) + "\n")
    return path
