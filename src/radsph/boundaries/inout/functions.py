"""Time functions of /SPH/INOUT (radioss_sph_inout.md 1.9).

The /SPH/INOUT conditions evaluate their ``/FUNCT`` curves with their own rule:

* ``t <= x_1``: linear extrapolation with the slope of the first interval;
* ``x_1 < t < x_N``: linear interpolation;
* ``t >= x_N``: ``y_N + max(-y_N, s_N (t - x_N))`` with ``s_N`` the slope of the last
  interval, i.e. the linear extrapolation clipped to ``>= 0`` (at ``x_N`` too).

A curve with a single point is taken as constant (clipped to >= 0 from ``x_1`` on).
Abscissas and ordinates are used as read (no unit conversion), as Radioss does.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np


def evaluate(x: np.ndarray, y: np.ndarray, t: float) -> float:
    """Value of the curve (x, y) at ``t`` with the /SPH/INOUT rule above."""
    n = len(x)
    if n == 0:
        return 0.0
    if n == 1:
        return float(y[0]) if t < x[0] else max(float(y[0]), 0.0)
    if t <= x[0]:
        slope = (y[1] - y[0]) / (x[1] - x[0])
        return float(y[0] + slope * (t - x[0]))
    if t >= x[n - 1]:
        slope = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2])
        return float(y[n - 1] + max(-y[n - 1], slope * (t - x[n - 1])))
    k = bisect_right(x, t) - 1
    s = (t - x[k]) / (x[k + 1] - x[k])
    return float(y[k] + s * (y[k + 1] - y[k]))


class ScaledFunction:
    """``scale * f(t)``, or the constant ``scale`` when no function is given.

    ``function`` is a :class:`radsph.model.Function` (or anything with ``x`` and ``y``)
    or ``None``.
    """

    def __init__(self, function=None, scale: float = 1.0):
        self.scale = float(scale)
        self.fct_id = 0 if function is None else int(getattr(function, "fct_id", 0))
        if function is None:
            self.x = self.y = None
        else:
            self.x = [float(v) for v in np.asarray(function.x, float)]
            self.y = [float(v) for v in np.asarray(function.y, float)]

    def __call__(self, t: float) -> float:
        if self.x is None:
            return self.scale
        return self.scale * evaluate(self.x, self.y, t)

    def breakpoints(self) -> list[float]:
        return [] if self.x is None else list(self.x)


def lookup(model, fct_id: int, scale: float, what: str) -> ScaledFunction:
    """ScaledFunction of ``model.functions[fct_id]`` (``fct_id = 0``: constant ``scale``)."""
    if fct_id == 0:
        return ScaledFunction(None, scale)
    functions = getattr(model, "functions", {}) or {}
    if fct_id not in functions:
        raise KeyError(f"/SPH/INOUT: {what} function {fct_id} does not exist")
    return ScaledFunction(functions[fct_id], scale)


def integral_of_product(f, g, t0: float, t1: float, n: int = 4000) -> float:
    """Trapezoidal integral of ``f(t) |g(t)|`` over [t0, t1], breakpoints included."""
    if t1 <= t0:
        return 0.0
    ts = set(np.linspace(t0, t1, n + 1).tolist())
    for fn in (f, g):
        ts.update(b for b in fn.breakpoints() if t0 < b < t1)
    t = np.array(sorted(ts))
    vals = np.array([f(s) * abs(g(s)) for s in t])
    return float(np.sum(0.5 * (vals[1:] + vals[:-1]) * np.diff(t)))
