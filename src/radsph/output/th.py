"""Time-history recorder: global variables and ``/TH/NODE|SPHCEL|SPH_FLOW`` requests.

Every record goes to the T01 writer (``ROOTTnn``) and to ``ROOTTnn.csv``; both are flushed
after each record.  CSV header: ``time``, the 22 global variables under their T01 names, then
one column per object and variable, ``KEYWORD/group_id/object_id/VAR``.

Variable codes and group keywords (walls spec sec. 6.1, sph_inout spec 1.14): the keywords of
a request are expanded (``DEF``, ``V``, ``STRESS`` ...), de-duplicated and sorted by code;
objects are de-duplicated and sorted by internal number (node row, ``/SPH/INOUT`` order).
"""

from __future__ import annotations

import math

import numpy as np

from radsph.output.t01 import GLOBAL_NAMES, NGLOB, T01Group, T01Header, T01Writer

NODE_VARS: dict[str, int] = {
    "DX": 1, "DY": 2, "DZ": 3, "VX": 4, "VY": 5, "VZ": 6, "AX": 7, "AY": 8, "AZ": 9,
    "VRX": 10, "VRY": 11, "VRZ": 12, "ARX": 13, "ARY": 14, "ARZ": 15,
    "X": 16, "Y": 17, "Z": 18, "TEMP": 19,
    "REACX": 620, "REACY": 621, "REACZ": 622, "REACXX": 623, "REACYY": 624, "REACZZ": 625,
    "DRX": 626, "DRY": 627, "DRZ": 628, "PEXT": 629,
}
NODE_GROUPS: dict[str, list[int]] = {
    "DEF": [1, 2, 3, 4, 5, 6], "D": [1, 2, 3], "V": [4, 5, 6], "A": [7, 8, 9],
    "VR": [10, 11, 12], "AR": [13, 14, 15], "XYZ": [16, 17, 18],
}
SPHCEL_VARS: dict[str, int] = {
    "OFF": 1, "SX": 2, "SY": 3, "SZ": 4, "SXY": 5, "SYZ": 6, "SXZ": 7, "IE": 8, "DENS": 9,
    "WFVIS": 10, "VOL": 11, "PLAS": 12, "TEMP": 13, "DIAMETER": 41,
}
SPHCEL_GROUPS: dict[str, list[int]] = {
    "DEF": [1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 41], "STRESS": [2, 3, 4, 5, 6, 7],
}
FLOW_VARS: dict[str, int] = {"FLOW": 1}
FLOW_GROUPS: dict[str, list[int]] = {"DEF": [1]}

TABLES = {
    "NODE": (NODE_VARS, NODE_GROUPS),
    "SPHCEL": (SPHCEL_VARS, SPHCEL_GROUPS),
    "SPH_FLOW": (FLOW_VARS, FLOW_GROUPS),
}
KEYWORD_ORDER = ("NODE", "SPHCEL", "SPH_FLOW")


def expand_variables(keyword: str, variables: list[str]) -> tuple[list[int], list[str]]:
    """Codes (sorted, unique) of the variable keywords of a request; unknown keywords."""
    names, groups = TABLES[keyword]
    codes: set[int] = set()
    unknown: list[str] = []
    for v in variables:
        key = v.strip().upper()
        if not key:
            continue
        if key in groups:
            codes.update(groups[key])
        elif key in names:
            codes.add(names[key])
        else:
            unknown.append(v.strip())
    return sorted(codes), unknown


def code_name(keyword: str, code: int) -> str:
    for name, c in TABLES[keyword][0].items():
        if c == code:
            return name
    return str(code)


class THRequest:
    """One resolved ``/TH`` group: objects, variables, and how to read their values."""

    def __init__(self, keyword: str, group_id: int, title: str, object_ids: list[int],
                 object_names: list[str], codes: list[int], node_rows: list[int],
                 skews: list[np.ndarray | None]):
        self.keyword = keyword
        self.group_id = group_id
        self.title = title
        self.object_ids = object_ids
        self.object_names = object_names
        self.codes = codes
        self.node_rows = node_rows  # model node row (NODE, SPHCEL); inout index (SPH_FLOW)
        self.skews = skews

    def columns(self) -> list[str]:
        return [f"{self.keyword}/{self.group_id}/{oid}/{code_name(self.keyword, c)}"
                for oid in self.object_ids for c in self.codes]

    def t01_group(self) -> T01Group:
        return T01Group(self.keyword, self.group_id, self.title, list(self.object_ids),
                        list(self.object_names), list(self.codes))

    # ------------------------------------------------------------------ values
    def values(self, sim) -> np.ndarray:
        out = np.zeros((len(self.object_ids), len(self.codes)))
        for k in range(len(self.object_ids)):
            if self.keyword == "NODE":
                out[k] = self._node_values(sim, k)
            elif self.keyword == "SPHCEL":
                out[k] = self._sphcel_values(sim, k)
            else:
                out[k] = self._flow_values(sim, k)
        return out

    def _node_values(self, sim, k: int) -> np.ndarray:
        row = self.node_rows[k]
        nodes, state = sim.nodes, sim.state
        x0 = np.asarray(nodes.x0[row], dtype=float)
        prow = int(nodes.particle_row[row]) if nodes.particle_row is not None else -1
        if prow >= 0:
            x, v, a = state.x[prow], state.v[prow], state.a[prow]
        else:
            x, v, a = nodes.x[row], nodes.v[row], nodes.a[row]
        d = np.asarray(x, float) - x0
        v = np.asarray(v, float)
        a = np.asarray(a, float)
        skew = self.skews[k]
        if skew is not None:
            d, v, a = skew @ d, skew @ v, skew @ a
        full = {1: d[0], 2: d[1], 3: d[2], 4: v[0], 5: v[1], 6: v[2], 7: a[0], 8: a[1],
                9: a[2], 16: x[0], 17: x[1], 18: x[2]}
        return np.array([full.get(c, 0.0) for c in self.codes])

    def _sphcel_values(self, sim, k: int) -> np.ndarray:
        state = sim.state
        prow = _particle_row(sim, self.node_rows[k], self.object_ids[k])
        if prow < 0:
            return np.zeros(len(self.codes))
        sig = state.sig[prow]
        full = {1: float(state.active[prow]), 2: sig[0], 3: sig[1], 4: sig[2], 5: sig[3],
                6: sig[4], 7: sig[5], 8: state.eint[prow], 9: state.rho[prow],
                10: state.wfvis[prow], 11: state.vol0[prow], 41: state.h[prow]}
        return np.array([full.get(c, 0.0) for c in self.codes], dtype=float)

    def _flow_values(self, sim, k: int) -> np.ndarray:
        inout = getattr(sim, "inout", None)
        conds = getattr(inout, "conditions", None) or []
        oid = self.object_ids[k]
        for cond in conds:
            if int(cond.inout_id) == oid:
                return np.array([float(cond.flow)] * len(self.codes))
        return np.zeros(len(self.codes))


def _particle_row(sim, node_row: int, node_id: int) -> int:
    nodes = getattr(sim, "nodes", None)
    if nodes is not None and node_row >= 0:
        r = int(nodes.particle_row[node_row])
        if r >= 0:
            return r
    hits = np.nonzero(sim.state.node_id == node_id)[0]
    return int(hits[0]) if hits.size else -1


def resolve_requests(model) -> tuple[list[THRequest], list[str]]:
    """The model's ``/TH`` groups as :class:`THRequest` (T01 order) and warnings."""
    warnings: list[str] = []
    requests: list[THRequest] = []
    inout_order = {iid: k for k, iid in enumerate(model.inouts)}
    groups = [g for g in model.th_groups if g.keyword.upper() in TABLES]
    for g in model.th_groups:
        if g.keyword.upper() not in TABLES:
            warnings.append(f"/TH/{g.keyword}/{g.thgroup_id}: time-history type not supported,"
                            " ignored")
    groups.sort(key=lambda g: KEYWORD_ORDER.index(g.keyword.upper()))  # stable: input order
    for g in groups:
        kw = g.keyword.upper()
        codes, unknown = expand_variables(kw, g.variables)
        for u in unknown:
            warnings.append(f"/TH/{kw}/{g.thgroup_id}: variable '{u}' not available, ignored")
        entries: dict[int, tuple[int, int, str, int]] = {}  # internal number -> entry
        for k, oid in enumerate(g.objects):
            oid = int(oid)
            name = g.names[k] if k < len(g.names) else ""
            skew_id = int(g.skews[k]) if k < len(g.skews) and g.skews[k] else 0
            if kw == "SPH_FLOW":
                if oid not in inout_order:
                    warnings.append(f"/TH/SPH_FLOW/{g.thgroup_id}: /SPH/INOUT {oid} does not"
                                    " exist, ignored")
                    continue
                internal = inout_order[oid]
            else:
                if oid not in model.node_index:
                    what = "node" if kw == "NODE" else "SPH cell"
                    warnings.append(f"/TH/{kw}/{g.thgroup_id}: {what} {oid} does not exist,"
                                    " ignored")
                    continue
                internal = int(model.node_index[oid])
            entries.setdefault(internal, (oid, internal, name, skew_id))
        ordered = [entries[i] for i in sorted(entries)]
        if not ordered or not codes:
            warnings.append(f"/TH/{kw}/{g.thgroup_id}: nothing to record, ignored")
            continue
        skews = []
        for _, _, _, sid in ordered:
            sk = model.skews.get(sid) if sid else None
            skews.append(None if sk is None else np.asarray(sk.axes, float))
        requests.append(THRequest(
            kw, int(g.thgroup_id), g.title, [e[0] for e in ordered],
            [e[2] or f"{kw} {e[0]}" for e in ordered], codes, [e[1] for e in ordered], skews))
    return requests, warnings


def global_values(sim) -> np.ndarray:
    """The 22 T01 global variables (sec. 6.2 table; items 19-20 carry the /SPH/INOUT masses)."""
    g = np.zeros(NGLOB)
    e = sim.energy
    state = sim.state
    g[0] = e.internal
    g[1] = e.kinetic
    act = state.active.astype(bool)
    mom = (state.mass[act, None] * state.v[act]).sum(axis=0) if act.any() else np.zeros(3)
    nodes = getattr(sim, "nodes", None)
    if nodes is not None and len(nodes.mass):
        other = np.asarray(nodes.particle_row) < 0
        if other.any():
            mom = mom + (nodes.mass[other, None] * nodes.v[other]).sum(axis=0)
    g[2:5] = mom
    g[5] = e.total_mass
    g[6] = sim.dt
    g[8] = e.external_work
    err = float(e.mass_error)
    g[16] = float(e.total_mass) * err / (1.0 + err) if err != -1.0 else 0.0
    g[17] = 100.0 * err
    acc = getattr(sim, "accounting", None)
    if acc is not None:
        g[18] = acc.m_injected
        g[19] = acc.m_exited
    return g


def _fmt(v: float) -> str:
    v = float(v)
    return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else
                                              ("inf" if v > 0 else "-inf"))


class WallForces:
    """CSV columns ``SPHBCS/<id>/FX|FY|FZ``: the force of the fluid on each ``/SPHBCS``
    plane [M L T^-2], the mean over the interval since the previous record (the impulse
    ``sum F DT12`` over that interval divided by its time); the first record, before any
    interval, gives the force of that cycle.  The force is the sum of the SPH pair forces
    (pressure and stress, artificial and Morris viscosity, Xi_Stab) between the particles
    and the plane's ghosts; ghosts across an edge or corner give each of their planes the
    component along its normal (physics/ghosts.py, ``plane_reactions``)."""

    def __init__(self, model):
        self.ids = [int(p.sphbcs_id) for p in model.sphbcs]
        self.columns = [f"SPHBCS/{i}/{c}" for i in self.ids for c in ("FX", "FY", "FZ")]
        self._impulse = np.zeros((len(self.ids), 3))
        self._time = 0.0

    def values(self, sim) -> np.ndarray:
        if not self.ids:
            return np.zeros(0)
        impulse = np.asarray(sim.wall_impulse, float)
        span = float(sim.wall_impulse_time) - self._time
        if span > 0.0:
            force = (impulse - self._impulse) / span
        else:
            force = np.asarray(sim.backend.wall_force, float)
        self._impulse = impulse.copy()
        self._time = float(sim.wall_impulse_time)
        return force.ravel()


class THRecorder:
    """Collects the time histories; writes T01 and CSV, keeps the values in memory."""

    def __init__(self, model, t01_path, csv_path):
        self.requests, self.warnings = resolve_requests(model)
        header = T01Header(
            title=model.title,
            parts=[(int(p.part_id), p.title, int(p.mat_id), int(p.prop_id))
                   for p in model.parts.values()],
            materials=[(int(m.mat_id), m.title) for m in model.materials.values()],
            properties=[(int(pid), p.title) for pid, p in
                        list(model.props_sph.items()) + list(model.props_shell.items())],
            groups=[r.t01_group() for r in self.requests],
        )
        self.columns = ["time", *GLOBAL_NAMES]
        for r in self.requests:
            self.columns += r.columns()
        # CSV only (T01 has no such group): the force of the fluid on each /SPHBCS plane
        self.walls = WallForces(model)
        self.columns += self.walls.columns
        self.t01 = T01Writer(t01_path, header)
        self.csv_path = str(csv_path)
        self._csv = open(self.csv_path, "w", encoding="ascii", newline="\n")
        self._csv.write(",".join(self.columns) + "\n")
        self._csv.flush()
        self.rows: list[np.ndarray] = []
        self.last_time: float | None = None

    def record(self, sim) -> None:
        t = float(sim.time)
        glob = global_values(sim)
        groups = [r.values(sim) for r in self.requests]
        self.t01.write(t, glob, groups)
        row = np.concatenate([[t], glob] + [v.ravel() for v in groups]
                             + [self.walls.values(sim)])
        self.rows.append(row)
        if self._csv is not None:
            self._csv.write(",".join(_fmt(v) for v in row) + "\n")
            self._csv.flush()
        self.last_time = t

    def arrays(self) -> dict[str, np.ndarray]:
        """Every column as a NumPy array (for the Python API)."""
        data = np.array(self.rows) if self.rows else np.zeros((0, len(self.columns)))
        return {name: data[:, k] for k, name in enumerate(self.columns)}

    def close(self) -> None:
        self.t01.close()
        if self._csv is not None:
            self._csv.close()
            self._csv = None
