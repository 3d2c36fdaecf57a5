"""Error metrics, report rows and helpers to read a run result.

A run result (``radsph.run``) is read through these attributes only:

* ``result.th``: mapping column name -> 1-D numpy array, the columns of ``ROOTT01.csv``
  (``time``, the global variables, ``SPH_FLOW/<th_id>/<inout_id>/FLOW``,
  ``NODE/<th_id>/<node_id>/X``, ``SPHCEL/<th_id>/<cell_id>/SX`` ...);
* ``result.state``: the final ``ParticleState`` (``x``, ``v``, ``rho``, ``sig``, ``eint``,
  ``mass``, ``vol0``, ``active``, ``part``, ``node_id``, ``h``, ``zone``);
* ``result.wall_time`` [s], ``result.cycles``, ``result.n_particles`` (active at the end, or
  total; used for particle-steps per second).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# ------------------------------------------------------------------ rows


@dataclass
class Row:
    """One line of the report: a measured quantity against its reference."""

    quantity: str
    reference: float
    measured: float
    error: float
    tolerance: float
    passed: bool
    error_kind: str = "rel"  # 'rel', 'abs', 'norm' (the error is already a norm)
    note: str = ""

    def as_dict(self) -> dict:
        return dict(quantity=self.quantity, reference=self.reference, measured=self.measured,
                    error=self.error, tolerance=self.tolerance, passed=self.passed,
                    error_kind=self.error_kind, note=self.note)


def rel_row(quantity: str, reference: float, measured: float, tol: float, note: str = "") -> Row:
    """Relative error |m - r| / |r| against ``tol``."""
    err = abs(measured - reference) / abs(reference) if reference != 0 else math.inf
    return Row(quantity, reference, measured, err, tol, _ok(err, tol), "rel", note)


def abs_row(quantity: str, reference: float, measured: float, tol: float, note: str = "") -> Row:
    """Absolute error |m - r| against ``tol``."""
    err = abs(measured - reference)
    return Row(quantity, reference, measured, err, tol, _ok(err, tol), "abs", note)


def bound_row(quantity: str, measured: float, tol: float, note: str = "") -> Row:
    """A quantity whose exact value is 0 and whose size must stay below ``tol``."""
    err = abs(measured)
    return Row(quantity, 0.0, measured, err, tol, _ok(err, tol), "abs", note)


def norm_row(quantity: str, error: float, tol: float, note: str = "") -> Row:
    """An error norm already computed (reference 0, measured = error)."""
    return Row(quantity, 0.0, error, error, tol, _ok(error, tol), "norm", note)


def _ok(err: float, tol: float) -> bool:
    return bool(np.isfinite(err) and err <= tol)


def missing_row(quantity: str, reason: str) -> Row:
    return Row(quantity, math.nan, math.nan, math.nan, math.nan, False, "abs", reason)


# ------------------------------------------------------------------ norms and fits


def l1_error(x: np.ndarray, f: np.ndarray, x_ref: np.ndarray, f_ref: np.ndarray,
             lo: float | None = None, hi: float | None = None) -> float:
    """Mean absolute error over [lo, hi]: integral of |f - f_ref| over the length."""
    order = np.argsort(x)
    x, f = np.asarray(x)[order], np.asarray(f)[order]
    lo = x[0] if lo is None else lo
    hi = x[-1] if hi is None else hi
    keep = (x >= lo) & (x <= hi)
    x, f = x[keep], f[keep]
    if x.size < 2:
        return math.nan
    diff = np.abs(f - np.interp(x, x_ref, f_ref))
    return float(np.trapezoid(diff, x) / (x[-1] - x[0]))


def l2_relative(measured: np.ndarray, exact: np.ndarray) -> float:
    """||m - e||_2 / ||e||_2."""
    measured, exact = np.asarray(measured, float), np.asarray(exact, float)
    return float(np.linalg.norm(measured - exact) / np.linalg.norm(exact))


def rms(values: np.ndarray) -> float:
    values = np.asarray(values, float)
    return float(np.sqrt(np.mean(values**2))) if values.size else math.nan


def slope(t: np.ndarray, y: np.ndarray, t0: float, t1: float) -> float:
    """Least-squares slope of y(t) over [t0, t1] (a mean rate)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    keep = (t >= t0) & (t <= t1)
    if keep.sum() < 2:
        return math.nan
    return float(np.polyfit(t[keep], y[keep], 1)[0])


def observed_order(err_coarse: float, err_fine: float, n_coarse: float, n_fine: float) -> float:
    """log(e_c / e_f) / log(N_f / N_c), N = particles per length."""
    if not (err_coarse > 0 and err_fine > 0) or n_fine == n_coarse:
        return math.nan
    return math.log(err_coarse / err_fine) / math.log(n_fine / n_coarse)


def binned_mean(x: np.ndarray, f: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean of f in the bins of x; empty bins give NaN.  Returns (centres, means)."""
    idx = np.digitize(x, edges) - 1
    nb = len(edges) - 1
    sums = np.bincount(idx[(idx >= 0) & (idx < nb)], weights=f[(idx >= 0) & (idx < nb)],
                       minlength=nb)
    counts = np.bincount(idx[(idx >= 0) & (idx < nb)], minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        means = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    return 0.5 * (edges[1:] + edges[:-1]), means


def binned_frame_mean(samples, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Time mean of per-frame bin means: ``samples`` is an iterable of ``(x, f)`` per
    frame; each frame weighs the same in a bin, frames with the bin empty do not count.
    Returns (centres, means), NaN where no frame fills the bin."""
    nb = len(edges) - 1
    total = np.zeros(nb)
    count = np.zeros(nb)
    centres = 0.5 * (edges[1:] + edges[:-1])
    for x, f in samples:
        _, m = binned_mean(x, f, edges)
        total += np.nan_to_num(m)
        count += np.isfinite(m)
    with np.errstate(invalid="ignore", divide="ignore"):
        return centres, np.where(count > 0, total / np.maximum(count, 1), np.nan)


def crossing(x: np.ndarray, f: np.ndarray, level: float, last: bool = True) -> float:
    """x where the sorted profile f(x) crosses ``level`` (linear interpolation)."""
    order = np.argsort(x)
    x, f = np.asarray(x)[order], np.asarray(f)[order]
    s = np.sign(f - level)
    k = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if k.size == 0:
        return math.nan
    i = k[-1] if last else k[0]
    return float(x[i] + (level - f[i]) * (x[i + 1] - x[i]) / (f[i + 1] - f[i]))


def arrival_time(t: np.ndarray, f: np.ndarray, level: float) -> float:
    """First time f(t) reaches ``level``."""
    t, f = np.asarray(t, float), np.asarray(f, float)
    k = np.nonzero(f >= level)[0]
    if k.size == 0:
        return math.nan
    i = k[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - f[i - 1]) * (t[i] - t[i - 1]) / (f[i] - f[i - 1]))


# ------------------------------------------------------------------ result access


def active_fields(state) -> dict[str, np.ndarray]:
    """Arrays of the active particles: x, v, rho, p, e (specific), mass, h, zone, part, id."""
    on = np.asarray(state.active).astype(bool)
    sig = np.asarray(state.sig)[on]
    rho = np.asarray(state.rho)[on]
    mass = np.asarray(state.mass)[on]
    vol0 = np.asarray(state.vol0)[on]
    eint = np.asarray(state.eint)[on]
    with np.errstate(invalid="ignore", divide="ignore"):
        e_spec = np.where(mass > 0, eint * vol0 / mass, 0.0)
    return dict(x=np.asarray(state.x)[on], v=np.asarray(state.v)[on], rho=rho,
                p=-(sig[:, 0] + sig[:, 1] + sig[:, 2]) / 3.0, e=e_spec, mass=mass,
                h=np.asarray(state.h)[on], zone=np.asarray(state.zone)[on],
                part=np.asarray(state.part)[on], node_id=np.asarray(state.node_id)[on])


def _vtu_is_empty(path) -> bool:
    """True when the VTU file's piece declares 0 points (read from its header)."""
    with open(path, "rb") as fh:
        head = fh.read(4096)
    return b'NumberOfPoints="0"' in head


def animation_frames(result, t0: float, names: tuple[str, ...]) -> list[dict]:
    """Particle fields of the animation frames (``ROOT.pvd`` in ``result.out_dir``) at
    times ``>= t0``: per frame ``t``, ``x`` and the point arrays ``names`` (``VEL``, ``P``,
    ``ZONE`` ...).  Empty when the run left no frames (then measure the final state).
    Frames without any particle are left out."""
    import xml.etree.ElementTree as ET
    from pathlib import Path

    out_dir = getattr(result, "out_dir", None)
    pvd = Path(out_dir) / "ROOT.pvd" if out_dir is not None else None
    frames: list[dict] = []
    if pvd is None or not pvd.is_file():
        return frames
    import meshio

    for ds in ET.parse(pvd).getroot().iter("DataSet"):
        t = float(ds.get("timestep"))
        if t < t0 - 1e-9 * max(abs(t0), 1e-30):
            continue
        path = pvd.parent / ds.get("file")
        if _vtu_is_empty(path):   # no particle yet (a domain that an inlet fills): meshio
            continue              # cannot read a piece of 0 points back
        m = meshio.read(path)
        if not set(names) <= set(m.point_data):
            continue
        frame = dict(t=t, x=np.asarray(m.points))
        frame.update({k: np.asarray(m.point_data[k]) for k in names})
        frames.append(frame)
    return frames


def th_columns(th, keyword: str, group: int, variable: str) -> dict[int, np.ndarray]:
    """Columns ``KEYWORD/group/object/VAR`` of a time history, keyed by object ID."""
    out = {}
    if not th:
        return out
    prefix = f"{keyword}/{group}/"
    suffix = f"/{variable}"
    for name in th:
        if name.startswith(prefix) and name.endswith(suffix):
            try:
                out[int(name[len(prefix):-len(suffix)])] = np.asarray(th[name], float)
            except ValueError:
                continue
    return out


def th_time(th) -> np.ndarray:
    """The ``time`` column, or an empty array when the run wrote no time history."""
    for key in ("time", "TIME", "Time"):
        if th and key in th:
            return np.asarray(th[key], float)
    return np.zeros(0)


def sphcel_pressure(th, group: int, cells) -> np.ndarray | None:
    """Mean pressure -(SX+SY+SZ)/3 over the given cells of a /TH/SPHCEL group, or None."""
    sx, sy, sz = (th_columns(th, "SPHCEL", group, v) for v in ("SX", "SY", "SZ"))
    rows = [-(sx[c] + sy[c] + sz[c]) / 3.0 for c in cells if c in sx and c in sy and c in sz]
    if not rows:
        return None
    return np.mean(rows, axis=0)
