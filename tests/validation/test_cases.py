"""Every case generator writes a deck with the expected particles, mass flux and geometry.

The decks are read back here with a small column-slicing reader written from the formats of
shared/spec/radioss_sph_inout.md sec. 1 (independent of radsph.deck).
"""

import math

import numpy as np
import pytest

from radsph.validation import cases
from radsph.validation.cases import ob1_plug_flow, ob2_filling, ob3_waves, ob4_nrf, ob5_poiseuille

ALL = cases.all_cases()
DEFAULT = [(m, v, r) for m in ALL for v in m.VARIANTS["default"] for r in m.RESOLUTIONS["default"]]
BUDGET = 3e7  # particle-steps of one default case (well under 60 s at ~1e6 per second)


def cut(line, widths):
    line = line.ljust(sum(widths))
    out, pos = [], 0
    for w in widths:
        out.append(line[pos:pos + w].strip())
        pos += w
    return out


def read_deck(text):
    """Blocks keyed by header: {'/NODE': [...lines], '/SPH/INOUT/1': [...], ...}."""
    blocks, key = {}, None
    for raw in text.splitlines():
        if raw.startswith("#") or raw.startswith("$"):
            continue
        if raw.startswith("/"):
            key = raw.strip()
            blocks[key] = []
        elif key is not None:
            blocks[key].append(raw)
    return blocks


class Deck:
    def __init__(self, path):
        self.blocks = read_deck(path.read_text())
        self.nodes = {}
        for ln in self.blocks["/NODE"]:
            f = cut(ln, [10, 20, 20, 20])
            self.nodes[int(f[0])] = np.array([float(v) for v in f[1:]])
        self.cells = {}
        for k, lines in self.blocks.items():
            if k.startswith("/SPHCEL/"):
                self.cells[int(k.split("/")[2])] = [int(cut(ln, [10])[0]) for ln in lines]
        self.reserve = {int(k.split("/")[3]): int(v[0]) for k, v in self.blocks.items()
                        if k.startswith("/SPH/RESERVE/")}
        self.surfaces = {}
        for k, lines in self.blocks.items():
            if k.startswith("/SURF/SEG/"):
                self.surfaces[int(k.split("/")[3])] = [
                    [int(v) for v in cut(ln, [10] * 5)[1:]] for ln in lines[1:]]
        self.inouts = {}
        for k, lines in self.blocks.items():
            if k.startswith("/SPH/INOUT/"):
                f = cut(lines[1], [10, 10, 10, 20])
                self.inouts[int(k.split("/")[3])] = dict(
                    Ityp=int(f[0]), part=int(f[1]), surf=int(f[2]), Dist=float(f[3] or 0),
                    cards=lines[2:])
        frames = {}
        for k, lines in self.blocks.items():
            if k.startswith("/FRAME/FIX/"):
                o, y, z = ([float(v) for v in cut(ln, [20] * 3)] for ln in lines[1:4])
                frames[int(k.split("/")[3])] = (np.array(o), np.cross(y, z) / np.linalg.norm(
                    np.cross(y, z)))
        self.planes = []
        for k, lines in self.blocks.items():
            if k.startswith("/SPHBCS/"):
                d, frame = cut(lines[1], [10, 10])
                assert d == "X"
                self.planes.append(frames[int(frame)])

    def particles(self, part=None):
        ids = [i for p, v in self.cells.items() if part in (None, p) for i in v]
        return np.array([self.nodes[i] for i in ids]).reshape(-1, 3)

    def segments(self, surf):
        """(centroid, area vector = right-hand normal x area) of each quad."""
        out = []
        for seg in self.surfaces[surf]:
            x1, x2, x3, x4 = (self.nodes[n] for n in seg)
            nvec = np.cross(0.5 * (x2 + x3 - x1 - x4), 0.5 * (x3 + x4 - x1 - x2))
            out.append(((x1 + x2 + x3 + x4) / 4, nvec))
        return out


@pytest.fixture(scope="module")
def decks(tmp_path_factory):
    out = {}
    for mod, v, r in DEFAULT:
        folder = tmp_path_factory.mktemp(f"{mod.__name__.rsplit('.', 1)[1]}_{v}")
        path = mod.write_deck(folder, r, v)
        out[(mod.NAME, v)] = (Deck(path), mod.build(r, v).meta, path)
    return out


@pytest.mark.parametrize("mod,variant,res", DEFAULT,
                         ids=[f"{m.NAME}-{v}" for m, v, _ in DEFAULT])
def test_default_case_fits_the_budget(mod, variant, res):
    meta = mod.build(res, variant).meta
    assert meta["particle_steps_est"] <= BUDGET
    assert meta["n_particles"] + meta["n_reserve"] > 0


def test_engine_deck_and_setup_written(decks):
    for (_name, _v), (_deck, meta, path) in decks.items():
        engine = (path.parent / "ROOT_0001.rad").read_text().splitlines()
        k = engine.index("/RUN/ROOT/1")
        assert float(engine[k + 1]) == pytest.approx(meta["tstop"])
        assert (path.parent / "case.json").is_file()
        assert path.read_text().rstrip().endswith("/END")


def test_particle_counts_and_masses(decks):
    for (name, _v), (deck, meta, _) in decks.items():
        n = sum(len(c) for c in deck.cells.values())
        assert n == meta["n_particles"], name
        assert sum(deck.reserve.values()) == meta["n_reserve"], name
        for part, lines in deck.blocks.items():
            if part.startswith("/PROP/SPH/"):
                pid = part.split("/")[3]
                mp = float(cut(lines[1], [20])[0])
                assert mp == pytest.approx(meta["parts"][pid]["mp"], rel=1e-14)


def test_particles_in_front_of_every_plane_and_off_them(decks):
    for (name, v), (deck, meta, _) in decks.items():
        x = deck.particles()
        if not x.size:
            continue
        for origin, normal in deck.planes:
            d = (x - origin) @ normal
            assert d.min() >= 0.25 * meta["dx"] - 1e-12, (name, v, origin, normal)


def test_reserve_point_is_away_from_the_fluid_and_the_zones(decks):
    for (name, _v), (deck, meta, _) in decks.items():
        rp = np.array(meta["reserve_point"])
        x = deck.particles()
        if x.size:
            assert np.min(np.linalg.norm(x - rp, axis=1)) > 2 * meta["h"], name
        for io in deck.inouts.values():
            for c, _ in deck.segments(io["surf"]):
                assert np.linalg.norm(c - rp) > io["Dist"] + 2 * meta["h"], name


def test_inlet_normals_point_into_the_fluid_and_outlets_upstream(decks):
    for (name, _v), (deck, meta, _) in decks.items():
        x = deck.particles()
        for io in deck.inouts.values():
            segs = deck.segments(io["surf"])
            n = segs[0][1] / np.linalg.norm(segs[0][1])
            for _c, nv in segs:
                assert np.allclose(nv / np.linalg.norm(nv), n)
            if not x.size or io["Ityp"] == 4:
                continue
            c0 = np.mean([c for c, _ in segs], axis=0)
            d = (x - c0) @ n
            # most of the fluid lies on the +n side (inlets: downstream; outlets: upstream)
            assert np.mean(d > 0) > 0.5, (name, io)
            if io["Ityp"] in (1, 2, 3):
                assert io["Dist"] >= 2 * meta["h"]
            if io["Ityp"] in (2, 3):
                # the outlet buffer is filled, but not beyond Dist
                assert d.min() > -io["Dist"], (name, io)


def test_ob1_inlet_mass_flux():
    for res in (10, 20):
        meta = ob1_plug_flow.build(res, "a").meta
        inlet = next(i for i in meta["inouts"] if i["Ityp"] == 1)
        mdot = inlet["area"] * inlet["rho_in"] * ob1_plug_flow.U
        assert mdot == pytest.approx(ob1_plug_flow.RHO0 * ob1_plug_flow.U * meta["area"])
        # per unit depth rho0 U H = 100 kg/s/m
        assert mdot / (2 * meta["dx"]) == pytest.approx(100.0)
        # one quad of side dx per lattice row: injected spacing mp / (rho A_seg) = dx
        a_seg = inlet["area"] / inlet["n_segments"]
        assert meta["mp"] / (inlet["rho_in"] * a_seg) == pytest.approx(meta["dx"])


def test_ob1_deck_inlet_segments_from_the_nodes(decks):
    deck, meta, _ = decks[("OB-1", "a")]
    inlet = next(io for io in deck.inouts.values() if io["Ityp"] == 1)
    segs = deck.segments(inlet["surf"])
    area = sum(np.linalg.norm(nv) for _, nv in segs)
    rho = float(cut(inlet["cards"][0], [10, 20])[1])
    assert area * rho * ob1_plug_flow.U == pytest.approx(100.0 * 2 * meta["dx"])
    assert all(nv[0] > 0 for _, nv in segs)
    # outlet variants: OUT-p has a pressure function, OUT-c none, NRF has lc = 10 H
    kinds = {v: next(io for io in decks[("OB-1", v)][0].inouts.values()
                     if io["Ityp"] in (2, 3)) for v in "abc"}
    assert kinds["a"]["Ityp"] == 2 and int(cut(kinds["a"]["cards"][0], [30, 10])[1]) > 0
    assert kinds["b"]["Ityp"] == 2 and int(cut(kinds["b"]["cards"][0], [30, 10])[1]) == 0
    assert kinds["c"]["Ityp"] == 3
    assert float(cut(kinds["c"]["cards"][0], [30, 10, 20, 20])[3]) == pytest.approx(1.0)


def test_reserve_covers_the_injected_particles():
    for mod, v, r in DEFAULT:
        meta = mod.build(r, v).meta
        for io in meta["inouts"]:
            if io["Ityp"] != 1:
                continue
            seg_area = io["area"] / io["n_segments"]
            mp = meta["parts"][str(io["part_id"])]["mp"]
            assert io["vn_max"] > 0
            # worst case: the inlet runs at its largest speed for the whole run
            n_inj = io["n_segments"] * math.floor(
                io["rho_in"] * seg_area * io["vn_max"] * meta["tstop"] / mp)
            assert meta["n_reserve"] >= 1.2 * n_inj, mod.NAME


def test_ob2_starts_empty_and_ob3a_injects_the_compressed_state():
    meta = ob2_filling.build(10).meta
    assert meta["n_particles"] == 0
    m3 = ob3_waves.build(200, "3a").meta
    inlet = m3["inouts"][0]
    assert inlet["rho_in"] == pytest.approx(m3["rho1"])
    assert m3["rho1"] == pytest.approx(1091.1, abs=0.05)


def test_ob4_pulse_function_is_the_simple_wave():
    b = ob4_nrf.build(10, "lc1")
    text = b.starter_text()
    blocks = read_deck(text)
    v = np.array([[float(a) for a in cut(ln, [20, 20])] for ln in blocks["/FUNCT/1"][1:]])
    r = np.array([[float(a) for a in cut(ln, [20, 20])] for ln in blocks["/FUNCT/2"][1:]])
    assert v[:, 1].max() == pytest.approx(1e-4 * ob4_nrf.C0)
    assert np.allclose(r[:, 1], ob4_nrf.RHO0 * (1 + v[:, 1] / ob4_nrf.C0))
    assert b.meta["lc"] == pytest.approx(ob4_nrf.SIGMA)


def test_ob5_walls_are_tied_and_c3_masses_are_equal():
    b = ob5_poiseuille.build(10)
    assert "/SPHBCS/TIED/3" in b.starter_text()
    from radsph.validation.cases import c3_sod

    meta = c3_sod.build(200).meta
    assert meta["parts"]["1"]["mp"] == pytest.approx(meta["parts"]["2"]["mp"])
    assert meta["parts"]["2"]["rho0"] == 0.125
    assert meta["parts"]["1"]["eos"]["E0"] == pytest.approx(2.5)
    assert meta["parts"]["2"]["eos"]["E0"] == pytest.approx(0.25)


def test_find_cases_by_name():
    assert cases.find("OB-1") is ob1_plug_flow
    assert cases.find("ob3") is ob3_waves
    assert cases.find("c3").NAME == "C-3"
    with pytest.raises(KeyError):
        cases.find("OB-9")


def test_ob3b_column_stays_in_compression_and_the_report_says_so():
    """OB-3b runs at an ambient pressure 1.5 |p_out| (EOS C0) with the outlet at
    p_a + p_out: every imposed pressure is positive, and the set-up column names it."""
    from radsph.validation.cases._common import setup_line

    meta = ob3_waves.build(200, "3b").meta
    p_a = meta["parts"]["1"]["eos"]["C0"]
    assert p_a == pytest.approx(-1.5 * ob3_waves.P_OUT)
    assert p_a + ob3_waves.P_OUT > 0.0
    assert "ambient p=1500" in setup_line(meta)
    assert "ambient" not in setup_line(ob3_waves.build(200, "3a").meta)


@pytest.mark.parametrize("module, dt_variant, plain, marker", [
    ("ob3_waves", "3c-dt0.225", "3c", "3c"),     # the title names the variant
    ("c3_sod", "dt0.225", None, None),
])
def test_dt_variant_writes_its_time_step_factor_and_nothing_else(tmp_path, module, dt_variant,
                                                                 plain, marker):
    """A DTFAC variant is its plain deck with /DT 0.225 in the engine deck: the starter decks
    are the same (but for the title), the engine deck reads back DTFAC = 0.225, and the plain
    variant keeps the default 0.9."""
    import importlib

    import radsph

    mod = importlib.import_module(f"radsph.validation.cases.{module}")
    mod.write_deck(tmp_path / "dt", 200, dt_variant)
    mod.write_deck(tmp_path / "plain", 200, plain)
    dt, base = ([ln for ln in (tmp_path / k / "ROOT_0000.rad").read_text().splitlines()
                 if marker is None or marker not in ln] for k in ("dt", "plain"))
    assert dt == base
    assert radsph.read_deck(str(tmp_path / "dt" / "ROOT_0000.rad")).engine.DTFAC == 0.225
    assert radsph.read_deck(str(tmp_path / "plain" / "ROOT_0000.rad")).engine.DTFAC == 0.9


def test_tolerances_of_the_issue_4_acceptance_rows():
    """The reduced set asserts these rows with the case modules' tolerances: pin them to
    the values of shared/cases/README.md (OB-2 injected mass 0.5 %, OB-3a p1 2 %, OB-4
    reflection ratio 0.02 absolute, C-3 plateaus 2 % and L1(rho) 1e-2 at N_L = 400)."""
    from radsph.validation.cases import c3_sod

    assert ob2_filling.TOLERANCE["injected mass"] == 0.005
    assert ob3_waves.TOLERANCE["p1 plateau"] == 0.02
    assert ob4_nrf.TOLERANCE["reflection ratio"] == 0.02
    assert c3_sod.TOLERANCE["plateau"] == 0.02 and c3_sod.TOLERANCE["L1(rho)"] == 1e-2
