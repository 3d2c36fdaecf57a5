"""Every example deck runs and writes every output a user looks at (issue 6).

Each example runs to a fraction of its end time (the full runs are the examples' own
claims, checked by the validation suite); the outputs must all be there and readable,
and the listing's accounting identity must hold at every print.
"""

from __future__ import annotations

import csv
import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import pytest

import radsph

EXAMPLES = sorted(Path(__file__).resolve().parents[1].glob("examples/*/*_0000.rad"))


def test_there_is_one_example_per_inout_type_and_a_main_channel():
    folders = {p.parent.name for p in EXAMPLES}
    assert {"inlet", "outlet", "frontier", "section", "channel"} <= folders


def _t01_records(path: Path) -> int:
    """Count the big-endian Fortran records of a T01 file (length, payload, length)."""
    data = path.read_bytes()
    pos, n = 0, 0
    while pos < len(data):
        (size,) = struct.unpack(">i", data[pos:pos + 4])
        (tail,) = struct.unpack(">i", data[pos + 4 + size:pos + 8 + size])
        assert size == tail
        pos += size + 8
        n += 1
    return n


@pytest.mark.parametrize("deck", EXAMPLES, ids=lambda p: p.parent.name)
def test_example_writes_listings_histories_animation_and_plots(deck, tmp_path):
    model = radsph.read_deck(deck)
    result = radsph.run(deck, out=tmp_path, tstop=0.2 * model.engine.Tstop)
    assert result.status == 0, result.reason
    root = deck.stem[: -len("_0000")]
    listing = (tmp_path / f"{root}_0001.out").read_text()
    assert "NORMAL TERMINATION" in listing
    identity = [ln for ln in listing.splitlines() if "ACCOUNTING:" in ln]
    assert identity and all(ln.rstrip().endswith("OK") for ln in identity)
    assert (tmp_path / f"{root}_0000.out").stat().st_size > 0
    assert _t01_records(tmp_path / f"{root}T01") > 5
    with open(tmp_path / f"{root}T01.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][0] == "time" and len(rows) > 2
    pvd = ET.parse(tmp_path / f"{root}.pvd").getroot()
    frames = [d.get("file") for d in pvd.iter("DataSet")]
    assert frames
    last = meshio.read(tmp_path / frames[-1])
    assert last.points.shape[0] == int((result.state.active == 1).sum())
    assert (tmp_path / f"{root}_energies.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    if model.th_groups and any(g.keyword == "SPH_FLOW" for g in model.th_groups):
        assert list(tmp_path.glob(f"{root}_sph_flow_*.png"))
