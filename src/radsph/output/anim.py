"""Animation frames for ParaView: ``ROOT_NNNN.vtu`` (active particles) + ``ROOT.pvd``.

Each frame holds the **active** particles only, as VTK vertex cells, with point data:

* always: ``ID`` (particle/node ID), ``PART`` (part ID), ``DIAMETER`` (h), ``ZONE``
  (0 outside any zone, else 1 + index of the ``/SPH/INOUT`` whose zone holds it),
  ``ZONE_ID`` (that condition's ``inout_id``, 0 outside);
* ``/ANIM/ELEM`` scalars: ``DENS`` (rho), ``P`` (-(sxx+syy+szz)/3), ``ENER`` (EINT / rho as
  Radioss ``dfunc0``), ``VONM``, ``SIGX SIGY SIGZ SIGXY SIGYZ SIGZX``, ``EPSP``/``TEMP``/
  ``HOUR`` (0 for the fluid laws), ``MASS``, ``VOL`` (initial volume);
* ``/ANIM/VECT`` vectors: ``VEL`` (v), ``ACC`` (a), ``DISP`` (x - starter position),
  ``CONT`` (the force of the walls on the particle in the cycle that wrote the frame [M L
  T^-2]: the part of its ``/SPHBCS`` ghost forces normal to each plane, its
  ``/INTER/TYPE7`` contact force and its ``/RWALL`` impulse over DT12; binned along a wall
  and divided by the bin's area it is the pressure the wall takes).

Frames are numbered from 0001 (Radioss ``A001``).  A frame is written at the first cycle with
``t >= Tstart + k Tfreq``; with ``Tfreq = 0`` only the first and the last states are written.
Wall shells (``/SHELL``, ``/SH3N``) go to a second series ``ROOT_walls_NNNN.vtu`` +
``ROOT_walls.pvd`` with cell data ``PART`` and ``ELEM_ID``.  Each file is written under a
temporary name and renamed, so that a run that dies leaves only complete files.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import meshio
import numpy as np

SCALARS = ("EPSP", "DENS", "ENER", "TEMP", "P", "VONM", "SIGX", "SIGY", "SIGZ", "SIGXY",
           "SIGYZ", "SIGZX", "HOUR", "MASS", "VOL")
VECTORS = ("VEL", "ACC", "DISP", "CONT")


def pressure(sig: np.ndarray) -> np.ndarray:
    return -(sig[:, 0] + sig[:, 1] + sig[:, 2]) / 3.0


def von_mises(sig: np.ndarray) -> np.ndarray:
    sxx, syy, szz, sxy, syz, sxz = (sig[:, k] for k in range(6))
    return np.sqrt(0.5 * ((sxx - syy) ** 2 + (syy - szz) ** 2 + (szz - sxx) ** 2)
                   + 3.0 * (sxy ** 2 + syz ** 2 + sxz ** 2))


def write_pvd(path: str, entries: list[tuple[float, str]]) -> None:
    """Write a ParaView collection file listing (time, file) entries (atomic rename)."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for t, fname in entries:
        ET.SubElement(coll, "DataSet", timestep=repr(float(t)), group="", part="0", file=fname)
    tree = ET.ElementTree(root)
    ET.indent(tree)
    tmp = path + ".tmp"
    tree.write(tmp, encoding="utf-8", xml_declaration=True)
    os.replace(tmp, path)


def _write_vtu(path: str, mesh: meshio.Mesh) -> None:
    """Write the frame under a temporary name and rename it (atomic).  The temporary name
    ends in ``.tmp``, not ``.vtu``: a run killed while writing leaves no partial file that a
    ``*.vtu`` series (ParaView's file list, a glob) would pick up."""
    tmp = path + ".tmp"
    if len(mesh.points) == 0:  # a frame with no active particle: valid, uncompressed, no cell
        mesh = meshio.Mesh(mesh.points, [], point_data=mesh.point_data)
        meshio.write(tmp, mesh, file_format="vtu", compression=None)
    else:
        meshio.write(tmp, mesh, file_format="vtu")
    os.replace(tmp, path)


class AnimWriter:
    def __init__(self, model, out_dir, root: str):
        self.model = model
        self.out_dir = str(out_dir)
        self.root = root
        eng = model.engine
        self.tstart = float(eng.anim_Tstart)
        self.tfreq = float(eng.anim_Tfreq)
        self.elem = [k.strip().upper() for k in eng.anim_elem if k.strip()]
        self.vect = [k.strip().upper() for k in eng.anim_vect if k.strip()]
        self.unknown = [k for k in self.elem if k not in SCALARS] + \
                       [k for k in self.vect if k not in VECTORS]
        self.frames: list[tuple[float, str]] = []
        self.wall_frames: list[tuple[float, str]] = []
        self._k = 0  # index of the next frame time Tstart + k Tfreq
        self.last_time: float | None = None
        self.written: list[str] = []  # every file name, for the listing
        self._part_ids = None
        self._zone_ids = np.array([0] + [int(i) for i in model.inouts], dtype=np.int64)
        self._shell_cells = self._build_shells()

    # ------------------------------------------------------------------ timing
    def due(self, t: float) -> bool:
        if self.tfreq <= 0.0:
            return False
        tn = self.tstart + self._k * self.tfreq
        return t >= tn - 1e-12 * max(abs(tn), 1.0)

    def _advance(self, t: float) -> None:
        if self.tfreq <= 0.0:
            return
        while t >= self.tstart + self._k * self.tfreq - 1e-12 * max(abs(t), 1.0):
            self._k += 1

    def maybe_write(self, sim, force: bool = False) -> str | None:
        t = float(sim.time)
        if force or self.due(t):
            self._advance(t)
            return self.write(sim)
        return None

    # ------------------------------------------------------------------ frames
    def particle_mesh(self, sim) -> meshio.Mesh:
        st = sim.state
        act = np.nonzero(st.active.astype(bool))[0]
        n = act.size
        points = np.ascontiguousarray(st.x[act], dtype=np.float64).reshape(n, 3)
        cells = [("vertex", np.arange(n, dtype=np.int64).reshape(n, 1))]
        pd: dict[str, np.ndarray] = {}
        pd["ID"] = st.node_id[act].astype(np.int64)
        pid = self._part_id_table(st)
        pidx = st.part[act].astype(np.int64)
        pd["PART"] = pid[pidx] if pid.size else pidx
        pd["DIAMETER"] = st.h[act].astype(np.float64)
        zone = st.zone[act].astype(np.int64)
        pd["ZONE"] = zone
        conds = getattr(getattr(sim, "inout", None), "conditions", None)
        zids = (np.array([0] + [int(c.inout_id) for c in conds], dtype=np.int64)
                if conds else self._zone_ids)
        pd["ZONE_ID"] = zids[np.clip(zone, 0, zids.size - 1)]
        sig = st.sig[act]
        rho = st.rho[act]
        for key in self.elem:
            if key == "DENS":
                pd[key] = rho.astype(np.float64)
            elif key == "P":
                pd[key] = pressure(sig)
            elif key == "ENER":
                with np.errstate(divide="ignore", invalid="ignore"):
                    pd[key] = np.where(rho != 0.0, st.eint[act] / np.where(rho != 0, rho, 1),
                                       0.0)
            elif key == "VONM":
                pd[key] = von_mises(sig)
            elif key in ("SIGX", "SIGY", "SIGZ", "SIGXY", "SIGYZ", "SIGZX"):
                col = {"SIGX": 0, "SIGY": 1, "SIGZ": 2, "SIGXY": 3, "SIGYZ": 4, "SIGZX": 5}[key]
                pd[key] = sig[:, col].astype(np.float64)
            elif key == "MASS":
                pd[key] = st.mass[act].astype(np.float64)
            elif key == "VOL":
                pd[key] = st.vol0[act].astype(np.float64)
            elif key in ("EPSP", "TEMP", "HOUR"):
                pd[key] = np.zeros(n)
        for key in self.vect:
            if key == "VEL":
                pd[key] = np.ascontiguousarray(st.v[act], dtype=np.float64)
            elif key == "ACC":
                pd[key] = np.ascontiguousarray(st.a[act], dtype=np.float64)
            elif key == "DISP":
                pd[key] = points - self._starter_positions(sim, st.node_id[act])
            elif key == "CONT":
                cont = sim.backend.contact_force
                pd[key] = (np.ascontiguousarray(cont[act], dtype=np.float64)
                           if cont.shape[0] == st.n else np.zeros((n, 3)))
        return meshio.Mesh(points, cells, point_data=pd)

    def _part_id_table(self, st) -> np.ndarray:
        if self._part_ids is None:
            if st.parts is not None:
                self._part_ids = np.asarray(st.parts.part_id, dtype=np.int64)
            else:
                self._part_ids = np.array([int(p) for p in self.model.parts], dtype=np.int64)
        return self._part_ids

    def _starter_positions(self, sim, node_ids: np.ndarray) -> np.ndarray:
        idx = self.model.node_index
        nodes = getattr(sim, "nodes", None)
        x0 = nodes.x0 if nodes is not None else self.model.node_xyz
        rows = np.array([idx.get(int(i), -1) for i in node_ids], dtype=np.int64)
        out = np.zeros((node_ids.size, 3))
        ok = rows >= 0
        if ok.any():
            out[ok] = np.asarray(x0)[rows[ok]]
        return out

    def _build_shells(self):
        if not self.model.shells:
            return None
        quads, tris, qattr, tattr = [], [], [], []
        for sh in self.model.shells:
            nodes = np.asarray(sh.nodes, dtype=np.int64).reshape(-1, 4)
            ids = np.asarray(sh.elem_id, dtype=np.int64).reshape(-1)
            is_tri = (nodes[:, 3] == nodes[:, 2]) | (nodes[:, 3] < 0)
            if sh.keyword.upper() == "SH3N":
                is_tri[:] = True
            for k in range(nodes.shape[0]):
                if is_tri[k]:
                    tris.append(nodes[k, :3])
                    tattr.append((sh.part_id, ids[k] if k < ids.size else 0))
                else:
                    quads.append(nodes[k])
                    qattr.append((sh.part_id, ids[k] if k < ids.size else 0))
        used = np.unique(np.concatenate([np.asarray(quads, np.int64).ravel(),
                                         np.asarray(tris, np.int64).ravel()]))
        remap = {int(r): k for k, r in enumerate(used)}
        blocks, parts, eids = [], [], []
        if quads:
            blocks.append(("quad", np.vectorize(remap.get)(np.asarray(quads, np.int64))))
            parts.append(np.array([a[0] for a in qattr], np.int64))
            eids.append(np.array([a[1] for a in qattr], np.int64))
        if tris:
            blocks.append(("triangle", np.vectorize(remap.get)(np.asarray(tris, np.int64))))
            parts.append(np.array([a[0] for a in tattr], np.int64))
            eids.append(np.array([a[1] for a in tattr], np.int64))
        return used, blocks, parts, eids

    def wall_mesh(self, sim) -> meshio.Mesh | None:
        if self._shell_cells is None:
            return None
        used, blocks, parts, eids = self._shell_cells
        nodes = getattr(sim, "nodes", None)
        xyz = nodes.x if nodes is not None else self.model.node_xyz
        points = np.ascontiguousarray(np.asarray(xyz)[used], dtype=np.float64)
        pdata = {"ID": np.asarray(self.model.node_ids)[used].astype(np.int64)}
        if nodes is not None:
            pdata["VEL"] = np.ascontiguousarray(np.asarray(nodes.v)[used], dtype=np.float64)
        return meshio.Mesh(points, blocks, point_data=pdata,
                           cell_data={"PART": parts, "ELEM_ID": eids})

    def write(self, sim) -> str:
        t = float(sim.time)
        num = len(self.frames) + 1
        fname = f"{self.root}_{num:04d}.vtu"
        _write_vtu(os.path.join(self.out_dir, fname), self.particle_mesh(sim))
        self.frames.append((t, fname))
        write_pvd(os.path.join(self.out_dir, f"{self.root}.pvd"), self.frames)
        self.written.append(fname)
        wm = self.wall_mesh(sim)
        if wm is not None:
            wname = f"{self.root}_walls_{num:04d}.vtu"
            _write_vtu(os.path.join(self.out_dir, wname), wm)
            self.wall_frames.append((t, wname))
            write_pvd(os.path.join(self.out_dir, f"{self.root}_walls.pvd"), self.wall_frames)
            self.written.append(wname)
        self.last_time = t
        return fname
