"""Radioss time-history file ``ROOTTnn`` (T01), binary, big-endian (walls spec sec. 6.2).

Version choice: radsph writes **ICODE = 3040** (the default ``TH_VERS = 40`` of the engine, the
layout of the reference ``CUBCT01``): 40-character titles and no unit record.  Readers that
know the 3041/3050/4021 variants all read 3040; the SI factors of the work units are printed
in the starter listing instead (``WORK UNIT SYSTEM``).

Record layout (each record: ``int32 nbytes``, payload, ``int32 nbytes``):

header
    1. ``int ICODE`` + ``char[80]`` title
    2. ``char[80]`` date + ``' RADIOSS '`` + version + CPU
    3. ``int[6]`` NPART, NUMMAT, NUMGEO, NSUBS, NTHGRP, NGLOB
    4. ``int[NGLOB]`` 1..NGLOB
    5. per part: ``int id, char[40] title, int subset, int mat_index, int prop_index, int NVAR``
       (NVAR is 0: no ``/TH/PART``)
    6. per material: ``int id, char[40] title``; 7. per property: the same
    8. per subset: ``int[5] id, parent, nchild, npart, nvar`` + ``char[40]``, then
       ``int[npart]`` part indices (1-based) when npart > 0
    9. per TH group: ``int[5] id, type, 0, NOBJ, NVAR`` + ``char[40]``; NOBJ records
       ``int object_id + char[40] name``; then ``int[NVAR]`` variable codes
data, one block per output time
    ``float[1]`` time; ``float[NGLOB]`` globals; one ``float[NOBJ*NVAR]`` record per group,
    object-major.
"""

from __future__ import annotations

import struct
import time
from dataclasses import dataclass, field

import numpy as np

ICODE = 3040
LTITL = 40
NGLOB = 22

#: The 22 global variables, in T01 order, under the names th_to_csv gives them.
GLOBAL_NAMES: tuple[str, ...] = (
    "INTERNAL ENERGY", "KINETIC ENERGY", "X-MOMENTUM", "Y-MOMENTUM", "Z-MOMENTUM", "MASS",
    "TIME STEP", "ROTATION ENERGY", "EXTERNAL WORK", "SPRING ENERGY", "CONTACT ENERGY",
    "HOURGLASS ENERGY", "ELASTIC CONTACT ENERGY", "FRICTIONAL CONTACT ENERGY",
    "DAMPING CONTACT ENERGY", "PLASTIC WORK", "ADDED MASS", "PERCENTAGE ADDED MASS",
    "INLET MASS", "OUTLET MASS", "INLET ENERGY", "OUTLET ENERGY",
)
assert len(GLOBAL_NAMES) == NGLOB

#: Group type codes (``ITHGRP(2)``).
GROUP_TYPE = {"NODE": 0, "SPHCEL": 51, "SPH_FLOW": 115}


def _chars(text: str, n: int) -> bytes:
    raw = (text or "").encode("ascii", "replace")[:n]
    return raw.ljust(n, b" ")


def _record(payload: bytes) -> bytes:
    marker = struct.pack(">i", len(payload))
    return marker + payload + marker


def _ints(values) -> bytes:
    return np.asarray(values, dtype=">i4").tobytes()


def _floats(values) -> bytes:
    arr = np.asarray(values, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        return arr.astype(">f4").tobytes()


@dataclass
class T01Group:
    """One TH group as written: type keyword, objects (id, name) and variable codes."""

    keyword: str
    group_id: int
    title: str
    object_ids: list[int]
    object_names: list[str]
    var_codes: list[int]

    @property
    def type_code(self) -> int:
        return GROUP_TYPE[self.keyword]


@dataclass
class T01Header:
    """What the header needs: model title, parts, materials, properties, groups."""

    title: str = ""
    parts: list[tuple[int, str, int, int]] = field(default_factory=list)  # id, title, mat, prop
    materials: list[tuple[int, str]] = field(default_factory=list)
    properties: list[tuple[int, str]] = field(default_factory=list)
    groups: list[T01Group] = field(default_factory=list)


def header_bytes(h: T01Header, date: str | None = None) -> bytes:
    """The whole header of a T01 file (records 1-9 of the module doc)."""
    out = [_record(_ints([ICODE]) + _chars(h.title, 80))]
    date = date if date is not None else time.ctime()
    line = _chars(date, 24) + _chars(" RADIOSS ", 9) + _chars("radsph", 26) + _chars("", 21)
    out.append(_record(_chars(line.decode("ascii"), 80)))
    nsubs = 1
    out.append(_record(_ints([len(h.parts), len(h.materials), len(h.properties), nsubs,
                              len(h.groups), NGLOB])))
    out.append(_record(_ints(np.arange(1, NGLOB + 1))))
    mat_index = {mid: k + 1 for k, (mid, _) in enumerate(h.materials)}
    prop_index = {pid: k + 1 for k, (pid, _) in enumerate(h.properties)}
    for pid, ptitle, mid, gid in h.parts:
        out.append(_record(_ints([pid]) + _chars(ptitle, LTITL)
                           + _ints([1, mat_index.get(mid, 0), prop_index.get(gid, 0), 0])))
    for mid, mtitle in h.materials:
        out.append(_record(_ints([mid]) + _chars(mtitle or "no_title", LTITL)))
    for gid, gtitle in h.properties:
        out.append(_record(_ints([gid]) + _chars(gtitle or "no_title", LTITL)))
    # the one subset: ID 0, "GLOBAL MODEL", every part
    npart = len(h.parts)
    out.append(_record(_ints([0, 0, 0, npart, 0]) + _chars("GLOBAL MODEL", LTITL)))
    if npart:
        out.append(_record(_ints(np.arange(1, npart + 1))))
    for g in h.groups:
        out.append(_record(_ints([g.group_id, g.type_code, 0, len(g.object_ids),
                                  len(g.var_codes)]) + _chars(g.title, LTITL)))
        for oid, name in zip(g.object_ids, g.object_names, strict=True):
            out.append(_record(_ints([oid]) + _chars(name, LTITL)))
        if g.var_codes:
            out.append(_record(_ints(g.var_codes)))
    return b"".join(out)


def data_bytes(time_value: float, globals_: np.ndarray, group_values: list[np.ndarray]) -> bytes:
    """One data block: time, NGLOB globals, one record per group (object-major)."""
    out = [_record(_floats([time_value])), _record(_floats(globals_))]
    for vals in group_values:
        out.append(_record(_floats(np.asarray(vals, dtype=np.float64).ravel())))
    return b"".join(out)


class T01Writer:
    """Writes the header at creation and one data block per :meth:`write` (flushed)."""

    def __init__(self, path, header: T01Header):
        self.path = str(path)
        self.header = header
        self._f = open(self.path, "wb")
        self._f.write(header_bytes(header))
        self._f.flush()
        self.n_records = 0

    def write(self, time_value: float, globals_: np.ndarray,
              group_values: list[np.ndarray]) -> None:
        if self._f is None:
            return
        self._f.write(data_bytes(time_value, globals_, group_values))
        self._f.flush()
        self.n_records += 1

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None
