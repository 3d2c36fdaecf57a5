"""Small runnable decks and readers of every output file (listings, T01, CSV, VTU, PVD)."""

from __future__ import annotations

import contextlib
import csv
import io
import re
import shutil
import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .corpus import DECKS

STATE_FIELDS = ("x", "v", "rho", "sig", "eint", "h", "active")


def channel_deck(folder: Path, name: str = "chan", tstop: float | None = None,
                 dtmin: float | None = None, reserve: int | None = None,
                 rfile: int | None = None, engine_extra: str = "") -> Path:
    """The example channel deck (96 particles, inlet, outlet, section) with edits."""
    folder.mkdir(parents=True, exist_ok=True)
    starter = (DECKS / "channel_0000.rad").read_text()
    engine = (DECKS / "channel_0001.rad").read_text()
    starter = starter.replace("\nchannel\n", f"\n{name}\n", 1)
    engine = engine.replace("/RUN/channel/1", f"/RUN/{name}/1")
    if reserve is not None:
        starter = re.sub(r"(/SPH/RESERVE/1\n)\s*\d+", lambda m: m.group(1) + f"{reserve:10d}",
                         starter)
    if tstop is not None:
        engine = re.sub(r"(/RUN/\S+\n)\S+", lambda m: m.group(1) + repr(tstop), engine)
    if dtmin is not None:
        engine = re.sub(r"(/DT/SPHCEL/STOP\n)(\S+) \S+", lambda m: m.group(1) + m.group(2)
                        + f" {dtmin!r}", engine)
    extra = engine_extra + (f"/RFILE/{rfile}\n" if rfile else "")
    engine = engine.replace("/END", extra + "/END")
    path = folder / f"{name}_0000.rad"
    path.write_text(starter)
    (folder / f"{name}_0001.rad").write_text(engine)
    return path


def copy_deck(src: Path, folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(src, folder / src.name)
    eng = src.with_name(src.name.replace("_0000", "_0001"))
    shutil.copy(eng, folder / eng.name)
    return folder / src.name


def cli(args: list[str]) -> tuple[int, str, str]:
    """``radsph.cli.main(args)`` with stdout and stderr captured; no traceback allowed."""
    from radsph.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(args)
    assert "Traceback" not in err.getvalue(), err.getvalue()
    return rc, out.getvalue(), err.getvalue()


# ------------------------------------------------------------------ output readers


def read_t01(path: Path) -> list[bytes]:
    """Records of a Fortran sequential file: each ``int32 n`` (big-endian), payload,
    ``int32 n``; the chain must cover the file exactly."""
    data = Path(path).read_bytes()
    records, pos = [], 0
    while pos < len(data):
        assert pos + 4 <= len(data), f"{path}: truncated record marker at byte {pos}"
        (n,) = struct.unpack(">i", data[pos:pos + 4])
        assert 0 <= n <= len(data) - pos - 8, f"{path}: bad record length {n} at byte {pos}"
        (tail,) = struct.unpack(">i", data[pos + 4 + n:pos + 8 + n])
        assert tail == n, f"{path}: record at byte {pos}: lengths {n} and {tail} differ"
        records.append(data[pos + 4:pos + 4 + n])
        pos += n + 8
    return records


def read_csv(path: Path) -> list[list[str]]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows, f"{path} is empty"
    width = len(rows[0])
    for k, row in enumerate(rows[1:], start=2):
        assert len(row) == width, f"{path}:{k}: {len(row)} fields, header has {width}"
        [float(v) for v in row]
    return rows


def read_outputs(out_dir: Path, root: str) -> dict:
    """Parse every output file of a run; return what was read (for further checks)."""
    import meshio

    out_dir = Path(out_dir)
    got: dict = {}
    for listing in (f"{root}_0000.out", f"{root}_0001.out"):
        p = out_dir / listing
        assert p.is_file(), f"missing {p}"
        got[listing] = p.read_text(encoding="ascii")
    got["t01"] = read_t01(out_dir / f"{root}T01")
    assert len(got["t01"]) > 1, "T01 holds no record after its header"
    got["csv"] = read_csv(out_dir / f"{root}T01.csv")
    pvd = out_dir / f"{root}.pvd"
    tree = ET.parse(pvd)
    files = [ds.get("file") for ds in tree.iter("DataSet")]
    assert files, f"{pvd} lists no frame"
    got["frames"] = []
    for f in files:
        mesh = meshio.read(out_dir / f)
        got["frames"].append(mesh)
    for vtu in sorted(out_dir.glob(f"{root}_*.vtu")):
        meshio.read(vtu)
    return got


def final_state(state) -> dict[str, np.ndarray]:
    """The particle arrays in node-ID order (rows are permuted at re-sorts)."""
    order = np.argsort(state.node_id, kind="stable")
    return {name: np.array(getattr(state, name))[order] for name in STATE_FIELDS}


def assert_same_state(a, b) -> None:
    """Bit-identical particle arrays, row by row (the row order included)."""
    for name in ("node_id",) + STATE_FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), f"'{name}' differs"
