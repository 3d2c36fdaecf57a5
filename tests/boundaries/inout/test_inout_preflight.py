"""Up-front warnings (reserve too small, uneven inlet segments) and the listing."""

import numpy as np
from inout_builders import (
    function,
    grid_surface,
    inlet_spec,
    make_model,
    make_nodes,
    make_state,
    points_spec,
)

from radsph.boundaries.inout import InOutSet
from radsph.boundaries.inout.preflight import needed_particles


def _set(n_reserve, dx=0.1, tstop=0.5, stretch=1.0):
    xyz, segs = grid_surface(2, 2, dx)
    xyz[:, 0] *= np.array([1.0, 1.0, stretch]).repeat(3)  # last column of nodes moved
    spec = inlet_spec(9, segs, Dist=0.25, rho=1000.0, vn_fct=1)
    model = make_model([spec], xyz, [function(1, [0.0, 0.25, 0.5], [0.0, 2.0, 2.0])],
                       tstop=tstop)
    # mp = rho dx^3: segments of area dx^2 match the lattice spacing
    state = make_state(np.zeros((0, 3)), n_reserve, mp=1000.0 * dx ** 3, h=0.11)
    return InOutSet(model, state, make_nodes(xyz))


def test_reserve_estimate_and_warning():
    inout = _set(10)
    inlet = inout.conditions[0]
    # integral of rho |Vn| = 1000 * (0.25 + 0.5) = 750 per unit area; A = 0.01, mp = 1
    assert needed_particles(inlet, 0.5) == 4 * 7
    assert any("needs about 28 reserve particles" in w for w in inout.warnings)
    assert not any("area" in w for w in inout.warnings)
    assert _set(40).warnings == []


def test_uneven_inlet_segments_are_reported():
    inout = _set(1000, stretch=1.5)
    text = "\n".join(inout.warnings)
    assert "2 of 4 inlet segments" in text


def test_listing_describes_every_condition():
    lines = _set(40).listing_lines()
    text = "\n".join(lines)
    assert "/SPH/INOUT/9" in text and "INLET" in text and "part 1" in text
    assert "segments 4" in text and "area 0.04" in text and "Dist 0.25" in text


def test_reversed_outlet_and_overlapping_zones_are_reported():
    x = np.array([[0.05, 0.05, z] for z in np.arange(0.05, 1.0, 0.1)])
    # fluid below z = 0.9; a correct outlet there has its normal -z (into the fluid)
    good = points_spec(2, 2, [0, 0, 0.9], [0, 1, 0.9], [1, 0, 0.9], Dist=0.3)
    reversed_ = points_spec(2, 2, [0, 0, 0.9], [1, 0, 0.9], [0, 1, 0.9], Dist=0.3)
    overlapping = points_spec(3, 2, [0, 0, 0.8], [0, 1, 0.8], [1, 0, 0.8], Dist=0.3)
    x = np.vstack([x, [[0.05, 0.05, 0.95]]])
    for specs, expect in (([good], []), ([reversed_], ["point out of the fluid"]),
                          ([good, overlapping], ["overlap"])):
        state = make_state(x[x[:, 2] < 0.9] if specs[0] is reversed_ else x, 0, h=0.11)
        inout = InOutSet(make_model(specs), state, None)
        got = [w for w in inout.warnings if "Dist =" not in w]
        assert len(got) == len(expect) and all(
            e in w for e, w in zip(expect, got, strict=True)), got


def test_a_part_fed_by_an_inlet_needs_an_outflow_that_holds_the_pressure():
    """OB-1 b's finding (validation/FINDINGS.md): behind an inlet a continuity outlet, or a
    frontier whose lc is not below half its distance from the inlet, leaves the pressure
    level free; a pressure outlet or a short lc holds it.  No outflow: nothing to say."""
    dx = 0.1
    xyz, segs = grid_surface(2, 2, dx)                 # the inlet at z = 0, normal +z
    plane = ([0, 0, 1.0], [0, 1, 1.0], [1, 0, 1.0])    # the outflows at z = 1, normal -z
    cases = (([], False), ([points_spec(2, 2, *plane, fct_IDP=1)], False),
             ([points_spec(2, 2, *plane)], "continuity outlet (fct_IDP = 0)"),
             ([points_spec(2, 3, *plane, lc=0.2)], False),
             ([points_spec(2, 3, *plane, lc=0.6)], "frontier with lc = 0.6"),
             ([points_spec(2, 2, *plane), points_spec(3, 2, *plane, fct_IDP=1)], False))
    for outflows, expect in cases:
        model = make_model([inlet_spec(1, segs, Dist=0.25, rho=1000.0, vn_fct=1)] + outflows,
                           xyz, [function(1, [0.0, 1.0], [1.0, 1.0])], tstop=0.1)
        state = make_state(np.zeros((0, 3)), 1000, mp=1000.0 * dx ** 3, h=0.11)
        got = [w for w in InOutSet(model, state, make_nodes(xyz)).warnings
               if "holds its pressure" in w]
        if expect:
            assert len(got) == 1 and expect in got[0] and "/SPH/INOUT/1" in got[0], got
        else:
            assert got == [], (outflows, got)
