import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))


@pytest.fixture
def centroid_placement(monkeypatch):
    """Inlets put a new particle on its segment's centroid (the OpenRadioss source's rule)
    instead of the documented default, for tests of what the injection does besides
    placing it (test_placement_puts_the_particle_where_... covers both rules)."""
    from radsph.boundaries.inout.inlet import InletCondition

    monkeypatch.setattr(InletCondition, "placement", "centroid")
