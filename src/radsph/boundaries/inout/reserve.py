"""Reserve of inactive particles: LIFO take/return on ``state.reserve`` (radioss_sph_inout.md
3.4 item 5, 3.6; decisions.md 3 and defect 7).

The top of ``state.reserve.stack[p, :count[p]]`` is taken first by an inlet; a particle
deactivated by an outlet is pushed on top, so it is the next one an inlet of the same part
reuses.  Deactivated particles are parked at ``state.reserve_point`` with zero velocity,
stress and energy; their density is left as it was (overwritten on reuse).
"""

from __future__ import annotations

import numpy as np


def available(state, part_index: int) -> int:
    """Number of reserve particles of part ``part_index``."""
    if state.reserve is None:
        return 0
    return int(state.reserve.count[part_index])


def take(state, part_index: int, k: int) -> np.ndarray:
    """Pop ``k`` rows of part ``part_index``, top of the stack first (caller checks stock)."""
    res = state.reserve
    c = int(res.count[part_index])
    if k > c:
        raise IndexError(f"reserve of part index {part_index} holds {c} particles, {k} asked")
    rows = res.stack[part_index, c - k:c][::-1].copy()
    res.count[part_index] = c - k
    return rows


def give_back(state, part_index: int, rows: np.ndarray) -> None:
    """Push ``rows`` on the stack of part ``part_index`` in the given order (last = top)."""
    res = state.reserve
    c = int(res.count[part_index])
    k = len(rows)
    if c + k > res.stack.shape[1]:
        grown = np.zeros((res.stack.shape[0], c + k), np.int64)
        grown[:, :res.stack.shape[1]] = res.stack
        res.stack = grown
    res.stack[part_index, c:c + k] = rows
    res.count[part_index] = c + k


def deactivate(state, rows: np.ndarray, remove_kinetic: bool = True) -> tuple[float, float, float]:
    """Switch ``rows`` off, park them and return them to their parts' reserves.

    Returns ``(kinetic, internal, mass)`` removed: kinetic ``sum m |v|^2 / 2`` (0 when
    ``remove_kinetic`` is false), internal ``sum eint vol0``, and the total mass.
    Rows are pushed in ascending order, so the highest row is reused first.
    """
    rows = np.sort(np.asarray(rows, np.int64))
    if rows.size == 0:
        return 0.0, 0.0, 0.0
    m = state.mass[rows]
    kinetic = float(np.sum(0.5 * m * np.sum(state.v[rows] ** 2, axis=1))) if remove_kinetic else 0.0
    internal = float(np.sum(state.eint[rows] * state.vol0[rows]))
    state.active[rows] = 0
    state.x[rows] = state.reserve_point
    state.v[rows] = 0.0
    state.a[rows] = 0.0
    state.eint[rows] = 0.0
    state.sig[rows] = 0.0
    state.zone[rows] = 0
    state.zone_normal[rows] = 0.0
    state.zone_dist[rows] = 0.0
    parts = state.part[rows]
    for p in np.unique(parts):
        give_back(state, int(p), rows[parts == p])
    return kinetic, internal, float(np.sum(m))
