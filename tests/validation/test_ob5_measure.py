"""OB-5 measures the steady profile and dp/dx as means over the frames of the last
``n_windows`` windows of L/U; dp/dx is the mean of the windows' slopes.

One state of the weakly compressible channel carries the acoustic standing wave: at H/dx =
10 and L = 6 H the window slope of the pressure swung by +-27,000 Pa/m about its mean
(-2,900 Pa/m), so the final state alone is not a measure of dp/dx (issue 7).  The frames are
equally spaced, so the mean of the frame slopes is the slope of the time-averaged pressure.
"""

from types import SimpleNamespace

import meshio
import numpy as np
import pytest

from radsph.output.anim import write_pvd
from radsph.validation.cases import ob5_poiseuille as c


def _frames(folder, meta, times, dpdx, amp, row_offset=0.0, sound=0.0, steps=None):
    """Frames of the exact flow; ``row_offset``: the particles moved that many dx in z
    towards the centre line (rows off their slab centres, as next to a wall); ``sound``:
    the amplitude [Pa] of the wave the inlet radiates at its injection period dx/U, of
    wavelength (c0 + U) dx/U, running downstream; ``steps``: a slope added per averaging
    window."""
    x = c.build(10).all_nodes()[:meta["n_particles"]].copy()
    x[:, 2] += np.where(x[:, 2] < 0.5 * c.H, 1.0, -1.0) * row_offset * meta["dx"]
    entries = []
    period = 2.0 * meta["L"] / c.C0
    for k, t in enumerate(times):
        v = np.zeros_like(x)
        v[:, 0] = c.profile(x[:, 2])
        slope = dpdx + amp * np.sin(2.0 * np.pi * t / period)
        if steps is not None:
            slope += steps[c.window_of(t, meta)]
        p = slope * (x[:, 0] - meta["L"])
        if sound:
            lam = (c.C0 + c.U) * meta["dx"] / c.U
            mid = 0.5 * sum(meta["window"])
            p += sound * np.sin(2 * np.pi * ((x[:, 0] - mid) / lam - t * c.U / meta["dx"]))
        if t < meta["tstop"] - c.averaged_time(meta):  # before the windows: not steady
            v[:, 0] = c.U
            p[:] = 1e6 * x[:, 0]
        name = f"ROOT_{k + 1:04d}.vtu"
        meshio.write(str(folder / name), meshio.Mesh(
            x, [("vertex", np.arange(len(x)).reshape(-1, 1))],
            point_data={"VEL": v, "P": p, "ZONE": np.zeros(len(x), np.int64)}))
        entries.append((t, name))
    write_pvd(str(folder / "ROOT.pvd"), entries)


def _result(folder, meta, final_slope):
    x = c.build(10).all_nodes()[:meta["n_particles"]]
    sig = np.zeros((len(x), 6))
    sig[:, :3] = -(final_slope * (x[:, 0] - meta["L"]))[:, None]
    v = np.zeros_like(x)
    v[:, 0] = c.profile(x[:, 2])
    n = len(x)
    st = SimpleNamespace(active=np.ones(n, np.uint8), x=x, v=v, rho=np.full(n, 1e3), sig=sig,
                         mass=np.ones(n), vol0=np.ones(n), eint=np.zeros(n),
                         h=np.ones(n), zone=np.zeros(n, np.int32), part=np.zeros(n, np.int32),
                         node_id=np.arange(n))
    return SimpleNamespace(state=st, th={"time": np.array([0.0])}, out_dir=folder)


@pytest.mark.parametrize("windows", [1, None])
def test_dpdx_and_profile_are_means_over_the_last_windows(tmp_path, windows):
    meta = c.build(10, windows=windows).meta
    assert (meta["anim_dt"], meta["n_frames"]) == c.frame_schedule(meta["dx"], meta["L"] / c.U)
    assert meta["t_avg"] == meta["n_frames"] * meta["anim_dt"]
    assert meta["n_windows"] == (windows or c.WINDOWS[10])
    ref = c.reference(meta)
    times = np.arange(0.0, meta["tstop"] + 1e-9, meta["anim_dt"])
    _frames(tmp_path, meta, times, ref["dpdx"], amp=27000.0)
    res = _result(tmp_path, meta, final_slope=ref["dpdx"] + 27000.0)
    m = c.measure(res, meta)
    n_used = meta["n_windows"] * meta["n_frames"]
    used = times[-n_used:]
    assert m["n_frames"] == n_used
    period = 2.0 * meta["L"] / c.C0
    expected = ref["dpdx"] + 27000.0 * np.mean(np.sin(2.0 * np.pi * used / period))
    assert abs(m["dpdx"] - expected) < 1e-6 * abs(expected)  # the mean of the frame slopes
    assert m["profile_l2"] < 1e-12  # the exact profile at the particles' positions
    rows = {r.quantity: r for r in c.compare(m, ref)}
    assert "frames" in rows["profile L2 error"].note


def test_each_window_has_its_own_slope_and_dpdx_is_their_mean(tmp_path):
    """Six windows whose slopes differ by a step each: the windows' values are those
    slopes, dp/dx their mean, and the row's note lists them with their scatter; a
    deck of one window is the case's previous measure (the H/dx = 40 runs)."""
    meta = c.build(10).meta
    ref = c.reference(meta)
    steps = np.array([240.0, -120.0, 48.0, 60.0, -240.0, 120.0])
    times = np.arange(0.0, meta["tstop"] + 1e-9, meta["anim_dt"])
    _frames(tmp_path, meta, times, ref["dpdx"], amp=0.0, steps=steps)
    m = c.measure(_result(tmp_path, meta, final_slope=ref["dpdx"]), meta)
    assert np.allclose(m["dpdx_windows"], ref["dpdx"] + steps, rtol=1e-9)
    assert abs(m["dpdx"] - (ref["dpdx"] + steps.mean())) < 1e-6
    row = {r.quantity: r for r in c.compare(m, ref)}["dp/dx"]
    assert row.note.startswith("mean of 6 windows of L/U (-10.0% / +5.0% / -2.0% / -2.5% / "
                               "+10.0% / -5.0%)")
    std = np.std(steps, ddof=1) / 2400.0
    assert f"one window's std {std:.1%}, std error of the mean {std / np.sqrt(6):.1%}" in row.note
    assert [c.window_of(t, meta) for t in times[-meta["n_frames"] - 1:-meta["n_frames"] + 1]] \
        == [4, 5]
    assert c.build(40, "shift").meta["n_windows"] == 1


@pytest.mark.parametrize("resolution", [10, 12, 20, 40])
def test_frame_schedule_samples_every_phase_of_the_injection(resolution):
    """n frames at T (m + 1/n), T = dx/U the injection period: their phases k/n against
    the injection, and they span about L/U (session 17)."""
    meta = c.build(resolution).meta if resolution == 10 else None
    dx = c.H / resolution
    t_flow = (6.0 if resolution == 10 else 8.0) * c.H / c.U
    dt, n = c.frame_schedule(dx, t_flow)
    phase = np.sort(np.mod(np.arange(n) * dt / (dx / c.U) + 1e-9, 1.0))
    assert np.allclose(phase, np.arange(n) / n, atol=1e-6)
    assert abs(n * dt - t_flow) < 0.05 * t_flow
    assert dt > dx / c.U   # at least one injection period between frames
    if meta is not None:
        assert meta["tstop"] / meta["anim_dt"] == pytest.approx(round(meta["tstop"] /
                                                                    meta["anim_dt"]))


def test_the_sound_of_the_injection_averages_out(tmp_path):
    """The inlet's sound (150 Pa, one wavelength (c0 + U) dx/U) in the frames: their mean
    gives the exact dp/dx.  The same wave in frames a whole number of injection periods
    apart (every 4 T, the schedule until session 16 at H/dx = 20) stands still and moves
    the slope by far more than the 3 % tolerance (one averaging window)."""
    meta = c.build(10, windows=1).meta
    ref = c.reference(meta)
    times = np.arange(0.0, meta["tstop"] + 1e-9, meta["anim_dt"])
    _frames(tmp_path, meta, times, ref["dpdx"], amp=0.0, sound=150.0)
    m = c.measure(_result(tmp_path, meta, final_slope=ref["dpdx"]), meta)
    assert abs(m["dpdx"] / ref["dpdx"] - 1.0) < 1e-6
    aliased = tmp_path / "aliased"
    aliased.mkdir()
    period = meta["dx"] / c.U
    every = meta["tstop"] - 4 * period * np.arange(meta["n_frames"])[::-1]
    _frames(aliased, meta, every, ref["dpdx"], amp=0.0, sound=150.0)
    m = c.measure(_result(aliased, meta, final_slope=ref["dpdx"]), meta)
    assert abs(m["dpdx"] / ref["dpdx"] - 1.0) > 0.1


def test_profile_error_is_taken_at_the_particles_positions(tmp_path):
    """Rows 0.15 dx off their slab centres moving at the exact velocity of where they are
    have no profile error; a 3 % faster flow has 3 %.  The slab-centre rule, kept in the
    row's note, reads the offset as an error (0.6 U dx / H per 0.1 dx of offset)."""
    meta = c.build(10).meta
    ref = c.reference(meta)
    times = np.arange(0.0, meta["tstop"] + 1e-9, meta["anim_dt"])
    _frames(tmp_path, meta, times, ref["dpdx"], amp=0.0, row_offset=0.15)
    m = c.measure(_result(tmp_path, meta, final_slope=ref["dpdx"]), meta)
    assert m["profile_l2"] < 1e-12
    assert m["profile_l2_slab_centre"] > 0.02
    row = {r.quantity: r for r in c.compare(m, ref)}["profile L2 error"]
    assert row.passed and f"{m['profile_l2_slab_centre']:.4f}" in row.note
    faster = tmp_path / "faster"
    faster.mkdir()
    _frames(faster, meta, times, ref["dpdx"], amp=0.0, row_offset=0.15)
    for f in sorted(faster.glob("ROOT_*.vtu")):
        mesh = meshio.read(str(f))
        mesh.point_data["VEL"][:, 0] *= 1.03
        meshio.write(str(f), mesh)
    m = c.measure(_result(faster, meta, final_slope=ref["dpdx"]), meta)
    assert abs(m["profile_l2"] - 0.03) < 1e-9


def test_final_state_without_frames(tmp_path):
    meta = c.build(10).meta
    ref = c.reference(meta)
    res = _result(tmp_path, meta, final_slope=ref["dpdx"] + 27000.0)  # no ROOT.pvd
    m = c.measure(res, meta)
    assert m["n_frames"] == 1
    assert abs(m["dpdx"] - (ref["dpdx"] + 27000.0)) < 1.0


def test_frames_without_particles_are_left_out(tmp_path):
    """A run that starts with an empty domain (an inlet fills it, OB-2, OB-8) writes frames
    of 0 points, which meshio cannot read back; the frame reader skips them."""
    from radsph.validation import metrics as mt

    x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    entries = []
    for k, pts in enumerate((np.zeros((0, 3)), x)):
        name = f"ROOT_{k + 1:04d}.vtu"
        cells = [("vertex", np.arange(len(pts)).reshape(-1, 1))]
        meshio.write(str(tmp_path / name), meshio.Mesh(
            pts, cells, point_data={"P": np.arange(len(pts), dtype=float)}))
        entries.append((0.1 * k, name))
    write_pvd(str(tmp_path / "ROOT.pvd"), entries)
    frames = mt.animation_frames(SimpleNamespace(out_dir=tmp_path), 0.0, ("P",))
    assert [f["t"] for f in frames] == [0.1]
    assert np.array_equal(frames[0]["P"], [0.0, 1.0])
