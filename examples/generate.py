"""Write the example decks of ``examples/`` (issue 4 item 9) from the validation builders.

    python examples/generate.py

Each folder gets a deck pair whose first comment lines state the expected result; every
deck runs with ``radsph run DECK`` in under a minute on two cores.

* ``inlet/``    impulsive inlet into water at rest (OB-3a): a shock of the Rankine-Hugoniot
                pressure p1 = 11977 Pa runs away from the inlet at 11.98 m/s;
* ``outlet/``   plug flow through a channel ending at a general outlet with P = 0 (OB-1a):
                the outlet passes rho U A = 2 kg/s and switches the fluid off;
* ``frontier/`` a Gaussian pulse leaving through a non-reflective frontier with lc = 10 sigma
                (OB-4): reflected / incident peak 0.0585 (the closed end reflects ~1);
* ``section/``  an inlet filling an empty channel (OB-2) with a control section at x = 5 dx:
                0.6 kg injected (600 particles), 2 kg/s through the section;
* ``channel/``  ``channel_0000.rad``: the README's main example, inlet + outlet (P = 0) +
                three control sections (OB-1a), every flow rho U A = 2 kg/s.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))

from radsph.validation.cases import ob1_plug_flow, ob2_filling, ob3_waves, ob4_nrf  # noqa: E402

EXAMPLES = {
    "inlet": (ob3_waves, 200, "3a", [
        "Expected: a shock leaves the inlet (Vn = 1 m/s, rho_in = 1091.1) into water at",
        "rest; behind it p = 11977 Pa (Rankine-Hugoniot for this EOS, within 2 %),",
        "rho = 1091.1; at Tstop it is near x = 0.82 m. The TH probes at 0.25, 0.5, 0.75 m",
        "(/TH/SPHCEL) see the jump at about 0.019, 0.040, 0.061 s.",
    ]),
    "outlet": (ob1_plug_flow, 10, "a", [
        "Expected: plug flow at U = 1 m/s through a free-slip channel; the general outlet",
        "(P = 0) at x = 0.5 m passes rho U A = 2 kg/s (/TH/SPH_FLOW FLOW slope, within",
        "0.5 %), switches about 3000 particles off and returns them to the reserve; p = 0",
        "and rho = 1000 in the channel; active mass constant within one layer (0.02 kg).",
    ]),
    "frontier": (ob4_nrf, 10, "lc10", [
        "Expected: a Gaussian pressure pulse (A = 100 Pa, sigma = 0.05 m) leaves through",
        "the non-reflective frontier (lc = 10 sigma, P_inf = 0) at x = 1 m; the reflected",
        "peak seen at x = 0.75 m is 0.0585 of the incident one (within 0.02); the",
        "listing prints the cutoff frequency fc = c / (4 pi lc) = 1.59 Hz.",
    ]),
    "section": (ob2_filling, 10, None, [
        "Expected: the inlet fills an empty channel at U = 1 m/s for 0.3 s: 0.6 kg",
        "injected (600 particles, within 0.5 % plus one layer of 0.02 kg); the control",
        "section at x = 0.05 m counts 2 kg/s once the front has passed it (/TH/SPH_FLOW).",
    ]),
}

CHANNEL = [
    "Expected: plug flow at U = 1 m/s; inlet, control sections at x = L/4, L/2, 3L/4",
    "and the outlet (P = 0) all pass rho U A = 2 kg/s (within 0.5 %); p = 0,",
    "rho = 1000; the listing prints the mass balance of every condition and the",
    "identity active + reserve = total at every output.",
]


def _with_comment(text: str, lines: list[str]) -> str:
    head, rest = text.split("\n", 1)
    return head + "\n" + "".join(f"# {s}\n" for s in lines) + rest


def write(name: str, mod, resolution, variant, lines, root: str = "ROOT") -> Path:
    folder = HERE / name
    b = mod.build(resolution, variant)
    starter = b.write(folder)
    (folder / "case.json").unlink(missing_ok=True)
    engine = folder / "ROOT_0001.rad"
    s_text = _with_comment(starter.read_text(), lines)
    e_text = _with_comment(engine.read_text(), lines)
    if root != "ROOT":
        s_text = s_text.replace("/BEGIN\nROOT\n", f"/BEGIN\n{root}\n", 1)
        e_text = e_text.replace("/RUN/ROOT/", f"/RUN/{root}/", 1)
        starter.unlink()
        engine.unlink()
        starter, engine = folder / f"{root}_0000.rad", folder / f"{root}_0001.rad"
    starter.write_text(s_text)
    engine.write_text(e_text)
    return starter


def main() -> None:
    for name, (mod, res, variant, lines) in EXAMPLES.items():
        print(write(name, mod, res, variant, lines, root=name))
    print(write("channel", ob1_plug_flow, 10, "a", CHANNEL, root="channel"))


if __name__ == "__main__":
    main()
