"""``python -m radsph.validation.profile_at_particles FOLDER...``: is a channel profile's
error the solver's or the sampling's?

Until session 16 OB-5's measure binned the particles of the window by z in slabs of one
dx and compared each slab's mean velocity with the exact profile at the slab's centre.
Next to a wall the particles keep lattice rows, and a row need not sit at its slab's
centre: a row 0.1 dx off, where the exact profile has the slope 6 U / H, reads
``0.6 U dx / H`` too fast or too slow although every particle moves at the exact velocity
of the place where it is.  The case now compares with the exact profile at each particle's
own z (``ob5_poiseuille.profile_errors``).  This tool reads the animation frames of a
finished run folder (the validation runner's ``case.json`` and ``ROOT.pvd``) and prints,
over the same window and frames as the case's measure:

* ``own position``: the report's row, ``||<u>_b - <u_a(z_i)>_b|| / ||<u_a(z_i)>_b||``
  (``<.>_b``: the frame mean of the slab mean over its particles ``i``);
* ``slab centre``: the former row, ``||<u>_b - u_a(z_b)|| / ||u_a(z_b)||``;
* the mean offset of each slab's particles from its centre, in dx, wall to centre
  (both walls folded onto one).

A diagnostic of validation/FINDINGS.md (OB-5, sessions 15 and 16).
"""

from __future__ import annotations

import argparse
import json
import sys
import types
from pathlib import Path

import numpy as np

from radsph.validation.cases import ob5_poiseuille as ob5


def run_folder_frames(folder: Path) -> tuple[dict, list[tuple[np.ndarray, np.ndarray]]]:
    """``case.json`` of a validation run folder and the (z, u_x) of its window's particles
    (outside the inlet and outlet zones) in the frames of the last averaging time."""
    setup = json.loads((folder / "case.json").read_text())
    result = types.SimpleNamespace(out_dir=str(folder))
    return setup, [(fr["x"][k, 2], fr["u"][k]) for fr, k in ob5.window_frames(result, setup)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m radsph.validation.profile_at_particles",
                                 description="OB-5 profile error at the slab centres and at "
                                             "the particles' own positions")
    ap.add_argument("folders", nargs="+", type=Path, help="OB-5 run folders (case.json)")
    args = ap.parse_args(argv)
    for folder in args.folders:
        if not (folder / "case.json").is_file():
            print(f"{folder}: no case.json (not a validation run folder)", file=sys.stderr)
            return 2
        setup, frames = run_folder_frames(folder)
        if not frames:
            print(f"{folder}: no animation frame in the averaging time", file=sys.stderr)
            return 2
        n = int(round(ob5.H / setup["dx"]))
        e = ob5.profile_errors(frames, ob5.H, n, ob5.profile)
        half = n // 2
        off = 0.5 * (e["offset"][:half] - e["offset"][::-1][:half])
        print(f"{folder}: H/dx = {n}, {len(frames)} frames: profile L2 at the slab centres "
              f"{e['slab_centre']:.4f}, at the particles' positions {e['own_position']:.4f}")
        print("  slab offset / dx (+: away from the wall), wall to centre: "
              + " ".join(f"{v:+.3f}" for v in off[:min(half, 10)]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
