"""``/SPHBCS`` symmetry planes and their ghost particles (radioss_walls_outputs.md 1).

Plane ``k``: origin ``O_k``, unit normal ``n_k`` pointing into the fluid; signed distance
``d_i = (x_i - O_k) . n_k``; reflection ``R = I - 2 n n^T``.

* Selection, at each re-sort (1.4): an active particle ``i`` owns a ghost of plane ``k``
  when ``d_i <= sqrt(1 + alpha) (h_i + h_max)``.  Ghosts are numbered plane by plane, owners
  ascending; ghost ``g`` has the extended index ``N + g``.
* Kinematics, every cycle (1.4): ``x' = x - 2 d n``; ``v' = R v`` (SLIDE) or ``-v`` (TIED).
* Mirrored quantities (1.5): stress ``R sig R`` (SLIDE) or ``sig`` (TIED); ``grad alpha``
  -> ``R grad alpha``; order-1 matrix ``B`` -> ``R B R`` (decisions.md defect 6, the source
  does not mirror it); force for the smoothing ``R F`` (SLIDE) or ``-F`` (TIED).
  Scalars (m, h, rho, c, div v, |rot v|, alpha) are the owner's.
* Rebound (1.6): a particle with ``d < -1e-20 h`` is reflected back, ``x -= 2 d n``,
  ``v <- R v`` (SLIDE) or ``-v`` (TIED), ``sig <- R sig R`` (SLIDE); the acceleration is
  kept.  Radioss does it for ``Ilev = 1`` only; radsph does it for every plane because
  walls must not leak whatever ``Ilev`` (decisions.md 9).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit, prange


@dataclass
class SymmetryPlanes:
    """The ``/SPHBCS`` planes as arrays (``K`` planes, possibly 0)."""

    origin: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # (K, 3)
    normal: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # (K, 3) into fluid
    tied: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))    # (K,) True: TIED
    ilev: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))  # (K,)

    def __post_init__(self):
        self.origin = np.ascontiguousarray(np.asarray(self.origin, float).reshape(-1, 3))
        nrm = np.asarray(self.normal, float).reshape(-1, 3)
        length = np.linalg.norm(nrm, axis=1)
        if np.any(length == 0.0):
            raise ValueError("SymmetryPlanes: zero normal")
        self.normal = np.ascontiguousarray(nrm / length[:, None])
        self.tied = np.ascontiguousarray(np.asarray(self.tied, bool).reshape(-1))
        self.ilev = np.ascontiguousarray(np.asarray(self.ilev, np.int64).reshape(-1))
        k = self.origin.shape[0]
        if not (self.normal.shape[0] == k == self.tied.shape[0] == self.ilev.shape[0]):
            raise ValueError("SymmetryPlanes: inconsistent array lengths")

    @property
    def n(self) -> int:
        return int(self.origin.shape[0])

    @classmethod
    def from_sphbcs(cls, items) -> SymmetryPlanes:
        """Build from ``model.SPHBCS`` records (``origin``, ``normal``, ``kind``, ``Ilev``)."""
        items = list(items)
        if not items:
            return cls()
        return cls(origin=np.array([it.origin for it in items], float),
                   normal=np.array([it.normal for it in items], float),
                   tied=np.array([str(it.kind).upper().startswith("TIED") for it in items]),
                   ilev=np.array([int(it.Ilev) for it in items], np.int64))


# --------------------------------------------------------------------------- mirror helpers


@njit(cache=True, inline="always")
def mirror_vec(vx, vy, vz, n0, n1, n2):
    """``R v = v - 2 (v.n) n``."""
    s = 2.0 * (vx * n0 + vy * n1 + vz * n2)
    return vx - s * n0, vy - s * n1, vz - s * n2


@njit(cache=True)
def mirror_sym_into(s, n, out):
    """``out = R s R`` for a Voigt stress ``s`` (xx yy zz xy yz xz); ``out`` may be ``s``."""
    u0 = s[0] * n[0] + s[3] * n[1] + s[5] * n[2]
    u1 = s[3] * n[0] + s[1] * n[1] + s[4] * n[2]
    u2 = s[5] * n[0] + s[4] * n[1] + s[2] * n[2]
    c4 = 4.0 * (u0 * n[0] + u1 * n[1] + u2 * n[2])
    out[0] = s[0] - 4.0 * n[0] * u0 + c4 * n[0] * n[0]
    out[1] = s[1] - 4.0 * n[1] * u1 + c4 * n[1] * n[1]
    out[2] = s[2] - 4.0 * n[2] * u2 + c4 * n[2] * n[2]
    out[3] = s[3] - 2.0 * (n[0] * u1 + u0 * n[1]) + c4 * n[0] * n[1]
    out[4] = s[4] - 2.0 * (n[1] * u2 + u1 * n[2]) + c4 * n[1] * n[2]
    out[5] = s[5] - 2.0 * (n[0] * u2 + u0 * n[2]) + c4 * n[0] * n[2]


@njit(cache=True)
def mirror_mat_into(b, n, out):
    """``out = R B R`` for a row-major 3x3 matrix ``B``."""
    u = np.empty(3)
    w = np.empty(3)
    for a in range(3):
        u[a] = b[3 * a] * n[0] + b[3 * a + 1] * n[1] + b[3 * a + 2] * n[2]   # (B n)_a
        w[a] = n[0] * b[a] + n[1] * b[3 + a] + n[2] * b[6 + a]               # (B^T n)_a
    c = n[0] * u[0] + n[1] * u[1] + n[2] * u[2]
    for a in range(3):
        for bb in range(3):
            out[3 * a + bb] = (b[3 * a + bb] - 2.0 * n[a] * w[bb] - 2.0 * u[a] * n[bb]
                               + 4.0 * c * n[a] * n[bb])


# --------------------------------------------------------------------------- selection


def select_ghost_owners(x, h, active, planes: SymmetryPlanes, alpha: float):
    """Owners and planes of the ghosts, and ``ghost_of[k, i]`` (extended index or -1).

    ``d_i <= sqrt(1 + alpha) (h_i + h_max)`` over active rows (radioss_walls_outputs.md 1.4).
    """
    n = x.shape[0]
    kp = planes.n
    ghost_of = np.full((kp, n), -1, np.int64)
    act = np.flatnonzero(active == 1)
    if kp == 0 or act.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int32), ghost_of
    hmax = float(h[act].max())
    fac = np.sqrt(1.0 + alpha)
    owners = []
    kinds = []
    for k in range(kp):   # loop over planes (K is small), vectorised over particles
        d = (x[act] - planes.origin[k]) @ planes.normal[k]
        sel = act[d <= fac * (h[act] + hmax)]
        owners.append(sel)
        kinds.append(np.full(sel.size, k, np.int32))
    owner = np.concatenate(owners).astype(np.int64)
    plane = np.concatenate(kinds)
    ghost_of[plane, owner] = n + np.arange(owner.size, dtype=np.int64)
    return owner, plane, ghost_of


# --------------------------------------------------------------------------- per-cycle kernels


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_positions(x, owner, plane, origin, normal, gx):
    """``x'_g = x_o - 2 d_o n`` (every cycle)."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        k = plane[g]
        d = ((x[o, 0] - origin[k, 0]) * normal[k, 0] + (x[o, 1] - origin[k, 1]) * normal[k, 1]
             + (x[o, 2] - origin[k, 2]) * normal[k, 2])
        for a in range(3):
            gx[g, a] = x[o, a] - 2.0 * d * normal[k, a]


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_vectors(vec, owner, plane, normal, tied, flip_tied, gvec):
    """Mirror a vector field: ``R u`` (SLIDE, or TIED when ``flip_tied`` is False), ``-u``
    (TIED with ``flip_tied``).  Velocity and force: ``flip_tied=True``; grad alpha: False."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        k = plane[g]
        if tied[k] and flip_tied:
            for a in range(3):
                gvec[g, a] = -vec[o, a]
        else:
            r0, r1, r2 = mirror_vec(vec[o, 0], vec[o, 1], vec[o, 2],
                                    normal[k, 0], normal[k, 1], normal[k, 2])
            gvec[g, 0] = r0
            gvec[g, 1] = r1
            gvec[g, 2] = r2


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_stress(sig, owner, plane, normal, tied, gsig):
    """Ghost stress: ``R sig R`` (SLIDE), ``sig`` (TIED)."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        k = plane[g]
        if tied[k]:
            for a in range(6):
                gsig[g, a] = sig[o, a]
        else:
            mirror_sym_into(sig[o], normal[k], gsig[g])


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_matrices(bmat, owner, plane, normal, gb):
    """Ghost order-1 matrix ``R B R`` (decisions.md defect 6)."""
    for g in prange(owner.shape[0]):
        mirror_mat_into(bmat[owner[g]], normal[plane[g]], gb[g])


@njit(parallel=True, cache=True, error_model="numpy")
def rebound(x, v, sig, h, active, origin, normal, tied, hit):
    """Reflect active particles behind a plane (``d < -1e-20 h``); ``hit[i]`` = reflections."""
    for i in prange(x.shape[0]):
        hit[i] = 0
        if active[i] != 1:
            continue
        for k in range(origin.shape[0]):
            d = ((x[i, 0] - origin[k, 0]) * normal[k, 0] + (x[i, 1] - origin[k, 1]) * normal[k, 1]
                 + (x[i, 2] - origin[k, 2]) * normal[k, 2])
            if d < -1e-20 * h[i]:
                hit[i] += 1
                for a in range(3):
                    x[i, a] -= 2.0 * d * normal[k, a]
                if tied[k]:
                    for a in range(3):
                        v[i, a] = -v[i, a]
                else:
                    r0, r1, r2 = mirror_vec(v[i, 0], v[i, 1], v[i, 2],
                                            normal[k, 0], normal[k, 1], normal[k, 2])
                    v[i, 0] = r0
                    v[i, 1] = r1
                    v[i, 2] = r2
                    mirror_sym_into(sig[i], normal[k], sig[i])   # in place is safe
