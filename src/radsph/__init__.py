"""radsph: SPH fluid solver for Radioss decks with the /SPH/INOUT open boundaries.

Python API::

    import radsph
    model = radsph.read_deck("model_0000.rad")
    result = radsph.run("model_0000.rad", out="results", threads=2)
"""

__version__ = "0.1.0"


def read_deck(path, engine=None, ignore_unsupported=False):
    """Read and check a starter deck (and its engine deck); return the :class:`Model`."""
    from radsph.deck import read_deck as _read

    return _read(path, engine=engine, ignore_unsupported=ignore_unsupported)


def run(path, out=None, threads=None, engine=None, **options):
    """Run a deck to its ``/RUN`` Tstop; return a result with time histories and state."""
    from radsph.cycle import run as _run

    return _run(path, out=out, threads=threads, engine=engine, **options)
