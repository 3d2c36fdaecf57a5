"""Evaluation of ``/FUNCT`` tables (time functions of loads and kinematic conditions)."""

from __future__ import annotations

import numpy as np

from radsph.model import Function


def interp_extrap(fn: Function, t: float) -> float:
    """y(t) by linear interpolation, linear extrapolation outside the abscissas.

    This is the general Radioss function evaluation (used by /GRAV and /IMPVEL);
    /SPH/INOUT uses its own evaluator (clipped to >= 0 after the last point).
    """
    x, y = fn.x, fn.y
    if x.shape[0] == 1:
        return float(y[0])
    k = int(np.clip(np.searchsorted(x, t) - 1, 0, x.shape[0] - 2))
    slope = (y[k + 1] - y[k]) / (x[k + 1] - x[k])
    return float(y[k] + slope * (t - x[k]))
