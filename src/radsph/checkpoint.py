"""Checkpoints (``/RFILE``-style restart files), written atomically, read without pickle.

A checkpoint holds everything the cycle needs to continue bit-identically: the particle
and node states (neighbour lists and reserve stacks included), the backend buffers, the
``/SPH/INOUT`` accumulators and flow-filter histories, the wall reactions, rigid-body and
contact state, the energy and accounting counters, the time, the cycle and the previous
step.

Format: one ``.npz`` file (``numpy.savez``).  Member ``__header__`` is UTF-8 JSON (as
``uint8`` bytes) describing the object graph of the :class:`~radsph.cycle.Simulation`
attributes; every numpy array of that graph is a member ``a<k>``.  It is loaded with
``allow_pickle=False``: no code and no class is ever created from the file.  Restoring
walks the freshly built simulation (same deck) and sets the saved values *into* its
existing objects: a field names an attribute of an object that already exists, so a
checkpoint can change numbers, strings and arrays, never types.  Objects built from the
deck alone (``radsph.model`` records, ``Where``, paths, functions) are not saved.

Written to a temporary file beside the target, flushed and fsync'ed, then renamed over
the target (and the folder fsync'ed), so that a run killed at any moment leaves the
previous checkpoint intact.
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from pathlib import Path

import numpy as np

from radsph.errors import DeckError, DeckIssue, Where

FORMAT = "radsph-checkpoint"
FORMAT_VERSION = 2
# Simulation attributes that are rebuilt from the deck or belong to the outputs; the
# engine options (time-step factor and DTMIN) come from the engine deck of the restart.
_NOT_SAVED = frozenset({"model", "outputs", "_outputs_started", "out_dir", "timers",
                        "dtfac", "dtmin"})
# Modules whose objects are constants of the deck: kept as built, never saved.
_CONSTANT_MODULES = ("radsph.model", "radsph.errors", "pathlib", "numba")
_KEEP = {"k": 1}  # "keep the freshly built value"


class CheckpointMismatch(Exception):
    """The checkpoint does not fit the simulation built from the deck."""


# ------------------------------------------------------------------ encoding


def _is_constant(obj) -> bool:
    mod = type(obj).__module__ or ""
    if any(mod == m or mod.startswith(m + ".") for m in _CONSTANT_MODULES):
        return True
    if callable(obj) and not hasattr(obj, "__dict__"):
        return True  # builtins, numba dispatchers without state
    return isinstance(obj, type) or type(obj).__name__ in ("function", "module", "method")


class _Encoder:
    def __init__(self, seeds: dict[int, str]):
        self.arrays: dict[str, np.ndarray] = {}
        self.memo: dict[int, str] = dict(seeds)
        self._alive: list = []  # keep encoded objects alive so that ids stay unique

    def encode(self, obj, path: str):
        if obj is None or isinstance(obj, (bool, str)):
            return {"v": obj}
        if isinstance(obj, np.generic):
            if obj.dtype.kind not in "biuf":
                raise TypeError(f"{path}: numpy scalar of dtype {obj.dtype}")
            return {"g": obj.dtype.str, "v": obj.item()}
        if isinstance(obj, (int, float)):
            return {"v": obj}
        if id(obj) in self.memo:
            return {"ref": self.memo[id(obj)]}
        if isinstance(obj, np.ndarray):
            if obj.dtype.hasobject:
                raise TypeError(f"{path}: array of Python objects")
            key = f"a{len(self.arrays)}"
            self.arrays[key] = obj
            self._remember(obj, path)
            return {"a": key}
        if _is_constant(obj):
            return _KEEP
        if isinstance(obj, tuple) and hasattr(obj, "_fields"):
            return _KEEP  # named tuples are built from the deck (e.g. the shell step)
        if isinstance(obj, (list, tuple)):
            self._remember(obj, path)
            tag = "l" if isinstance(obj, list) else "t"
            return {tag: [self.encode(x, f"{path}[{k}]") for k, x in enumerate(obj)]}
        if isinstance(obj, dict):
            self._remember(obj, path)
            items = []
            for k, x in obj.items():
                if not isinstance(k, (int, str)) or isinstance(k, bool):
                    raise TypeError(f"{path}: dict key {k!r}")
                items.append([k, self.encode(x, f"{path}[{k!r}]")])
            return {"d": items}
        if hasattr(obj, "__dict__"):
            self._remember(obj, path)
            fields = {name: self.encode(val, f"{path}.{name}")
                      for name, val in vars(obj).items()}
            return {"o": type(obj).__qualname__, "f": fields}
        return _KEEP

    def _remember(self, obj, path: str) -> None:
        self.memo[id(obj)] = path
        self._alive.append(obj)


# ------------------------------------------------------------------ decoding


class _Decoder:
    def __init__(self, arrays, seeds: dict[str, object]):
        self.arrays = arrays
        self.done: dict[str, object] = dict(seeds)

    def decode(self, node: dict, target, path: str):
        if "v" in node:
            return node["v"]
        if "g" in node:
            dtype = np.dtype(node["g"])
            if dtype.kind not in "biuf":
                raise CheckpointMismatch(f"{path}: scalar of dtype {dtype}")
            return dtype.type(node["v"])
        if "k" in node:
            return target
        if "ref" in node:
            if node["ref"] not in self.done:
                raise CheckpointMismatch(f"{path}: reference to unknown {node['ref']}")
            return self.done[node["ref"]]
        if "a" in node:
            key = node["a"]
            if key not in self.arrays:
                raise CheckpointMismatch(f"{path}: array {key} missing")
            arr = np.array(self.arrays[key])  # a writable copy
            if isinstance(target, np.ndarray) and target.dtype != arr.dtype:
                raise CheckpointMismatch(f"{path}: dtype {arr.dtype}, expected {target.dtype}")
            self.done[path] = arr
            return arr
        if "l" in node or "t" in node:
            items = node.get("l", node.get("t"))
            old = target if isinstance(target, (list, tuple)) else None
            if old is not None and len(old) != len(items):
                old_objs = [x for x in old if hasattr(x, "__dict__")]
                if old_objs:
                    raise CheckpointMismatch(f"{path}: {len(items)} items, expected {len(old)}")
                old = None
            out = []
            placeholder = [] if "l" in node else None
            if placeholder is not None:
                self.done[path] = placeholder
            for k, item in enumerate(items):
                sub = old[k] if old is not None else None
                out.append(self.decode(item, sub, f"{path}[{k}]"))
            if placeholder is not None:
                placeholder.extend(out)
                return placeholder
            value = tuple(out)
            self.done[path] = value
            return value
        if "d" in node:
            old = target if isinstance(target, dict) else {}
            out: dict = {}
            self.done[path] = out
            for key, item in node["d"]:
                out[key] = self.decode(item, old.get(key), f"{path}[{key!r}]")
            return out
        if "o" in node:
            if target is None or not hasattr(target, "__dict__"):
                raise CheckpointMismatch(f"{path}: no {node['o']} in the simulation of this deck")
            if type(target).__qualname__ != node["o"]:
                raise CheckpointMismatch(
                    f"{path}: {node['o']} saved, {type(target).__qualname__} built")
            self.done[path] = target
            current = vars(target)
            for name, item in node["f"].items():
                if not isinstance(name, str) or not name.isidentifier() \
                        or name.startswith("__"):
                    raise CheckpointMismatch(f"{path}: bad field name {name!r}")
                value = self.decode(item, current.get(name), f"{path}.{name}")
                object.__setattr__(target, name, value)
            return target
        raise CheckpointMismatch(f"{path}: unknown entry {sorted(node)}")


# ------------------------------------------------------------------ public API


def _deck_digest(path: str) -> str:
    try:
        with open(path, "rb") as fh:
            return hashlib.sha256(fh.read()).hexdigest()
    except OSError:
        return ""


def _sim_fields(sim) -> dict:
    return {k: v for k, v in vars(sim).items() if k not in _NOT_SAVED}


def write_checkpoint(sim, path: str | Path) -> Path:
    """Write the continuation data of ``sim`` to ``path`` atomically."""
    path = Path(path)
    enc = _Encoder({id(sim.model): "<model>", id(sim): "<sim>"})
    graph = {name: enc.encode(value, name) for name, value in _sim_fields(sim).items()}
    header = {"format": FORMAT, "version": FORMAT_VERSION, "deck": str(sim.model.path),
              "deck_sha256": _deck_digest(str(sim.model.path)), "time": float(sim.time),
              "cycle": int(sim.cycle), "n_particles": int(sim.state.n), "graph": graph}
    blob = np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        np.savez(fh, __header__=blob, **enc.arrays)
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


def _unusable(path, message: str) -> DeckError:
    return DeckError(DeckIssue(Where(str(path), 0), "--restart", message, "file", str(path),
                               "a checkpoint written by radsph"))


def read_checkpoint(path: str | Path) -> dict:
    """Load a checkpoint written by :func:`write_checkpoint`; DeckError if unusable.

    Returns ``{"deck", "time", "cycle", "header", "arrays"}`` (arrays: name -> ndarray).
    """
    path = Path(path)
    if not path.is_file():
        raise _unusable(path, "the checkpoint is not a regular file" if path.exists()
                        else "checkpoint file not found")
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {name: npz[name] for name in npz.files}
        header = json.loads(arrays.pop("__header__").tobytes().decode("utf-8"))
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile,
            UnicodeDecodeError) as exc:
        raise _unusable(path, f"cannot read the checkpoint ({type(exc).__name__}: {exc})") \
            from None
    if not isinstance(header, dict) or header.get("format") != FORMAT \
            or header.get("version") != FORMAT_VERSION or not isinstance(header.get("graph"), dict):
        raise _unusable(path, f"not a radsph checkpoint of version {FORMAT_VERSION}")
    return {"deck": header.get("deck", ""), "time": header.get("time", 0.0),
            "cycle": header.get("cycle", 0), "header": header, "arrays": arrays,
            "path": str(path)}


def restore(sim, payload: dict) -> None:
    """Put the continuation data of a checkpoint into a freshly built simulation."""
    header = payload["header"]
    where = payload.get("path", "checkpoint")
    if header.get("n_particles") != sim.state.n:
        raise _unusable(where, f"the checkpoint has {header.get('n_particles')} particle rows, "
                        f"the deck {sim.state.n}: it was written for another deck")
    dec = _Decoder(payload["arrays"], {"<model>": sim.model, "<sim>": sim})
    current = vars(sim)
    try:
        for name, node in header["graph"].items():
            if name in _NOT_SAVED or not name.isidentifier() or name.startswith("__"):
                raise CheckpointMismatch(f"unexpected entry {name!r}")
            setattr(sim, name, dec.decode(node, current.get(name), name))
    except (CheckpointMismatch, TypeError, ValueError, KeyError, AttributeError) as exc:
        raise _unusable(where, f"the checkpoint does not fit this deck ({exc})") from None
    digest = header.get("deck_sha256", "")
    if digest and digest != _deck_digest(str(sim.model.path)):
        sim.model.warnings.append(
            f"WARNING: {where}: --restart: the starter deck changed since the checkpoint")
