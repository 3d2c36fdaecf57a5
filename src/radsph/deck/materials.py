"""``/MAT/HYDRO``, ``/MAT/HYD_VISC`` (LAW6), ``/MAT/HYDPLA`` (LAW3), ``/MAT/ELAST`` (LAW1),
``/MAT/VOID`` (LAW0) and ``/EOS/POLYNOMIAL``."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import DENSITY, KIN_VISC, PRESSURE
from radsph.model import EOSPolynomial, Material

LAWS = {"HYDRO": 6, "HYD_VISC": 6, "HYDPLA": 3, "ELAST": 1, "VOID": 0}
SPH_LAWS = {1, 2, 3, 4, 5, 6, 10, 12}  # laws whose reader accepts SPH elements


def _density(block: Block, b: Builder) -> tuple[float, float]:
    c = block.card(1, b.ctx)
    rho_i = c.real(1, 20, "RHO_I", DENSITY)
    rho_0 = c.real(21, 40, "RHO_0", DENSITY)
    if rho_i <= 0 and block.parts[1] != "VOID":
        b.ctx.error(c.where(1, 20), block.keyword, "initial density must be positive",
                    "RHO_I", c.text(1, 20), "a density > 0")
    return rho_i, rho_0 or rho_i


def read_material(block: Block, b: Builder) -> None:
    """Any supported ``/MAT/<name>/mat_ID``; values after the starter defaults."""
    ctx = b.ctx
    name = block.parts[1]
    uid = b.header_id(block, 2, "mat_ID")
    law = LAWS[name]
    if name == "VOID":
        mat = Material(uid, block.title(), name, 0, 0.0, 0.0, where=block.where())
    else:
        rho_i, rho_0 = _density(block, b)
        mat = Material(uid, block.title(), name, law, rho_i, rho_0, where=block.where())
    if law == 6:
        c = block.card(2, ctx)
        mat.Nu = c.real(1, 20, "Nu", KIN_VISC)
        pmin = c.real(21, 40, "Pmin", PRESSURE)
        if any(ln.text.strip() for ln in block.lines[3:6]):
            # legacy embedded EOS: C0..C3 / Pmin Psh / C4 C5 E0
            c4, c5, c6 = block.card(3, ctx), block.card(4, ctx), block.card(5, ctx)
            eos = EOSPolynomial(uid, block.title(), where=block.where())
            eos.C0, eos.C1, eos.C2, eos.C3 = c4.reals(4, ["C0", "C1", "C2", "C3"], PRESSURE)
            pmin = c5.real(1, 20, "Pmin", PRESSURE) or pmin
            eos.Psh = c5.real(21, 40, "Psh", PRESSURE)
            eos.C4, eos.C5, eos.E0 = c6.reals(3, ["C4", "C5", "E0"], PRESSURE)
            mat.eos = eos
        mat.Pmin = pmin if pmin != 0.0 else -np.inf
    elif law == 3:
        c3, c4, c5 = block.card(2, ctx), block.card(3, ctx), block.card(4, ctx)
        mat.E = c3.real(1, 20, "E", PRESSURE)
        mat.nu = c3.real(21, 40, "nu")
        mat.a = c4.real(1, 20, "a", PRESSURE)
        mat.b = c4.real(21, 40, "b", PRESSURE)
        mat.n = c4.real(41, 60, "n")
        mat.eps_max = c4.real(61, 80, "eps_max")
        mat.sigma_max = c4.real(81, 100, "sigma_max", PRESSURE)
        pmin = c5.real(1, 20, "Pmin", PRESSURE)
        mat.Pmin = pmin if pmin != 0.0 else -1e20
    elif law == 1:
        c3 = block.card(2, ctx)
        mat.E = c3.real(1, 20, "E", PRESSURE)
        mat.nu = c3.real(21, 40, "nu")
        if mat.E <= 0:
            ctx.error(c3.where(1, 20), block.keyword, "Young's modulus must be positive", "E",
                      c3.text(1, 20), "E > 0")
        if mat.nu == 0.5:
            mat.nu = 0.499
    if law in (1, 3) and not (-1.0 < mat.nu < 0.5):
        c3 = block.card(2, ctx)
        ctx.error(c3.where(21, 40), block.keyword, "invalid Poisson's ratio", "nu",
                  c3.text(21, 40), "-1 < nu < 0.5")
    b.keep("material", uid, block, "mat_ID", b.model.materials, mat)


def read_eos_polynomial(block: Block, b: Builder) -> None:
    """``/EOS/POLYNOMIAL/mat_ID``: C0..C3; C4 C5 E0 Psh C6 (before 2026: RHO_0 instead of C6)."""
    ctx = b.ctx
    uid = b.header_id(block, 2, "mat_ID")
    c2, c3 = block.card(1, ctx), block.card(2, ctx)
    eos = EOSPolynomial(uid, block.title(), where=block.where())
    eos.C0, eos.C1, eos.C2, eos.C3 = c2.reals(4, ["C0", "C1", "C2", "C3"], PRESSURE)
    eos.C4, eos.C5, eos.E0, eos.Psh = c3.reals(4, ["C4", "C5", "E0", "Psh"], PRESSURE)
    if ctx.Invers >= 2026:
        eos.C6 = c3.real(81, 100, "C6", PRESSURE)
    else:
        eos.RHO_0 = c3.real(81, 100, "RHO_0", DENSITY)
    if b.register("EOS", uid, block.where(), block.keyword, "mat_ID"):
        b.eos[uid] = eos


def attach_eos(b: Builder) -> None:
    """Give each ``/EOS/POLYNOMIAL`` to the material of the same ID (which must exist)."""
    for uid, eos in b.eos.items():
        mat = b.model.materials.get(uid)
        if mat is None:
            b.ctx.error(eos.where, "/EOS/POLYNOMIAL", "no material with this ID", "mat_ID",
                        str(uid), "the ID of a /MAT card")
            continue
        mat.eos = eos
        if eos.RHO_0 > 0 and mat.RHO_0 == mat.RHO_I:
            mat.RHO_0 = eos.RHO_0
