"""The diagnostic ``python -m radsph.validation.window_scatter``: a run longer by whole
averaging windows, and the report's dp/dx estimator applied window by window."""

import json

import meshio
import numpy as np

from radsph.validation import window_scatter as ws
from radsph.validation.cases import ob5_poiseuille as ob5


def test_longer_run_adds_whole_windows():
    base = ob5.build(10, "shift", windows=1).meta
    longer = ob5.build(10, "shift", windows=3).meta
    span = base["n_frames"] * base["anim_dt"]
    assert abs(longer["tstop"] - (base["tstop"] + 2 * span)) < 1e-9 * base["tstop"]
    for key in ("anim_dt", "n_frames", "t_avg", "window", "dx", "L"):
        assert longer[key] == base[key]


def _write_frames(folder, setup, slopes):
    """One frame per animation interval over len(slopes) windows; in window k the pressure
    is p = 500 + slopes[k] x exactly, plus a zone particle whose pressure must not count."""
    lo, hi = setup["window"]
    n, adt = setup["n_frames"], setup["anim_dt"]
    x = np.linspace(lo + 1e-4, hi - 1e-4, 400)
    pts = np.zeros((x.size + 1, 3))
    pts[:-1, 0] = x
    pts[-1, 0] = 0.5 * (lo + hi)
    zone = np.zeros(x.size + 1)
    zone[-1] = 2.0
    t_first = setup["tstop"] - len(slopes) * n * adt
    entries = []
    for k, s in enumerate(slopes):
        for j in range(n):
            t = t_first + (k * n + j + 1) * adt
            p = np.append(500.0 + s * x, 1e9)
            name = f"ROOT_{len(entries):04d}.vtu"
            meshio.write(folder / name, meshio.Mesh(pts, [("vertex", np.arange(len(pts))[:, None])],
                                                     point_data={"P": p, "ZONE": zone,
                                                                 "VEL": np.zeros_like(pts)}))
            entries.append(f'<DataSet timestep="{float(t)!r}" group="" part="0" file="{name}" />')
    (folder / "ROOT.pvd").write_text(
        '<?xml version="1.0"?><VTKFile type="Collection"><Collection>'
        + "".join(entries) + "</Collection></VTKFile>")
    (folder / "case.json").write_text(json.dumps(setup))


def test_each_window_gets_its_own_slope(tmp_path):
    setup = {k: v for k, v in ob5.build(10, None).meta.items()
             if k in ("window", "dx", "n_frames", "anim_dt", "tstop")}
    setup["n_frames"] = 4   # fewer frames: the estimator is the same
    setup["t_avg"] = setup["n_frames"] * setup["anim_dt"]
    slopes = [-2400.0, -2600.0, -2300.0]
    _write_frames(tmp_path, setup, slopes)
    setup, frames = ws.read_run(tmp_path, 3)
    rows = ws.window_slopes(setup, frames)
    assert [r["frames"] for r in rows] == [4, 4, 4]
    # the estimator fits the bin centres, not the particles' mean x: 0.1 % off here
    assert np.allclose([r["dpdx"] for r in rows], slopes, rtol=2e-3)
    line = ws.summary(slopes, -2400.0)
    assert "mean -2433 Pa/m (+1.4%)" in line and "one window's std 153 (6.4%)" in line


def test_strongest_lines_find_two_sinusoids_in_frame_times():
    t = np.sort(np.random.default_rng(3).uniform(1.6, 6.4, 240))
    s = -2400.0 + 300.0 * np.sin(2 * np.pi * 1.2 * t) + 100.0 * np.cos(2 * np.pi * 0.6 * t)
    (f1, a1), (f2, a2) = ws.strongest_lines(t, s, count=2)
    assert abs(f1 - 1.2) < 0.02 and abs(a1 - 300.0) < 30.0
    assert abs(f2 - 0.6) < 0.02 and abs(a2 - 100.0) < 30.0
