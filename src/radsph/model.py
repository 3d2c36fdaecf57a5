"""The typed model: what a Radioss deck says, checked, in work units.

The deck reader (``radsph.deck``) builds a :class:`Model`; everything downstream
(state, cycle, outputs) reads only this, never the deck text.  Field names are the
Radioss field names of the reference guide (``fct_IDVn``, ``Dist``, ``FscaleP``).

Conventions
-----------
* Every real value is in **work units** (``/BEGIN`` line 5), after the unit conversion
  of shared/spec/radioss_walls_outputs.md sec. 7, and after the starter defaults
  (``qa = 0`` means 2, ``Pmin = 0`` means -inf, ...).
* User IDs are kept as given; ``Model.node_index`` maps a node ID to its row in
  ``Model.node_xyz``.  Node lists inside objects (segments, groups) are stored as
  **internal node indices** (rows of ``node_xyz``), as ``np.int64`` arrays.
* ``where`` on each object is the deck place of its header line, for later messages.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from radsph.errors import Where

# --------------------------------------------------------------------------- units


@dataclass
class Units:
    """``/BEGIN`` unit systems and the conversion factors input -> work."""

    input_mass: str = "kg"
    input_length: str = "m"
    input_time: str = "s"
    work_mass: str = "kg"
    work_length: str = "m"
    work_time: str = "s"
    si_input: tuple[float, float, float] = (1.0, 1.0, 1.0)  # SI value of input M, L, T
    si_work: tuple[float, float, float] = (1.0, 1.0, 1.0)  # SI value of work M, L, T

    @property
    def fac_m(self) -> float:
        return self.si_input[0] / self.si_work[0]

    @property
    def fac_l(self) -> float:
        return self.si_input[1] / self.si_work[1]

    @property
    def fac_t(self) -> float:
        return self.si_input[2] / self.si_work[2]

    def factor(self, m: float, l: float, t: float) -> float:
        """Input -> work factor of a quantity of dimension M^m L^l T^t."""
        return self.fac_m**m * self.fac_l**l * self.fac_t**t


# ----------------------------------------------------------------- parts, props, materials


@dataclass
class Part:
    part_id: int
    title: str
    prop_id: int
    mat_id: int
    subset_id: int = 0
    Thick: float = 0.0
    where: Where = field(default_factory=Where)


@dataclass
class PropSPH:
    """``/PROP/TYPE34`` = ``/PROP/SPH`` after starter defaults (radioss_sph_inout.md 1.4)."""

    prop_id: int
    title: str
    mp: float  # particle mass [M]; <= 0 in the deck gives 1 with a warning
    qa: float  # quadratic artificial-viscosity coefficient (0 in deck -> 2)
    qb: float  # linear artificial-viscosity coefficient (0 in deck -> 1)
    alpha_cs: float  # conservative smoothing coefficient
    skew_ID: int
    h_1D: int  # 0 3-D dilatation, 1 uniaxial, 2 constant h, 3 bounded
    Order: int  # -1 none, 0 Shepard, 1 first order
    h: float  # smoothing length ("diameter") [L]; 0 = from the mass
    Xi_Stab: float
    hmin: float
    hmax: float
    hcst: float
    where: Where = field(default_factory=Where)

    @property
    def h_dilatation(self) -> float:
        """Coefficient k of dh/h = k div(v) dt (radioss_sph_inout.md 2.11)."""
        return {0: 1.0 / 3.0, 1: 1.0, 2: 0.0, 3: 1.0 / 3.0}.get(self.h_1D, 1.0 / 3.0)


@dataclass
class PropShell:
    """``/PROP/SHELL`` = ``/PROP/TYPE1`` (only what walls need)."""

    prop_id: int
    title: str
    Ishell: int = 0
    Ismstr: int = 0
    Ish3n: int = 0
    Idrill: int = 0
    Ipinch: int = 0
    P_Thick_Fail: float = 0.0
    Hm: float = 0.0
    Hf: float = 0.0
    Hr: float = 0.0
    Dm: float = 0.0
    Dn: float = 0.0
    N: int = 0
    Thick: float = 0.0
    Ashear: float = 0.0
    Ithick: int = 0
    Iplas: int = 0
    Ipos: int = 0
    where: Where = field(default_factory=Where)


@dataclass
class EOSPolynomial:
    """``/EOS/POLYNOMIAL``: P = C0-Psh + C1 mu + C2 mu+^2 + C3 mu^3 + (C4 + C5 mu + C6 mu+^2) E.

    E is the energy per unit initial volume [M L^-1 T^-2]; C* in pressure units.
    ``C0`` stores the value as read (the shift by ``Psh`` is applied by the EOS kernel).
    """

    mat_id: int
    title: str
    C0: float = 0.0
    C1: float = 0.0
    C2: float = 0.0
    C3: float = 0.0
    C4: float = 0.0
    C5: float = 0.0
    C6: float = 0.0
    E0: float = 0.0
    Psh: float = 0.0
    RHO_0: float = 0.0  # present in some legacy second cards
    where: Where = field(default_factory=Where)


@dataclass
class Material:
    """One material card.

    ``law``: 6 for ``/MAT/HYDRO`` and ``/MAT/HYD_VISC``, 3 for ``/MAT/HYDPLA``,
    1 for ``/MAT/ELAST``.  ``RHO_0`` is the reference density (defaults to RHO_I).
    ``Pmin`` is -inf when the deck gives 0 (LAW6) or -1e20 (LAW3).
    For LAW3 without an EOS, and LAW1, ``E``/``nu`` define a linear EOS with bulk
    modulus ``E / (3 (1 - 2 nu))``.
    """

    mat_id: int
    title: str
    keyword: str  # 'HYDRO', 'HYD_VISC', 'HYDPLA', 'ELAST'
    law: int
    RHO_I: float
    RHO_0: float
    Nu: float = 0.0  # kinematic viscosity [L^2 T^-1] (LAW6)
    Pmin: float = -np.inf
    E: float = 0.0  # Young's modulus (LAW1, LAW3)
    nu: float = 0.0  # Poisson's ratio (LAW1, LAW3)
    a: float = 0.0  # LAW3 yield
    b: float = 0.0
    n: float = 0.0
    eps_max: float = 0.0
    sigma_max: float = 0.0
    eos: EOSPolynomial | None = None  # /EOS/POLYNOMIAL with the same mat_id, or legacy cards
    where: Where = field(default_factory=Where)

    @property
    def bulk_modulus(self) -> float:
        if self.eos is not None:
            return self.eos.C1
        if self.E > 0:
            return self.E / (3.0 * (1.0 - 2.0 * self.nu))
        return 0.0


# ----------------------------------------------------------------- functions, groups, surfaces


@dataclass
class Function:
    """``/FUNCT``: y(x) by linear interpolation.  x and y are not unit-converted."""

    fct_id: int
    title: str
    x: np.ndarray
    y: np.ndarray
    where: Where = field(default_factory=Where)


@dataclass
class NodeGroup:
    """``/GRNOD/NODE``, ``/GRNOD/PART``, ``/GRNOD/GENE``: the resolved node set."""

    grnod_id: int
    kind: str  # 'NODE', 'PART', 'GENE'
    title: str
    nodes: np.ndarray  # internal node indices, sorted, unique (int64)
    where: Where = field(default_factory=Where)


@dataclass
class Surface:
    """``/SURF/SEG`` or ``/SURF/PART``: segments as 4 internal node indices (triangle: n4 = n3).

    The right-hand normal of (n1, n2, n3, n4) is the surface normal.
    """

    surf_id: int
    kind: str  # 'SEG' or 'PART'
    title: str
    segments: np.ndarray  # (nseg, 4) int64 internal node indices
    where: Where = field(default_factory=Where)


# ----------------------------------------------------------------- SPH particles, reserve, inout


@dataclass
class SPHCells:
    """All SPH particles of the model (``/SPHCEL`` then ``/SPH/RESERVE``), one row each.

    ``node``: internal node index; ``part_id``: user part ID; ``Flag`` 0 mass from the
    property, 1 ``MASS`` is the mass, 2 ``MASS`` is the volume; ``reserve`` True for the
    inactive particles created for ``/SPH/RESERVE`` (placed at ``reserve_point``).
    """

    node: np.ndarray  # (N,) int64
    part_id: np.ndarray  # (N,) int64
    Flag: np.ndarray  # (N,) int64
    MASS: np.ndarray  # (N,) float64, mass or volume in work units
    reserve: np.ndarray  # (N,) bool


@dataclass
class Reserve:
    """``/SPH/RESERVE/part_ID``: Np inactive particles for that part."""

    part_id: int
    Np: int
    where: Where = field(default_factory=Where)


@dataclass
class SPHInOut:
    """``/SPH/INOUT/inout_ID`` after starter defaults (radioss_sph_inout.md 1.7).

    Ityp 1 general inlet, 2 general outlet, 3 non-reflective frontier, 4 control section.
    ``surface_mode`` 0 segments of ``surf_ID``, 1 three fixed points M, M1, M2,
    2 three nodes ``node_ID1..3`` (which follow their nodes).  The normal of the
    surface points into the fluid (downstream of an inlet, upstream of an outlet).
    ``Dist`` [L]; ``Fcut`` [1/T, not converted]; ``lc`` [L].
    Function IDs are 0 when not given.  Defaults: ``Fscaler``/``FscaleE``/``FscaleP``
    become 1 (work units of their quantity) when a function is given and the scale is 0.
    """

    inout_id: int
    title: str
    Ityp: int
    part_id: int
    surf_ID: int = 0
    Dist: float = 0.0
    node_ID1: int = 0
    node_ID2: int = 0
    node_ID3: int = 0
    Fcut: float = 0.0
    M: np.ndarray = field(default_factory=lambda: np.zeros(3))
    M1: np.ndarray = field(default_factory=lambda: np.zeros(3))
    M2: np.ndarray = field(default_factory=lambda: np.zeros(3))
    fct_IDr: int = 0
    Fscaler: float = 0.0
    fct_IDE: int = 0
    FscaleE: float = 0.0
    fct_IDVn: int = 0
    fct_IDP: int = 0
    FscaleP: float = 0.0
    lc: float = 0.0
    surface_mode: int = 0
    segments: np.ndarray = field(default_factory=lambda: np.zeros((0, 4), np.int64))
    nodes3: np.ndarray = field(default_factory=lambda: np.zeros(3, np.int64))  # mode 2
    where: Where = field(default_factory=Where)

    @property
    def type_name(self) -> str:
        return {1: "INLET", 2: "GENERAL OUTLET", 3: "SILENT BOUNDARY",
                4: "SPH CONTROL SECTION"}.get(self.Ityp, "?")


@dataclass
class SPHGlo:
    """``/SPHGLO`` with its defaults."""

    Alpha_sort: float = 0.25
    Maxsph: int = 0
    Lneigh: int = 120
    Nneigh: int = 240
    Isol2sph: int = 0
    where: Where = field(default_factory=Where)


@dataclass
class SPHShift:
    """``/SPH/SHIFT`` (a radsph extension, not a Radioss keyword): particle shifting with
    coefficient ``A`` (physics/shifting.py)."""

    A: float = 0.01
    where: Where = field(default_factory=Where)


# --------------------------------------------------------------------------- frames, walls, loads


@dataclass
class Frame:
    """``/FRAME/FIX`` or ``/SKEW/FIX``: origin and orthonormal axes (rows x', y', z')."""

    frame_id: int
    kind: str  # 'FRAME' or 'SKEW'
    title: str
    origin: np.ndarray
    axes: np.ndarray  # (3, 3): axes[0] = x', axes[1] = y', axes[2] = z'
    where: Where = field(default_factory=Where)


@dataclass
class SPHBCS:
    """``/SPHBCS/SLIDE|TIED``: symmetry plane through the frame origin, normal = frame axis Dir."""

    sphbcs_id: int
    kind: str  # 'SLIDE' or 'TIED'
    title: str
    Dir: str  # 'X', 'Y', 'Z'
    frame_ID: int
    grnod_ID: int
    Ilev: int
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))
    normal: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    where: Where = field(default_factory=Where)


@dataclass
class BCS:
    """``/BCS``: fixed translations / rotations (0/1 each) on a node group in a skew."""

    bcs_id: int
    title: str
    Tx: int
    Ty: int
    Tz: int
    Rx: int
    Ry: int
    Rz: int
    skew_ID: int
    grnod_ID: int
    where: Where = field(default_factory=Where)


@dataclass
class Grav:
    """``/GRAV``: a_DIR += Fscale_Y f(t / Ascale_x) on the node group (0 = all)."""

    grav_id: int
    title: str
    funct_IDT: int
    DIR: str
    skew_ID: int
    sensor_ID: int
    grnod_ID: int
    Ascale_x: float
    Fscale_Y: float
    where: Where = field(default_factory=Where)


@dataclass
class IniVel:
    """``/INIVEL/TRA``: initial velocity (Vx, Vy, Vz) on a node group, in a skew."""

    inivel_id: int
    title: str
    Vx: float
    Vy: float
    Vz: float
    grnod_ID: int
    skew_ID: int = 0
    Tstart: float = 0.0
    sens_ID: int = 0
    where: Where = field(default_factory=Where)
    V_global: np.ndarray = field(default_factory=lambda: np.zeros(3))  # rotated from skew_ID


@dataclass
class ImpVel:
    """``/IMPVEL``: v_Dir(t) = Fscale_Y f((t)/Ascale_x) for Tstart <= t <= Tstop."""

    impvel_id: int
    title: str
    funct_IDT: int
    Dir: str
    skew_ID: int
    sensor_ID: int
    grnod_ID: int
    frame_ID: int
    Icoor: int
    Ascale_x: float
    Fscale_Y: float
    Tstart: float
    Tstop: float  # inf when 0 in the deck
    where: Where = field(default_factory=Where)


@dataclass
class RWallPlane:
    """``/RWALL/PLANE``: infinite plane through M with normal (M1 - M)/|M1 - M|.

    ``secondary_nodes`` are the internal node indices selected in the starter
    (distance ``d`` on starter positions, plus ``grnd_ID1``, minus ``grnd_ID2``).
    """

    rwall_id: int
    title: str
    node_ID: int
    Slide: int
    grnd_ID1: int
    grnd_ID2: int
    Iform: int
    d: float
    fric: float
    Diameter: float
    ffac: float
    ifq: int
    M: np.ndarray
    M1: np.ndarray
    Mass: float = 0.0
    V0: np.ndarray = field(default_factory=lambda: np.zeros(3))
    normal: np.ndarray = field(default_factory=lambda: np.zeros(3))
    secondary_nodes: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    where: Where = field(default_factory=Where)


@dataclass
class ShellElements:
    """``/SHELL`` (quads) and ``/SH3N`` (triangles, n4 = n3) of one part."""

    part_id: int
    keyword: str  # 'SHELL' or 'SH3N'
    elem_id: np.ndarray  # (ne,) int64
    nodes: np.ndarray  # (ne, 4) int64 internal node indices
    phi: np.ndarray  # (ne,)
    Thick: np.ndarray  # (ne,) 0 = from the property
    where: Where = field(default_factory=Where)


@dataclass
class RBody:
    """``/RBODY``: rigid body; main node + secondary node group."""

    rbody_id: int
    title: str
    node_ID: int
    sens_ID: int
    Skew_ID: int
    Ispher: int
    Mass: float
    grnd_ID: int
    Ikrem: int
    ICoG: int
    surf_ID: int
    Jxx: float = 0.0
    Jyy: float = 0.0
    Jzz: float = 0.0
    Jxy: float = 0.0
    Jyz: float = 0.0
    Jxz: float = 0.0
    Ioptoff: int = 0
    Ifail: int = 0
    where: Where = field(default_factory=Where)


@dataclass
class InterType7:
    """``/INTER/TYPE7``: node-to-surface penalty contact (walls spec sec. 3).

    Every field of the 2026 format is kept, after the starter defaults of sec. 3.2.
    """

    inter_id: int
    title: str
    grnd_IDs: int
    surf_IDm: int
    Istf: int = 0
    Ithe: int = 0
    Igap: int = 0
    Ibag: int = 0
    Idel: int = 0
    Icurv: int = 0
    Iadm: int = 0
    Fscalegap: float = 0.0
    Gap_max: float = 0.0
    Fpenmax: float = 0.0
    Itied: int = 0
    Ists: int = 0
    Stmin: float = 0.0
    Stmax: float = 0.0
    mesh_size: float = 0.0
    dtmin: float = 0.0
    Irem_gap: int = 0
    Irem_i2: int = 0
    Stfac: float = 1.0
    Fric: float = 0.0
    Gapmin: float = 0.0
    Tstart: float = 0.0
    Tstop: float = 1e30
    IBC: tuple[int, int, int] = (0, 0, 0)
    Inacti: int = 0
    VIS_S: float = 0.05
    VIS_F: float = 0.0
    Bumult: float = 0.2
    Ifric: int = 0
    Ifiltr: int = 0
    Xfreq: float = 0.0
    Iform: int = 0
    sens_ID: int = 0
    fct_IDF: int = 0
    AscaleF: float = 0.0
    fric_ID: int = 0
    where: Where = field(default_factory=Where)


# --------------------------------------------------------------------------- outputs and engine


@dataclass
class THGroup:
    """A ``/TH/...`` request: ``keyword`` is 'SPH_FLOW', 'NODE' or 'SPHCEL'.

    ``variables``: the keywords as written (expanded later by the output code);
    ``objects``: user IDs (inout IDs, node IDs or particle IDs); ``names`` one per object.
    """

    keyword: str
    thgroup_id: int
    title: str
    variables: list[str]
    objects: list[int]
    names: list[str] = field(default_factory=list)
    skews: list[int] = field(default_factory=list)
    where: Where = field(default_factory=Where)
    prefix: str = "TH"  # 'TH', or 'ATH' .. 'ITH' for the extra files


@dataclass
class Engine:
    """The engine deck (``ROOT_0001.rad``), values in work units as Radioss reads them."""

    runname: str = ""
    run_number: int = 1
    Tstop: float = 0.0
    tfile_type: int = 4
    dt_TH: float = 0.0  # 0: no time history beyond t = 0
    anim_Tstart: float = 0.0
    anim_Tfreq: float = 0.0  # 0: no animation
    anim_Tstop: float = 0.0  # 0: never stop writing
    anim_nb_frame: int = 0
    anim_fct_ID: int = 0
    anim_elem: list[str] = field(default_factory=list)
    anim_vect: list[str] = field(default_factory=list)
    DTFAC: float = 0.9
    DTMIN: float = 0.0
    sph_DTFAC: float = 0.0  # /DT/SPHCEL factor; 0 = use DTFAC
    sph_DTMIN: float = 0.0
    sph_dt_action: str = "STOP"  # STOP, DEL or KILL
    noda_DTFAC: float = 0.0  # /DT/NODA (0 = not requested)
    noda_DTMIN: float = 0.0
    noda_action: str = ""
    noda_addmass: float = 0.0  # /DT/NODA third value (%addmass)
    print_n: int = -100
    print_line: int = 55
    vers: int = 0
    rfile_n: int = 0  # /RFILE/n: checkpoint every n cycles (0 = none)
    file: str = ""


# --------------------------------------------------------------------------- the model


@dataclass
class Model:
    """Everything a run needs, read from a starter deck (and its engine deck)."""

    path: str
    title: str = ""
    runname: str = ""
    Invers: int = 2026
    units: Units = field(default_factory=Units)
    node_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    node_xyz: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    node_index: dict[int, int] = field(default_factory=dict)
    parts: dict[int, Part] = field(default_factory=dict)
    props_sph: dict[int, PropSPH] = field(default_factory=dict)
    props_shell: dict[int, PropShell] = field(default_factory=dict)
    materials: dict[int, Material] = field(default_factory=dict)
    functions: dict[int, Function] = field(default_factory=dict)
    groups: dict[int, NodeGroup] = field(default_factory=dict)
    surfaces: dict[int, Surface] = field(default_factory=dict)
    sph: SPHCells | None = None
    reserves: dict[int, Reserve] = field(default_factory=dict)
    reserve_point: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inouts: dict[int, SPHInOut] = field(default_factory=dict)
    sphglo: SPHGlo = field(default_factory=SPHGlo)
    sph_shift: SPHShift | None = None   # /SPH/SHIFT (radsph extension)
    frames: dict[int, Frame] = field(default_factory=dict)
    skews: dict[int, Frame] = field(default_factory=dict)
    sphbcs: list[SPHBCS] = field(default_factory=list)
    bcs: list[BCS] = field(default_factory=list)
    gravs: list[Grav] = field(default_factory=list)
    inivels: list[IniVel] = field(default_factory=list)
    impvels: list[ImpVel] = field(default_factory=list)
    rwalls: list[RWallPlane] = field(default_factory=list)
    shells: list[ShellElements] = field(default_factory=list)
    rbodies: list[RBody] = field(default_factory=list)
    inter7: list[InterType7] = field(default_factory=list)
    th_groups: list[THGroup] = field(default_factory=list)
    engine: Engine = field(default_factory=Engine)
    warnings: list[str] = field(default_factory=list)
    unsupported: list[str] = field(default_factory=list)  # 'file:line: /KEYWORD' entries

    @property
    def n_nodes(self) -> int:
        return int(self.node_ids.shape[0])

    def prop_of_part(self, part_id: int) -> PropSPH | None:
        part = self.parts.get(part_id)
        return None if part is None else self.props_sph.get(part.prop_id)

    def material_of_part(self, part_id: int) -> Material | None:
        part = self.parts.get(part_id)
        return None if part is None else self.materials.get(part.mat_id)
