"""Unit codes of ``/BEGIN`` and the dimensions (M, L, T exponents) of deck fields."""

from __future__ import annotations

import re

# Dimensions as (mass, length, time) exponents.
DIMLESS = (0, 0, 0)
MASS = (1, 0, 0)
LENGTH = (0, 1, 0)
TIME = (0, 0, 1)
FREQ = (0, 0, -1)
AREA = (0, 2, 0)
VOLUME = (0, 3, 0)
DENSITY = (1, -3, 0)
VELOCITY = (0, 1, -1)
ACCEL = (0, 1, -2)
PRESSURE = (1, -1, -2)  # also energy per unit volume
KIN_VISC = (0, 2, -1)
STIFFNESS = (1, 0, -2)  # force / length
INERTIA = (1, 2, 0)

_PREFIX = {
    "y": 1e-24, "z": 1e-21, "a": 1e-18, "f": 1e-15, "p": 1e-12, "n": 1e-9, "mu": 1e-6,
    "u": 1e-6, "m": 1e-3, "c": 1e-2, "d": 1e-1, "": 1.0, "da": 1e1, "h": 1e2, "k": 1e3,
    "K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "P": 1e15, "E": 1e18, "Z": 1e21, "Y": 1e24,
}
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


def unit_factor(code: str, base: str) -> float | None:
    """SI value of one unit code (``kg``, ``mm``, ``mus``, or a number); None if invalid.

    ``base`` is ``g`` (mass, SI base kg), ``m`` (length) or ``s`` (time).  A blank code
    gives 0 (the caller then takes the other side's value).
    """
    code = code.strip()
    if not code:
        return 0.0
    if _NUMBER.match(code):
        return float(code.replace("d", "e").replace("D", "e"))
    if not code.endswith(base):
        return None
    prefix = code[: -len(base)]
    if prefix not in _PREFIX:
        return None
    value = _PREFIX[prefix]
    return value * 1e-3 if base == "g" else value
