"""Reference loaders return the published numbers of shared/cases/README.md, and the exact
solutions recomputed for the deck EOS agree with the Tait tables where the EOS agree."""

import numpy as np
import pytest

from radsph.validation import references as rf


class Tait:
    """Tait EOS with the interface the barotropic solvers use."""

    def __init__(self, rho0, c0, gamma=7.0):
        self.rho0, self.c0, self.gamma = rho0, c0, gamma

    def pressure(self, rho):
        return rf.tait_pressure(rho, self.rho0, self.c0, self.gamma)

    def dp_drho(self, rho):
        return self.c0**2 * (np.asarray(rho) / self.rho0) ** (self.gamma - 1)

    def sound_speed(self, rho):
        return np.sqrt(self.dp_drho(rho))

    def density(self, p):
        B = self.rho0 * self.c0**2 / self.gamma
        return self.rho0 * (1 + p / B) ** (1 / self.gamma)


def test_data_dir_found_and_overridable(monkeypatch, tmp_path):
    assert (rf.data_dir() / "analytic" / "sod_exact_t0.2.csv").is_file()
    monkeypatch.setenv("RADSPH_CASES", str(tmp_path))
    assert rf.data_dir() == tmp_path
    (tmp_path / "data" / "analytic").mkdir(parents=True)
    assert rf.data_dir() == tmp_path / "data"


def test_sod_star_state_matches_toro_and_the_file():
    ps, us, rl, rr = rf.riemann_star((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    assert (round(ps, 5), round(us, 5), round(rl, 5), round(rr, 5)) == (
        0.30313, 0.92745, 0.42632, 0.26557)
    prof = rf.riemann_profile("analytic/sod_exact_t0.2.csv")
    plateau = (prof["x"] > 0.5) & (prof["x"] < 0.68)
    assert np.allclose(prof["p"][plateau], ps, rtol=1e-5)
    assert np.allclose(prof["rho"][plateau], rl, rtol=1e-5)


def test_supersonic_inlet_star_state():
    ps, us, rl, rr = rf.riemann_star((1.0, 2.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    assert (round(ps, 5), round(us, 5), round(rl, 5), round(rr, 5)) == (
        0.87206, 2.11457, 0.90685, 0.4528)
    head = 2.0 - np.sqrt(1.4)
    assert round(head, 3) == 0.817


def test_tait_piston_table_and_rankine_hugoniot():
    tab = rf.tait_piston_table()
    row = {round(v, 3): k for k, v in enumerate(tab["V"])}
    published = {0.1: (1020.0, 1009.90, 10.200), 0.5: (5499.5, 1047.62, 10.999),
                 1.0: (11992, 1090.97, 11.992), 2.0: (27906, 1167.32, 13.953)}
    for V, (p1, r1, s) in published.items():
        k = row[V]
        assert tab["p1_RH"][k] == pytest.approx(p1, rel=1e-4)
        assert tab["rho1_RH"][k] == pytest.approx(r1, abs=0.006)
        assert tab["s_RH"][k] == pytest.approx(s, abs=6e-4)
        r1c, p1c, sc = rf.piston_shock(V, Tait(1000.0, 10.0))
        assert (r1c, p1c, sc) == pytest.approx((tab["rho1_RH"][k], tab["p1_RH"][k],
                                               tab["s_RH"][k]), rel=1e-8)


def test_polynomial_piston_is_close_to_tait():
    r1, p1, s = rf.piston_shock(1.0, rf.water_eos(1000.0, 10.0))
    assert p1 == pytest.approx(11992, rel=2e-3)
    assert r1 == pytest.approx(1090.97, rel=2e-4)
    lin = rf.piston_shock(1.0, rf.water_eos(1000.0, 10.0, order=1))
    assert lin[1] == pytest.approx(1.0512 * 1000 * 10 * 1.0, rel=1e-4)  # README, gamma = 1


def test_outlet_release_table():
    tab = rf.tait_release_table()
    published = {-0.001: 0.010020, -0.01: 0.10208, -0.05: 0.5619}
    for scaled, u in published.items():
        k = int(np.argmin(np.abs(tab["p_out_scaled"] - scaled)))
        assert tab["u_exact"][k] == pytest.approx(u, rel=2e-4)
        _, uc = rf.release_velocity(scaled * 1e5, Tait(1000.0, 10.0))
        assert uc == pytest.approx(tab["u_exact"][k], rel=1e-7)
    _, u_lin = rf.release_velocity(-1000.0, rf.water_eos(1000.0, 10.0, order=1))
    assert u_lin == pytest.approx(10 * np.log(1 / 0.99), rel=1e-9)


def test_nrf_gaussian_table_and_exact_ode():
    tab = rf.nrf_gaussian_table()
    published = {0.1: 0.938, 0.5: 0.596, 1: 0.399, 2: 0.241, 5: 0.111, 10: 0.0585, 100: 0.0062}
    for r, v in published.items():
        k = int(np.argmin(np.abs(tab["lc_over_sigma"] - r)))
        assert tab["ratio"][k] == pytest.approx(v, abs=6e-4)
    for r in (0.1, 1.0, 10.0):
        assert rf.nrf_gaussian_reflection(r) == pytest.approx(published[r], abs=1e-3)
    assert tab["ratio"][-1] == pytest.approx(np.sqrt(2 * np.pi) / 400, rel=0.02)


def test_nrf_harmonic_table():
    tab = rf.nrf_harmonic_table()
    for w, R in ((0.1, 0.928), (1.0, 0.243), (10.0, 0.025)):
        assert np.interp(np.log(w), np.log(tab["omega_lc_over_c"]), tab["R"]) == pytest.approx(
            R, abs=2e-3)


def test_jet_plate_table():
    tab = rf.jet_plate_table()
    assert tab["Cp"][0] == 1.0
    for cp, xb in ((0.5, 0.953), (0.1, 1.641), (0.01, 2.404)):
        assert np.interp(-cp, -tab["Cp"], tab["x_over_b"]) == pytest.approx(xb, abs=2e-3)
    assert np.trapezoid(tab["Cp"], tab["x_over_b"]) == pytest.approx(1.0, abs=2e-3)


def test_hydrostatic_column_with_the_deck_eos():
    tab = rf.hydrostatic_table()
    assert tab["p_tait"][0] == pytest.approx(9834.323388)
    c0 = 10 * np.sqrt(2 * 9.81)
    col = rf.hydrostatic_column(1.0, 9.81, rf.water_eos(1000.0, c0))
    # same mass per area: the surface is lower by about g H^2 / (2 c0^2)
    assert 1.0 - col.Hc == pytest.approx(9.81 / (2 * c0**2), rel=0.03)
    # the Tait file fixes the height at H; shift to compare the same depth below the surface
    depth = 1.0 - tab["z"]
    inside = depth < col.Hc
    p = col.pressure(col.Hc - depth[inside])
    assert np.max(np.abs(p - tab["p_tait"][inside])) < 1e-5 * 9810


def test_experimental_surge_data():
    mm = rf.martin_moyce_table()
    assert (mm["T"][0], mm["Z"][0]) == (0.832, 1.217)
    assert np.all(np.diff(mm["T"]) > 0)
    tr = rf.martin_moyce_trixi_table()
    # data/README.md says the two digitisations agree to about 2 %; they differ by up to
    # 8 % near T = 2.7 (TrixiParticles' curve is lower), so the report uses the PySPH set
    lo, hi = max(mm["T"][0], tr["T"][0]), min(mm["T"][-1], tr["T"][-1])
    T = np.linspace(lo, hi, 10)
    assert np.max(np.abs(np.interp(T, tr["T"], tr["Z"]) / np.interp(T, mm["T"], mm["Z"]) - 1)) < 0.1


def test_polynomial_eos_pressure_and_ideal_gas():
    eos = rf.water_eos(1000.0, 10.0)
    assert eos.C1 == 1e5 and eos.C2 == 3e5 and eos.C3 == 5e5
    mu = 0.02
    assert eos.pressure(1000 * (1 + mu)) == pytest.approx(1e5 * (mu + 3 * mu**2 + 5 * mu**3))
    assert eos.pressure(1000 * (1 - mu)) == pytest.approx(1e5 * (-mu - 5 * mu**3))
    assert rf.tait_pressure(1020.0, 1000.0, 10.0) == pytest.approx(
        eos.pressure(1020.0), rel=2e-4)
    gas = rf.ideal_gas_eos(0.125, 1.4, 0.25)
    # E per initial volume; p = (gamma - 1) rho e, e = E / rho0
    assert gas.pressure(0.25, E=0.25) == pytest.approx(0.4 * 0.25 * 0.25 / 0.125)
