"""Resource guard: the memory a run will need, estimated from the deck before anything
is allocated, against the memory the machine has available.

Estimate (bytes) for ``N`` particle rows (deck particles + reserve rows):

    N * (bytes_per_particle + Nneigh * 4 * 2)

``bytes_per_particle`` is the sum of the per-particle arrays of ``radsph.state``
(``PARTICLE_ARRAYS``) plus the backend's per-row work arrays; the neighbour lists hold
up to ``Nneigh`` 4-byte indices per row, twice (candidates and true neighbours).
Available memory is ``MemAvailable`` of ``/proc/meminfo`` (unknown elsewhere: no check).
``RADSPH_MEMORY_LIMIT`` (bytes, or with a K/M/G/T suffix) replaces it, for tests and for
machines shared with other jobs.
"""

from __future__ import annotations

import os

import numpy as np

BACKEND_BYTES_PER_ROW = 8 * 32  # pvis, dpnear, dt, counts, copies, stabilisation, ...
NEIGHBOUR_COPIES = 2  # candidate and true-neighbour lists
INDEX_BYTES = 4


def bytes_per_particle() -> int:
    """Bytes of the per-particle arrays of one row (state + backend work arrays)."""
    from radsph.state import PARTICLE_ARRAYS

    total = 0
    for _, shape, dtype in PARTICLE_ARRAYS:
        total += int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize
    return total + BACKEND_BYTES_PER_ROW


def estimate_bytes(n_rows: int, nneigh: int = 240) -> int:
    """Memory estimate of a run of ``n_rows`` particle rows (Python int: no overflow)."""
    n_rows = max(int(n_rows), 0)
    per_row = bytes_per_particle() + max(int(nneigh), 1) * INDEX_BYTES * NEIGHBOUR_COPIES
    return n_rows * per_row


def _parse_size(text: str) -> int | None:
    text = text.strip().upper().rstrip("B")
    scale = 1
    for suffix, factor in (("K", 1 << 10), ("M", 1 << 20), ("G", 1 << 30), ("T", 1 << 40)):
        if text.endswith(suffix):
            text, scale = text[:-1], factor
            break
    try:
        value = float(text)
    except ValueError:
        return None
    return int(value * scale) if value >= 0 else None


def available_bytes() -> int | None:
    """Memory available to a new run, in bytes; None when it cannot be known."""
    limit = os.environ.get("RADSPH_MEMORY_LIMIT", "")
    if limit:
        parsed = _parse_size(limit)
        if parsed is not None:
            return parsed
    try:
        with open("/proc/meminfo", encoding="ascii", errors="replace") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def human(nbytes: float) -> str:
    """``1.5e9`` -> ``'1.4 GiB'``."""
    value = float(nbytes)
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(value) < 1024.0 or unit == "PiB":
            return f"{value:.3g} {unit}" if unit != "B" else f"{int(value)} B"
        value /= 1024.0
    return f"{value:.3g} PiB"


def memory_shortfall(n_rows: int, nneigh: int = 240) -> tuple[int, int] | None:
    """``(needed, available)`` bytes when a run of ``n_rows`` rows does not fit, else None."""
    avail = available_bytes()
    if avail is None:
        return None
    need = estimate_bytes(n_rows, nneigh)
    return (need, avail) if need > avail else None


#: arrays larger than this [B] are mapped from the system one by one and given back to it
#: when freed (glibc's ``M_MMAP_THRESHOLD``)
MMAP_THRESHOLD = 256 * 1024
_M_MMAP_THRESHOLD = -3     # the mallopt parameter number (glibc malloc.h)


def give_back_freed_arrays() -> bool:
    """Make the C allocator map every large block on its own and unmap it when freed
    (glibc only; False elsewhere or when it refuses).

    By default glibc raises its mapping threshold each time a mapped block is freed, so
    the arrays of the next re-sort come from the heap, where freed blocks of one size
    stay resident beside new ones of another: the resident memory of a run then grows
    from re-sort to re-sort by chance (0.9 to 1.2 kB per particle, the same deck twice).
    With a fixed threshold the resident memory is the memory in use."""
    try:
        import ctypes
        import ctypes.util

        name = ctypes.util.find_library("c")
        if not name:
            return False
        libc = ctypes.CDLL(name)
        if not hasattr(libc, "mallopt") or not hasattr(libc, "gnu_get_libc_version"):
            return False
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD))
    except (OSError, AttributeError):
        return False

