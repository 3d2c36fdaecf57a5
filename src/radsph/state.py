"""Simulation state: structure of arrays, the one place where the array layout lives.

Particles
---------
Every SPH particle of the model (active and reserve) is one row ``i`` of the per-particle
arrays below, all of length ``N`` (``ParticleState.n``).  Rows are permuted together at
each neighbour re-sort (``ParticleState.permute``) so that neighbours sit close in memory;
``node_id`` keeps the user ID of each row.  Reserve particles have ``active == 0``; they are
never in a neighbour list, receive no load and do not count in the energies.

Ghost particles of ``/SPHBCS`` planes are rows ``N .. N + n_ghost - 1`` of the *extended*
arrays ``xe, ve, rhoe, he, ...`` (``GhostSet``), rebuilt at each re-sort; kernels read
neighbours from the extended arrays and write only rows ``< N``.

Units: work units of the deck.  Stress ``sig`` is the Cauchy stress in Voigt order
(xx, yy, zz, xy, yz, xz), positive in tension, so pressure p = -(sxx + syy + szz)/3.
``eint`` is the internal energy per unit *initial* volume (Radioss ``EINT``);
``vol0 = m / rho_ref`` the initial volume.

Neighbour lists (``NeighbourLists``)
------------------------------------
CSR over extended indices: the candidates of particle ``i`` are
``cand[cand_start[i]:cand_start[i + 1]]`` (sorted ascending, real indices then ghosts),
kept between re-sorts.  The true neighbours (``r < h_i + h_j``, active) are
``nbr[nbr_start[i]:nbr_end[i]]``, ascending, found every cycle.  The classification moves
them to the front of the row's candidates, so ``nbr`` is the candidate array itself and
``nbr_start`` is ``cand_start`` (one list in memory, not two).  Sorted lists and
per-particle gather loops make every sum independent of the thread count.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

# Per-particle arrays permuted together at a re-sort: (name, trailing shape, dtype).
PARTICLE_ARRAYS: tuple[tuple[str, tuple[int, ...], type], ...] = (
    ("node_id", (), np.int64),      # user node/particle ID
    ("part", (), np.int32),         # index into PartTable
    ("active", (), np.uint8),       # 1 active, 0 reserve / deactivated
    ("x", (3,), np.float64),        # position [L]
    ("v", (3,), np.float64),        # velocity v^{n-1/2} [L/T]
    ("a", (3,), np.float64),        # force, then acceleration [M L T^-2] / [L T^-2]
    ("rho", (), np.float64),        # density [M L^-3]
    ("rho_old", (), np.float64),    # density at the start of the step
    ("h", (), np.float64),          # smoothing length ("diameter"), support h_i + h_j [L]
    ("h0", (), np.float64),         # reference h for h_1D = 3 bounds
    ("mass", (), np.float64),       # particle mass [M]
    ("vol0", (), np.float64),       # initial volume m / rho_ref [L^3]
    ("eint", (), np.float64),       # internal energy per unit initial volume [M L^-1 T^-2]
    ("sig", (6,), np.float64),      # Cauchy stress, Voigt xx yy zz xy yz xz
    ("c", (), np.float64),          # sound speed [L/T]
    ("grad_v", (9,), np.float64),   # velocity gradient terms WA(1..9): xx yy zz xy yz xz yx zy zx
    ("divv", (), np.float64),       # div v [1/T]
    ("rotv", (), np.float64),       # |rot v| [1/T]
    ("mumax", (), np.float64),      # max_j mu_ij for the time step [L/T]
    ("alpha", (), np.float64),      # kernel correction, order 0 factor
    ("dalpha", (3,), np.float64),   # gradient of alpha
    ("B", (9,), np.float64),        # order 1 correction matrix, row-major (one zero row
                                    # when no part uses Order 1: CpuBackend)
    ("x_sort", (3,), np.float64),   # position at the last re-sort
    ("h_sort", (), np.float64),     # h at the last re-sort
    ("zone", (), np.int32),         # 0, or 1 + index of the /SPH/INOUT whose zone holds it
    ("zone_normal", (3,), np.float64),  # unit normal stored by the zone (inlet +n, outlet -n)
    ("zone_dist", (), np.float64),  # signed distance to that condition's surface
    ("veln_old", (2,), np.float64),  # SPHVELN: previous (Vn, P) for the NRF law
    ("wfvis", (), np.float64),      # cumulated viscous work [M L^2 T^-2]
    ("shift", (3,), np.float64),    # /SPH/SHIFT displacement of the last step [L] (one
                                    # zero row without /SPH/SHIFT: Simulation)
)


@dataclass
class PartTable:
    """Per-part constants as arrays indexed by part index (numba friendly)."""

    part_id: np.ndarray            # (P,) int64 user IDs
    mat: np.ndarray                # (P,) int32 index into MaterialTable
    mp: np.ndarray                 # (P,) particle mass of the property
    h_new: np.ndarray              # (P,) h given to injected particles
    qa: np.ndarray                 # (P,)
    qb: np.ndarray                 # (P,)
    alpha_cs: np.ndarray           # (P,)
    order: np.ndarray              # (P,) int32 -1, 0, 1
    xi_stab: np.ndarray            # (P,)
    h_dil: np.ndarray              # (P,) dilatation coefficient k
    h_1D: np.ndarray               # (P,) int32
    hmin: np.ndarray               # (P,)
    hmax: np.ndarray               # (P,)


@dataclass
class MaterialTable:
    """Per-material constants as arrays indexed by material index."""

    mat_id: np.ndarray     # (M,) int64
    law: np.ndarray        # (M,) int32: 6 hydro, 3 hydpla, 1 elast
    rho_ref: np.ndarray    # (M,)
    nu_visc: np.ndarray    # (M,) kinematic viscosity (LAW6)
    pmin: np.ndarray       # (M,)
    eos: np.ndarray        # (M, 9): C0 C1 C2 C3 C4 C5 C6 E0 Psh (C0 as read)
    shear: np.ndarray      # (M,) shear modulus G (LAW1, LAW3), 0 for fluids
    yield_a: np.ndarray    # (M,) LAW3 yield stress a (0: elastic)
    # (M,) bulk modulus K of the linear EOS P = K mu used by LAW1/LAW3 without /EOS
    # (optional: the backend uses it where the ``eos`` row is all zero; or put K in C1).
    bulk: np.ndarray | None = None


@dataclass
class Reserve:
    """Inactive particles of each part as a LIFO stack of particle rows.

    ``stack[p, :count[p]]`` are the inactive rows of part ``p``; the top
    (``stack[p, count[p] - 1]``) is taken first by an inlet, and a particle
    deactivated by an outlet is pushed on top, so it is the next one reused.
    """

    stack: np.ndarray   # (P, capacity) int64 particle rows
    count: np.ndarray   # (P,) int64


@dataclass
class NeighbourLists:
    """CSR candidate and true-neighbour lists over extended indices (see module doc)."""

    cand_start: np.ndarray = field(default_factory=lambda: np.zeros(1, np.int64))
    cand: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    nbr_start: np.ndarray = field(default_factory=lambda: np.zeros(1, np.int64))
    nbr: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    nbr_end: np.ndarray | None = None   # None: a plain CSR, nbr_end = nbr_start[1:]

    def __post_init__(self):
        if self.nbr_end is None:
            self.nbr_end = np.asarray(self.nbr_start, np.int64)[1:]


@dataclass
class GhostSet:
    """Ghost particles of /SPHBCS planes: owner row, image index, and their state.

    ``plane[g]`` is the index of the mirror image in ``CpuBackend.images``
    (``physics.ghosts.Images``: one plane, or the edge/corner image of two or three
    planes, listed in ``images.members``).

    Ghost ``g`` has the extended index ``N + g``.  Scalars (m, h, rho, rho_old, c, div v,
    |rot v|, alpha) are the owner's and are read through ``owner``; the mirrored
    quantities are stored here (radioss_walls_outputs.md 1.5): position ``x``,
    velocity ``v``, stress ``sig`` (SLIDE: R sig R, TIED: sig), ``dalpha`` (R dalpha),
    order-1 matrix ``B`` (R B R, decisions.md defect 6) and the force ``a`` used by the
    conservative smoothing (SLIDE: R F, TIED: -F).
    """

    owner: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    plane: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int32))
    x: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    v: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    sig: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    dalpha: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    B: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))
    a: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def n(self) -> int:
        return int(self.owner.shape[0])


@dataclass
class ParticleState:
    """All per-particle arrays (see ``PARTICLE_ARRAYS``) plus tables and counters."""

    node_id: np.ndarray
    part: np.ndarray
    active: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    rho: np.ndarray
    rho_old: np.ndarray
    h: np.ndarray
    h0: np.ndarray
    mass: np.ndarray
    vol0: np.ndarray
    eint: np.ndarray
    sig: np.ndarray
    c: np.ndarray
    grad_v: np.ndarray
    divv: np.ndarray
    rotv: np.ndarray
    mumax: np.ndarray
    alpha: np.ndarray
    dalpha: np.ndarray
    B: np.ndarray
    x_sort: np.ndarray
    h_sort: np.ndarray
    zone: np.ndarray
    zone_normal: np.ndarray
    zone_dist: np.ndarray
    veln_old: np.ndarray
    wfvis: np.ndarray
    shift: np.ndarray
    parts: PartTable | None = None
    materials: MaterialTable | None = None
    reserve: Reserve | None = None
    neighbours: NeighbourLists = field(default_factory=NeighbourLists)
    ghosts: GhostSet = field(default_factory=GhostSet)
    reserve_point: np.ndarray = field(default_factory=lambda: np.zeros(3))
    time: float = 0.0
    cycle: int = 0
    dt1: float = 0.0  # previous step DT1
    dt2: float = 0.0  # current step DT2

    @property
    def n(self) -> int:
        return int(self.x.shape[0])

    @classmethod
    def allocate(cls, n: int, **tables) -> ParticleState:
        """Zero-filled state of ``n`` particles (reserve included)."""
        arrays = {name: np.zeros((n if name != "shift" else 1,) + shape, dtype)
                  for name, shape, dtype in PARTICLE_ARRAYS}
        arrays["alpha"][:] = 1.0
        return cls(**arrays, **tables)

    def permute(self, perm: np.ndarray, take=None) -> None:
        """Reorder every per-particle array by ``perm`` (new row k = old row perm[k]);
        ``take(arr, perm)`` gathers one array (default ``arr[perm]``; the backend passes
        its parallel one).

        Index arrays that refer to rows (the reserve stacks) are remapped too.
        """
        take = take or (lambda arr, p: np.ascontiguousarray(arr[p]))
        for name, _, _ in PARTICLE_ARRAYS:
            arr = getattr(self, name)
            if arr.shape[0] == perm.shape[0]:   # (B may be one shared zero row)
                setattr(self, name, take(arr, perm))
        inverse = np.empty_like(perm)
        inverse[perm] = np.arange(perm.shape[0], dtype=perm.dtype)
        if self.reserve is not None:
            for p in range(self.reserve.count.shape[0]):
                k = int(self.reserve.count[p])
                self.reserve.stack[p, :k] = inverse[self.reserve.stack[p, :k]]

    def particle_array_names(self) -> list[str]:
        return [f.name for f in fields(self) if f.name in {a[0] for a in PARTICLE_ARRAYS}]


@dataclass
class NodeState:
    """Kinematics of every model node (rows of ``Model.node_xyz``), for the nodes that are
    not SPH particles: wall shells, rigid-body main nodes, surface nodes of /SPH/INOUT.

    Particle nodes also have a row here, but their motion lives in ``ParticleState``;
    ``particle_row[k]`` is the particle row of node ``k`` (-1 for other nodes), kept
    up to date at every re-sort by the cycle.
    """

    x: np.ndarray          # (n_nodes, 3) current position
    v: np.ndarray          # (n_nodes, 3) velocity v^{n-1/2}
    a: np.ndarray          # (n_nodes, 3) force, then acceleration
    mass: np.ndarray       # (n_nodes,) lumped mass (0 for massless wall nodes)
    x0: np.ndarray         # (n_nodes, 3) starter position
    particle_row: np.ndarray  # (n_nodes,) int64
