"""The model under construction: staging lists, ID registries, lookups with checks."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from radsph.deck.context import Context
from radsph.deck.lines import Block
from radsph.errors import Where
from radsph.model import Model


@dataclass
class Builder:
    """State shared by the keyword readers while a deck is read."""

    model: Model
    ctx: Context
    node_ids: list[int] = field(default_factory=list)
    node_xyz: list[tuple[float, float, float]] = field(default_factory=list)
    # family -> user ID -> place of its definition (duplicate detection, 'defined at')
    ids: dict[str, dict[int, Where]] = field(default_factory=dict)
    # part ID -> arrays of internal node indices of its elements (SPH cells, reserve, shells)
    part_nodes: dict[int, list[np.ndarray]] = field(default_factory=dict)
    sph_node: list[int] = field(default_factory=list)
    sph_part: list[int] = field(default_factory=list)
    sph_flag: list[int] = field(default_factory=list)
    sph_mass: list[float] = field(default_factory=list)
    sph_reserve: list[bool] = field(default_factory=list)
    sph_where: list[Where] = field(default_factory=list)
    # reserve particles, added in bulk: node IDs, and (part ID, count) per /SPH/RESERVE
    reserve_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    reserve_parts: list[tuple[int, int]] = field(default_factory=list)
    other_materials: dict[int, str] = field(default_factory=dict)  # mat ID -> keyword
    eos: dict[int, object] = field(default_factory=dict)
    deferred: list[tuple] = field(default_factory=list)
    inout_functions: list[tuple] = field(default_factory=list)  # (inout, field, fct_ID, where)
    inout_card1: dict[int, object] = field(default_factory=dict)
    rwall_cards: dict[int, tuple] = field(default_factory=dict)
    th_refs: list[tuple] = field(default_factory=list)  # (THGroup, object ID, where)
    part_cards: dict[int, object] = field(default_factory=dict)  # part ID -> its data card

    # ------------------------------------------------------------------ IDs

    def header_id(self, block: Block, index: int, name: str, required: bool = True) -> int:
        """Integer ID in the header part ``index`` (``/PART/12`` -> 12)."""
        text = block.parts[index] if index < len(block.parts) else ""
        if text.lstrip("+-").isdigit():
            return int(text)
        if text or required:
            self.ctx.error(block.where(), block.keyword, "missing or invalid ID in the header",
                           name, text, f"an integer ID: /{'/'.join(block.parts[:index])}/ID")
        return 0

    def register(self, family: str, uid: int, where: Where, keyword: str, name: str) -> bool:
        """Record a definition; a duplicate ID is an error.  Returns False for duplicates."""
        seen = self.ids.setdefault(family, {})
        if uid in seen:
            self.ctx.error(where, keyword, f"duplicate {family} ID (first defined at "
                           f"{seen[uid]})", name, str(uid), f"a {family} ID used only once")
            return False
        seen[uid] = where
        return True

    def exists(self, family: str, uid: int) -> bool:
        return uid in self.ids.get(family, {})

    def ref(self, family: str, uid: int, where: Where, keyword: str, name: str,
            zero_ok: bool = True) -> bool:
        """Check that ``uid`` names an existing object of ``family`` (0 allowed if zero_ok)."""
        if uid == 0 and zero_ok:
            return True
        if self.exists(family, uid):
            return True
        what = f"an existing {family} ID" + (" or 0" if zero_ok else "")
        self.ctx.error(where, keyword, f"unknown {family} ID", name, str(uid), what)
        return False

    def later(self, family: str, uid: int, where: Where, keyword: str, name: str,
              zero_ok: bool = True) -> None:
        """Check a reference once every keyword has been read."""
        self.deferred.append((family, uid, where, keyword, name, zero_ok))

    def refs(self, keyword: str, card, *specs) -> None:
        """Deferred reference checks of one card: (family, ID, col1, col2, field[, zero_ok])."""
        for family, uid, c1, c2, name, *zero_ok in specs:
            self.later(family, uid, card.where(c1, c2), keyword, name, *zero_ok)

    def keep(self, family: str, uid: int, block: Block, name: str, store, obj) -> None:
        """Register ``uid`` and store ``obj`` (list: append, dict: by ID) unless duplicated."""
        if self.register(family, uid, block.where(), block.keyword, name):
            if isinstance(store, list):
                store.append(obj)
            else:
                store[uid] = obj

    def run_deferred(self) -> None:
        for family, uid, where, keyword, name, zero_ok in self.deferred:
            if family == "skew" and uid and self.exists("frame", uid):
                continue  # a frame may be used where a skew is asked
            self.ref(family, uid, where, keyword, name, zero_ok)

    # ------------------------------------------------------------------ nodes

    def node(self, uid: int, where: Where, keyword: str, name: str) -> int:
        """Internal index of node ``uid``; -1 (and an error) when it does not exist."""
        idx = self.model.node_index.get(uid)
        if idx is None:
            self.ctx.error(where, keyword, "unknown node ID", name, str(uid),
                           "a node defined in /NODE")
            return -1
        return idx

    def add_node(self, uid: int, xyz) -> int:
        self.node_ids.append(uid)
        self.node_xyz.append(tuple(xyz))
        return len(self.node_ids) - 1

    def freeze_nodes(self) -> None:
        """Copy staged nodes into the model arrays and the ID -> index map."""
        m = self.model
        n_res = len(self.reserve_ids)
        m.node_ids = np.concatenate([np.asarray(self.node_ids, dtype=np.int64),
                                     self.reserve_ids])
        m.node_xyz = np.concatenate([np.asarray(self.node_xyz, dtype=float).reshape(-1, 3),
                                     np.tile(m.reserve_point, (n_res, 1))])
        m.node_index = dict(zip(m.node_ids.tolist(), range(len(m.node_ids)), strict=True))

    def part_node_set(self, part_id: int) -> np.ndarray:
        """Sorted unique internal node indices of the elements of a part."""
        arrs = self.part_nodes.get(part_id, [])
        return np.unique(np.concatenate(arrs)) if arrs else np.zeros(0, np.int64)

    def add_sph(self, node: int, part_id: int, flag: int, mass: float, reserve: bool,
                where: Where) -> None:
        self.sph_node.append(node)
        self.sph_part.append(part_id)
        self.sph_flag.append(flag)
        self.sph_mass.append(mass)
        self.sph_reserve.append(reserve)
        self.sph_where.append(where)
        self.part_nodes.setdefault(part_id, []).append(np.array([node]))
