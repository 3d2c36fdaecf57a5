"""``/SPHBCS`` symmetry planes and their ghost particles (radioss_walls_outputs.md 1).

Plane ``k``: origin ``O_k``, unit normal ``n_k`` pointing into the fluid; signed distance
``d_i = (x_i - O_k) . n_k``; reflection ``R = I - 2 n n^T``.

* Selection, at each re-sort (1.4): an active particle ``i`` owns a ghost of plane ``k``
  when ``d_i <= sqrt(1 + alpha) (h_i + h_max)``; near two or three non-parallel planes it
  also owns the edge and corner images (``Images``).  Ghosts are numbered image by image,
  owners ascending; ghost ``g`` has the extended index ``N + g``.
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


# --------------------------------------------------------------------------- images


@dataclass
class Images:
    """The mirror images of the fluid across the planes and their intersections.

    Image ``m`` is the composition of the reflections across the planes ``members[m]``
    (one plane; two non-parallel planes: the image across an edge; three: across a
    corner).  With ``R_k = I - 2 n_k n_k^T`` and ``b_k = 2 (O_k . n_k) n_k`` applied in
    order, a point maps to ``A x + b``; a velocity or force to ``T v`` (factor ``R_k``
    for SLIDE, ``-I`` for TIED); a stress to ``S sig S^T`` (``R_k`` for SLIDE, ``I`` for
    TIED); ``grad alpha`` to ``A g`` and the order-1 matrix to ``A B A^T``.
    The edge and corner images complete the kernel support of particles near two or
    three walls, which single-plane ghosts leave empty (beyond Radioss, decisions.md 9).
    """

    members: np.ndarray  # (M, 3) plane indices, -1 padded
    A: np.ndarray        # (M, 3, 3)
    b: np.ndarray        # (M, 3)
    T: np.ndarray        # (M, 3, 3)
    S: np.ndarray        # (M, 3, 3)

    @property
    def n(self) -> int:
        return int(self.members.shape[0])


def plane_reactions(image_force: np.ndarray, members: np.ndarray,
                    normals: np.ndarray) -> np.ndarray:
    """Force of the fluid on each plane (K, 3) from the force on each image's ghosts
    (M, 3): a single-plane image gives its plane the whole force; an edge or corner image
    gives each of its planes the component along that plane's normal, ``(F.n_k) n_k``."""
    out = np.zeros((normals.shape[0], 3))
    for m in range(image_force.shape[0]):
        ks = [int(k) for k in members[m] if k >= 0]
        if len(ks) == 1:
            out[ks[0]] += image_force[m]
            continue
        for k in ks:
            nk = normals[k] / np.linalg.norm(normals[k])
            out[k] += float(image_force[m] @ nk) * nk
    return out


def normal_projectors(members: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Per image (M, 3, 3), ``sum_k n_k n_k^T`` over its planes ``k`` (unit normals): the
    part of a ghost's force that ``plane_reactions`` books as normal to the planes."""
    out = np.zeros((members.shape[0], 3, 3))
    for m in range(members.shape[0]):
        for k in members[m]:
            if k >= 0:
                nk = normals[k] / np.linalg.norm(normals[k])
                out[m] += np.outer(nk, nk)
    return out


def build_images(planes: SymmetryPlanes, parallel_tol: float = 1e-6) -> Images:
    """Single, edge and corner images of a set of planes (pairwise non-parallel only)."""
    kp = planes.n
    combos: list[tuple[int, ...]] = [(k,) for k in range(kp)]
    nn = planes.normal

    def independent(c):
        return all(abs(abs(float(nn[i] @ nn[j])) - 1.0) > parallel_tol
                   for a, i in enumerate(c) for j in c[a + 1:])

    for i in range(kp):
        for j in range(i + 1, kp):
            if independent((i, j)):
                combos.append((i, j))
    for i in range(kp):
        for j in range(i + 1, kp):
            for k in range(j + 1, kp):
                if independent((i, j, k)):
                    combos.append((i, j, k))
    m = len(combos)
    members = np.full((m, 3), -1, np.int64)
    A = np.zeros((m, 3, 3))
    b = np.zeros((m, 3))
    T = np.zeros((m, 3, 3))
    S = np.zeros((m, 3, 3))
    eye = np.eye(3)
    for c, combo in enumerate(combos):
        a_mat, b_vec, t_mat, s_mat = eye.copy(), np.zeros(3), eye.copy(), eye.copy()
        for slot, k in enumerate(combo):
            members[c, slot] = k
            n = nn[k]
            r = eye - 2.0 * np.outer(n, n)
            a_mat = r @ a_mat
            b_vec = r @ b_vec + 2.0 * float(planes.origin[k] @ n) * n
            t_mat = (-eye if planes.tied[k] else r) @ t_mat
            s_mat = (eye if planes.tied[k] else r) @ s_mat
        A[c], b[c], T[c], S[c] = a_mat, b_vec, t_mat, s_mat
    return Images(members, A, b, T, S)


# --------------------------------------------------------------------------- selection


@njit(cache=True, inline="always")
def plane_distance(x, i, origin, normal, k):
    """Signed distance ``(x_i - o_k).n_k`` of row i from plane k, summed x, y, z in that
    order (for axis planes the same bits as any other order)."""
    return ((x[i, 0] - origin[k, 0]) * normal[k, 0] + (x[i, 1] - origin[k, 1]) * normal[k, 1]
            + (x[i, 2] - origin[k, 2]) * normal[k, 2])


@njit(parallel=True, cache=True)
def _near_planes(x, h, act, origin, normal, fac, hmax, near):
    """``near[k, q]``: active row ``act[q]`` is within ``fac (h + h_max)`` of plane k
    (``plane_distance``)."""
    for q in prange(act.shape[0]):
        i = act[q]
        lim = fac * (h[i] + hmax)
        for k in range(origin.shape[0]):
            d = plane_distance(x, i, origin, normal, k)
            near[k, q] = d <= lim


def select_ghost_owners(x, h, active, planes: SymmetryPlanes, alpha: float,
                        images: Images | None = None):
    """Owners and images of the ghosts, and ``ghost_of[m, i]`` (extended index or -1).

    Particle ``i`` has an image ``m`` when ``d_i <= sqrt(1 + alpha) (h_i + h_max)`` for
    every plane of that image (radioss_walls_outputs.md 1.4 for one plane).
    """
    images = build_images(planes) if images is None else images
    n = x.shape[0]
    ghost_of = np.full((images.n, n), -1, np.int32)
    act = np.flatnonzero(active == 1)
    if images.n == 0 or act.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int32), ghost_of
    hmax = float(h[act].max())
    fac = np.sqrt(1.0 + alpha)
    near = np.empty((planes.n, act.size), np.bool_)
    _near_planes(x, h, act, np.ascontiguousarray(planes.origin, dtype=float),
                 np.ascontiguousarray(planes.normal, dtype=float), fac, hmax, near)
    owners = []
    kinds = []
    for m in range(images.n):
        sel = np.ones(act.size, bool)
        for k in images.members[m]:
            if k >= 0:
                sel &= near[k]
        owners.append(act[sel])
        kinds.append(np.full(int(sel.sum()), m, np.int32))
    owner = np.concatenate(owners).astype(np.int64)
    image = np.concatenate(kinds)
    ghost_of[image, owner] = n + np.arange(owner.size, dtype=np.int64)
    return owner, image, ghost_of


# --------------------------------------------------------------------------- per-cycle kernels


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_positions(x, owner, image, A, b, gx):
    """``x'_g = A x_o + b`` (every cycle)."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        m = image[g]
        for a in range(3):
            gx[g, a] = (A[m, a, 0] * x[o, 0] + A[m, a, 1] * x[o, 1] + A[m, a, 2] * x[o, 2]
                        + b[m, a])


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_vectors(vec, owner, image, M, gvec):
    """``u'_g = M u_o``: ``M = T`` for velocities and forces, ``A`` for grad alpha."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        m = image[g]
        for a in range(3):
            gvec[g, a] = M[m, a, 0] * vec[o, 0] + M[m, a, 1] * vec[o, 1] + M[m, a, 2] * vec[o, 2]


@njit(cache=True, inline="always")
def _voigt(s, a, b):
    if a == b:
        return s[a]
    if a + b == 1:
        return s[3]
    if a + b == 3:
        return s[4]
    return s[5]


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_stress(sig, owner, image, S, gsig):
    """Ghost stress ``S sig S^T`` (SLIDE factors R, TIED factors I)."""
    ia = (0, 1, 2, 0, 1, 0)
    ib = (0, 1, 2, 1, 2, 2)
    for g in prange(owner.shape[0]):
        o = owner[g]
        m = image[g]
        for c in range(6):
            p = ia[c]
            q = ib[c]
            acc = 0.0
            for a in range(3):
                for bb in range(3):
                    acc += S[m, p, a] * _voigt(sig[o], a, bb) * S[m, q, bb]
            gsig[g, c] = acc


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_hydrostatic(gsig, owner, gx, x, rho, body_force):
    """Add the hydrostatic pressure difference to the ghost stress.

    p_ghost = p_owner + rho_owner g . (x_ghost - x_owner), i.e. sig_kk -= that difference,
    with ``g`` the body-force acceleration [L T^-2].  Without it a mirror ghost carries its
    owner's pressure, so the pressure gradient vanishes at the wall and the first layer
    of fluid under gravity sits on a pressure a few percent too high (beyond Radioss).
    """
    for g in prange(owner.shape[0]):
        o = owner[g]
        dp = rho[o] * (body_force[0] * (gx[g, 0] - x[o, 0]) + body_force[1] * (gx[g, 1] - x[o, 1])
                       + body_force[2] * (gx[g, 2] - x[o, 2]))
        for a in range(3):
            gsig[g, a] -= dp


@njit(parallel=True, cache=True, error_model="numpy")
def ghost_matrices(bmat, owner, image, A, gb):
    """Ghost order-1 matrix ``A B A^T`` (row-major; decisions.md defect 6)."""
    for g in prange(owner.shape[0]):
        o = owner[g]
        m = image[g]
        for p in range(3):
            for q in range(3):
                acc = 0.0
                for a in range(3):
                    for bb in range(3):
                        acc += A[m, p, a] * bmat[o, 3 * a + bb] * A[m, q, bb]
                gb[g, 3 * p + q] = acc


@njit(parallel=True, cache=True, error_model="numpy")
def rebound(x, v, sig, h, active, origin, normal, tied, hit):
    """Reflect active particles behind a plane (``d < -1e-20 h``); ``hit[i]`` = reflections."""
    for i in prange(x.shape[0]):
        hit[i] = 0
        if active[i] != 1:
            continue
        for k in range(origin.shape[0]):
            d = plane_distance(x, i, origin, normal, k)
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
