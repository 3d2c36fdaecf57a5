"""Decks of the meshed-wall acceptance runs (issue 5), written with the validation deck
writer: SPH particles (part 1) against shell walls (/SHELL of parts 3, 4...) through an
/INTER/TYPE7 whose secondaries are the /GRNOD/PART of the fluid (reserve included) and whose
main surface is the /SURF/PART of the walls.

Units kg-m-s.  Particles on a cubic lattice of spacing dx at cell centres, so that the first
layer sits dx/2 from a wall; the contact gap is ``GAP_FACTOR dx`` and the penalty stiffness
``K0 = 1/2 Stfac t E`` is chosen per case (``wall_stiffness``) so that the wall holds the
largest expected pressure force on one particle at a small fraction of the gap.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from radsph.validation import deckwriter as dw
from radsph.validation.cases._common import (
    AV_WATER,
    DIST_FACTOR,
    CaseBuilder,
    centres,
    estimate_dt,
    grid,
    h_of,
)
from radsph.validation.references import water_eos

RHO0 = 1000.0
GAP_FACTOR = 0.5    # gap g = dx/2: the first lattice layer starts exactly at the gap
WALL_THICK = 1e-3   # shell thickness t [m]
WALL_RHO = 7800.0
WALL_NU = 0.3


def wall_E(K0: float, thick: float = WALL_THICK, stfac: float = 1.0) -> float:
    """Young's modulus that gives the penalty factor K0 = 1/2 Stfac t E [N/m]."""
    return 2.0 * K0 / (stfac * thick)


class WallDeck(CaseBuilder):
    """CaseBuilder + shell walls, rigid bodies and the fluid-wall contact."""

    def __init__(self, case: str, title: str, resolution, dx: float):
        super().__init__(case, title, resolution)
        self.dx = dx
        self.wall_parts: list[int] = []
        self.wall_nodes: dict[int, np.ndarray] = {}
        self.n_elem = 0
        self.ids.update(bcs=0, impvel=0, rbody=0, inter=0)

    def add_wall_material(self, mat_id: int, K0: float) -> None:
        self.blocks.append(dw.mat_elast(mat_id, "wall", WALL_RHO, wall_E(K0), WALL_NU))
        self.blocks.append(dw.prop_shell(mat_id, "wall shell", WALL_THICK))

    def add_shell_rect(self, part_id: int, mat_id: int, origin, e1, e2, n1: int, n2: int,
                       title: str) -> np.ndarray:
        """A /SHELL part: n1 x n2 quads on origin + [0,1] e1 + [0,1] e2 (normal e1 x e2).

        Returns the node IDs of the part.
        """
        o, e1, e2 = (np.asarray(v, float) for v in (origin, e1, e2))
        ids = np.zeros((n1 + 1, n2 + 1), int)
        for i in range(n1 + 1):
            for j in range(n2 + 1):
                ids[i, j] = self.corner_node(o + e1 * i / n1 + e2 * j / n2)
        elems = [[ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]]
                 for i in range(n1) for j in range(n2)]
        self.blocks.append(dw.part(part_id, title, mat_id, mat_id))
        self.blocks.append(dw.shell_cards(part_id, elems, first_id=self.n_elem + 1))
        self.n_elem += len(elems)
        self.wall_parts.append(part_id)
        self.wall_nodes[part_id] = np.unique(ids)
        self.meta["walls"].append(f"/SHELL part {part_id} {title}: {len(elems)} quads")
        return np.unique(ids)

    def add_contact(self, fluid_part: int, wall_parts, gap: float, fric: float = 0.0,
                    vis_s: float = 0.0) -> int:
        """/GRNOD/PART of the fluid, /SURF/PART of the walls, /INTER/TYPE7 (Istf 0)."""
        g = self.next_id("grnod")
        self.blocks.append(dw.grnod_part(g, "fluid and reserve", [fluid_part]))
        s = self.next_id("surf")
        self.blocks.append(dw.surf_part(s, "walls", wall_parts))
        iid = self.next_id("inter")
        self.blocks.append(dw.inter_type7(iid, "fluid-wall", g, s, Stfac=1.0, Fric=fric,
                                          Gapmin=gap, VIS_S=vis_s))
        return iid

    def add_part_group(self, parts, title: str) -> int:
        g = self.next_id("grnod")
        self.blocks.append(dw.grnod_part(g, title, parts))
        return g

    def add_bcs(self, group: int, trans=(1, 1, 1), rot=(1, 1, 1), title="fixed") -> int:
        bid = self.next_id("bcs")
        self.blocks.append(dw.bcs(bid, title, group, trans, rot))
        return bid

    def add_rbody(self, main_point, wall_parts, title="rigid wall") -> int:
        """A /RBODY of the wall parts' nodes with a new main node; returns its node ID."""
        main = int(self.add_nodes(np.asarray(main_point, float))[0])
        grp = self.add_part_group(wall_parts, f"{title} nodes")
        rid = self.next_id("rbody")
        self.blocks.append(dw.rbody(rid, title, main, grp, mass=1.0, J=(1.0, 1.0, 1.0)))
        self.meta["walls"][-1] += f" in /RBODY {rid}"
        return main

    def add_impvel(self, fct: int, dir_: str, group: int) -> int:
        vid = self.next_id("impvel")
        self.blocks.append(dw.impvel(vid, "moving wall", fct, dir_, group))
        return vid

    def write_to(self, folder: Path, tstop: float, dt_est: float, **extra) -> Path:
        self.finish(tstop, dt_th=tstop / 50, dt_est=dt_est, dx=self.dx, h=h_of(self.dx),
                    **extra)
        return self.write(folder)


# ------------------------------------------------------------------ the cases


def column_on_floor(folder: Path, nxy: int = 4, nz: int = 16, dx: float = 0.01,
                    t_ramp: float = 0.06, tstop: float = 1.0, rigid: bool = False,
                    impvel: tuple[float, float, float] | None = None) -> Path:
    """A nxy x nxy x nz particle column on a shell floor z = 0 under a gravity ramp.

    Side walls: four /SPHBCS/SLIDE planes (quasi-1-D).  Floor: 2 x 2 quads over the
    section, nodes fixed by /BCS 111 111 (``rigid`` False) or in a /RBODY whose main node is
    fixed (``rigid`` True) or driven by /IMPVEL in Z (``impvel`` = (t0, t1, V): the floor
    speed ramps linearly from 0 at t0 to V at t1, then stays).
    """
    g = 9.81
    W, H = nxy * dx, nz * dx
    c0 = max(10.0 * math.sqrt(2 * g * H), 10.0 * abs(impvel[2]) if impvel else 0.0)
    b = WallDeck("walls-column", "particle column on a shell floor", nz, dx)
    b.add_part(1, "water", RHO0 * dx**3, water_eos(RHO0, c0), 0.0, AV_WATER)
    fluid = b.add_particles(1, grid(centres(0, nxy, dx), centres(0, nxy, dx),
                                    centres(0, nz, dx)))
    for point, normal, name in (((0, 0, 0), (1, 0, 0), "x=0"), ((W, 0, 0), (-1, 0, 0), "x=W"),
                                ((0, 0, 0), (0, 1, 0), "y=0"), ((0, W, 0), (0, -1, 0), "y=W")):
        b.add_plane(point, normal, "SLIDE", f"side {name}")
    weight_bottom = RHO0 * g * H * dx * dx  # pressure force on one bottom particle [N]
    K0 = 20.0 * weight_bottom / (GAP_FACTOR * dx)
    b.add_wall_material(3, K0)
    b.add_shell_rect(3, 3, (0, 0, 0), (W, 0, 0), (0, W, 0), 2, 2, "floor z=0")
    b.add_contact(1, [3], GAP_FACTOR * dx)
    fct = b.add_function([0.0, t_ramp, 100.0], [0.0, 1.0, 1.0], "gravity ramp")
    b.add_gravity(-g, "Z", 0, fct)
    if rigid or impvel:
        main = b.add_rbody((0.5 * W, 0.5 * W, -dx), [3], "floor body")
        mg = b.add_node_group([main], "floor main node")
        if impvel:
            t0, t1, V = impvel
            fv = b.add_function([0.0, t0, t1, 100.0], [0.0, 0.0, V, V], "floor speed")
            b.add_bcs(mg, (1, 1, 0), (1, 1, 1), "floor main: z free")
            b.add_impvel(fv, "Z", mg)
        else:
            b.add_bcs(mg, title="floor main fixed")
    else:
        b.add_bcs(b.add_part_group([3], "floor nodes"), title="floor nodes fixed")
    dt = estimate_dt(h_of(dx), c0, AV_WATER)
    return b.write_to(folder, tstop, dt, c0=c0, W=W, H=H, K0=K0, n_fluid=len(fluid),
                      mass=len(fluid) * RHO0 * dx**3, g=g)


def square_duct(folder: Path, n: int = 4, length: int = 16, dx: float = 0.01, U: float = 1.0,
                g: float = 2.0, tstop: float = 0.5) -> Path:
    """A square duct n dx x n dx, L = length dx, walls = 4 shell parts (nodes fixed by /BCS),
    inlet at x = 0, outlet at x = L, control section at L/2; plug flow at U, free slip
    (Fric = 0).  A small transverse gravity g (-z) presses the fluid on the floor, so that
    without the contact particles leave through the wall.
    """
    W, L = n * dx, length * dx
    h = h_of(dx)
    c0 = 20.0 * U
    dist = DIST_FACTOR * h
    b = WallDeck("walls-duct", "plug flow in a square shell duct", n, dx)
    b.add_part(1, "water", RHO0 * dx**3, water_eos(RHO0, c0), 0.0, AV_WATER)
    xs = np.arange(0.0, L + 2 * h, dx)
    fluid = b.add_particles(1, grid(xs, centres(0, n, dx), centres(0, n, dx)))
    b.add_inivel((U, 0.0, 0.0), b.add_gene_group(fluid, "initial fluid"))
    K0 = 50.0 * RHO0 * (g * W + U * U) * dx * dx / (GAP_FACTOR * dx)
    b.add_wall_material(3, K0)
    x0, x1 = -dist - dx, L + dist + 2 * dx
    nl = int(round((x1 - x0) / (2 * dx)))
    ext = (x1 - x0, 0, 0)
    b.add_shell_rect(3, 3, (x0, 0, 0), ext, (0, W, 0), nl, 2, "floor z=0")
    b.add_shell_rect(4, 3, (x0, 0, W), (0, W, 0), ext, 2, nl, "ceiling z=W")
    b.add_shell_rect(5, 3, (x0, 0, 0), (0, 0, W), ext, 2, nl, "side y=0")
    b.add_shell_rect(6, 3, (x0, W, 0), ext, (0, 0, W), nl, 2, "side y=W")
    walls = [3, 4, 5, 6]
    b.add_contact(1, walls, GAP_FACTOR * dx)
    b.add_bcs(b.add_part_group(walls, "duct nodes"), title="duct fixed")
    section = grid([0.0], centres(0, n, dx), centres(0, n, dx))
    fct_u = b.constant_function(U, tstop, "inlet velocity")
    inlet = b.add_inlet(1, section, (1, 0, 0), dx, dist, fct_u, RHO0, vn_max=U)
    mid = b.add_section(1, section + [0.5 * L, 0, 0], (1, 0, 0), dx, title="section L/2")
    fct_p = b.constant_function(0.0, tstop, "outlet pressure")
    out = b.add_outlet(1, section + [L, 0, 0], (-1, 0, 0), dx, dist, fct_p=fct_p, scale_p=1.0,
                       title="outlet OUT-p")
    b.add_th_flow([mid, out])
    if g:
        b.add_gravity(-g, "Z", 0)
    b.add_reserve(1, 1.3 * n * n * U * tstop / dx + 2 * n * n)
    dt = estimate_dt(h, c0, AV_WATER)
    return b.write_to(folder, tstop, dt, c0=c0, W=W, L=L, U=U, K0=K0, area=W * W,
                      inouts_ids=dict(inlet=inlet, section=mid, outlet=out))


def jet_on_plate(folder: Path, nb: int = 6, b_jet: float = 0.03, V: float = 20.0,
                 z_in: float = 4.0, x_out: float = 4.0, tstop: float | None = None) -> Path:
    """OB-8 in small: a quasi-2-D planar jet (thickness b, speed V, /SPHBCS slab planes in y)
    from an inlet z_in b above a plate z = 0 made of shells in a /RBODY whose main node is
    fixed by /BCS 111 111; outlets (OUT-p, P = 0) across the sheets at x = +-x_out b."""
    dx = b_jet / nb
    h = h_of(dx)
    ny = 2
    c0 = 10.0 * V
    dist = DIST_FACTOR * h
    Z, X = z_in * b_jet, round(x_out * b_jet / dx) * dx
    tstop = tstop or (Z + X) / V + 12 * b_jet / V
    b = WallDeck("walls-jet", "planar jet on a rigid shell plate", nb, dx)
    b.add_part(1, "water", RHO0 * dx**3, water_eos(RHO0, c0), 0.0, AV_WATER)
    b.add_slab_planes(ny * dx)
    K0 = 20.0 * 0.5 * RHO0 * V * V * dx * dx / (GAP_FACTOR * dx)
    b.add_wall_material(3, K0)
    xp = X - 2 * h  # the plate ends before the outlet zones: the outlet velocity
    # extrapolation overrides the contact force of the zone particles (sec. 0: SPONFV is
    # after ACCELE), so a zone particle driven into a wall cannot be stopped by it
    b.add_shell_rect(3, 3, (-xp, 0, 0), (2 * xp, 0, 0), (0, ny * dx, 0),
                     int(round(xp / dx)), 1, "plate z=0")
    b.add_contact(1, [3], GAP_FACTOR * dx)
    main = b.add_rbody((0.0, 0.5 * ny * dx, -b_jet), [3], "plate body")
    b.add_bcs(b.add_node_group([main], "plate main node"), title="plate main fixed")
    fct_v = b.constant_function(V, tstop, "jet velocity")
    inlet = grid(centres(-0.5 * b_jet, nb, dx), centres(0.0, ny, dx), [Z])
    b.add_inlet(1, inlet, (0, 0, -1), dx, dist, fct_v, RHO0, title="jet inlet", vn_max=V)
    sheet = lambda x: grid([x], centres(0, ny, dx), centres(0, nb, dx))  # noqa: E731
    fct_p = b.constant_function(0.0, tstop, "outlet pressure")
    right = b.add_outlet(1, sheet(X), (-1, 0, 0), dx, dist, fct_p=fct_p, scale_p=1.0,
                         title="outlet x=+X")
    left = b.add_outlet(1, sheet(-X), (1, 0, 0), dx, dist, fct_p=fct_p, scale_p=1.0,
                        title="outlet x=-X")
    b.add_th_flow([right, left])
    n_seg = nb * ny
    b.add_reserve(1, 1.3 * n_seg * V * tstop / dx + n_seg)
    dt = estimate_dt(h, c0, AV_WATER)
    return b.write_to(folder, tstop, dt, c0=c0, V=V, b=b_jet, X=X, Z=Z, width=ny * dx,
                      K0=K0, force=RHO0 * V * V * b_jet * ny * dx)
