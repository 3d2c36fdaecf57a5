"""Checkpoints (``/RFILE``-style restart files), written atomically.

A checkpoint holds everything the cycle needs to continue bit-identically: the particle
and node states (neighbour lists included), the ``/SPH/INOUT`` accumulators and filters,
the energy and accounting counters, the time, the cycle and the previous step.  It is
written to a temporary file beside the target, flushed and fsync'ed, then renamed over
the target, so that a run killed at any moment leaves the previous checkpoint intact.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path

from radsph.errors import DeckError, DeckIssue, Where

FORMAT_VERSION = 1
_FIELDS = ("state", "nodes", "inout", "time", "cycle", "dt", "dt1", "energy",
           "accounting", "work_loads", "m_initial", "n_total", "rwalls")


def write_checkpoint(sim, path: str | Path) -> Path:
    """Write the continuation data of ``sim`` to ``path`` atomically."""
    path = Path(path)
    payload = {"version": FORMAT_VERSION, "deck": str(sim.model.path)}
    payload.update({name: getattr(sim, name) for name in _FIELDS})
    if hasattr(sim.backend, "checkpoint_state"):
        payload["backend"] = sim.backend.checkpoint_state()
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        pickle.dump(payload, fh, protocol=pickle.HIGHEST_PROTOCOL)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    try:  # make the rename durable
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass
    return path


def read_checkpoint(path: str | Path) -> dict:
    """Load a checkpoint written by :func:`write_checkpoint`; clear error if unusable."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            payload = pickle.load(fh)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError) as exc:
        raise DeckError(DeckIssue(Where(str(path), 0), "--restart",
                                  f"cannot read the checkpoint: {exc}")) from None
    if not isinstance(payload, dict) or payload.get("version") != FORMAT_VERSION:
        raise DeckError(DeckIssue(Where(str(path), 0), "--restart",
                                  "not a radsph checkpoint of this version"))
    return payload


def restore(sim, payload: dict) -> None:
    """Put the continuation data of a checkpoint into a freshly built simulation."""
    for name in _FIELDS:
        setattr(sim, name, payload[name])
    sim.walls = sim.rwalls
    sim.backend.attach(sim.state) if hasattr(sim.backend, "attach") else None
    if "backend" in payload and hasattr(sim.backend, "restore_state"):
        sim.backend.restore_state(payload["backend"])
