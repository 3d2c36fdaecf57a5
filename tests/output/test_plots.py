"""``radsph plot`` and the plots written after a run are valid PNGs."""

import fakesim
import numpy as np
import pytest

from radsph.cli import main
from radsph.output.plots import flow_rate

PNG = b"\x89PNG\r\n\x1a\n"


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == PNG and path.stat().st_size > 1000


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("plots")
    fakesim.run(fakesim.make_model(), d, n_cycles=15, quiet=True)
    return d


def test_plots_after_run(run_dir):
    assert is_png(run_dir / "CASE_energies.png")
    assert is_png(run_dir / "CASE_sph_flow_1.png")


def test_plot_command(run_dir, tmp_path, capsys):
    csv = str(run_dir / "CASET01.csv")
    assert main(["plot", csv, "KINETIC ENERGY", "SPH_FLOW/1/*/FLOW", "--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["CASE_KINETIC_ENERGY.png", "CASE_SPH_FLOW_1_1_FLOW.png",
                     "CASE_SPH_FLOW_1_2_FLOW.png"]
    assert all(is_png(tmp_path / n) for n in names)
    out2 = tmp_path / "default"
    assert main(["plot", csv, "--out", str(out2)]) == 0
    assert is_png(out2 / "CASE_energies.png") and is_png(out2 / "CASE_sph_flow_1.png")
    assert main(["plot", csv, "NO SUCH COLUMN", "--out", str(tmp_path)]) == 2
    assert "no column matches" in capsys.readouterr().err


def test_flow_rate():
    t = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(flow_rate(t, 3.0 * t + 1.0), 3.0)


def test_flow_rate_of_particle_steps_reads_as_the_mean_flow():
    """A cumulated mass that jumps by one particle mass (0.004 kg every 2 ms: 2 kg/s) must
    not read as spikes: the windowed rate (15 particles wide) stays within 20 % of 2 kg/s
    away from the ends, where the raw centred difference would swing from 0 to 20 kg/s."""
    t = np.linspace(0.0, 1.5, 7501)
    m = 0.004 * np.floor(t / 0.002 + 1e-9)
    rate = flow_rate(t, m)
    inner = (t > 0.1) & (t < 1.4)
    assert np.all(np.abs(rate[inner] - 2.0) < 0.4)
